#include "multiarm/planning/time_adjustment/collision_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <unordered_map>

#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"

namespace multiarm::planning::time_adjustment {

// ---------------------------------------------------------------- DisplacementBound

DisplacementBound DisplacementBound::linear(double rate) {
  if (!std::isfinite(rate) || rate < 0.0)
    throw Error("DisplacementBound::linear: rate must be finite and >= 0, got " + formatValue(rate));
  return DisplacementBound({0.0, rate});
}

DisplacementBound DisplacementBound::fromSamples(std::vector<double> samples) {
  if (samples.size() < 2)
    throw Error("DisplacementBound::fromSamples: need at least 2 samples, got " + std::to_string(samples.size()));
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!std::isfinite(samples[k]))
      throw Error("DisplacementBound::fromSamples: samples[" + std::to_string(k) + "] is " + formatValue(samples[k]));
    if (k > 0 && samples[k] < samples[k - 1])
      throw Error("DisplacementBound::fromSamples: samples[" + std::to_string(k) + "] = " + formatValue(samples[k]) +
                  " decreases");
  }
  const double first = samples.front();
  for (double& v : samples) v -= first;
  return DisplacementBound(std::move(samples));
}

double DisplacementBound::operator()(double s) const {
  const double n = static_cast<double>(samples_.size() - 1);
  const double x = std::clamp(s, 0.0, 1.0) * n;
  const auto k = std::min(static_cast<std::size_t>(x), samples_.size() - 2);
  const double f = x - static_cast<double>(k);
  return samples_[k] + f * (samples_[k + 1] - samples_[k]);
}

double DisplacementBound::maxRate() const {
  const double n = static_cast<double>(samples_.size() - 1);
  double m = 0.0;
  for (std::size_t k = 0; k + 1 < samples_.size(); ++k) m = std::max(m, (samples_[k + 1] - samples_[k]) * n);
  return m;
}

double DisplacementBound::radius(double a, double c, double b) const {
  const double ac = (*this)(c);
  return std::max(ac - (*this)(a), (*this)(b)-ac);
}

// ---------------------------------------------------------------- CollisionMap::compute

namespace {

// Calls f(i, j, size) on the four quadrants of a cell, in the order the quadtree visits them.
template <typename F>
void quadrants(int i, int j, int size, F&& f) {
  const int half = size / 2;
  f(i, j, half);
  f(i + half, j, half);
  f(i, j + half, half);
  f(i + half, j + half, half);
}

struct Builder {
  const ClearanceFunction& clearance;  // the first worker's; clearance_ is the one used
  const DisplacementBound& bound1;
  const DisplacementBound& bound2;
  const CollisionMapRequest& request;
  int n;     // finest cells per axis
  double h;  // finest cell width
  std::vector<MapCell> leaves;
  long evaluations = 0;
  long work = 0;
  bool timed_out = false;
  // Evaluations keyed by the point on the half-cell lattice; value and the `needed` it was
  // asked with (a value >= needed is only a lower bound, see ClearanceFunction).
  struct Cached {
    double value, needed;
    long work;  // of the evaluation (CollisionMapRequest::work)
  };
  std::unordered_map<std::uint64_t, Cached> cache;
  const ClearanceFunction* clearance_ = nullptr;  // the evaluating worker's function
  int worker = 0;                                 // its index

  double eval(int x2, int y2, double needed) {
    const std::uint64_t key = (static_cast<std::uint64_t>(x2) << 32) | static_cast<std::uint32_t>(y2);
    auto it = cache.find(key);
    if (it != cache.end() && (it->second.value < it->second.needed || needed <= it->second.needed))
      return it->second.value;
    const long before = request.work ? request.work(worker) : 0;
    const double v = (*clearance_)(0.5 * h * x2, 0.5 * h * y2, needed);
    const long cost = request.work ? request.work(worker) - before : 1;
    ++evaluations;
    work += cost;
    cache[key] = {v, needed, cost};
    return v;
  }

  // Settles the cell: pushes it as a leaf (true) or leaves it to be split (false).
  bool settle(int i, int j, int size, int depth) {
    if (timed_out || request.deadline.passed()) {
      timed_out = true;
      leaves.push_back({i, j, size, false});  // unevaluated: obstacle
      return true;
    }
    if (depth >= request.min_depth) {
      const double a1 = i * h, b1 = (i + size) * h, a2 = j * h, b2 = (j + size) * h;
      const double c1 = 0.5 * (a1 + b1), c2 = 0.5 * (a2 + b2);
      const double r = bound1.radius(a1, c1, b1) + bound2.radius(a2, c2, b2);
      // Strictly above r: the closed cell has clearance > 0 everywhere.
      const double needed = r + 1e-12;
      const double cl = eval(2 * i + size, 2 * j + size, needed);
      if (cl > r) {
        leaves.push_back({i, j, size, true});
        return true;
      }
      if (depth >= request.max_depth) {
        leaves.push_back({i, j, size, false});
        return true;
      }
      if (depth >= request.interior_depth && cl <= 0.0) {
        const double tiny = 1e-12;
        const bool inside = eval(2 * i, 2 * j, tiny) <= 0.0 && eval(2 * (i + size), 2 * j, tiny) <= 0.0 &&
                            eval(2 * i, 2 * (j + size), tiny) <= 0.0 &&
                            eval(2 * (i + size), 2 * (j + size), tiny) <= 0.0;
        if (inside) {
          leaves.push_back({i, j, size, false});
          return true;
        }
      }
    }
    return false;
  }

  void visit(int i, int j, int size, int depth) {
    if (settle(i, j, size, depth)) return;
    quadrants(i, j, size, [&](int qi, int qj, int qsize) { visit(qi, qj, qsize, depth + 1); });
  }
};

}  // namespace

CollisionMap CollisionMap::compute(const ClearanceFunction& clearance, const DisplacementBound& bound1,
                                   const DisplacementBound& bound2, const CollisionMapRequest& request) {
  if (!clearance) throw Error("CollisionMap::compute: clearance function is empty");
  CollisionMapRequest one = request;
  one.threads = 1;  // one function: one thread
  return compute([&](int) { return clearance; }, bound1, bound2, one);
}

CollisionMap CollisionMap::compute(const ClearanceFactory& make, const DisplacementBound& bound1,
                                   const DisplacementBound& bound2, const CollisionMapRequest& request) {
  if (!make) throw Error("CollisionMap::compute: clearance factory is empty");
  if (request.max_depth < 1 || request.max_depth > 12)
    throw Error("CollisionMapRequest.max_depth must be in 1..12, got " + std::to_string(request.max_depth));
  if (request.min_depth < 0 || request.min_depth > request.max_depth)
    throw Error("CollisionMapRequest.min_depth must be in 0..max_depth, got " + std::to_string(request.min_depth));
  if (request.interior_depth < 0)
    throw Error("CollisionMapRequest.interior_depth must be >= 0, got " + std::to_string(request.interior_depth));
  if (request.threads < 1)
    throw Error("CollisionMapRequest.threads must be >= 1, got " + std::to_string(request.threads));

  CollisionMap map;
  map.depth_ = request.max_depth;
  map.n_ = 1 << request.max_depth;
  // The subtrees at split depth, in the order the recursive visit reaches them (so that their
  // leaves, concatenated, are the leaves of one visit from the root).
  const int split = std::min(kMapSplitDepth, request.min_depth);
  struct Root {
    int i, j, size;
  };
  std::vector<Root> roots;
  std::function<void(int, int, int, int)> collect = [&](int i, int j, int size, int depth) {
    if (depth == split) {
      roots.push_back({i, j, size});
      return;
    }
    quadrants(i, j, size, [&](int qi, int qj, int qsize) { collect(qi, qj, qsize, depth + 1); });
  };
  collect(0, 0, map.n_, 0);
  const int workers = std::min<int>(request.threads, 1 << (2 * request.max_depth));
  std::vector<ClearanceFunction> functions;
  for (int w = 0; w < workers; ++w) {
    functions.push_back(make(w));
    if (!functions.back()) throw Error("CollisionMap::compute: clearance factory returned an empty function");
  }
  // Each subtree at split depth is one "group" with its own evaluation cache: its evaluations are
  // the points it queries. One thread visits each group recursively. More threads need more,
  // smaller tasks than 16 groups (the obstacle boundary, where the work is, crosses a few of
  // them): the cells down to the task depth are settled level by level, each cell with a cache
  // holding its ancestors' evaluations, and the cells left at the task depth are visited
  // recursively, one task each. The leaves and the evaluation count are the same: whether a cell
  // is a leaf depends only on values, not on the cache (a value obtained with a larger `needed`
  // settles a query for a smaller one the same way), a point is evaluated once per group (a
  // centre is queried before any corner at the same point, only by its descendants, and always
  // with a larger `needed`; corners all with the same), so the count is the number of distinct
  // points a group queries, counted here as the union of its tasks' keys; the points two tasks
  // of a group share are corners, evaluated with the same `needed`, so they get the same value
  // either way.
  const int task_depth = workers == 1 ? split : std::min(request.max_depth, split + 2);
  struct Node {
    int i, j, size, depth, group;
    int first_child = -1;  // index of its first of four children when it was split above the task depth
    std::vector<std::pair<std::uint64_t, Builder::Cached>> inherited;  // its ancestors' evaluations
    std::vector<MapCell> leaves;                                       // settled: its leaves
    std::vector<std::pair<std::uint64_t, long>> keys;                  // the points it queried, their work
    long evaluations = 0, work = 0;
    bool timed_out = false;
  };
  std::vector<Node> nodes;
  nodes.reserve(roots.size());
  for (std::size_t k = 0; k < roots.size(); ++k)
    nodes.push_back(
        Node{roots[k].i, roots[k].j, roots[k].size, split, static_cast<int>(k), -1, {}, {}, {}, 0, 0, false});
  auto runNode = [&](Node& node, int worker, bool recurse) {
    Builder b{functions[0], bound1, bound2, request, map.n_, 1.0 / map.n_, {}, 0, 0, false, {}};
    b.clearance_ = &functions[static_cast<std::size_t>(worker)];
    b.worker = worker;
    b.cache.reserve(recurse && task_depth == split ? 1024 : 64);
    for (const auto& [key, value] : node.inherited) b.cache.emplace(key, value);
    bool settled = true;
    if (recurse) {
      b.visit(node.i, node.j, node.size, node.depth);
    } else {
      settled = b.settle(node.i, node.j, node.size, node.depth);
    }
    node.leaves = std::move(b.leaves);
    node.timed_out = b.timed_out;
    node.evaluations = b.evaluations;
    node.work = b.work;
    if (task_depth != split) {
      node.keys.reserve(b.cache.size());
      for (const auto& [key, value] : b.cache) node.keys.emplace_back(key, value.work);
    }
    if (!settled) {
      // Children inherit every evaluation so far (the node's own and its ancestors').
      node.inherited.clear();
      for (const auto& entry : b.cache) node.inherited.push_back(entry);
    }
    return settled;
  };
  std::size_t level_begin = 0;
  for (int depth = split; depth < task_depth; ++depth) {
    const std::size_t level_end = nodes.size();
    // A few dozen evaluations: on this thread (a loop's join costs more on a loaded machine).
    std::vector<char> settled(level_end - level_begin, 1);
    for (std::size_t k = level_begin; k < level_end; ++k) settled[k - level_begin] = runNode(nodes[k], 0, false);
    for (std::size_t k = level_begin; k < level_end; ++k) {
      if (settled[k - level_begin]) continue;
      nodes[k].first_child = static_cast<int>(nodes.size());
      const Node parent = nodes[k];  // copied: the pushes below may move nodes
      quadrants(parent.i, parent.j, parent.size, [&](int qi, int qj, int qsize) {
        nodes.push_back(Node{qi, qj, qsize, depth + 1, parent.group, -1, parent.inherited, {}, {}, 0, 0, false});
      });
      nodes[k].inherited.clear();
    }
    level_begin = level_end;
  }
  parallelFor(static_cast<int>(nodes.size() - level_begin), workers,
              [&](int k, int worker) { runNode(nodes[level_begin + static_cast<std::size_t>(k)], worker, true); });
  // Leaves in the order of one recursive visit from the root.
  std::function<void(const Node&)> gather = [&](const Node& node) {
    if (node.first_child < 0) {
      map.leaves_.insert(map.leaves_.end(), node.leaves.begin(), node.leaves.end());
      return;
    }
    for (int c = 0; c < 4; ++c) gather(nodes[static_cast<std::size_t>(node.first_child + c)]);
  };
  std::vector<std::vector<std::pair<std::uint64_t, long>>> group_keys(roots.size());
  for (const Node& node : nodes) {
    auto& keys = group_keys[static_cast<std::size_t>(node.group)];
    if (task_depth != split) keys.insert(keys.end(), node.keys.begin(), node.keys.end());
    map.timed_out_ = map.timed_out_ || node.timed_out;
  }
  for (std::size_t g = 0; g < roots.size(); ++g) {
    gather(nodes[g]);
    auto& keys = group_keys[g];
    if (task_depth == split) {
      map.evaluations_ += nodes[g].evaluations;  // one visit per group: its own count
      map.work_ += nodes[g].work;
      continue;
    }
    // A point's work is the same in every task that evaluated it (the same value, see above).
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
               keys.end());
    map.evaluations_ += static_cast<long>(keys.size());
    for (const auto& [key, work] : keys) map.work_ += work;
  }
  map.blocked_.assign(static_cast<std::size_t>(map.n_) * map.n_, 0);
  for (const MapCell& c : map.leaves_) {
    if (c.free) continue;
    for (int y = c.j; y < c.j + c.size; ++y)
      for (int x = c.i; x < c.i + c.size; ++x) map.blocked_[static_cast<std::size_t>(y) * map.n_ + x] = 1;
    map.obstacle_cells_ += static_cast<long>(c.size) * c.size;
  }
  return map;
}

// ---------------------------------------------------------------- queries

namespace {
// Finest-cell index range [lo, hi] covering [a, b] (closed); a degenerate range on a cell
// boundary takes the cell above it, which is conservative.
std::pair<int, int> cellRange(double a, double b, int n) {
  const double x0 = std::clamp(a, 0.0, 1.0) * n, x1 = std::clamp(b, 0.0, 1.0) * n;
  int lo = static_cast<int>(std::floor(x0));
  int hi = std::max(lo, static_cast<int>(std::ceil(x1)) - 1);
  lo = std::clamp(lo, 0, n - 1);
  hi = std::clamp(hi, 0, n - 1);
  return {lo, hi};
}
}  // namespace

bool CollisionMap::rectangleFree(double s1a, double s1b, double s2a, double s2b) const {
  if (obstacle_cells_ == 0) return true;
  if (s1b < s1a) std::swap(s1a, s1b);
  if (s2b < s2a) std::swap(s2a, s2b);
  const auto [i0, i1] = cellRange(s1a, s1b, n_);
  const auto [j0, j1] = cellRange(s2a, s2b, n_);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (blocked_[static_cast<std::size_t>(j) * n_ + i]) return false;
  return true;
}

bool CollisionMap::segmentFree(double s1a, double s2a, double s1b, double s2b) const {
  if (obstacle_cells_ == 0) return true;
  // Pieces no longer than half a cell per axis; their bounding boxes cover the segment.
  const double span = std::max(std::abs(s1b - s1a), std::abs(s2b - s2a));
  const int pieces = std::max(1, static_cast<int>(std::ceil(span * n_ * 2.0)));
  for (int k = 0; k < pieces; ++k) {
    const double f0 = static_cast<double>(k) / pieces, f1 = static_cast<double>(k + 1) / pieces;
    if (!rectangleFree(s1a + f0 * (s1b - s1a), s1a + f1 * (s1b - s1a), s2a + f0 * (s2b - s2a), s2a + f1 * (s2b - s2a)))
      return false;
  }
  return true;
}

}  // namespace multiarm::planning::time_adjustment

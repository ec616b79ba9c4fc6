#pragma once
/// @file
/// The collision map of two robots on fixed paths (Lee & Lee; Chang's Traveling Length vs
/// Sampling Time graph, thesis sec. 4.2): the set of path-parameter pairs (s1, s2) ∈ [0,1]² at
/// which the robots collide or come closer than the safety distance.
///
/// Computed adaptively and certified, not sampled on a grid: for a cell [a1,b1]×[a2,b2] with
/// centre c, no point of robot i moves more than r_i = max(A_i(c_i) − A_i(a_i), A_i(b_i) − A_i(c_i))
/// inside the cell, where A_i is a non-decreasing displacement bound of robot i along its path
/// (DisplacementBound). Distance is 1-Lipschitz in the bodies' displacements, so
/// clearance(c) > r_1 + r_2 proves the closed cell free. Cells that cannot be proved free are
/// split (quadtree) down to CollisionMapRequest::max_depth; what is left unproved is the
/// obstacle region, a union of cells. A schedule avoiding those cells is free in continuous
/// time, not only at samples.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "multiarm/planning/types/deadline.hpp"

namespace multiarm::planning::time_adjustment {

/// A non-decreasing bound A(s), s ∈ [0,1], on how far any point of a robot moves along its path:
/// for all a ≤ b, every point moves at most A(b) − A(a) [m] while s goes from a to b.
/// Stored as samples at s = k/n (linear in between), A(0) = 0.
class DisplacementBound {
 public:
  /// A(s) = rate · s: a constant Lipschitz bound of @p rate [m per unit s].
  /// @throws multiarm::Error when rate is negative or not finite.
  static DisplacementBound linear(double rate);
  /// From samples A(k/n), k = 0..n (n ≥ 1), non-decreasing, first 0.
  /// Between samples A is linear, so the samples must already include any sub-sample motion.
  /// @throws multiarm::Error on fewer than 2 samples, a decrease, or a non-finite value.
  static DisplacementBound fromSamples(std::vector<double> samples);

  /// A(s) [m], s clamped to [0, 1].
  double operator()(double s) const;
  /// Upper bound on how far any point moves for parameters in [a, b] from its position at c ∈ [a, b] [m].
  double radius(double a, double c, double b) const;
  /// A(1): the bound over the whole path [m].
  double total() const { return samples_.back(); }
  /// Largest slope dA/ds of the piecewise-linear bound [m per unit s].
  double maxRate() const;

 private:
  explicit DisplacementBound(std::vector<double> samples) : samples_(std::move(samples)) {}
  std::vector<double> samples_;
};

/// Clearance of the two robots at (s1, s2) [m]: distance minus safety distance, ≤ 0 when they
/// touch or violate it. @p needed is the value that would settle the query: an evaluator may
/// return any value ≥ needed when the true clearance is ≥ needed (e.g. a capped FCL distance).
using ClearanceFunction = std::function<double(double s1, double s2, double needed)>;

/// Makes the clearance function of worker @p worker (0 .. threads − 1) of a parallel build; each
/// function it returns is called from one thread only (give each its own CollisionWorld copy).
using ClearanceFactory = std::function<ClearanceFunction(int worker)>;

/// Settings of the adaptive construction.
struct CollisionMapRequest {
  /// Finest cells are 2^-max_depth of each axis (7 → 128 × 128), 1..12.
  int max_depth = 7;
  /// Cells coarser than this are always split, never classified (guards against a thin
  /// obstacle hidden between the samples of a coarse cell), 0..max_depth.
  int min_depth = 2;
  /// A cell at depth ≥ interior_depth whose centre and four corners all have clearance ≤ 0 is
  /// kept as obstacle without splitting (it lies inside the obstacle region when that region is
  /// convex at the cell's scale). Conservative either way: it can only remove free space.
  /// Set it to max_depth + 1 to split every unproved cell to the finest level.
  int interior_depth = 4;
  /// Past it no cell is evaluated any more: the cells left are obstacle (conservative) and the
  /// map is timed_out(), so it proves nothing about the free space. Default: never.
  types::Deadline deadline;
  /// Threads that build the map (compute with a ClearanceFactory; 1 with a single function).
  /// The quadtree is always cut into the 4^split_depth subtrees at depth split_depth =
  /// min(kMapSplitDepth, min_depth), each built with its own evaluation cache, so the leaves and
  /// the evaluation count are the same for any thread count.
  int threads = 1;
  /// Optional: the work counter of worker w's clearance function (e.g. its distance queries so
  /// far). Read around each evaluation, it gives CollisionMap::work(): the work of the
  /// evaluations of one sequential build, the same for any thread count (a parallel build
  /// evaluates a few points twice, see compute). Empty: each evaluation counts 1.
  std::function<long(int worker)> work;
};

/// Depth at which the quadtree is cut into independent subtrees (16 at depth 2).
inline constexpr int kMapSplitDepth = 2;

/// One leaf of the quadtree. Coordinates are in finest cells: the cell covers
/// [i·h, (i+size)·h] × [j·h, (j+size)·h] with h = 2^-max_depth.
struct MapCell {
  int i = 0, j = 0;
  int size = 1;
  bool free = false;  ///< proved free (true) or obstacle (false)
};

/// A certified collision map over [0,1]². Immutable once built.
class CollisionMap {
 public:
  /// Builds the map adaptively (see file comment).
  /// @throws multiarm::Error on request values out of range.
  static CollisionMap compute(const ClearanceFunction& clearance, const DisplacementBound& bound1,
                              const DisplacementBound& bound2, const CollisionMapRequest& request = {});
  /// The same map built by request.threads workers, worker w evaluating with make(w).
  /// @throws multiarm::Error on request values out of range (threads < 1 too).
  static CollisionMap compute(const ClearanceFactory& make, const DisplacementBound& bound1,
                              const DisplacementBound& bound2, const CollisionMapRequest& request);

  int depth() const { return depth_; }
  /// Finest cells per axis, 2^depth.
  int resolution() const { return n_; }
  /// Width of a finest cell in s.
  double cellSize() const { return 1.0 / n_; }
  /// Leaves of the quadtree (free and obstacle).
  const std::vector<MapCell>& leaves() const { return leaves_; }
  /// True when finest cell (i, j) lies in an obstacle leaf; out-of-range cells are free.
  bool blocked(int i, int j) const {
    return i >= 0 && j >= 0 && i < n_ && j < n_ && blocked_[static_cast<std::size_t>(j) * n_ + i] != 0;
  }
  /// True when the closed rectangle [s1a, s1b] × [s2a, s2b] touches no obstacle cell.
  bool rectangleFree(double s1a, double s1b, double s2a, double s2b) const;
  /// True when the closed segment from (s1a, s2a) to (s1b, s2b) touches no obstacle cell
  /// (every finest cell the segment's bounding box covers along its length is checked).
  bool segmentFree(double s1a, double s2a, double s1b, double s2b) const;
  /// True when nothing is blocked.
  bool empty() const { return obstacle_cells_ == 0; }
  /// Obstacle area as a fraction of the map (finest cells blocked / n²).
  double obstacleFraction() const { return static_cast<double>(obstacle_cells_) / (static_cast<double>(n_) * n_); }
  /// Clearance evaluations made while building (by one sequential build: the same for any thread count).
  long evaluations() const { return evaluations_; }
  /// The work of those evaluations by CollisionMapRequest::work (evaluations() without it).
  long work() const { return work_; }
  /// The request's deadline passed while building: unevaluated cells were kept as obstacle, so
  /// a missing schedule on this map proves nothing.
  bool timed_out() const { return timed_out_; }

 private:
  CollisionMap() = default;
  int depth_ = 0, n_ = 1;
  std::vector<MapCell> leaves_;
  std::vector<std::uint8_t> blocked_;
  long obstacle_cells_ = 0;
  long evaluations_ = 0;
  long work_ = 0;
  bool timed_out_ = false;
};

/// A curve drawn on an exported map (io/png_collision_map.hpp), in map coordinates (s1, s2).
struct MapCurve {
  std::vector<double> s1, s2;
};

}  // namespace multiarm::planning::time_adjustment

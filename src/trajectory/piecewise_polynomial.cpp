#include "multiarm/trajectory/piecewise_polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unsupported/Eigen/Polynomials>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

namespace {

/// Degrees up to this are solved by bracketing (below); higher ones by Eigen's companion matrix.
constexpr int kMaxBracketedDegree = 12;

double horner(const double* c, int n, double x) {
  double v = c[n];
  for (int k = n - 1; k >= 0; --k) v = v * x + c[k];
  return v;
}

/// The root of the polynomial in [a, b] where it changes sign once (fa·fb < 0): Newton steps
/// kept inside the shrinking bracket, bisection when a step leaves it.
double bracketedRoot(const double* c, const double* d, int n, double a, double b, double fa) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    const double fx = horner(c, n, x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double dfx = horner(d, n - 1, x);
    double next = dfx != 0.0 ? x - fx / dfx : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x)) ||
        b - a <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x))) {
      return next;
    }
    x = next;
  }
  return x;
}

/// Real roots in [lo, hi] of c[0] + c[1] x + … + c[n] xⁿ (c[n] ≠ 0, 1 ≤ n ≤
/// kMaxBracketedDegree), ascending, appended to @p out. Between consecutive roots of the
/// derivative (found the same way, down to a line) the polynomial is monotone, so each sign
/// change there brackets exactly one root; a critical point where the value vanishes to
/// round-off is a double root. No allocation, no eigenvalue problem (the companion matrix costs
/// ~30 times more on the quintic pieces the planners check).
void bracketedRoots(const double* c, int n, double lo, double hi, std::vector<double>& out) {
  if (n == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) out.push_back(x);
    return;
  }
  double d[kMaxBracketedDegree];
  for (int k = 1; k <= n; ++k) d[k - 1] = static_cast<double>(k) * c[k];
  double breaks[kMaxBracketedDegree + 1];
  int count = 0;
  {
    std::vector<double> critical;
    critical.reserve(static_cast<std::size_t>(n));
    bracketedRoots(d, n - 1, lo, hi, critical);
    for (double x : critical) breaks[count++] = x;
  }
  breaks[count++] = hi;
  const double span = std::max({std::abs(lo), std::abs(hi), 1.0});
  double scale = 0.0;
  for (int k = 0; k <= n; ++k) scale = std::max(scale, std::abs(c[k]) * std::pow(span, static_cast<double>(k)));
  const double zero = 1e-14 * scale;
  double a = lo, fa = horner(c, n, lo);
  if (fa == 0.0) out.push_back(lo);
  for (int i = 0; i < count; ++i) {
    const double b = breaks[i], fb = horner(c, n, b);
    if (fb == 0.0) {
      if (out.empty() || out.back() != b) out.push_back(b);
    } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
      out.push_back(bracketedRoot(c, d, n, a, b, fa));
    } else if (i + 1 < count && std::abs(fb) <= zero) {
      out.push_back(b);  // touches zero at a critical point: a double root
    }
    a = b;
    fa = fb;
  }
}

}  // namespace

namespace poly {

double evaluate(const Eigen::Ref<const Eigen::VectorXd>& c, double x) {
  double v = 0.0;
  for (Eigen::Index k = c.size() - 1; k >= 0; --k) v = v * x + c[k];
  return v;
}

double evaluate(const double* c, int n, double x) { return n > 0 ? horner(c, n - 1, x) : 0.0; }

int derivativeInto(const double* c, int n, int order, double* out) {
  if (order >= n) return 0;
  for (int k = order; k < n; ++k) {
    double f = 1.0;
    for (int i = 0; i < order; ++i) f *= static_cast<double>(k - i);
    out[k - order] = f * c[k];
  }
  return n - order;
}

double derivativeAt(const Eigen::Ref<const Eigen::VectorXd>& c, int order, double x) {
  constexpr int kShort = 16;
  const int n = static_cast<int>(c.size());
  if (n > kShort) {
    const Eigen::VectorXd d = derivative(c, order);
    return evaluate(d, x);
  }
  double d[kShort];
  return evaluate(d, derivativeInto(c.data(), n, order, d), x);
}

Eigen::VectorXd derivative(const Eigen::Ref<const Eigen::VectorXd>& c, int order) {
  Eigen::VectorXd d = c;
  for (int o = 0; o < order; ++o) {
    if (d.size() <= 1) return Eigen::VectorXd();
    Eigen::VectorXd next(d.size() - 1);
    for (Eigen::Index k = 1; k < d.size(); ++k) next[k - 1] = static_cast<double>(k) * d[k];
    d = next;
  }
  return d;
}

namespace {

/// realRootsIn() on c[0 .. size-1], appending to @p roots (which it does not clear).
void realRootsInto(const double* c, Eigen::Index size, double lo, double hi, std::vector<double>& roots) {
  double scale = 0.0;
  for (Eigen::Index k = 0; k < size; ++k) scale = std::max(scale, std::abs(c[k]));
  if (scale == 0.0) return;
  // Drop leading coefficients that are negligible on [lo, hi]: their term never exceeds
  // round-off of the others, and a tiny leading coefficient makes the companion matrix blow up.
  const double span = std::max({std::abs(lo), std::abs(hi), 1.0});
  Eigen::Index n = size - 1;
  while (n > 0 && std::abs(c[n]) * std::pow(span, static_cast<double>(n)) <= 1e-14 * scale) --n;
  if (n == 0) return;
  const auto in_range = [&](double x) {
    const double eps = 1e-12 * std::max(1.0, hi - lo);
    return x >= lo - eps && x <= hi + eps;
  };
  if (n == 1) {
    const double x = -c[0] / c[1];
    if (in_range(x)) roots.push_back(std::clamp(x, lo, hi));
    return;
  }
  if (n == 2) {
    const double a = c[2], b = c[1], cc = c[0];
    const double disc = b * b - 4.0 * a * cc;
    if (disc < 0.0) {
      // A (near-)double root: the vertex. Harmless to include: it is inside the segment.
      const double x = -b / (2.0 * a);
      if (disc > -1e-12 * b * b && in_range(x)) roots.push_back(std::clamp(x, lo, hi));
      return;
    }
    // Numerically stable quadratic formula.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    const double x1 = q / a;
    if (in_range(x1)) roots.push_back(std::clamp(x1, lo, hi));
    if (q != 0.0) {
      const double x2 = cc / q;
      if (in_range(x2)) roots.push_back(std::clamp(x2, lo, hi));
    }
    return;
  }
  if (n <= kMaxBracketedDegree) {
    bracketedRoots(c, static_cast<int>(n), lo, hi, roots);
    return;
  }
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver;
  solver.compute(Eigen::Map<const Eigen::VectorXd>(c, n + 1));
  for (Eigen::Index i = 0; i < solver.roots().size(); ++i) {
    const std::complex<double> r = solver.roots()[i];
    // Nearly real roots are kept: evaluating at a point inside the segment can only
    // under-, never over-estimate a maximum, and a missed double root of h' is an
    // inflection of h, not an extremum.
    if (std::abs(r.imag()) <= 1e-7 * std::max(1.0, std::abs(r.real())) && in_range(r.real())) {
      roots.push_back(std::clamp(r.real(), lo, hi));
    }
  }
}

}  // namespace

std::vector<double> realRootsIn(const Eigen::Ref<const Eigen::VectorXd>& c, double lo, double hi) {
  std::vector<double> roots;
  if (c.size() > 0) realRootsInto(c.data(), c.size(), lo, hi, roots);
  return roots;
}

Eigen::VectorXd quinticHermite(double p0, double v0, double a0, double p1, double v1, double a1, double h) {
  Eigen::VectorXd c(6);
  const double dp = p1 - p0, h2 = h * h, h3 = h2 * h;
  c << p0, v0, a0 / 2.0, (20.0 * dp - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
      (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h3 * h),
      (12.0 * dp - 6.0 * (v1 + v0) * h + (a1 - a0) * h2) / (2.0 * h3 * h2);
  return c;
}

}  // namespace poly

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> knots, std::vector<Eigen::VectorXd> coefficients)
    : knots_(std::move(knots)), coefficients_(std::move(coefficients)) {
  if (coefficients_.empty()) throw Error("piecewise polynomial: at least one segment is needed");
  if (knots_.size() != coefficients_.size() + 1) {
    throw Error("piecewise polynomial: " + std::to_string(knots_.size()) + " knots for " +
                std::to_string(coefficients_.size()) + " segments (need segments + 1)");
  }
  for (size_t i = 0; i < knots_.size(); ++i) {
    if (!std::isfinite(knots_[i])) {
      throw Error("piecewise polynomial: knots[" + std::to_string(i) + "] = " + formatValue(knots_[i]) +
                  " is not finite");
    }
    if (i > 0 && !(knots_[i] > knots_[i - 1])) {
      throw Error("piecewise polynomial: knots[" + std::to_string(i) + "] = " + formatValue(knots_[i]) +
                  " is not after knots[" + std::to_string(i - 1) + "] = " + formatValue(knots_[i - 1]));
    }
  }
  for (size_t s = 0; s < coefficients_.size(); ++s) {
    if (coefficients_[s].size() == 0) {
      throw Error("piecewise polynomial: segment " + std::to_string(s) + " has no coefficients");
    }
    if (!coefficients_[s].allFinite()) {
      throw Error("piecewise polynomial: segment " + std::to_string(s) + " has a non-finite coefficient");
    }
  }
}

PiecewisePolynomial PiecewisePolynomial::constant(double value, double t0, double duration) {
  return PiecewisePolynomial({t0, t0 + duration}, {Eigen::VectorXd::Constant(1, value)});
}

double PiecewisePolynomial::segmentStart(int s) const {
  if (s < 0 || s >= segmentCount())
    throw Error("piecewise polynomial: segment index " + std::to_string(s) + " out of range");
  return knots_[static_cast<size_t>(s)];
}

double PiecewisePolynomial::segmentDuration(int s) const {
  return knots_[static_cast<size_t>(s) + 1] - segmentStart(s);
}

const Eigen::VectorXd& PiecewisePolynomial::coefficients(int s) const {
  if (s < 0 || s >= segmentCount())
    throw Error("piecewise polynomial: segment index " + std::to_string(s) + " out of range");
  return coefficients_[static_cast<size_t>(s)];
}

int PiecewisePolynomial::segmentIndex(double t) const {
  // The segment whose start is the last knot <= t; the end knot belongs to the last segment.
  const auto it = std::upper_bound(knots_.begin() + 1, knots_.end() - 1, t);
  return static_cast<int>(it - (knots_.begin() + 1));
}

double PiecewisePolynomial::derivative(double t, int order) const {
  if (order < 0) throw Error("piecewise polynomial: negative derivative order " + std::to_string(order));
  double x = 0.0;
  int s = 0;
  if (t < knots_.front()) {
    if (order > 0) return 0.0;  // clamped: at rest before the start
  } else if (t >= knots_.back()) {
    if (order > 0 && t > knots_.back()) return 0.0;  // clamped: at rest after the end
    s = segmentCount() - 1;
    x = segmentDuration(s);
  } else {
    s = segmentIndex(t);
    x = t - knots_[static_cast<size_t>(s)];
  }
  const Eigen::VectorXd& c = coefficients_[static_cast<size_t>(s)];
  // Horner on the derivative without building it: Σ_k c_k k!/(k-order)! x^(k-order).
  double v = 0.0;
  for (Eigen::Index k = c.size() - 1; k >= order; --k) {
    double f = 1.0;
    for (int j = 0; j < order; ++j) f *= static_cast<double>(k - j);
    v = v * x + f * c[k];
  }
  return v;
}

void PiecewisePolynomial::evaluate(double t, double& position, double& velocity, double& acceleration) const noexcept {
  int s = 0;
  double x = 0.0;
  if (t < knots_.front() || t > knots_.back()) {
    const bool before = t < knots_.front();
    s = before ? 0 : segmentCount() - 1;
    x = before ? 0.0 : knots_.back() - knots_[static_cast<size_t>(s)];
    position = poly::evaluate(coefficients_[static_cast<size_t>(s)], x);
    velocity = 0.0;
    acceleration = 0.0;
    return;
  }
  s = segmentIndex(t);
  x = t - knots_[static_cast<size_t>(s)];
  // Simultaneous Horner for h, h', h''/2.
  const Eigen::VectorXd& c = coefficients_[static_cast<size_t>(s)];
  const Eigen::Index d = c.size() - 1;
  double p = c[d], v = 0.0, a = 0.0;
  for (Eigen::Index k = d - 1; k >= 0; --k) {
    a = a * x + v;
    v = v * x + p;
    p = p * x + c[k];
  }
  position = p;
  velocity = v;
  acceleration = 2.0 * a;
}

double PiecewisePolynomial::maxAbsDerivative(int order, int segment) const {
  const Eigen::VectorXd& c = coefficients(segment);
  const Eigen::Index size = c.size() - order;  // coefficients of the order-th derivative
  if (size <= 0) return 0.0;
  const double T = segmentDuration(segment);
  if (c.size() > kMaxBracketedDegree + 1) {
    const Eigen::VectorXd d = poly::derivative(c, order);
    double peak = std::max(std::abs(d[0]), std::abs(poly::evaluate(d, T)));
    for (double x : poly::realRootsIn(poly::derivative(d, 1), 0.0, T))
      peak = std::max(peak, std::abs(poly::evaluate(d, x)));
    return peak;
  }
  // Without allocating: this runs for every joint and piece of every timing the planners check.
  double d[kMaxBracketedDegree + 1], dd[kMaxBracketedDegree + 1];
  for (Eigen::Index k = 0; k < size; ++k) {
    double f = 1.0;
    for (int j = 0; j < order; ++j) f *= static_cast<double>(k + order - j);
    d[k] = f * c[k + order];
  }
  for (Eigen::Index k = 1; k < size; ++k) dd[k - 1] = static_cast<double>(k) * d[k];
  const int n = static_cast<int>(size) - 1;
  double peak = std::max(std::abs(d[0]), std::abs(horner(d, n, T)));
  if (n >= 1) {
    thread_local std::vector<double> roots;
    roots.clear();
    poly::realRootsInto(dd, n, 0.0, T, roots);
    for (double x : roots) peak = std::max(peak, std::abs(horner(d, n, x)));
  }
  return peak;
}

ValueRange PiecewisePolynomial::range(int segment) const {
  const Eigen::VectorXd& c = coefficients(segment);
  const double t0 = segmentStart(segment), T = segmentDuration(segment);
  ValueRange r;
  r.min = r.max = poly::evaluate(c, 0.0);
  r.min_time = r.max_time = t0;
  auto consider = [&](double x) {
    const double v = poly::evaluate(c, x);
    if (v < r.min) r.min = v, r.min_time = t0 + x;
    if (v > r.max) r.max = v, r.max_time = t0 + x;
  };
  consider(T);
  if (c.size() > 2)
    for (double x : poly::realRootsIn(poly::derivative(c, 1), 0.0, T)) consider(x);
  return r;
}

ValueRange PiecewisePolynomial::range() const {
  ValueRange r = range(0);
  for (int s = 1; s < segmentCount(); ++s) {
    const ValueRange q = range(s);
    if (q.min < r.min) r.min = q.min, r.min_time = q.min_time;
    if (q.max > r.max) r.max = q.max, r.max_time = q.max_time;
  }
  return r;
}

double PiecewisePolynomial::maxAbsDerivative(int order) const {
  double peak = 0.0;
  for (int s = 0; s < segmentCount(); ++s) peak = std::max(peak, maxAbsDerivative(order, s));
  return peak;
}

double PiecewisePolynomial::integratedSquaredJerk() const {
  double total = 0.0;
  std::vector<double> powers;
  for (int s = 0; s < segmentCount(); ++s) {
    const Eigen::VectorXd j = poly::derivative(coefficients_[static_cast<size_t>(s)], 3);
    if (j.size() == 0) continue;
    // ∫_0^T (Σ j_a x^a)(Σ j_b x^b) dx = Σ_ab j_a j_b T^(a+b+1) / (a+b+1).
    const double T = segmentDuration(s);
    // T^(a+b+1) by repeated multiplication (std::pow dominated the report's figures).
    powers.resize(static_cast<size_t>(2 * j.size()));
    powers[0] = T;
    for (size_t k = 1; k < powers.size(); ++k) powers[k] = powers[k - 1] * T;
    for (Eigen::Index a = 0; a < j.size(); ++a) {
      for (Eigen::Index b = 0; b < j.size(); ++b) {
        total += j[a] * j[b] * powers[static_cast<size_t>(a + b)] / static_cast<double>(a + b + 1);
      }
    }
  }
  return total;
}

PiecewisePolynomial PiecewisePolynomial::timeScaled(double factor) const {
  if (!(factor > 0.0) || !std::isfinite(factor)) {
    throw Error("piecewise polynomial: time-scaling factor must be positive and finite, got " + formatValue(factor));
  }
  std::vector<double> knots(knots_.size());
  for (size_t i = 0; i < knots_.size(); ++i) knots[i] = knots_[0] + (knots_[i] - knots_[0]) * factor;
  std::vector<Eigen::VectorXd> coefficients = coefficients_;
  for (auto& c : coefficients) {
    double f = 1.0;
    for (Eigen::Index k = 0; k < c.size(); ++k, f /= factor) c[k] *= f;
  }
  return PiecewisePolynomial(std::move(knots), std::move(coefficients));
}

std::vector<double> sampleTimes(const std::vector<double>& knots, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw Error("sample times: dt must be positive and finite, got " + formatValue(dt));
  if (knots.empty()) return {};
  const double t0 = knots.front(), t1 = knots.back();
  const double n = std::floor((t1 - t0) / dt);
  const long steps = static_cast<long>(n);
  const double tol = 1e-9 * dt;
  std::vector<double> merged;
  merged.reserve(static_cast<size_t>(n) + 1 + knots.size());
  // Knots out of order (no polynomial has them) are merged as sorted; the grid still runs from
  // the first given to the last given.
  std::vector<double> sorted_copy;
  if (!std::is_sorted(knots.begin(), knots.end())) {
    sorted_copy = knots;
    std::sort(sorted_copy.begin(), sorted_copy.end());
  }
  const std::vector<double>& ks = sorted_copy.empty() ? knots : sorted_copy;
  // Every dt from t0 and every knot, ascending; a time within tol of the one before is dropped,
  // and an exact knot value replaces a k·dt value that is a rounding away from it.
  auto add = [&](double t, bool knot) {
    if (t > t1) return;
    if (!merged.empty() && t - merged.back() <= tol) {
      if (knot || std::binary_search(ks.begin(), ks.end(), t)) merged.back() = t;
      return;
    }
    merged.push_back(t);
  };
  // Both sequences ascending: merged in one pass as the grid is generated (on a tie the grid
  // value first), without building either (a 30 s motion has 30 000 samples at 1 ms; sorting
  // them together, then copying, dominated the stop count of a 2,000 s motion).
  size_t i = 0;
  for (long k = 0; k <= steps; ++k) {
    const double g = t0 + static_cast<double>(k) * dt;
    for (; i < ks.size() && ks[i] < g; ++i) add(ks[i], true);
    add(g, false);
  }
  for (; i < ks.size(); ++i) add(ks[i], true);
  return merged;
}

double PiecewisePolynomial::position(double t, int& segment) const {
  const int last = segmentCount() - 1;
  int s = 0;
  double x = 0.0;
  if (t < knots_.front()) {
    s = 0;
  } else if (t >= knots_.back()) {
    s = last;
    x = segmentDuration(s);
  } else {
    // The segment segmentIndex(t) finds: knots_[s] <= t < knots_[s + 1], the last one from its start on.
    s = std::clamp(segment, 0, last);
    auto holds = [&](int k) {
      return (k == 0 || knots_[static_cast<size_t>(k)] <= t) && (k == last || t < knots_[static_cast<size_t>(k) + 1]);
    };
    if (!holds(s)) {
      if (s < last && holds(s + 1)) {
        ++s;
      } else if (s > 0 && holds(s - 1)) {
        --s;
      } else {
        s = segmentIndex(t);
      }
    }
    x = t - knots_[static_cast<size_t>(s)];
  }
  segment = s;
  // derivative(t, 0)'s Horner, term for term.
  const Eigen::VectorXd& c = coefficients_[static_cast<size_t>(s)];
  double v = 0.0;
  for (Eigen::Index k = c.size() - 1; k >= 0; --k) v = v * x + 1.0 * c[k];
  return v;
}

}  // namespace multiarm::trajectory

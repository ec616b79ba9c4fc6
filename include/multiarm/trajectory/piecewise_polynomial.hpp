#pragma once
/// @file
/// A scalar piecewise polynomial in real time (seconds): the representation every
/// joint profile of thesis ch. 3 (4-3-4, 3-5-3, five-cubic, splines) is stored in.

#include <Eigen/Core>
#include <vector>

namespace multiarm::trajectory {

/// Exact extremes of a piecewise polynomial (or one of its segments) and where they are.
struct ValueRange {
  double min = 0.0;       ///< smallest value [its unit]
  double max = 0.0;       ///< largest value [its unit]
  double min_time = 0.0;  ///< a time where min is taken [s]
  double max_time = 0.0;  ///< a time where max is taken [s]
};

/// h(τ) on [τ_0, τ_S] made of S segments. Segment s covers [τ_s, τ_{s+1}] and is
///   h_s(τ) = Σ_k c_{s,k} (τ − τ_s)^k,
/// i.e. coefficients in ascending powers of the time since the segment's start, in
/// real units ([unit/s^k]). This is the thesis's normalized form (eqs. 3.2–3.8) with
/// the 1/t_i^k factors folded into the coefficients. Immutable.
///
/// Outside [τ_0, τ_S] the value is clamped: position holds the end value and all
/// derivatives are zero there. At a knot τ_s (0 < s < S) the segment starting there
/// is used, so boundaries are exact (h_s(τ_s) = c_{s,0}).
class PiecewisePolynomial {
 public:
  /// @param knots S+1 strictly increasing finite times [s].
  /// @param coefficients S vectors, each non-empty and finite (degree = size − 1).
  /// @throws multiarm::Error naming the knot/segment index and value otherwise.
  PiecewisePolynomial(std::vector<double> knots, std::vector<Eigen::VectorXd> coefficients);

  /// A constant value over [t0, t0 + duration] (one segment).
  static PiecewisePolynomial constant(double value, double t0, double duration);

  int segmentCount() const { return static_cast<int>(coefficients_.size()); }
  /// Knot times τ_0..τ_S [s] (S+1 entries).
  const std::vector<double>& knots() const { return knots_; }
  double startTime() const { return knots_.front(); }                 ///< τ_0 [s]
  double endTime() const { return knots_.back(); }                    ///< τ_S [s]
  double duration() const { return knots_.back() - knots_.front(); }  ///< [s]
  double segmentStart(int s) const;                                   ///< τ_s [s]
  double segmentDuration(int s) const;                                ///< τ_{s+1} − τ_s [s]
  /// Coefficients c_{s,0..deg} of segment s (ascending powers of τ − τ_s, real time).
  const Eigen::VectorXd& coefficients(int s) const;
  /// Index of the segment used at time t (clamped to [0, S−1]).
  int segmentIndex(double t) const;

  /// The `order`-th time derivative at t (0 position, 1 velocity, 2 acceleration, 3 jerk...).
  double derivative(double t, int order) const;
  double position(double t) const { return derivative(t, 0); }  ///< h(t)
  /// h(t), the same value as position(t), starting the segment search at @p segment (a hint,
  /// any value) and leaving there the segment used: a caller whose times move little between
  /// calls (a map's neighbouring cells, samples in order) skips the binary search.
  double position(double t, int& segment) const;
  double velocity(double t) const { return derivative(t, 1); }      ///< dh/dτ
  double acceleration(double t) const { return derivative(t, 2); }  ///< d²h/dτ²
  double jerk(double t) const { return derivative(t, 3); }          ///< d³h/dτ³
  /// Position, velocity and acceleration at t in one pass (same clamping as derivative()).
  void evaluate(double t, double& position, double& velocity, double& acceleration) const noexcept;

  /// Exact max over [τ_s, τ_{s+1}] of |d^order h/dτ^order|, from the end points and the
  /// real roots of the next derivative (companion-matrix eigenvalues), not sampling.
  double maxAbsDerivative(int order, int segment) const;
  /// Exact max over the whole profile of |d^order h/dτ^order|.
  double maxAbsDerivative(int order) const;
  /// Exact range of h over segment s: its ends and the real roots of dh/dτ inside.
  ValueRange range(int segment) const;
  /// Exact range of h over the whole profile.
  ValueRange range() const;
  /// ∫ (d³h/dτ³)² dτ over the whole profile, exactly [unit²/s⁵].
  double integratedSquaredJerk() const;

  /// The same motion slowed down by `factor` > 0: g(τ) = h(τ_0 + (τ − τ_0)/factor);
  /// durations × factor, velocities / factor, accelerations / factor².
  PiecewisePolynomial timeScaled(double factor) const;

 private:
  std::vector<double> knots_;
  std::vector<Eigen::VectorXd> coefficients_;
};

/// Sample times of [t0, t1]: t0, t0 + dt, t0 + 2dt, ... plus every knot, sorted, with
/// duplicates closer than 1e-9·dt merged and t1 always last.
/// @throws multiarm::Error when dt is not positive and finite.
std::vector<double> sampleTimes(const std::vector<double>& knots, double dt);

/// Polynomial helpers on coefficient vectors in ascending powers (exposed for the profiles).
namespace poly {
/// Value of Σ c_k x^k (Horner).
double evaluate(const Eigen::Ref<const Eigen::VectorXd>& c, double x);
/// Coefficients of the `order`-th derivative (empty vector → zero polynomial).
Eigen::VectorXd derivative(const Eigen::Ref<const Eigen::VectorXd>& c, int order);
/// Quintic Hermite coefficients (ascending powers of τ ∈ [0, h]) matching position p, velocity v
/// and acceleration a at both ends of a segment of duration h > 0.
Eigen::VectorXd quinticHermite(double p0, double v0, double a0, double p1, double v1, double a1, double h);
/// Σ c_k x^k for c[0..n) (n = 0: the zero polynomial), without allocating.
double evaluate(const double* c, int n, double x);
/// Coefficients of the `order`-th derivative of c[0..n) written to out (room for n values);
/// returns their count (0: the zero polynomial). Allocates nothing.
int derivativeInto(const double* c, int n, int order, double* out);
/// The `order`-th derivative of Σ c_k x^k at x (allocates nothing up to 16 coefficients).
double derivativeAt(const Eigen::Ref<const Eigen::VectorXd>& c, int order, double x);
/// Real roots of Σ c_k x^k inside [lo, hi] (tiny leading coefficients are dropped).
std::vector<double> realRootsIn(const Eigen::Ref<const Eigen::VectorXd>& c, double lo, double hi);
}  // namespace poly

}  // namespace multiarm::trajectory

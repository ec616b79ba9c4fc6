#include "multiarm/trajectory/profiles.hpp"

#include <Eigen/LU>
#include <Eigen/SparseLU>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

namespace {

// ---------------------------------------------------------------------------------
// One assembler for every profile. Each segment s is h_s(x) = Σ_k a_{s,k} x^k in the
// normalized time x = (τ − τ_s)/T_s ∈ [0, 1] (thesis eq. 3.3); real-time derivatives are
// h_s^(o)(x)/T_s^o (eqs. 3.7–3.8). The unknowns are all a_{s,k}; the rows are the
// boundary conditions of the thesis, written directly:
//   point 0:      h_0(0) = θ0,  h_0'(0) = v0 T_0,  h_0''(0) = a0 T_0²
//   interior i:   h_{i−1}(1) = θ_i and h_i(0) = θ_i        (a prescribed knot), or
//                 h_{i−1}(1) − h_i(0) = 0                  (a free point, five-cubic)
//                 continuity of velocity and acceleration across the knot
//   point S:      h_{S−1}(1) = θf, h_{S−1}'(1) = vf T, h_{S−1}''(1) = af T²
// The matrix depends on the durations only; the right-hand side holds one column per joint.
// ---------------------------------------------------------------------------------

constexpr int kMaxDenseUnknowns = 20;  // five cubics; every fixed profile fits on the stack
constexpr double kSingularPivot = 1e-13;

struct Layout {
  int segments = 0;
  int degree[kMaxDenseUnknowns] = {};  // used for the fixed profiles
  bool uniform_cubic = false;          // spline: every segment is a cubic
  /// For point i (0..S): index of its prescribed knot, or −1 for a free point.
  int knot_of_point(int i) const {
    if (five_cubic) {
      static constexpr int map[6] = {0, 1, -1, -1, 2, 3};
      return map[i];
    }
    if (!free_end_points) return i;
    // Spline with two free points, the midpoints of the first and last knot intervals.
    if (i == 0) return 0;
    if (i == 1 || i == segments - 1) return -1;
    return i == segments ? segments - 2 : i - 1;
  }
  bool five_cubic = false;
  /// Spline imposing a0 and af: a free point splits the first and the last interval.
  bool free_end_points = false;
  bool impose_end_accelerations = true;
  int deg(int s) const { return uniform_cubic ? 3 : degree[s]; }
};

/// Where a row's right-hand side comes from.
struct RowSource {
  int knot = -1;       // knots(j, knot)
  int boundary = -1;   // 0 v0, 1 a0, 2 vf, 3 af
  double scale = 0.0;  // boundary value × scale
};

Layout layoutFor(ProfileType type, int knot_count, bool spline_end_accelerations) {
  Layout L;
  switch (type) {
    case ProfileType::FourThreeFour:
      L.segments = 3;
      L.degree[0] = 4, L.degree[1] = 3, L.degree[2] = 4;
      break;
    case ProfileType::ThreeFiveThree:
      L.segments = 3;
      L.degree[0] = 3, L.degree[1] = 5, L.degree[2] = 3;
      break;
    case ProfileType::FiveCubic:
      L.segments = 5;
      L.uniform_cubic = true;
      L.five_cubic = true;
      break;
    case ProfileType::CubicSpline:
      L.segments = knot_count - 1;
      L.uniform_cubic = true;
      L.impose_end_accelerations = false;
      break;
    case ProfileType::TimeOptimal:
      break;  // rejected by validate(): no polynomial system
  }
  if (type == ProfileType::CubicSpline && spline_end_accelerations) {
    L.segments = knot_count + 1;
    L.free_end_points = true;
    L.impose_end_accelerations = true;
  }
  return L;
}

/// k!/(k−o)!
double fallingFactorial(int k, int o) {
  double f = 1.0;
  for (int j = 0; j < o; ++j) f *= static_cast<double>(k - j);
  return f;
}

/// Calls add(row, col, value) for every matrix entry, fills `sources`, returns the unknown count.
template <typename Add>
int assemble(const Layout& L, const Eigen::Ref<const Eigen::VectorXd>& T, Add&& add, RowSource* sources) {
  const int S = L.segments;
  int offsets[kMaxDenseUnknowns + 1];
  std::vector<int> big_offsets;  // only for long splines
  int* off = offsets;
  if (S + 1 > kMaxDenseUnknowns + 1) {
    big_offsets.resize(static_cast<size_t>(S) + 1);
    off = big_offsets.data();
  }
  off[0] = 0;
  for (int s = 0; s < S; ++s) off[s + 1] = off[s] + L.deg(s) + 1;

  int row = 0;
  // h_s^(o)(x) at x ∈ {0, 1}, times `scale`, into row r.
  const auto derivativeAt = [&](int r, int s, int o, bool at_end, double scale) {
    const int d = L.deg(s);
    if (!at_end) {
      if (o <= d) add(r, off[s] + o, scale * fallingFactorial(o, o));
      return;
    }
    for (int k = o; k <= d; ++k) add(r, off[s] + k, scale * fallingFactorial(k, o));
  };
  const auto source = [&](int knot, int boundary, double scale) {
    sources[row] = RowSource{knot, boundary, scale};
    ++row;
  };

  // Start point.
  derivativeAt(row, 0, 0, false, 1.0);
  source(L.knot_of_point(0), -1, 0.0);
  derivativeAt(row, 0, 1, false, 1.0);
  source(-1, 0, T[0]);
  if (L.impose_end_accelerations) {
    derivativeAt(row, 0, 2, false, 1.0);
    source(-1, 1, T[0] * T[0]);
  }
  // Interior points.
  for (int i = 1; i < S; ++i) {
    const int a = i - 1, b = i;
    const int knot = L.knot_of_point(i);
    if (knot >= 0) {
      derivativeAt(row, a, 0, true, 1.0);
      source(knot, -1, 0.0);
      derivativeAt(row, b, 0, false, 1.0);
      source(knot, -1, 0.0);
    } else {
      derivativeAt(row, a, 0, true, 1.0);
      derivativeAt(row, b, 0, false, -1.0);
      source(-1, -1, 0.0);
    }
    // Rows scaled by m^o, m = min(T_a, T_b), so that their entries are O(1).
    const double m = std::min(T[a], T[b]);
    for (int o = 1; o <= 2; ++o) {
      derivativeAt(row, a, o, true, std::pow(m / T[a], o));
      derivativeAt(row, b, o, false, -std::pow(m / T[b], o));
      source(-1, -1, 0.0);
    }
  }
  // End point.
  const int last = S - 1;
  derivativeAt(row, last, 0, true, 1.0);
  source(L.knot_of_point(S), -1, 0.0);
  derivativeAt(row, last, 1, true, 1.0);
  source(-1, 2, T[last]);
  if (L.impose_end_accelerations) {
    derivativeAt(row, last, 2, true, 1.0);
    source(-1, 3, T[last] * T[last]);
  }
  if (row != off[S]) {
    // The layouts above are square by construction; this guards future edits.
    throw Error("profile: internal error, " + std::to_string(row) + " conditions for " + std::to_string(off[S]) +
                " unknowns");
  }
  return off[S];
}

double boundaryValue(const BoundaryConditions& bc, int which) {
  switch (which) {
    case 0:
      return bc.v0;
    case 1:
      return bc.a0;
    case 2:
      return bc.vf;
    default:
      return bc.af;
  }
}

const BoundaryConditions& boundaryOf(const ProfileRequest& r, int joint) {
  static const BoundaryConditions zero{};
  if (r.boundary.empty()) return zero;
  if (r.boundary.size() == 1) return r.boundary.front();
  return r.boundary[static_cast<size_t>(joint)];
}

void validate(const ProfileRequest& r) {
  const std::string name = profileTypeName(r.type);
  if (r.type == ProfileType::TimeOptimal) {
    throw Error(
        "profile time-optimal: not a fixed-duration polynomial profile; time a BlendedPath with "
        "timeOptimalTrajectory() (time_optimal.hpp)");
  }
  const int dof = static_cast<int>(r.knots.rows());
  const int K = static_cast<int>(r.knots.cols());
  if (dof < 1) throw Error("profile " + name + ": knots: no joints (0 rows)");
  const int need_knots = requiredKnotCount(r.type);
  if (need_knots > 0 && K != need_knots) {
    throw Error("profile " + name + ": knots: expected " + std::to_string(need_knots) + " (θ0, θ1, θ2, θf), got " +
                std::to_string(K));
  }
  if (need_knots < 0 && K < 2)
    throw Error("profile " + name + ": knots: expected at least 2, got " + std::to_string(K));
  const int S = segmentCountFor(r.type, K);
  if (r.durations.size() != S) {
    throw Error("profile " + name + ": durations: expected " + std::to_string(S) + " for " + std::to_string(K) +
                " knots, got " + std::to_string(r.durations.size()));
  }
  for (int s = 0; s < S; ++s) {
    const double d = r.durations[s];
    if (!std::isfinite(d) || !(d > 0.0)) {
      throw Error("profile " + name + ": durations[" + std::to_string(s) + "] must be positive and finite, got " +
                  formatValue(d));
    }
  }
  for (int j = 0; j < dof; ++j) {
    for (int k = 0; k < K; ++k) {
      if (!std::isfinite(r.knots(j, k))) {
        throw Error("profile " + name + ": knots[" + std::to_string(j) + "][" + std::to_string(k) +
                    "] is not finite: " + formatValue(r.knots(j, k)));
      }
    }
  }
  if (!std::isfinite(r.start_time))
    throw Error("profile " + name + ": start_time is not finite: " + formatValue(r.start_time));
  if (r.boundary.size() > 1 && static_cast<int>(r.boundary.size()) != dof) {
    throw Error("profile " + name + ": boundary: expected 0, 1 or " + std::to_string(dof) + " entries, got " +
                std::to_string(r.boundary.size()));
  }
  static const char* names[4] = {"v0", "a0", "vf", "af"};
  for (size_t j = 0; j < r.boundary.size(); ++j) {
    for (int w = 0; w < 4; ++w) {
      const double v = boundaryValue(r.boundary[j], w);
      if (!std::isfinite(v)) {
        throw Error("profile " + name + ": boundary[" + std::to_string(j) + "]." + names[w] +
                    " is not finite: " + formatValue(v));
      }
      if (r.type == ProfileType::CubicSpline && !r.spline_end_accelerations && (w == 1 || w == 3) && v != 0.0) {
        throw Error(
            "profile spline: boundary[" + std::to_string(j) + "]." + names[w] + " = " + formatValue(v) +
            ": a clamped cubic spline cannot impose end accelerations (set spline_end_accelerations, or use five-cubic)");
      }
    }
  }
}

/// The layout's segment durations: the request's, except for a spline with free end points,
/// whose first and last intervals are halved (one interval alone: in thirds).
Eigen::VectorXd segmentDurations(const ProfileRequest& r, const Layout& L) {
  if (!L.free_end_points) return r.durations;
  const Eigen::Index n = r.durations.size();
  Eigen::VectorXd T(n + 2);
  if (n == 1) {
    T.setConstant(r.durations[0] / 3.0);
    return T;
  }
  T[0] = T[1] = 0.5 * r.durations[0];
  T.segment(2, n - 2) = r.durations.segment(1, n - 2);
  T[n] = T[n + 1] = 0.5 * r.durations[n - 1];
  return T;
}

/// Builds the trajectory from the normalized solution X (unknowns × dof) on segments of
/// durations @p T.
template <typename Solution>
JointTrajectory toTrajectory(const ProfileRequest& r, const Layout& L, const Eigen::VectorXd& T, const Solution& X) {
  const int S = L.segments;
  std::vector<double> knots(static_cast<size_t>(S) + 1);
  knots[0] = r.start_time;
  for (int s = 0; s < S; ++s) knots[static_cast<size_t>(s) + 1] = knots[static_cast<size_t>(s)] + T[s];
  std::vector<PiecewisePolynomial> joints;
  joints.reserve(static_cast<size_t>(X.cols()));
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    std::vector<Eigen::VectorXd> coefficients(static_cast<size_t>(S));
    int offset = 0;
    for (int s = 0; s < S; ++s) {
      const int d = L.deg(s);
      Eigen::VectorXd c(d + 1);
      // Real-time coefficients: c_k = a_k / T^k.
      const double inv_T = 1.0 / T[s];
      double f = 1.0;
      for (int k = 0; k <= d; ++k, f *= inv_T) c[k] = X(offset + k, j) * f;
      coefficients[static_cast<size_t>(s)] = std::move(c);
      offset += d + 1;
    }
    joints.emplace_back(knots, std::move(coefficients));
  }
  return JointTrajectory(std::move(joints));
}

template <typename Rhs>
void fillRhs(const ProfileRequest& r, const RowSource* sources, int n, Rhs& B) {
  for (Eigen::Index j = 0; j < r.knots.rows(); ++j) {
    const BoundaryConditions& bc = boundaryOf(r, static_cast<int>(j));
    for (int i = 0; i < n; ++i) {
      const RowSource& src = sources[i];
      B(i, j) = src.knot >= 0       ? r.knots(j, src.knot)
                : src.boundary >= 0 ? boundaryValue(bc, src.boundary) * src.scale
                                    : 0.0;
    }
  }
}

std::string singularMessage(const ProfileRequest& r) {
  std::string d;
  for (Eigen::Index s = 0; s < r.durations.size(); ++s) d += (s ? "," : "") + formatValue(r.durations[s]);
  return "profile " + profileTypeName(r.type) + ": the boundary-condition system is singular for durations " + d;
}

}  // namespace

ProfileType parseProfileType(const std::string& text, const std::string& what) {
  if (text == "434") return ProfileType::FourThreeFour;
  if (text == "353") return ProfileType::ThreeFiveThree;
  if (text == "five-cubic") return ProfileType::FiveCubic;
  if (text == "spline") return ProfileType::CubicSpline;
  if (text == "time-optimal") return ProfileType::TimeOptimal;
  throw Error(what + ": unknown profile '" + text + "' (expected 434, 353, five-cubic, spline or time-optimal)");
}

std::string profileTypeName(ProfileType type) {
  switch (type) {
    case ProfileType::FourThreeFour:
      return "434";
    case ProfileType::ThreeFiveThree:
      return "353";
    case ProfileType::FiveCubic:
      return "five-cubic";
    case ProfileType::CubicSpline:
      return "spline";
    case ProfileType::TimeOptimal:
      return "time-optimal";
  }
  return "?";
}

int requiredKnotCount(ProfileType type) {
  return type == ProfileType::CubicSpline || type == ProfileType::TimeOptimal ? -1 : 4;
}

int segmentCountFor(ProfileType type, int knot_count) {
  switch (type) {
    case ProfileType::FourThreeFour:
    case ProfileType::ThreeFiveThree:
      return 3;
    case ProfileType::FiveCubic:
      return 5;
    case ProfileType::CubicSpline:
    case ProfileType::TimeOptimal:
      return knot_count - 1;
  }
  return 0;
}

JointTrajectory solveProfile(const ProfileRequest& request) {
  validate(request);
  const Layout L = layoutFor(request.type, static_cast<int>(request.knots.cols()), request.spline_end_accelerations);
  const Eigen::VectorXd T = segmentDurations(request, L);
  const Eigen::Index dof = request.knots.rows();
  int unknowns = 0;
  for (int s = 0; s < L.segments; ++s) unknowns += L.deg(s) + 1;

  if (unknowns <= kMaxDenseUnknowns) {
    // Small fixed profiles: a dense LU on the stack (no heap allocation for the system).
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDenseUnknowns, kMaxDenseUnknowns>;
    Mat A = Mat::Zero(unknowns, unknowns);
    RowSource sources[kMaxDenseUnknowns];
    assemble(
        L, T, [&](int r, int c, double v) { A(r, c) += v; }, sources);
    Eigen::PartialPivLU<Mat> lu(A);
    // Singular (or numerically so) when a pivot of U vanishes relative to the largest one:
    // cheaper than rcond() and enough here, since the rows are scaled to O(1).
    const auto pivots = lu.matrixLU().diagonal().cwiseAbs();
    if (!(pivots.minCoeff() > kSingularPivot * pivots.maxCoeff())) throw Error(singularMessage(request));
    Eigen::MatrixXd B(unknowns, dof);
    fillRhs(request, sources, unknowns, B);
    const Eigen::MatrixXd X = lu.solve(B);
    return toTrajectory(request, L, T, X);
  }

  // Long splines: the same system, banded, solved sparse.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(unknowns) * 6);
  std::vector<RowSource> sources(static_cast<size_t>(unknowns));
  assemble(
      L, T, [&](int r, int c, double v) { entries.emplace_back(r, c, v); }, sources.data());
  Eigen::SparseMatrix<double> A(unknowns, unknowns);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw Error(singularMessage(request));
  Eigen::MatrixXd B(unknowns, dof);
  fillRhs(request, sources.data(), unknowns, B);
  const Eigen::MatrixXd X = lu.solve(B);
  if (lu.info() != Eigen::Success || !X.allFinite()) throw Error(singularMessage(request));
  return toTrajectory(request, L, T, X);
}

PiecewisePolynomial solveProfile(ProfileType type, const Eigen::Ref<const Eigen::VectorXd>& knots,
                                 const Eigen::Ref<const Eigen::VectorXd>& durations, const BoundaryConditions& boundary,
                                 double start_time) {
  ProfileRequest r;
  r.type = type;
  r.knots = knots.transpose();
  r.durations = durations;
  r.boundary = {boundary};
  r.start_time = start_time;
  return solveProfile(r).joint(0);
}

PiecewisePolynomial profile434(const Eigen::Vector4d& knots, const Eigen::Vector3d& durations,
                               const BoundaryConditions& boundary) {
  return solveProfile(ProfileType::FourThreeFour, knots, durations, boundary);
}

PiecewisePolynomial profile353(const Eigen::Vector4d& knots, const Eigen::Vector3d& durations,
                               const BoundaryConditions& boundary) {
  return solveProfile(ProfileType::ThreeFiveThree, knots, durations, boundary);
}

PiecewisePolynomial profileFiveCubic(const Eigen::Vector4d& knots, const Eigen::Matrix<double, 5, 1>& durations,
                                     const BoundaryConditions& boundary) {
  return solveProfile(ProfileType::FiveCubic, knots, durations, boundary);
}

PiecewisePolynomial cubicSpline(const Eigen::Ref<const Eigen::VectorXd>& waypoints,
                                const Eigen::Ref<const Eigen::VectorXd>& durations, double v0, double vf) {
  BoundaryConditions bc;
  bc.v0 = v0;
  bc.vf = vf;
  return solveProfile(ProfileType::CubicSpline, waypoints, durations, bc);
}

}  // namespace multiarm::trajectory

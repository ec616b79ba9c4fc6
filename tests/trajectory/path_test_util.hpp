#pragma once
/// @file
/// Helpers shared by the blended-path and time-optimal tests.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <random>

namespace multiarm::test {

/// dof × K waypoints with random steps of 0.2–1.5 per joint (never two equal in a row).
inline Eigen::MatrixXd randomWaypoints(std::mt19937& rng, int dof, int K) {
  std::uniform_real_distribution<double> step(0.2, 1.5), sign(-1.0, 1.0);
  Eigen::MatrixXd w(dof, K);
  w.col(0).setZero();
  for (int k = 1; k < K; ++k) {
    for (int j = 0; j < dof; ++j) w(j, k) = w(j, k - 1) + step(rng) * (sign(rng) < 0 ? -1.0 : 1.0);
  }
  return w;
}

/// Euclidean distance from q to the polyline through the columns of w.
inline double distanceToPolyline(const Eigen::VectorXd& q, const Eigen::MatrixXd& w) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k + 1 < w.cols(); ++k) {
    const Eigen::VectorXd a = w.col(k), d = w.col(k + 1) - w.col(k);
    const double L2 = d.squaredNorm();
    const double t = L2 > 0.0 ? std::clamp((q - a).dot(d) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - a - t * d).norm());
  }
  return best;
}

}  // namespace multiarm::test

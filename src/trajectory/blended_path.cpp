#include "multiarm/trajectory/blended_path.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

namespace {

constexpr double kDuplicateDistance = 1e-12;    // merged waypoints [joint units]
constexpr double kCollinearAngle = 1e-9;        // below this turn a corner is straight [rad]
constexpr double kReversalAngle = M_PI - 1e-6;  // above this a blend would stop anyway: a break
constexpr double kMidDeviation = 3.0 / 16.0;    // deviation / (ℓ sin θ) at λ = 1/2
constexpr double kSliver = 1e-12;               // shorter lines (relative to the path) are dropped

std::string field(const char* name, Eigen::Index i) {
  return std::string("blended path: ") + name + "[" + std::to_string(i) + "]";
}

}  // namespace

BlendedPath::BlendedPath(const BlendedPathRequest& r) {
  const Eigen::Index dof = r.waypoints.rows(), K = r.waypoints.cols();
  if (K < 2 || dof < 1) {
    throw Error("blended path: waypoints is " + std::to_string(dof) + " x " + std::to_string(K) +
                ": needs at least 1 joint and 2 waypoints");
  }
  for (Eigen::Index k = 0; k < K; ++k) {
    for (Eigen::Index j = 0; j < dof; ++j) {
      if (!std::isfinite(r.waypoints(j, k))) {
        throw Error(field("waypoints", k) + "[" + std::to_string(j) + "] = " + formatValue(r.waypoints(j, k)) +
                    ": must be finite");
      }
    }
  }
  if (!std::isfinite(r.tolerance) || r.tolerance < 0.0) {
    throw Error("blended path: tolerance = " + formatValue(r.tolerance) + ": must be finite and >= 0");
  }
  if (r.blend_scale.size() != 0 && r.blend_scale.size() != K) {
    throw Error("blended path: blend_scale has " + std::to_string(r.blend_scale.size()) + " entries, expected 0 or " +
                std::to_string(K) + " (one per waypoint)");
  }
  for (Eigen::Index k = 0; k < r.blend_scale.size(); ++k) {
    const double v = r.blend_scale[k];
    if (!(v >= 0.0 && v <= 1.0)) throw Error(field("blend_scale", k) + " = " + formatValue(v) + ": must be in [0, 1]");
  }

  // Distinct points (duplicates merged) and, for each request waypoint, its distinct index.
  std::vector<Eigen::VectorXd> p{r.waypoints.col(0)};
  std::vector<int> distinct_of(static_cast<size_t>(K), 0);
  for (Eigen::Index k = 1; k < K; ++k) {
    if ((r.waypoints.col(k) - p.back()).norm() > kDuplicateDistance) p.push_back(r.waypoints.col(k));
    distinct_of[static_cast<size_t>(k)] = static_cast<int>(p.size()) - 1;
  }
  const int P = static_cast<int>(p.size());
  if (P < 2) throw Error("blended path: all " + std::to_string(K) + " waypoints coincide: the path has length 0");
  // The request waypoint that stands for each distinct point (its first occurrence) sets the scale.
  std::vector<double> scale(static_cast<size_t>(P), 1.0);
  if (r.blend_scale.size() == K) {
    for (Eigen::Index k = K - 1; k >= 0; --k)
      scale[static_cast<size_t>(distinct_of[static_cast<size_t>(k)])] = r.blend_scale[k];
  }

  std::vector<double> seg_len(static_cast<size_t>(P - 1)), cum(static_cast<size_t>(P), 0.0);
  std::vector<Eigen::VectorXd> dir(static_cast<size_t>(P - 1));
  for (int i = 0; i + 1 < P; ++i) {
    const Eigen::VectorXd d = p[static_cast<size_t>(i + 1)] - p[static_cast<size_t>(i)];
    seg_len[static_cast<size_t>(i)] = d.norm();
    dir[static_cast<size_t>(i)] = d / d.norm();
    cum[static_cast<size_t>(i + 1)] = cum[static_cast<size_t>(i)] + seg_len[static_cast<size_t>(i)];
  }
  start_ = p.front();
  goal_ = p.back();
  length_ = cum.back();

  // Blend half-lengths, deviations and angles of the distinct corners.
  std::vector<double> half(static_cast<size_t>(P), 0.0), dev(static_cast<size_t>(P), 0.0),
      ang(static_cast<size_t>(P), 0.0);
  // Each corner's wish: the half-length that reaches the tolerance (0 where nothing is blended).
  std::vector<double> wish(static_cast<size_t>(P), 0.0);
  for (int i = 1; i + 1 < P; ++i) {
    const auto& u1 = dir[static_cast<size_t>(i - 1)];
    const auto& u2 = dir[static_cast<size_t>(i)];
    const double c = std::clamp(u1.dot(u2), -1.0, 1.0);
    const double theta = std::atan2((u2 - c * u1).norm(), c);
    ang[static_cast<size_t>(i)] = theta;
    if (theta >= kCollinearAngle && theta < kReversalAngle && r.tolerance > 0.0)
      wish[static_cast<size_t>(i)] = r.tolerance / (kMidDeviation * std::sin(theta));
  }
  // A corner can never use more than either of its segments: cap its wish there first (an almost
  // straight corner wishes for a huge blend, an infinite one at a huge tolerance).
  std::vector<double> capped(wish);
  for (int i = 1; i + 1 < P; ++i) {
    capped[static_cast<size_t>(i)] =
        std::min({wish[static_cast<size_t>(i)], seg_len[static_cast<size_t>(i - 1)], seg_len[static_cast<size_t>(i)]});
  }
  // The part of segment i (between corners i and i+1) corner i may use: all of it when both capped
  // wishes fit; else each gets at least half, and what one leaves the other may take (max-min fair),
  // so the two blends never overlap and a sharp corner keeps min(wish, L/2) beside a gentle one
  // (its jerk grows like ℓ⁻³; a share in proportion to the wishes gave it almost nothing). The first
  // and last segments have one blend only, which may take the whole segment: a repaired path's
  // short final set-down after a long transfer. The shares come from the unscaled wishes, so
  // shrinking one blend never grows another.
  auto share = [&](int i, int corner) {
    const double a = capped[static_cast<size_t>(i)], b = capped[static_cast<size_t>(i + 1)];
    const double L = seg_len[static_cast<size_t>(i)];
    if (a + b <= L) return L;
    const double other = corner == i ? b : a;
    return std::max(0.5 * L, L - other);
  };
  for (int i = 1; i + 1 < P; ++i) {
    const double theta = ang[static_cast<size_t>(i)];
    if (theta < kCollinearAngle) continue;
    double l = 0.0;
    if (wish[static_cast<size_t>(i)] > 0.0) {
      l = std::min({wish[static_cast<size_t>(i)], share(i - 1, i), share(i, i)});
      l *= scale[static_cast<size_t>(i)];
    }
    half[static_cast<size_t>(i)] = l;
    dev[static_cast<size_t>(i)] = kMidDeviation * l * std::sin(theta);
    if (l == 0.0) breaks_.push_back(cum[static_cast<size_t>(i)]);
  }

  // Pieces: line i runs from s = cum_i + ℓ_i to cum_{i+1} − ℓ_{i+1}; blend i around cum_i.
  for (int i = 0; i + 1 < P; ++i) {
    if (i > 0 && half[static_cast<size_t>(i)] > 0.0) {
      Piece b;
      b.blend = true;
      b.half = half[static_cast<size_t>(i)];
      b.s0 = std::max(0.0, cum[static_cast<size_t>(i)] - b.half);  // a blend may reach an end
      b.s1 = std::min(length_, cum[static_cast<size_t>(i)] + b.half);
      b.u1 = dir[static_cast<size_t>(i - 1)];
      b.u2 = dir[static_cast<size_t>(i)];
      b.a = p[static_cast<size_t>(i)] - b.half * b.u1;
      pieces_.push_back(std::move(b));
    }
    Piece line;
    line.s0 = cum[static_cast<size_t>(i)] + half[static_cast<size_t>(i)];
    line.s1 = cum[static_cast<size_t>(i + 1)] - half[static_cast<size_t>(i + 1)];
    line.u1 = dir[static_cast<size_t>(i)];
    line.a = p[static_cast<size_t>(i)] + half[static_cast<size_t>(i)] * line.u1;
    // A line fully eaten by its two blends (ℓ_i + ℓ_{i+1} = L_i) has zero length: skip it.
    // (The round-off of ℓ_i + ℓ_{i+1} = L_i may leave a sliver: skipped too.)
    if (line.s1 - line.s0 > kSliver * length_) pieces_.push_back(std::move(line));
  }
  boundaries_.push_back(0.0);
  for (const Piece& piece : pieces_) boundaries_.push_back(piece.s1);
  boundaries_.back() = length_;

  // Per request waypoint.
  for (Eigen::Index k = 0; k < K; ++k) {
    const auto i = static_cast<size_t>(distinct_of[static_cast<size_t>(k)]);
    const bool first = k == 0 || distinct_of[static_cast<size_t>(k - 1)] != distinct_of[static_cast<size_t>(k)];
    waypoint_s_.push_back(cum[i]);
    half_.push_back(first ? half[i] : 0.0);
    deviation_.push_back(first ? dev[i] : 0.0);
    angle_.push_back(first ? ang[i] : 0.0);
  }
}

double BlendedPath::waypointS(int k) const { return waypoint_s_.at(static_cast<size_t>(k)); }
double BlendedPath::blendHalfLength(int k) const { return half_.at(static_cast<size_t>(k)); }
double BlendedPath::blendDeviation(int k) const { return deviation_.at(static_cast<size_t>(k)); }
double BlendedPath::turnAngle(int k) const { return angle_.at(static_cast<size_t>(k)); }

int BlendedPath::pieceIndex(double s) const {
  // First piece whose end is beyond s (the outgoing piece at a boundary).
  const auto it = std::upper_bound(boundaries_.begin() + 1, boundaries_.end() - 1, s);
  return static_cast<int>(it - (boundaries_.begin() + 1));
}

PathPoint BlendedPath::evaluate(double s) const {
  PathPoint point;
  evaluate(s, point);
  return point;
}

void BlendedPath::evaluate(double s, PathPoint& pt) const {
  const Eigen::Index n = start_.size();
  pt.q.resize(n);
  pt.dq.resize(n);
  pt.ddq.resize(n);
  pt.dddq.resize(n);
  s = std::clamp(s, 0.0, length_);
  const Piece& piece = pieces_[static_cast<size_t>(pieceIndex(s))];
  const double x = s - piece.s0;
  if (!piece.blend) {
    pt.q = s <= 0.0 ? start_ : s >= length_ ? goal_ : Eigen::VectorXd(piece.a + x * piece.u1);
    pt.dq = piece.u1;
    pt.ddq.setZero();
    pt.dddq.setZero();
    return;
  }
  const double l = piece.half, lam = std::clamp(x / (2.0 * l), 0.0, 1.0);
  const double H = lam * lam * lam - 0.5 * lam * lam * lam * lam;  // ∫h
  const double h = 3.0 * lam * lam - 2.0 * lam * lam * lam;
  const double dh = 6.0 * lam - 6.0 * lam * lam, ddh = 6.0 - 12.0 * lam;
  const auto du = piece.u2 - piece.u1;
  pt.q = piece.a + 2.0 * l * (lam * piece.u1 + H * du);
  if (s <= 0.0) pt.q = start_;  // a blend that reaches an end still starts or ends exactly there
  if (s >= length_) pt.q = goal_;
  pt.dq = piece.u1 + h * du;
  pt.ddq = (dh / (2.0 * l)) * du;
  pt.dddq = (ddh / (4.0 * l * l)) * du;
}

}  // namespace multiarm::trajectory

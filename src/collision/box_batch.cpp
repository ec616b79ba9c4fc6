// The batched narrow phase (box_batch.hpp), compiled once per instruction set Highway targets
// (foreach_target.h re-includes this file) and dispatched at run time: no -march flag, so the
// library runs on any x86-64 and uses AVX2 or AVX-512 where the machine has them.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "box_batch.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "box_batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace multiarm::collision::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::CappedTag<double, kRowLanes>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

/// A box in the separating-axis frame: centre, rotation (row-major), half extents.
struct Box {
  V c[3];
  V r[9];
  V h[3];
};

inline Box broadcast(const BodyColumns& b, int k) {
  const D d;
  Box out;
  out.c[0] = hn::Set(d, b.cx[k]);
  out.c[1] = hn::Set(d, b.cy[k]);
  out.c[2] = hn::Set(d, b.cz[k]);
  for (int e = 0; e < 9; ++e) out.r[e] = hn::Set(d, b.r[e][k]);
  out.h[0] = hn::Set(d, b.hx[k]);
  out.h[1] = hn::Set(d, b.hy[k]);
  out.h[2] = hn::Set(d, b.hz[k]);
  return out;
}

inline Box load(const BodyColumns& b, int k) {
  const D d;
  Box out;
  out.c[0] = hn::LoadU(d, b.cx.data() + k);
  out.c[1] = hn::LoadU(d, b.cy.data() + k);
  out.c[2] = hn::LoadU(d, b.cz.data() + k);
  for (int e = 0; e < 9; ++e) out.r[e] = hn::LoadU(d, b.r[e].data() + k);
  out.h[0] = hn::LoadU(d, b.hx.data() + k);
  out.h[1] = hn::LoadU(d, b.hy.data() + k);
  out.h[2] = hn::LoadU(d, b.hz.data() + k);
  return out;
}

/// The 15-axis separating-axis test of boxes a and b per lane: `touch` as boxesIntersect decides
/// it, `gap` the largest separation over the axes (edge axes normalised, unpadded), >= 0. Lanes
/// in `decided` whose face gap exceeds `threshold` need no edge axes: when that is every lane of
/// `decided`, the edge axes are skipped (touch false there, gap the face gap).
inline void separatingAxes(const Box& a, const Box& b, M decided, V threshold, M& touch, V& gap, bool edges = true) {
  const D d;
  const V zero = hn::Zero(d);
  const V one = hn::Set(d, 1.0);
  V p[3], pp[3], R[9], Q[9];
  for (int i = 0; i < 3; ++i) p[i] = hn::Sub(b.c[i], a.c[i]);
  // b's centre and axes in a's frame: pp = Raᵀ p, R = Raᵀ Rb.
  for (int i = 0; i < 3; ++i) {
    pp[i] = hn::MulAdd(a.r[i], p[0], hn::MulAdd(a.r[3 + i], p[1], hn::Mul(a.r[6 + i], p[2])));
    for (int j = 0; j < 3; ++j) {
      R[3 * i + j] = hn::MulAdd(a.r[i], b.r[j], hn::MulAdd(a.r[3 + i], b.r[3 + j], hn::Mul(a.r[6 + i], b.r[6 + j])));
      Q[3 * i + j] = hn::Abs(R[3 * i + j]);
    }
  }
  const V* A = a.h;
  const V* B = b.h;
  gap = zero;
  for (int i = 0; i < 3; ++i) {  // a's face normals
    const V ri = hn::MulAdd(Q[3 * i], B[0], hn::MulAdd(Q[3 * i + 1], B[1], hn::MulAdd(Q[3 * i + 2], B[2], A[i])));
    gap = hn::Max(gap, hn::Sub(hn::Abs(pp[i]), ri));
  }
  for (int j = 0; j < 3; ++j) {  // b's face normals
    const V proj = hn::MulAdd(b.r[j], p[0], hn::MulAdd(b.r[3 + j], p[1], hn::Mul(b.r[6 + j], p[2])));
    const V rj = hn::MulAdd(Q[j], A[0], hn::MulAdd(Q[3 + j], A[1], hn::MulAdd(Q[6 + j], A[2], B[j])));
    gap = hn::Max(gap, hn::Sub(hn::Abs(proj), rj));
  }
  M separated = hn::Gt(gap, zero);
  if (!edges || hn::AllFalse(d, hn::AndNot(hn::Gt(gap, threshold), decided))) {  // early exit: the faces decide
    touch = hn::Not(separated);
    return;
  }
  // Edge-edge axes a_i x b_j. The decision pads |R| as FCL does (10 eps times the largest half
  // extent, at least 1) so round-off cannot make a near-parallel pair's axis separate; the gap
  // uses the unpadded radius, normalised by |a_i x b_j| (pairs with |a_i x b_j|² < 1e-18 are
  // parallel edges, covered by the face axes, as in box_distance.cpp).
  const V largest = hn::Max(one, hn::Max(hn::Max(hn::Max(A[0], A[1]), hn::Max(A[2], B[0])), hn::Max(B[1], B[2])));
  const V pad = hn::Mul(largest, hn::Set(d, 10.0 * std::numeric_limits<double>::epsilon()));
  const V parallel = hn::Set(d, 1e-18);
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const V t = hn::Abs(hn::Sub(hn::Mul(pp[i2], R[3 * i1 + j]), hn::Mul(pp[i1], R[3 * i2 + j])));
      const V r =
          hn::MulAdd(A[i1], Q[3 * i2 + j],
                     hn::MulAdd(A[i2], Q[3 * i1 + j], hn::MulAdd(B[j1], Q[3 * i + j2], hn::Mul(B[j2], Q[3 * i + j1]))));
      const V r_pad = hn::MulAdd(pad, hn::Add(hn::Add(A[i1], A[i2]), hn::Add(B[j1], B[j2])), r);
      separated = hn::Or(separated, hn::Gt(hn::Sub(t, r_pad), zero));
      const V l2 = hn::MulAdd(R[3 * i1 + j], R[3 * i1 + j], hn::Mul(R[3 * i2 + j], R[3 * i2 + j]));
      const V num = hn::Sub(t, r);
      const M use = hn::And(hn::Ge(l2, parallel), hn::Gt(num, zero));
      const V edge_gap = hn::Div(num, hn::Sqrt(hn::IfThenElse(use, l2, one)));  // no 0 / 0 off `use`
      gap = hn::IfThenElse(use, hn::Max(gap, edge_gap), gap);
    }
  }
  touch = hn::Not(separated);
}

/// The lanes of one chunk of a row: broad-phase bound, and what kind of pair each lane is.
struct Chunk {
  M valid, aligned_pair, box_pair, other_pair;
  V broad;  // a lower bound on the pair's distance: spheres and AABBs (exact for two aligned boxes)
  V upper;  // an upper bound on it: the centres' distance (a shape contains its centre), or broad
};

inline Chunk chunk(const BodyColumns& b, const RowSet& set, const Row& row, int first, double fixed_box,
                   double fixed_aligned) {
  const D d;
  const V zero = hn::Zero(d);
  const V half = hn::Set(d, 0.5);
  const int k = row.start + first;
  const int f = row.fixed;
  Chunk out;
  out.valid = hn::Gt(hn::LoadU(d, set.valid.data() + row.lanes + first), half);
  const V dx = hn::Sub(hn::LoadU(d, b.cx.data() + k), hn::Set(d, b.cx[f]));
  const V dy = hn::Sub(hn::LoadU(d, b.cy.data() + k), hn::Set(d, b.cy[f]));
  const V dz = hn::Sub(hn::LoadU(d, b.cz.data() + k), hn::Set(d, b.cz[f]));
  const V gx = hn::Max(zero, hn::Sub(hn::Abs(dx), hn::Add(hn::LoadU(d, b.ax.data() + k), hn::Set(d, b.ax[f]))));
  const V gy = hn::Max(zero, hn::Sub(hn::Abs(dy), hn::Add(hn::LoadU(d, b.ay.data() + k), hn::Set(d, b.ay[f]))));
  const V gz = hn::Max(zero, hn::Sub(hn::Abs(dz), hn::Add(hn::LoadU(d, b.az.data() + k), hn::Set(d, b.az[f]))));
  const V centre = hn::Sqrt(hn::MulAdd(dx, dx, hn::MulAdd(dy, dy, hn::Mul(dz, dz))));
  const V gap = hn::Sqrt(hn::MulAdd(gx, gx, hn::MulAdd(gy, gy, hn::Mul(gz, gz))));
  const V sphere = hn::Sub(centre, hn::Add(hn::LoadU(d, b.radius.data() + k), hn::Set(d, b.radius[f])));
  out.broad = hn::Max(sphere, gap);
  const M box = hn::Gt(hn::LoadU(d, b.box.data() + k), half);
  const M aligned = hn::Gt(hn::LoadU(d, b.aligned.data() + k), half);
  const M none = hn::Lt(zero, zero);
  out.aligned_pair = fixed_aligned > 0.5 ? hn::And(out.valid, aligned) : none;
  out.box_pair = fixed_box > 0.5 ? hn::AndNot(out.aligned_pair, hn::And(out.valid, box)) : none;
  out.other_pair = hn::AndNot(hn::Or(out.aligned_pair, out.box_pair), out.valid);
  out.upper = hn::IfThenElse(out.aligned_pair, out.broad, centre);
  return out;
}

/// Scan: which lanes of a chunk may be within margin, from squared distances (no square roots):
/// the spheres, each axis's AABB gap, and the AABBs' gap vector.
inline M nearLanes(const BodyColumns& b, const RowSet& set, const Row& row, int first, double margin) {
  const D d;
  const V zero = hn::Zero(d);
  const int k = row.start + first;
  const int f = row.fixed;
  const V vmargin = hn::Set(d, margin);
  const M valid = hn::Gt(hn::LoadU(d, set.valid.data() + row.lanes + first), hn::Set(d, 0.5));
  const V dx = hn::Sub(hn::LoadU(d, b.cx.data() + k), hn::Set(d, b.cx[f]));
  const V dy = hn::Sub(hn::LoadU(d, b.cy.data() + k), hn::Set(d, b.cy[f]));
  const V dz = hn::Sub(hn::LoadU(d, b.cz.data() + k), hn::Set(d, b.cz[f]));
  const V rr = hn::Add(hn::Add(hn::LoadU(d, b.radius.data() + k), hn::Set(d, b.radius[f])), vmargin);
  const V gx = hn::Sub(hn::Abs(dx), hn::Add(hn::LoadU(d, b.ax.data() + k), hn::Set(d, b.ax[f])));
  const V gy = hn::Sub(hn::Abs(dy), hn::Add(hn::LoadU(d, b.ay.data() + k), hn::Set(d, b.ay[f])));
  const V gz = hn::Sub(hn::Abs(dz), hn::Add(hn::LoadU(d, b.az.data() + k), hn::Set(d, b.az[f])));
  const M sphere_far = hn::Gt(hn::MulAdd(dx, dx, hn::MulAdd(dy, dy, hn::Mul(dz, dz))), hn::Mul(rr, rr));
  const M axis_far = hn::Or(hn::Gt(gx, vmargin), hn::Or(hn::Gt(gy, vmargin), hn::Gt(gz, vmargin)));
  M far = hn::Or(sphere_far, axis_far);
  if (margin > 0.0) {  // the AABBs' gap vector at least the margin long
    const V px = hn::Max(gx, zero), py = hn::Max(gy, zero), pz = hn::Max(gz, zero);
    far = hn::Or(far, hn::Ge(hn::MulAdd(px, px, hn::MulAdd(py, py, hn::Mul(pz, pz))), hn::Mul(vmargin, vmargin)));
  }
  return hn::AndNot(far, valid);
}

int ScanRowsImpl(const BodyColumns& b, const RowSet& set, const int* active, int n, double margin, ScanMode mode,
                 LaneResults& out) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const V zero = hn::Zero(d);
  const V one = hn::Set(d, 1.0);
  const V two = hn::Set(d, 2.0);
  const V three = hn::Set(d, 3.0);
  const V four = hn::Set(d, 4.0);
  const V half = hn::Set(d, 0.5);
  const V vmargin = hn::Set(d, margin);
  const bool both = mode == ScanMode::ContactAndMargin;
  out.flagged.clear();
  for (int a = 0; a < n; ++a) {
    const Row& row = set.rows[active[a]];
    const bool fixed_box = b.box[row.fixed] > 0.5, fixed_aligned = b.aligned[row.fixed] > 0.5;
    bool hit = false, flagged = false;
    for (int first = 0; first < row.count; first += lanes) {
      const M near = nearLanes(b, set, row, first, margin);
      if (hn::AllFalse(d, near)) {
        hn::StoreU(zero, d, out.value.data() + row.lanes + first);
        continue;
      }
      const int k = row.start + first;
      const M box = fixed_box ? hn::Gt(hn::LoadU(d, b.box.data() + k), half) : hn::Lt(one, zero);
      const M aligned = fixed_aligned ? hn::Gt(hn::LoadU(d, b.aligned.data() + k), half) : hn::Lt(one, zero);
      // Two aligned boxes: their AABBs are the boxes (exact); a cylinder or a sphere: the scalar test.
      const M near_aligned = hn::And(near, aligned);
      V status;
      if (both && !hn::AllFalse(d, near_aligned)) {  // touching AABBs, or only within the margin
        const M touching = hn::And(near_aligned, nearLanes(b, set, row, first, 0.0));
        status = hn::IfThenElse(touching, one, hn::IfThenElseZero(near_aligned, three));
      } else {
        status = hn::IfThenElseZero(near_aligned, one);
      }
      status = hn::IfThenElse(hn::AndNot(box, near), both ? four : two, status);
      const M sat = hn::AndNot(aligned, hn::And(near, box));
      if (!hn::AllFalse(d, sat)) {
        const Box fixed = broadcast(b, row.fixed);
        const Box other = load(b, k);
        M touch;
        V gap;
        separatingAxes(fixed, other, sat, margin > 0.0 ? vmargin : zero, touch, gap);
        status = hn::IfThenElse(hn::And(sat, touch), one, status);
        if (margin > 0.0) status = hn::IfThenElse(hn::AndNot(touch, hn::And(sat, hn::Lt(gap, vmargin))), two, status);
      }
      hn::StoreU(status, d, out.value.data() + row.lanes + first);
      hit = hit || !hn::AllFalse(d, hn::Eq(status, one));
      flagged = flagged || !hn::AllFalse(d, hn::Gt(status, zero));
    }
    if (flagged) out.flagged.push_back(a);
    if (hit) return a + 1;  // the first contact is in the rows processed so far
  }
  return n;
}

void CandidateRowsImpl(const BodyColumns& b, const RowSet& set, const int* active, int n, double cap,
                       LaneResults& out) {
  const D d;
  const hn::RebindToSigned<D> di;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const V vcap = hn::Set(d, cap);
  const V inf = hn::Set(d, std::numeric_limits<double>::infinity());
  const V half = hn::Set(d, 0.5);
  // Pass 1: every lane's sphere/AABB bound (into out.value) and the upper bound over all rows
  // (lane-wise, reduced once), so that pass 2 computes face axes only below the final upper.
  V upper_lanes = inf;  // per lane: least distance some pair is known not to exceed
  for (int a = 0; a < n; ++a) {
    const Row& row = set.rows[active[a]];
    const double fixed_box = b.box[row.fixed], fixed_aligned = b.aligned[row.fixed];
    for (int first = 0; first < row.count; first += lanes) {
      const Chunk c = chunk(b, set, row, first, fixed_box, fixed_aligned);
      // A shape contains its centre; two aligned boxes are exactly as far apart as their AABBs.
      upper_lanes = hn::Min(upper_lanes, hn::IfThenElse(c.valid, c.upper, inf));
      hn::StoreU(hn::IfThenElse(c.valid, c.broad, inf), d, out.value.data() + row.lanes + first);
    }
  }
  const V upper = hn::MinOfLanes(d, upper_lanes);
  const V vbelow = hn::Min(upper, vcap);
  // Pass 2: box pairs (not two aligned boxes) below min(upper, cap) get their face axes' gap;
  // then the candidates and the floor.
  V floor = inf;                 // lane-wise least bound at or above the cap
  auto floor_id = hn::Zero(di);  // and its pair
  // Lane numbers once: Highway's Iota builds its vector through memory (a store-forwarding
  // stall when made per chunk).
  const auto lane_index = hn::Iota(di, 0);
  std::size_t count = 0;
  for (int a = 0; a < n; ++a) {
    const Row& row = set.rows[active[a]];
    const bool fixed_box = b.box[row.fixed] > 0.5, fixed_aligned = b.aligned[row.fixed] > 0.5;
    for (int first = 0; first < row.count; first += lanes) {
      const int k = row.start + first;
      V bound = hn::LoadU(d, out.value.data() + row.lanes + first);
      if (fixed_box) {
        M box_pair = hn::And(hn::Lt(bound, vbelow), hn::Gt(hn::LoadU(d, b.box.data() + k), half));
        if (fixed_aligned) box_pair = hn::AndNot(hn::Gt(hn::LoadU(d, b.aligned.data() + k), half), box_pair);
        if (!hn::AllFalse(d, box_pair)) {
          M touch;
          V gap;
          separatingAxes(broadcast(b, row.fixed), load(b, k), box_pair, vbelow, touch, gap, /*edges=*/false);
          bound = hn::IfThenElse(box_pair, hn::Max(bound, gap), bound);
        }
      }
      const auto ids = hn::Add(lane_index, hn::Set(di, static_cast<std::int64_t>(a) * kLaneIdStride + first));
      const M within = hn::Le(bound, upper);
      const M candidate = hn::And(within, hn::Lt(bound, vcap));
      const M capped = hn::AndNot(candidate, within);
      const M lower_floor = hn::And(capped, hn::Lt(bound, floor));
      floor = hn::IfThenElse(lower_floor, bound, floor);
      floor_id = hn::IfThenElse(hn::RebindMask(di, lower_floor), ids, floor_id);
      if (hn::AllFalse(d, candidate)) continue;
      hn::CompressStore(bound, candidate, d, out.candidate_bound.data() + count);
      count += hn::CompressStore(ids, hn::RebindMask(di, candidate), di, out.candidate_id.data() + count);
    }
  }
  out.candidates = static_cast<int>(count);
  out.upper = hn::GetLane(upper);
  // The least bound at or above the cap, and its pair.
  alignas(64) double floors[kRowLanes];
  alignas(64) std::int64_t floor_ids[kRowLanes];
  hn::StoreU(floor, d, floors);
  hn::StoreU(floor_id, di, floor_ids);
  out.floor = std::numeric_limits<double>::infinity();
  out.floor_id = -1;
  for (int l = 0; l < lanes; ++l) {
    if (floors[l] < out.floor) {
      out.floor = floors[l];
      out.floor_id = floor_ids[l];
    }
  }
}

int NearestVertexImpl(const double* c, const double* e0, const double* e1, const double* e2, const double* h,
                      double& d2) {
  const D d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  // Vertex s's sign of each half axis (bit k of s).
  alignas(64) static constexpr double kSign[3][8] = {
      {-1, 1, -1, 1, -1, 1, -1, 1}, {-1, -1, 1, 1, -1, -1, 1, 1}, {-1, -1, -1, -1, 1, 1, 1, 1}};
  int best = 0;
  double best2 = std::numeric_limits<double>::infinity();
  for (int first = 0; first < 8; first += lanes) {
    const V s0 = hn::Load(d, kSign[0] + first), s1 = hn::Load(d, kSign[1] + first), s2 = hn::Load(d, kSign[2] + first);
    V sum = hn::Zero(d);
    for (int k = 0; k < 3; ++k) {
      // c + s0 e0 + s1 e1 + s2 e2, left to right (the products are exact).
      const V v =
          hn::Add(hn::Add(hn::Add(hn::Set(d, c[k]), hn::Mul(s0, hn::Set(d, e0[k]))), hn::Mul(s1, hn::Set(d, e1[k]))),
                  hn::Mul(s2, hn::Set(d, e2[k])));
      const V hk = hn::Set(d, h[k]);
      const V g = hn::Sub(v, hn::Min(hn::Max(v, hn::Neg(hk)), hk));
      sum = hn::Add(sum, hn::Mul(g, g));
    }
    const V least = hn::MinOfLanes(d, sum);
    const double m = hn::GetLane(least);
    if (m < best2) {  // the first lane attaining it
      best2 = m;
      best = first + static_cast<int>(hn::FindFirstTrue(d, hn::Eq(sum, least)));
    }
  }
  d2 = best2;
  return best;
}

}  // namespace HWY_NAMESPACE
}  // namespace multiarm::collision::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace multiarm::collision::detail {

HWY_EXPORT(ScanRowsImpl);
HWY_EXPORT(CandidateRowsImpl);
HWY_EXPORT(NearestVertexImpl);

void LaneResults::resize(std::size_t lanes) {
  value.resize(lanes);
  candidate_bound.resize(lanes + kRowLanes);
  candidate_id.resize(lanes + kRowLanes);
}

void BodyColumns::resize(std::size_t bodies) {
  const std::size_t n = bodies + kRowLanes;  // a row's last vector may read past the end
  for (auto* v : {&cx, &cy, &cz, &hx, &hy, &hz, &ax, &ay, &az, &radius, &box, &aligned}) v->assign(n, 0.0);
  for (auto& v : r) v.assign(n, 0.0);
}

int scanRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, double margin, ScanMode mode,
             LaneResults& out) noexcept {
  return HWY_DYNAMIC_DISPATCH(ScanRowsImpl)(bodies, set, active, n, margin, mode, out);
}

void candidateRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, double cap,
                   LaneResults& out) noexcept {
  HWY_DYNAMIC_DISPATCH(CandidateRowsImpl)(bodies, set, active, n, cap, out);
}

int nearestVertex(const double* c, const double* e0, const double* e1, const double* e2, const double* h,
                  double& d2) noexcept {
  return HWY_DYNAMIC_DISPATCH(NearestVertexImpl)(c, e0, e1, e2, h, d2);
}

}  // namespace multiarm::collision::detail
#endif  // HWY_ONCE

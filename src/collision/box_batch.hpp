#pragma once
/// @file
/// Internal to the collision module: the batched narrow phase. The candidate pairs of a query
/// are tested in one SIMD pass (Highway, the instruction set chosen at run time: SSE4, AVX2 or
/// AVX-512 lanes of doubles, one pair per lane) instead of one pair at a time.
///
/// Pairs come in rows: one body (the row's fixed body, broadcast) against a contiguous range of
/// bodies (loaded straight from the columns, no gathers). A scene's pairs fall into such rows
/// naturally: a link of one robot against all links of another robot, an obstacle against all
/// links of a robot, a link against the later links of its own robot; a lane mask drops the
/// allowed pairs. Per lane the pass computes the broad-phase bound (bounding spheres, world
/// AABBs), then for box-box pairs the 15-axis separating-axis test — FCL's boxBox2 decision
/// (box_distance.hpp's boxesIntersect: the same axes, the same padding) and the largest gap over
/// the axes (a lower bound on the distance) — skipping the edge axes once the face axes decide a
/// whole vector. An axis-aligned box of constant orientation (a gantry's carriage and mast,
/// walls) is the box of rotation I and half extents its world AABB, and a pair of them is
/// decided by the AABBs alone, exactly.

#include <cstdint>
#include <vector>

namespace multiarm::collision::detail {

/// Lanes a row is padded to (the widest vector of doubles the kernels use: AVX-512's 8).
inline constexpr int kRowLanes = 8;

/// Posed bodies in columns, one entry per body plus kRowLanes of padding (a row's last vector
/// may read past the last body; those lanes are masked). Rotations row-major: r[3 * i + j] is
/// R(i, j), the world rotation of the separating-axis frame.
struct BodyColumns {
  std::vector<double> cx, cy, cz;  // centre, world [m]
  std::vector<double> r[9];        // rotation (aligned boxes: I)
  std::vector<double> hx, hy, hz;  // half extents in that frame (aligned boxes: the AABB's) [m]
  std::vector<double> ax, ay, az;  // world AABB half extents [m]
  std::vector<double> radius;      // bounding sphere about the centre [m]
  std::vector<double> box;         // 1: a box, 0: a cylinder or a sphere (constant)
  std::vector<double> aligned;     // 1: an axis-aligned box of constant orientation (constant)
  void resize(std::size_t bodies);
};

/// One body against the contiguous bodies [start, start + count).
struct Row {
  int fixed = 0;
  int start = 0;
  int count = 0;
  int lanes = 0;           // offset of this row's lanes in the per-lane arrays (a multiple of kRowLanes)
  bool fixed_is_a = true;  // the pairs are (fixed, start + k); else (start + k, fixed)
};

/// The rows of one category of pairs with their lane masks: valid[row.lanes + k] is 1 when pair
/// k of the row is a candidate (not allowed, inside the range), else 0.
struct RowSet {
  std::vector<Row> rows;
  std::vector<double> valid;
  int lanes = 0;  // total lanes (valid.size())
};

/// Per-lane results of a pass (sized RowSet::lanes).
/// A candidate's pair as an id: active-row index * kLaneIdStride + lane in the row.
inline constexpr std::int64_t kLaneIdStride = std::int64_t{1} << 20;

struct LaneResults {
  std::vector<double> value;
  std::vector<int> flagged;  // scanRows: the active rows (indices into `active`) with a non-zero lane, in order
  // candidateRows: the pairs left for branch and bound (first `candidates` entries; sized to the
  // lanes plus kRowLanes: a compressing store may write a whole vector), and the least bound at
  // or above the cap (+inf, id -1: none).
  std::vector<double> candidate_bound;
  std::vector<std::int64_t> candidate_id;
  int candidates = 0;
  double floor = 0.0;
  std::int64_t floor_id = -1;
  double upper = 0.0;
  void resize(std::size_t lanes);
};

/// What scanRows looks for.
enum class ScanMode {
  /// Contact (margin 0): value[lane] = 0 clear, 1 touching (two aligned boxes' AABBs, or no
  /// separating axis), 2 only the exact scalar test can tell (a cylinder or a sphere).
  Contact,
  /// Safety distance (margin > 0), no contact anywhere: 0 apart by at least margin, 1 nearer than
  /// margin (two aligned boxes, or boxes the axes find touching), 2 only the exact distance can tell.
  Margin,
  /// Both at once (margin > 0): 0 apart by at least margin, 1 touching, 3 not touching but nearer
  /// than margin (two aligned boxes), 2 a box pair not touching whose separating-axis gap is below
  /// margin (the exact distance tells), 4 a cylinder or a sphere within margin by the bounds (the
  /// exact scalar test tells contact, the exact distance the margin).
  ContactAndMargin,
};

/// One pass over the rows active[0..n) (in this order), lane results in out.value and the rows
/// with a non-zero lane in out.flagged. Stops after the first row with a 1; returns the number of
/// active rows it processed.
int scanRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, double margin, ScanMode mode,
             LaneResults& out) noexcept;

/// Distance pass over the rows active[0..n): the pairs that may be the minimum, for branch and
/// bound. A first pass gives each lane a lower bound on the pair's distance from its bounding
/// spheres and AABBs (exact for two aligned boxes; kept in out.value) and an upper bound on the
/// minimum over all the rows (`upper`: the least over the pairs of the distance of their
/// centres — each shape contains its centre — or of two aligned boxes' exact distance). In a
/// second pass, box pairs (not two aligned boxes) whose bound is below min(upper, cap) get
/// max(bound, their gap on the six face axes): with the final upper bound, fewer pairs need them. Stored: the pairs
/// with bound <= upper and < cap as candidates (bound and id, in row order), the least bound >= cap
/// (<= upper) as the floor, the final upper bound. A pair left out has a bound above a distance
/// some candidate or the floor's pair does not exceed, so it cannot be the minimum.
/// The nine edge axes are left out: on the sand pool the distance query was slower with them
/// (1.48 vs 1.32 us, and 1.43 us with no face axes either): the exact distances they save cost
/// less than the extra axes.
void candidateRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, double cap,
                   LaneResults& out) noexcept;

/// The vertex of a box nearest to the axis-aligned box [-h, h] (the exact box distance's
/// vertex-box upper bound, all eight vertices in one pass): the vertices are c ± e0 ± e1 ± e2
/// (vertex s takes +e_k where bit k of s is set, -e_k else). Returns the first nearest vertex
/// and its squared distance in d2. Plain adds and multiplies (no fused multiply-add), so every
/// instruction set gives the same bits.
int nearestVertex(const double* c, const double* e0, const double* e1, const double* e2, const double* h,
                  double& d2) noexcept;

}  // namespace multiarm::collision::detail

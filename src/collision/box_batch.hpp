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
struct LaneResults {
  std::vector<double> value;
  std::vector<int> flagged;  // scanRows: the active rows (indices into `active`) with a non-zero lane, in order
};

/// Contact (margin == 0) or safety-distance (margin > 0) pass over the rows active[0..n):
/// value[lane] = 0 when the pair is clear (apart, or apart by at least margin), 1 when it is in
/// contact (margin 0) or nearer than margin (known without an exact distance: aligned boxes, or
/// boxes the separating axes find touching), 2 when only the exact scalar test can tell (a
/// cylinder or a sphere; with margin > 0, a box pair whose separating-axis gap is below it).
/// Stops after the first row with a 1; returns the number of active rows it processed.
int scanRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, double margin,
             LaneResults& out) noexcept;

/// Distance pass over the rows active[0..n): value[lane] = a lower bound on the pair's distance
/// from its bounding spheres and AABBs (exact for two aligned boxes) [m], +inf for lanes that are
/// not candidates. Returns an upper bound on the minimum: the least over the candidate pairs of
/// the distance of their centres (each shape contains its centre) or, for two aligned boxes,
/// their exact distance; +inf when there is none.
double boundRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, LaneResults& out) noexcept;

/// Tightens the bounds of boundRows: every box pair (not two aligned boxes) whose bound is below
/// `below` gets max(bound, its gap on the six face axes). The nine edge axes are left out here:
/// on the sand pool the distance query was slower with them (1.44 vs 1.34 us; without this pass
/// at all 1.35 us): the exact distances they would save cost less than the extra axes.
void refineRows(const BodyColumns& bodies, const RowSet& set, const int* active, int n, double below,
                LaneResults& out) noexcept;

}  // namespace multiarm::collision::detail

#pragma once
/// @file
/// A generated scene: N gantries sharing one pair of rails over one long bed (a composite lay-up
/// line, a warehouse buffer), with problems in which neighbours must be coordinated — the scene
/// that `multiarm generate gantry-row` writes (environments/gantry_row_4.yaml, gantry_row_8.yaml).
///
/// The rig (SI units, world frame z up, the bed's west end at x = 0):
/// - the bed: a box x ∈ [0, L], y ∈ [0, 3], top at z = 0.8;
/// - every gantry is the same portal (robots/<name>.urdf, written with the scene): the girder
///   (0.25 m wide, z ∈ [2.45, 2.75]) spans y ∈ [-0.6, 3.6] on the -x side of its carriage, standing on
///   two legs (y ∈ [-0.6, -0.4] and [3.4, 3.6], from the floor to the girder) that ride the rails.
///   All of it is collision geometry, so a carriage (z ∈ [2.475, 2.725]) meets the next girder at
///   the same height wherever it is along y: neighbours can never pass each other, and
///   carriage centres stay at least kGantryRowMinSpacing apart.
/// - every robot's base is the rails' origin; its x joint is its place along the rails [0, L],
///   narrowed (position_limits) by the neighbours that are always on either side of it.
///
/// Problems (each gantry's start at the centre of its cell of length p = L / N; y, z and the
/// wrist's yaw drawn from the seed):
/// - `shift_east` (first, the hardest): every gantry moves east to where its east neighbour's tool
///   stood at the start (a ground that neighbour occupies), the east end one into the free ground
///   at the bed's end. Gantries alternate between slow (working while they travel, four times the
///   duration) and fast ones, the east end one slow, so each fast gantry catches up with the slow
///   one ahead of it when all start at once: it must wait, and only an east-first priority order
///   can make it wait (a west-first order fixes it before the slow one is scheduled).
/// - `shift_west`: the mirror image (the west end one slow, everyone moving west).
/// - `split`: the west half moves west and the east half east, each into its outer neighbour's
///   ground (the two end ones into free ground); a gap opens in the middle.
/// A rail order is invariant, so one gantry per direction of travel (the chain's end) cannot go
/// to ground a neighbour occupied: it goes to free ground at the bed's end.
/// Each motion has lift-off and set-down knots (the tool raised 0.3 m at a third and two thirds of
/// the way) and durations, so that the slow and fast gantries keep their timing.

#include <cstdint>
#include <optional>
#include <string>

namespace multiarm::scene {

/// Closest two carriage centres on the shared rails can be [m]: the carriage's half length (0.2)
/// plus the girder's far face behind the next carriage (0.45) plus the safety distance (0.05).
inline constexpr double kGantryRowMinSpacing = 0.7;
/// Shortest bed per gantry [m]: room for the end gantries' free ground (half a cell, less 0.3 m,
/// must be at least kGantryRowMinSpacing).
inline constexpr double kGantryRowMinPitch = 2.0;
/// Default bed length per gantry [m].
inline constexpr double kGantryRowDefaultPitch = 3.0;
/// Most gantries in one row (a collision query's robot mask has 64 bits).
inline constexpr int kGantryRowMaxCount = 64;
/// Longest bed [m] (the rails' length; a URDF joint limit).
inline constexpr double kGantryRowMaxBed = 1000.0;

/// What to generate.
struct GantryRowRequest {
  int count = 4;                                     ///< gantries, 2..kGantryRowMaxCount
  std::uint32_t seed = 1;                            ///< draws the tools' y, z and wrist yaw and the durations' jitter
  std::optional<double> bed_length;                  ///< [m]; default kGantryRowDefaultPitch · count
  std::string name = "gantry_row";                   ///< the scene's name (the file stem)
  std::string urdf_path = "robots/gantry_row.urdf";  ///< the URDF as the scene refers to it (relative)
};

/// The generated files' text.
struct GantryRow {
  std::string scene_yaml;   ///< the scene (loads with Scene::fromString / fromFile)
  std::string urdf;         ///< the gantry's URDF, to be written at request.urdf_path beside the scene
  double bed_length = 0.0;  ///< [m]
};

/// Generates the scene and URDF text (see the file comment). Deterministic: the same request
/// gives the same bytes.
/// @throws multiarm::Error naming the field and the value: count outside 2..64, a bed length that
///         is not finite, longer than kGantryRowMaxBed or shorter than kGantryRowMinPitch · count,
///         an empty name or URDF path.
GantryRow generateGantryRow(const GantryRowRequest& request);

}  // namespace multiarm::scene

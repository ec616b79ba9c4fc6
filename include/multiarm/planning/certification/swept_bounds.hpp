#pragma once
/// @file
/// Swept-volume bounds: for each robot, a world axis-aligned box that contains every collision
/// shape of the robot at every point of its trajectory — of its *path*, so the box also holds for
/// any retiming that stays on the path (time adjustment only retimes). Two robots whose boxes are
/// farther apart than the safety distance can never come closer than it, whatever their timing:
/// such a pair needs no collision map and no robot–robot certification (Siméon et al. 2002 prune
/// a coordination diagram's pairs the same way). With gantries in a row only neighbours interact,
/// so the pairs left grow linearly with the robot count, not quadratically.
///
/// The box is conservative: the robot is posed at samples of its trajectory (the world's own
/// shape poses), each sample's shapes enclosed exactly (an oriented box's AABB: |R| half extents),
/// and the union is grown by the largest distance any point can move between two consecutive
/// samples (motion_bound.hpp's bound of the joint step plus the peak acceleration's term).

#include <Eigen/Geometry>
#include <cstdint>
#include <utility>
#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::collision {
class CollisionWorld;
}

namespace multiarm::planning::certification {

/// Samples along each trajectory of sweptBoxes().
inline constexpr int kSweptSamples = 64;

/// One box per robot of world.scene() (scene order) containing all its collision shapes along
/// @p trajectories[r] over [0, its end time]. A robot without collision links, or outside the
/// @p robots mask (bit r; its trajectory is not read), gets an empty box.
/// Only the world's workspace is modified. @throws multiarm::Error on a count or dof mismatch.
std::vector<Eigen::AlignedBox3d> sweptBoxes(collision::CollisionWorld& world,
                                            const trajectory::RobotTrajectories& trajectories,
                                            int samples = kSweptSamples, std::uint64_t robots = ~std::uint64_t{0});

/// Distance between two boxes [m] (0 when they touch or overlap; +inf when one is empty).
double boxDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b);

/// The robot pairs (a < b, ascending) whose boxes are closer than @p margin (the safety
/// distance): the only pairs that can interact.
std::vector<std::pair<int, int>> interactingPairs(const std::vector<Eigen::AlignedBox3d>& boxes, double margin);

}  // namespace multiarm::planning::certification

#pragma once
/// @file
/// The composite configuration space of all arms of a scene: one OMPL state space whose
/// coordinates are the joints of arm 0, then the joints of arm 1, ... (thesis ch. 4: the
/// multi-arm problem planned in the product of the arms' joint spaces).
///
/// Why one RealVectorStateSpace with per-arm views, not a CompoundStateSpace of one
/// RealVectorStateSpace per arm: an OMPL state of this space is one contiguous array of
/// doubles, so the composite joint vector is an `Eigen::Map` of the state (no copy) and an
/// arm's block is a segment of it. The planners (time adjustment, path modification,
/// certification) convert states on every validity check and every interpolation step; a
/// compound state would cost one pointer chase and one copy per arm each time. OMPL's
/// planners see the same metric either way (a compound space with unit weights is also the
/// Euclidean norm over all joints), and the per-arm structure is kept here: arm names,
/// offsets, and dimension names "<robot>/<joint>" in the OMPL space.

#include <ompl/base/State.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace multiarm::scene {
class Scene;
}

namespace multiarm::planning::ompl {

/// One arm's block of the composite space.
struct ArmBlock {
  std::string name;                      ///< robot name (scene `robots[i].name`)
  std::vector<std::string> joint_names;  ///< actuated joints in q order
  Eigen::VectorXd lower;                 ///< joint lower limits [m or rad]
  Eigen::VectorXd upper;                 ///< joint upper limits [m or rad]
  int offset = 0;                        ///< index of this arm's first joint in the composite vector
  int dof() const { return static_cast<int>(joint_names.size()); }
};

/// OMPL state space of N arms: a RealVectorStateSpace of dimension Σ dof_i with bounds
/// from the joint limits, plus per-arm views and conversions. Immutable after construction
/// (OMPL's own setup() may still be called on it by SpaceInformation::setup()).
class CompositeSpace : public ::ompl::base::RealVectorStateSpace {
 public:
  using StateType = ::ompl::base::RealVectorStateSpace::StateType;

  /// Blocks from the arms given (their `offset` fields are recomputed).
  /// @throws multiarm::Error when there is no arm, an arm has no joint, a name repeats,
  ///         limit vectors have the wrong size, or a limit is not finite or lower > upper.
  explicit CompositeSpace(std::vector<ArmBlock> arms);

  /// All robots of a scene, in scene order, bounds from their (scene-overridden) joint limits.
  explicit CompositeSpace(const scene::Scene& scene);

  /// Shared pointer, as OMPL's SpaceInformation wants one.
  static std::shared_ptr<CompositeSpace> fromScene(const scene::Scene& scene);

  int armCount() const { return static_cast<int>(arms_.size()); }
  /// Total number of joints Σ dof_i.
  int dof() const { return dof_; }
  const std::vector<ArmBlock>& arms() const { return arms_; }
  const ArmBlock& arm(int index) const { return arms_.at(static_cast<std::size_t>(index)); }
  /// Index of the arm called @p name. @throws multiarm::Error naming the unknown robot.
  int armIndex(const std::string& name) const;

  /// Lower / upper limits of the composite vector [m or rad].
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }

  // ---- Conversions (no allocation except where a vector is returned by value).

  /// The composite joint vector of a state, as a view into the state (no copy).
  Eigen::Map<const Eigen::VectorXd> view(const ::ompl::base::State* state) const {
    return {state->as<StateType>()->values, dof_};
  }
  Eigen::Map<Eigen::VectorXd> view(::ompl::base::State* state) const { return {state->as<StateType>()->values, dof_}; }
  /// Arm @p arm's block of a state, as a view (no copy).
  Eigen::Map<const Eigen::VectorXd> armView(const ::ompl::base::State* state, int arm) const {
    const ArmBlock& b = arms_[static_cast<std::size_t>(arm)];
    return {state->as<StateType>()->values + b.offset, b.dof()};
  }
  Eigen::Map<Eigen::VectorXd> armView(::ompl::base::State* state, int arm) const {
    const ArmBlock& b = arms_[static_cast<std::size_t>(arm)];
    return {state->as<StateType>()->values + b.offset, b.dof()};
  }
  /// Arm @p arm's block of a composite vector.
  Eigen::Ref<const Eigen::VectorXd> armSegment(const Eigen::Ref<const Eigen::VectorXd>& q, int arm) const;

  /// Copies a composite vector into a state. @throws multiarm::Error on a size mismatch.
  void fromVector(const Eigen::Ref<const Eigen::VectorXd>& q, ::ompl::base::State* state) const;
  /// Copy of a state as a composite vector.
  Eigen::VectorXd toVector(const ::ompl::base::State* state) const { return view(state); }

  /// Concatenates per-arm joint vectors (in arm order) into a composite vector.
  /// @throws multiarm::Error naming the arm whose vector has the wrong size.
  Eigen::VectorXd compose(const std::vector<Eigen::VectorXd>& per_arm) const;
  /// Splits a composite vector into per-arm vectors. @throws multiarm::Error on a size mismatch.
  std::vector<Eigen::VectorXd> split(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// True when every joint of @p q is within its limits (inclusive).
  bool withinLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// The default projection (for KPIECE1 and the other projection planners): OMPL's kind for a
  /// real vector space — identity up to 2 joints, else a random linear projection to
  /// max(2, ceil(ln n)) dimensions with orthonormal rows — but drawn from a generator with a fixed
  /// seed of its own, with bounds and cell sizes from the joint box's image. OMPL's version draws
  /// from its process-wide seed generator during SpaceInformation::setup() (the matrix, and a state
  /// sampler that estimates the bounds), outside any plan's OmplSeedScope: that shifted the seeds of
  /// a plan running in another thread, and made the projection differ between processes.
  void registerProjections() override;

 private:
  void checkSize(Eigen::Index size, const char* what) const;

  std::vector<ArmBlock> arms_;
  int dof_ = 0;
  Eigen::VectorXd lower_, upper_;
};

using CompositeSpacePtr = std::shared_ptr<CompositeSpace>;

}  // namespace multiarm::planning::ompl

// The composite OMPL space of a scene: OMPL's own sanity checks, bounds from the joint limits,
// conversions to and from joint vectors, the space information factory.
#include <gtest/gtest.h>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/state_conversion.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace multiarm::planning::ompl {
namespace {

using multiarm::test::sandPool;

Eigen::VectorXd randomWithin(const CompositeSpace& space, std::mt19937& rng) {
  Eigen::VectorXd q(space.dof());
  for (int i = 0; i < space.dof(); ++i) {
    q[i] = std::uniform_real_distribution<double>(space.lowerLimits()[i], space.upperLimits()[i])(rng);
  }
  return q;
}

TEST(CompositeSpace, OmplSanityChecks) {
  auto si = makeSpaceInformation(sandPool());
  EXPECT_NO_THROW(si->getStateSpace()->sanityChecks());
  EXPECT_EQ(si->getStateDimension(), 12u);
}

TEST(CompositeSpace, ThreeArms) {
  const scene::Scene scene = scene::Scene::fromFile(test::sourcePath("environments/three_gantries.yaml"));
  ASSERT_EQ(scene.robotCount(), 3);
  auto si = makeSpaceInformation(scene);
  EXPECT_NO_THROW(si->getStateSpace()->sanityChecks());
  const auto& space = compositeSpace(*si);
  ASSERT_EQ(space.armCount(), 3);
  EXPECT_EQ(space.dof(), scene.totalDof());
  for (int r = 0; r < 3; ++r) EXPECT_EQ(space.arm(r).offset, scene.robots()[r].offset);
  // Every problem's start is a valid state of the composite space.
  ::ompl::base::ScopedState<> state(si);
  for (const scene::Problem& p : scene.problems()) {
    space.fromVector(p.start, state.get());
    EXPECT_TRUE(si->isValid(state.get())) << p.name;
    EXPECT_TRUE(test::matrixNear(space.armView(state.get(), 2), p.arms[2].start, 0.0));
  }
}

TEST(CompositeSpace, BlocksAndBoundsFollowTheScene) {
  const scene::Scene& scene = sandPool();
  const auto space = CompositeSpace::fromScene(scene);
  ASSERT_EQ(space->armCount(), 2);
  EXPECT_EQ(space->dof(), scene.totalDof());
  const auto& bounds = space->getBounds();
  for (int r = 0; r < scene.robotCount(); ++r) {
    const scene::Robot& robot = scene.robots()[r];
    EXPECT_EQ(space->arm(r).name, robot.name);
    EXPECT_EQ(space->arm(r).offset, robot.offset);
    EXPECT_EQ(space->armIndex(robot.name), r);
    for (int j = 0; j < robot.dof(); ++j) {
      EXPECT_EQ(bounds.low[robot.offset + j], robot.lower[j]);
      EXPECT_EQ(bounds.high[robot.offset + j], robot.upper[j]);
      EXPECT_EQ(space->getDimensionIndex(robot.name + "/" + robot.jointNames()[j]), robot.offset + j);
    }
  }
  // The receiver's x_axis is narrowed by the scene to [0, 5].
  EXPECT_EQ(bounds.high[space->arm(1).offset], 5.0);
  EXPECT_THROW(space->armIndex("nobody"), Error);
}

TEST(CompositeSpace, ConversionRoundTrips) {
  const auto space = CompositeSpace::fromScene(sandPool());
  std::mt19937 rng(7);
  ::ompl::base::State* state = space->allocState();
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = randomWithin(*space, rng);
    space->fromVector(q, state);
    EXPECT_TRUE(test::matrixNear(space->toVector(state), q, 0.0));
    EXPECT_TRUE(space->satisfiesBounds(state));
    const std::vector<Eigen::VectorXd> parts = space->split(q);
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_TRUE(test::matrixNear(space->compose(parts), q, 0.0));
    for (int a = 0; a < space->armCount(); ++a) {
      EXPECT_TRUE(test::matrixNear(space->armView(state, a), parts[a], 0.0));
      EXPECT_TRUE(test::matrixNear(Eigen::VectorXd(space->armSegment(q, a)), parts[a], 0.0));
    }
    // Writing through a per-arm view changes exactly that block of the state.
    space->armView(state, 1).setConstant(0.25);
    EXPECT_TRUE(test::matrixNear(space->armView(state, 0), parts[0], 0.0));
    EXPECT_EQ((*state->as<CompositeSpace::StateType>())[space->arm(1).offset + 3], 0.25);
  }
  space->freeState(state);
  EXPECT_THROW(space->fromVector(Eigen::VectorXd::Zero(5), nullptr), Error);
  EXPECT_THROW(space->compose({Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(5)}), Error);
  EXPECT_THROW(space->split(Eigen::VectorXd::Zero(13)), Error);
}

TEST(CompositeSpace, RejectsBadBlocks) {
  ArmBlock a{"a", {"j"}, Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0), 0};
  ArmBlock unbounded = a;
  unbounded.name = "b";
  unbounded.upper[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CompositeSpace({a, a}), Error);
  EXPECT_THROW(CompositeSpace({a, unbounded}), Error);
  EXPECT_THROW(CompositeSpace(std::vector<ArmBlock>{}), Error);
  try {
    CompositeSpace({a, unbounded});
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
  }
  const CompositeSpace ok({a});
  EXPECT_EQ(ok.dof(), 1);
}

TEST(SpaceInformation, InstallsTheChosenValidator) {
  auto certified = makeSpaceInformation(sandPool());
  EXPECT_NE(std::dynamic_pointer_cast<CertifiedMotionValidator>(certified->getMotionValidator()), nullptr);
  EXPECT_NE(std::dynamic_pointer_cast<CompositeValidityChecker>(certified->getStateValidityChecker()), nullptr);
  SpaceInformationOptions o;
  o.motion_validation = MotionValidation::Discrete;
  o.discrete_resolution = 0.005;
  auto discrete = makeSpaceInformation(sandPool(), o);
  EXPECT_NE(std::dynamic_pointer_cast<::ompl::base::DiscreteMotionValidator>(discrete->getMotionValidator()), nullptr);
  EXPECT_DOUBLE_EQ(discrete->getStateValidityCheckingResolution(), 0.005);
  EXPECT_EQ(compositeSpace(*discrete).armCount(), 2);
  o.discrete_resolution = 0.0;
  EXPECT_THROW(makeSpaceInformation(sandPool(), o), Error);
  EXPECT_EQ(parseMotionValidation("discrete"), MotionValidation::Discrete);
  EXPECT_THROW(parseMotionValidation("exact"), Error);
}

// Building a space information draws nothing from OMPL's process-wide seed generator: its setup
// happens outside the plan's OmplSeedScope (path_modification.cpp), and a draw there would shift the
// seeds of a plan running in another thread. OMPL's default projection for a real vector space drew
// two (its random matrix, and a sampler estimating its bounds). The default projection is the same
// in every call and projects the joint box inside its bounds.
TEST(SpaceInformation, SetupDrawsNothingFromOmplsSeedGenerator) {
  std::uint_fast32_t undisturbed = 0, after_setup = 0;
  {
    const OmplSeedScope seed(5);
    undisturbed = ::ompl::RNG().getLocalSeed();
  }
  ::ompl::base::SpaceInformationPtr si;
  {
    const OmplSeedScope seed(5);
    si = makeSpaceInformation(sandPool());
    after_setup = ::ompl::RNG().getLocalSeed();
  }
  EXPECT_EQ(after_setup, undisturbed);

  const ::ompl::base::ProjectionEvaluatorPtr projection = si->getStateSpace()->getDefaultProjection();
  ASSERT_TRUE(projection);
  const auto again = makeSpaceInformation(sandPool())->getStateSpace()->getDefaultProjection();
  const auto& space = compositeSpace(*si);
  EXPECT_EQ(projection->getDimension(), again->getDimension());
  EXPECT_EQ(projection->getDimension(),
            static_cast<unsigned int>(std::max(2.0, std::ceil(std::log(static_cast<double>(space.dof()))))));
  std::mt19937 rng(3);
  ::ompl::base::ScopedState<> state(si);
  Eigen::VectorXd a(projection->getDimension()), b(projection->getDimension());
  const ::ompl::base::RealVectorBounds& bounds = projection->getBounds();
  for (int k = 0; k < 200; ++k) {
    space.fromVector(randomWithin(space, rng), state.get());
    projection->project(state.get(), a);
    again->project(state.get(), b);
    EXPECT_EQ(a, b);
    for (unsigned int i = 0; i < projection->getDimension(); ++i) {
      EXPECT_GE(a[i], bounds.low[i] - 1e-12);
      EXPECT_LE(a[i], bounds.high[i] + 1e-12);
    }
  }
}

TEST(StateValidity, StartStatesValidAndClearanceMatchesDistances) {
  const scene::Scene& scene = sandPool();
  auto si = makeSpaceInformation(scene);
  const auto& space = compositeSpace(*si);
  const auto checker = std::dynamic_pointer_cast<CompositeValidityChecker>(si->getStateValidityChecker());
  ::ompl::base::ScopedState<> state(si);
  collision::CollisionWorld world(scene);
  for (const scene::Problem& p : scene.problems()) {
    SCOPED_TRACE(p.name);
    space.fromVector(p.start, state.get());
    EXPECT_TRUE(si->isValid(state.get()));
    const collision::DistanceResult d = world.distance(p.start);
    const double expected =
        std::min({d.robot_robot.distance - scene.safetyDistance(), d.self.distance, d.obstacle.distance});
    EXPECT_NEAR(checker->clearance(state.get()), expected, 1e-12);
    EXPECT_GT(checker->clearance(state.get()), 0.0);
  }
  // The crossing start: the receiver's girder 0.1 m over the walls it rides on is the nearest
  // (antennas 0.15-0.17 m above the sand, robots 1.35 m apart; see `multiarm check`).
  EXPECT_NEAR(checker->clearance(scene.problem("crossing").start), 0.1, 1e-9);
  // Transmitter antenna lowered onto the receiver's at the crossing point: invalid, clearance <= 0.
  Eigen::VectorXd q = scene.problem("crossing").start;
  q.segment(0, 3) << 6.5, 2.5, 0.5;  // transmitter tool at (7, 3, 1.15)
  q.segment(6, 3) << 2.5, 2.5, 0.0;  // receiver tool at (7, 3, 1.15)
  space.fromVector(q, state.get());
  EXPECT_FALSE(si->isValid(state.get()));
  EXPECT_LE(checker->clearance(state.get()), 0.0);
  const collision::CollisionResult c = checker->collide(q);
  EXPECT_TRUE(c.in_collision);
  // Outside the bounds is invalid even when collision free.
  q = scene.problem("crossing").start;
  q[0] = -0.5;
  space.fromVector(q, state.get());
  EXPECT_FALSE(si->isValid(state.get()));
}

TEST(StateValidity, SafetyDistanceOverride) {
  const scene::Scene& scene = sandPool();
  // San Diego start: robots 0.54 m apart; valid at the scene's 0.1 m, invalid at 0.6 m.
  const Eigen::VectorXd q = scene.problem("san_diego").start;
  auto si = makeSpaceInformation(scene);
  SpaceInformationOptions strict;
  strict.safety_distance = 0.6;
  auto si_strict = makeSpaceInformation(scene, strict);
  const auto loose = std::dynamic_pointer_cast<CompositeValidityChecker>(si->getStateValidityChecker());
  const auto tight = std::dynamic_pointer_cast<CompositeValidityChecker>(si_strict->getStateValidityChecker());
  EXPECT_TRUE(loose->isValid(q));
  EXPECT_FALSE(tight->isValid(q));
  EXPECT_TRUE(tight->collide(q).safety_violation);
  collision::CollisionWorld world(scene);
  const collision::DistanceResult d = world.distance(q);
  EXPECT_NEAR(tight->clearance(q), d.robot_robot.distance - 0.6, 1e-12);  // negative: the binding limit
  EXPECT_NEAR(loose->clearance(q), std::min({d.robot_robot.distance - 0.1, d.self.distance, d.obstacle.distance}),
              1e-12);
  EXPECT_DOUBLE_EQ(tight->safetyDistance(), 0.6);
}

// The one state conversion (state_conversion.hpp) agrees with the composite space's own view and
// works on a space that is not ours (a compound space, values in OMPL's order).
TEST(StateConversion, RoundTripsOnTheCompositeAndOnACompoundSpace) {
  auto si = makeSpaceInformation(sandPool());
  const auto& space = static_cast<const CompositeSpace&>(*si->getStateSpace());
  std::mt19937 rng(5);
  const Eigen::VectorXd q = randomWithin(space, rng);
  ::ompl::base::ScopedState<> s = makeState(si, q);
  EXPECT_TRUE(test::matrixNear(space.view(s.get()), q, 0.0));
  EXPECT_TRUE(test::matrixNear(stateVector(space, s.get()), q, 0.0));
  EXPECT_THROW(setStateVector(space, s.get(), Eigen::VectorXd::Zero(3)), Error);

  auto compound = std::make_shared<::ompl::base::CompoundStateSpace>();
  auto a = std::make_shared<::ompl::base::RealVectorStateSpace>(2);
  auto b = std::make_shared<::ompl::base::RealVectorStateSpace>(1);
  a->setBounds(-1, 1);
  b->setBounds(-1, 1);
  compound->addSubspace(a, 1.0);
  compound->addSubspace(b, 1.0);
  auto csi = std::make_shared<::ompl::base::SpaceInformation>(compound);
  csi->setup();
  const Eigen::Vector3d v(0.25, -0.5, 0.75);
  ::ompl::base::ScopedState<> cs = makeState(csi, v);
  EXPECT_EQ(cs->as<::ompl::base::CompoundState>()->as<::ompl::base::RealVectorStateSpace::StateType>(1)->values[0],
            0.75);
  EXPECT_TRUE(test::matrixNear(stateVector(*compound, cs.get()), v, 0.0));
}

}  // namespace
}  // namespace multiarm::planning::ompl

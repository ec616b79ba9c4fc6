#include <gtest/gtest.h>

#include <random>

#include "kinematics_test_util.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "multiarm/kinematics/soa_operators.hpp"
#include "support/test_support.hpp"

namespace multiarm::kinematics {
namespace {

using multiarm::test::matrixNear;
using multiarm::test::sourcePath;

Chain robot(int i) {
  return Chain::fromUrdfFile(sourcePath("environments/robots/thesis_robot" + std::to_string(i) + ".urdf"));
}

// The URDFs carry exactly the thesis's frame assignment (eqs. 2.14-2.17).
TEST(ThesisRobots, FrameAssignmentMatchesEquations) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  struct Expected {
    Eigen::Vector3d h[3];
    Eigen::Vector3d l[4];  // l12, l23, l34, l4t
  };
  // l_{4,t} = 0.5 z_2 (z_3 for robot 1) with the tool axis pointing down: -0.5 z in the base frame.
  const Expected expected[2] = {{{y, z, x}, {2 * y, -z, -0.5 * z, -0.5 * z}},     // robot 1, eqs. 2.14-2.15
                                {{z, x, y}, {1 * z, 2 * y, 0.5 * y, -0.5 * z}}};  // robot 2, eqs. 2.16-2.17
  for (int r = 1; r <= 2; ++r) {
    const Chain chain = robot(r);
    ASSERT_EQ(chain.dof(), 6);
    ASSERT_EQ(chain.bodyCount(), 4);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(chain.joints()[k].type, JointType::Prismatic);
      EXPECT_TRUE(matrixNear(chain.joints()[k].axis, expected[r - 1].h[k], 1e-15)) << "robot " << r << " h" << k + 1;
    }
    EXPECT_EQ(chain.joints()[3].type, JointType::Spherical);
    EXPECT_TRUE(matrixNear(chain.joints()[3].spherical_axes, Eigen::Matrix3d::Identity(), 1e-15));  // eq. 2.13
    for (int k = 0; k < 4; ++k) {
      EXPECT_TRUE(matrixNear(chain.joints()[k].link_to_next, expected[r - 1].l[k], 1e-15))
          << "robot " << r << " l" << k;
    }
  }
}

// Eq. (5.2) as printed: robot 2's Jacobian at zero wrist angles (prismatic coordinates do not
// change it). The tip point's linear velocity from a wrist rate ω is ω × l_{4,t}; with the tool
// pointing down (l_{4,t} = -0.5 z) the ωx column has vy = +0.5 and the ωy column vx = -0.5,
// exactly the thesis's print. Every one of the 36 entries is compared.
TEST(ThesisRobots, Robot2JacobianEquation5_2) {
  const Chain chain = robot(2);
  Jacobian expected(6, 6);
  expected << 0, 0, 0, 1, 0, 0,  //
      0, 0, 0, 0, 1, 0,          //
      0, 0, 0, 0, 0, 1,          //
      0, 1, 0, 0, -0.5, 0,       //
      0, 0, 1, 0.5, 0, 0,        //
      1, 0, 0, 0, 0, 0;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  for (const Jacobian& j : {Jacobian(jacobian(chain, q)), Jacobian(jacobianFromOperators(soaOperators(chain, q)))}) {
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        EXPECT_EQ(j(r, c), expected(r, c)) << "eq. 5.2 entry (" << r + 1 << ", " << c + 1 << ")";
      }
    }
  }
  q.head<3>() << 0.3, -1.2, 0.7;
  EXPECT_TRUE(matrixNear(jacobian(chain, q), expected, 1e-14));
  EXPECT_GT(std::abs(expected.determinant()), 0.5);  // full rank, as the thesis notes
}

// The block structure of V = φ H θ̇ described with figs. 5.3-5.5 for robot 2.
TEST(ThesisRobots, Robot2JointVelocityBlocks) {
  const Chain chain = robot(2);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(chain, rng);
    Eigen::VectorXd qd(6);
    qd << 0.3, -0.2, 0.4, 0.5, -0.6, 0.7;
    const SoaOperators ops = soaOperators(chain, q);
    const Eigen::VectorXd v = jointSpatialVelocities(ops, qd);
    ASSERT_EQ(v.size(), 24);
    SpatialVector v1, v2, v3;
    v1 << 0, 0, 0, 0, 0, qd[0];          // fig. 5.3: joint 1 has only v_z
    v2 << 0, 0, 0, qd[1], 0, qd[0];      // fig. 5.4: v_z from joint 1, v_x from joint 2
    v3 << 0, 0, 0, qd[1], qd[2], qd[0];  // fig. 5.5: no ω, v_x, v_y, v_z from joints 2, 3, 1
    EXPECT_TRUE(matrixNear(v.segment<6>(0), v1, 1e-15));
    EXPECT_TRUE(matrixNear(v.segment<6>(6), v2, 1e-15));
    EXPECT_TRUE(matrixNear(v.segment<6>(12), v3, 1e-15));
    // Joint 4 (the wrist, fig. 5.6): ω from the three wrist rates about their current axes;
    // its centre O_4 moves with the prismatic joints only.
    const Eigen::Vector3d omega = ops.H.block<3, 3>(18, 3) * qd.tail<3>();
    EXPECT_GT(omega.norm(), 0.1);
    EXPECT_TRUE(matrixNear(v.segment<3>(18), omega, 1e-15));
    EXPECT_TRUE(matrixNear(v.segment<3>(21), v3.tail<3>(), 1e-15));
  }
}

// H's wrist columns are the current world axes of the three revolutes: x, R_x(roll) y,
// R_x(roll) R_y(pitch) z; identity only at zero wrist angles (eq. 2.13).
TEST(SoaOperators, WristColumnsAreCurrentAxes) {
  const Chain chain = robot(1);
  Eigen::VectorXd q(6);
  q << 0.1, 0.2, 0.3, 0.4, -0.7, 1.1;
  const SoaOperators ops = soaOperators(chain, q);
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d axes;
  axes << Eigen::Vector3d::UnitX(), rx * Eigen::Vector3d::UnitY(), rx * ry * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(matrixNear(ops.H.block<3, 3>(18, 3), axes, 1e-14));
  EXPECT_TRUE(matrixNear(ops.H.block<3, 3>(21, 3), Eigen::Matrix3d::Zero(), 0.0));
  // Prismatic blocks: [0; h].
  EXPECT_TRUE(matrixNear(ops.H.block<6, 1>(0, 0), (SpatialVector() << 0, 0, 0, 0, 1, 0).finished(), 0.0));
}

// φ is block lower-triangular with identity diagonal blocks, composes as φ_{k,j} = φ_{k,m} φ_{m,j},
// and V = φ H θ̇ satisfies the recursion V_k = φ_{k,k-1} V_{k-1} + H_k θ̇_k (eqs. 2.1-2.2, 2.9).
// V_t = σ_t V = J θ̇ (eq. 2.26).
TEST(SoaOperators, StructureAndRecursion) {
  for (const char* file : {"environments/robots/gantry.urdf", "environments/robots/thesis_robot1.urdf",
                           "environments/robots/thesis_robot2.urdf"}) {
    const Chain chain = Chain::fromUrdfFile(sourcePath(file));
    std::mt19937 rng(11);
    const int n = chain.bodyCount();
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(chain, rng);
      Eigen::VectorXd qd = test::randomConfiguration(chain, rng);
      const SoaOperators ops = soaOperators(chain, q);
      ASSERT_EQ(ops.phi.rows(), 6 * n);
      ASSERT_EQ(ops.H.rows(), 6 * n);
      ASSERT_EQ(ops.H.cols(), chain.dof());
      ASSERT_EQ(ops.sigma.cols(), 6 * n);
      for (int k = 0; k < n; ++k) {
        EXPECT_TRUE(matrixNear(ops.phi.block<6, 6>(6 * k, 6 * k), SpatialMatrix::Identity(), 0.0));
        for (int j = k + 1; j < n; ++j)
          EXPECT_TRUE(matrixNear(ops.phi.block<6, 6>(6 * k, 6 * j), SpatialMatrix::Zero(), 0.0));
        for (int j = 0; j < k; ++j) {
          for (int m = j; m <= k; ++m) {
            EXPECT_TRUE(matrixNear(ops.phi.block<6, 6>(6 * k, 6 * j),
                                   ops.phi.block<6, 6>(6 * k, 6 * m) * ops.phi.block<6, 6>(6 * m, 6 * j), 1e-12));
          }
        }
      }
      const Eigen::VectorXd v = jointSpatialVelocities(ops, qd);
      const Eigen::VectorXd hqd = ops.H * qd;
      for (int k = 1; k < n; ++k) {
        const SpatialVector recursed =
            ops.phi.block<6, 6>(6 * k, 6 * (k - 1)) * v.segment<6>(6 * (k - 1)) + hqd.segment<6>(6 * k);
        ASSERT_TRUE(matrixNear(v.segment<6>(6 * k), recursed, 1e-12)) << file << " body " << k;
        // The physically right sign: v_k = v_{k-1} + ω_{k-1} × l_{k-1,k}.
        const Eigen::Vector3d l = ops.body_origins[k] - ops.body_origins[k - 1];
        const Eigen::Vector3d expected_v =
            v.segment<3>(6 * (k - 1) + 3) + v.segment<3>(6 * (k - 1)).cross(l) + hqd.segment<3>(6 * k + 3);
        ASSERT_TRUE(matrixNear(v.segment<3>(6 * k + 3), expected_v, 1e-12));
      }
      const SpatialVector vt = tipVelocity(jacobian(chain, q), qd);
      ASSERT_TRUE(matrixNear(vt, ops.sigma * v, 1e-12)) << file;
    }
  }
}

// The tip velocity matches the motion of the tip frame over a small time step.
TEST(SoaOperators, TipVelocityIsTheTipFrameRate) {
  const Chain chain = robot(1);
  Eigen::VectorXd q(6), qd(6);
  q << 0.5, -0.3, 0.2, 0.3, 0.4, -0.2;
  qd << 0.1, 0.2, -0.3, 0.4, 0.5, 0.6;
  const double dt = 1e-6;
  const Eigen::Isometry3d a = forwardKinematics(chain, q - 0.5 * dt * qd).tip_pose;
  const Eigen::Isometry3d b = forwardKinematics(chain, q + 0.5 * dt * qd).tip_pose;
  const Eigen::AngleAxisd rot(Eigen::Matrix3d(b.linear() * a.linear().transpose()));
  SpatialVector fd;
  fd << rot.axis() * rot.angle() / dt, (b.translation() - a.translation()) / dt;
  EXPECT_TRUE(matrixNear(tipVelocity(jacobian(chain, q), qd), fd, 1e-6));
  EXPECT_THROW(tipVelocity(jacobian(chain, q), Eigen::VectorXd::Zero(3)), Error);
}

}  // namespace
}  // namespace multiarm::kinematics

// libFuzzer target: the URDF chain builder (urdfdom's parse, the tree checks, the SOA bodies).
// The first input byte picks the root/tip choice, so named links are exercised too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const std::string xml(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const char* const kLinks[] = {"", "base_link", "bridge", "carriage", "mast", "wrist", "tool", "a", "b"};
  constexpr std::size_t kLinkCount = sizeof(kLinks) / sizeof(kLinks[0]);
  const std::string root = kLinks[(mode & 0x0f) % kLinkCount];
  const std::string tip = kLinks[(mode >> 4) % kLinkCount];
  try {
    const multiarm::kinematics::Chain chain = multiarm::kinematics::Chain::fromUrdfString(xml, "fuzz.urdf", root, tip);
    // A chain that builds must pose: forward kinematics at q = 0 (inside any limits' hull or not).
    const multiarm::kinematics::ForwardKinematicsResult fk =
        multiarm::kinematics::forwardKinematics(chain, Eigen::VectorXd::Zero(chain.dof()));
    (void)fk;
  } catch (const multiarm::Error&) {
  }
  return 0;
}

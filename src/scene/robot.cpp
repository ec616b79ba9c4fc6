#include "multiarm/scene/robot.hpp"

#include "multiarm/scene/problem.hpp"

namespace multiarm::scene {

int Robot::linkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<Eigen::VectorXd> ArmTask::knots() const {
  std::vector<Eigen::VectorXd> k;
  k.push_back(start);
  if (lift_off) k.push_back(*lift_off);
  if (set_down) k.push_back(*set_down);
  k.push_back(goal);
  return k;
}

}  // namespace multiarm::scene

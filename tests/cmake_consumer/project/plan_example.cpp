// Plans the sand pool's crossing problem and prints the composite joint vector every second.
#include <iostream>

#include <multiarm/multiarm.hpp>

int main(int argc, char** argv) {
  namespace mp = multiarm::planning;
  const auto scene = multiarm::scene::Scene::fromFile(argc > 1 ? argv[1] : "environments/sand_pool.yaml");
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::Auto;  // time adjustment first, path modification if needed
  options.profile = multiarm::trajectory::ProfileType::CubicSpline;
  options.seed = 42;
  const mp::types::PlanResult result = mp::plan(scene, "crossing", options);
  std::cout << mp::types::toString(result.status) << ", makespan " << result.report.makespan_s << " s, clearance "
            << result.report.min_clearance_m << " m\n";
  if (!result.solved()) return 1;
  for (double t = 0.0; t <= result.report.makespan_s; t += 1.0) {
    std::cout << "t=" << t << "  q=" << result.positionsAt(t).transpose() << "\n";
  }
  return 0;
}

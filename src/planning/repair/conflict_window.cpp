#include "multiarm/planning/repair/conflict_window.hpp"

#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/state_conversion.hpp"

namespace multiarm::planning::repair {
namespace {

struct StateHolder {
  const ::ompl::base::SpaceInformation& si;
  ::ompl::base::State* state;
  explicit StateHolder(const ::ompl::base::SpaceInformation& s) : si(s), state(s.allocState()) {}
  ~StateHolder() { si.freeState(state); }
  StateHolder(const StateHolder&) = delete;
  StateHolder& operator=(const StateHolder&) = delete;
};

}  // namespace

ConflictWindowResult findConflictWindows(const ::ompl::base::SpaceInformation& si, const SynchronousPath& path) {
  ConflictWindowResult result;
  const int M = static_cast<int>(path.states.size());
  if (M < 2) throw Error("conflict windows: the path has fewer than two samples");
  const ::ompl::base::StateSpacePtr& space = si.getStateSpace();
  StateHolder a(si), b(si);
  auto load = [&](::ompl::base::State* s, const Eigen::VectorXd& q) { ompl::setStateVector(*space, s, q); };
  std::vector<char> valid(static_cast<size_t>(M));
  for (int k = 0; k < M; ++k) {
    load(a.state, path.states[static_cast<size_t>(k)]);
    valid[static_cast<size_t>(k)] = si.isValid(a.state) ? 1 : 0;
  }
  result.start_valid = valid.front() != 0;
  result.goal_valid = valid.back() != 0;
  result.segment_free.assign(static_cast<size_t>(M - 1), 0);
  for (int k = 0; k + 1 < M; ++k) {
    if (!valid[static_cast<size_t>(k)] || !valid[static_cast<size_t>(k) + 1]) continue;
    load(a.state, path.states[static_cast<size_t>(k)]);
    load(b.state, path.states[static_cast<size_t>(k) + 1]);
    result.segment_free[static_cast<size_t>(k)] = si.checkMotion(a.state, b.state) ? 1 : 0;
  }
  for (int k = 0; k + 1 < M;) {
    if (result.segment_free[static_cast<size_t>(k)]) {
      ++k;
      continue;
    }
    int m = k;
    while (m + 1 < M - 1 && !result.segment_free[static_cast<size_t>(m) + 1]) ++m;
    result.windows.push_back({k, m + 1});
    k = m + 1;
  }
  return result;
}

}  // namespace multiarm::planning::repair

#pragma once
/// @file
/// OMPL geometric planners by name, and reproducible seeding of OMPL's random numbers.
///
/// OMPL draws the seed of every `ompl::RNG` it constructs (in planners, state samplers, the
/// PathSimplifier) from one process-wide seed generator. `ompl::RNG::setSeed` re-seeds that
/// generator; every RNG constructed afterwards gets a seed from the re-seeded sequence. So
/// "same seed, same plan" holds when (1) the generator is re-seeded right before the planner,
/// its samplers and the simplifier are constructed, and (2) nothing else constructs RNGs in
/// between. `OmplSeedScope` does (1) and, by holding a process-wide mutex for its lifetime,
/// (2) for every multiarm planning call; it also keeps the "seed changed after RNGs were
/// created" notice OMPL emits out of the user's log. A planning run is then reproducible when
/// it ends by finding a solution, not by running out of time — also with other plans running in
/// other threads, because nothing of multiarm constructs an `ompl::RNG` (or a sampler, planner or
/// simplifier, which construct one) outside such a scope: the composite space's default
/// projection, built by SpaceInformation::setup() before the scope, has a generator of its own
/// (composite_space.hpp). OMPL's planners, samplers and PathSimplifier keep their generators
/// private and seed them from the process-wide generator, some lazily inside solve(), so the
/// OMPL part of concurrent plans cannot run in parallel and stay reproducible: the scope
/// serializes it.

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace multiarm::planning::ompl {

/// Names accepted by makePlanner(), in the spelling OMPL uses for the planner classes
/// (ompl::geometric::<name>), e.g. "RRTConnect", "PRM", "BITstar", "KPIECE1".
const std::vector<std::string>& plannerNames();

/// Checks that @p name is one of plannerNames() before any work is done (e.g. when parsing
/// options). @throws multiarm::Error naming @p what, the value and the known names otherwise.
void checkPlannerName(const std::string& name, const std::string& what = "option planner");

/// Allocates the OMPL geometric planner called @p name on @p si (not yet set up).
/// Planners that need a projection (KPIECE1, BKPIECE1, LBKPIECE1, SBL, ProjEST, PDST, STRIDE)
/// get a random linear projection of the state's real coordinates registered as the space's
/// default projection when the space has none.
/// @throws multiarm::Error naming the option `planner`, the value and the known names when
///         @p name is not one of plannerNames().
::ompl::base::PlannerPtr makePlanner(const ::ompl::base::SpaceInformationPtr& si, const std::string& name);

/// Ensures @p si's state space has a default projection (a random linear projection of its
/// real coordinates to max(2, ceil(ln n)) dimensions, as OMPL does for real vector spaces).
/// The projection matrix is drawn from the currently seeded OMPL generator.
void ensureDefaultProjection(const ::ompl::base::SpaceInformationPtr& si);

/// Scope that makes OMPL's random numbers a function of @p seed: re-seeds OMPL's global seed
/// generator on construction (seed 0 is mapped to 1, as OMPL requires a non-zero seed) and
/// holds a process-wide recursive mutex until destruction, so concurrent multiarm planning
/// calls cannot interleave their RNG constructions. Construct it before constructing any
/// planner, sampler or simplifier of the run; nested scopes in one thread are allowed.
class OmplSeedScope {
 public:
  explicit OmplSeedScope(std::uint32_t seed);
  OmplSeedScope(const OmplSeedScope&) = delete;
  OmplSeedScope& operator=(const OmplSeedScope&) = delete;
  ~OmplSeedScope() = default;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
};

}  // namespace multiarm::planning::ompl

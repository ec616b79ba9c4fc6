#pragma once
/// @file
/// The outcome of an inner planning step (fixed paths, a coordination pass, a repair): the
/// one vocabulary the strategies turn into a PlanStatus (planStatus(), plan_result.hpp).

namespace multiarm::planning::types {

/// What an inner step came to.
enum class Outcome {
  Done,        ///< it produced what it was asked for
  Impossible,  ///< it proved there is nothing to produce (e.g. a knot in collision): no_solution
  GaveUp,      ///< it found nothing within its budget, or its result did not certify: failed
};

/// "done", "impossible", "gave_up".
const char* toString(Outcome outcome);

}  // namespace multiarm::planning::types

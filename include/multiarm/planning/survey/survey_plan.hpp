#pragma once
/// @file
/// `planSurvey(scene, name, options)`: a whole GPR survey (scene/survey.hpp, issue #16) as ONE
/// certified coordinated motion of the transmitter and receiver gantries, and its trace table.
///
/// The acquisition lines are planned first (acquisition_line.hpp: straight antenna lines followed
/// by resolved rate, at constant speed or stop-and-go); the transitions between them — home to
/// the first line, line to line in serpentine order, the last line back home — are ordinary
/// problems for the facade plan() (options.plan: the strategy, `auto` = time adjustment, path
/// modification where timing alone cannot help; the profile times them), each solved and
/// certified on its own. Lines and transitions all start and end at rest (with zero
/// acceleration), so joining them keeps every joint C2; the joined trajectory is then certified
/// again as a whole in continuous time (certification.hpp: collisions with every body of the
/// scene, joint limits, C2 at every knot, the tools' orientation tolerances). A survey whose
/// composite is not certified is not solved.

#include <string>
#include <vector>

#include "multiarm/planning/survey/survey_stations.hpp"
#include "multiarm/planning/survey/survey_traces.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::survey {

/// The profile of a survey's transitions unless one is given: 4-3-4, rest to rest with zero
/// end accelerations (the spline's end accelerations are not zero, so it cannot be joined C2;
/// the time-optimal profile joins C2 too but costs about 0.5 s a transition here).
inline constexpr trajectory::ProfileType kDefaultSurveyProfile = trajectory::ProfileType::FourThreeFour;

/// PlanOptions for survey transitions: the defaults with kDefaultSurveyProfile.
types::PlanOptions defaultSurveyPlanOptions();

/// Options of planSurvey().
struct SurveyOptions {
  /// How each transition is planned (strategy, profile, planner, seed, certification); its
  /// time limit is each transition's budget [s].
  types::PlanOptions plan = defaultSurveyPlanOptions();
  /// Plan the survey from this line on (0-based): a survey interrupted on the rig is resumed
  /// from home at line K, its traces keep their numbers.
  int from_line = 0;
};

/// One transition of the survey and how it was planned.
struct SurveyTransition {
  std::string name;      ///< e.g. "home -> line 0", "line 3 -> line 4", "line 11 -> home"
  std::string strategy;  ///< the strategy that solved it (report.strategy), "none" when nothing moved
  double duration_s = 0.0;
};

/// Figures of a survey plan (the `multiarm survey` summary).
struct SurveyFigures {
  int lines = 0;                    ///< acquisition lines planned
  int stations = 0;                 ///< stations (traces) planned
  double survey_time_s = 0.0;       ///< the composite trajectory's duration [s]
  double acquisition_time_s = 0.0;  ///< time spent on acquisition lines [s]
  TraceAccuracy accuracy;           ///< measured on the planned trajectory (when solved)
};

/// The result of planSurvey().
struct SurveyResult {
  /// The composite plan: status (solved only when the whole trajectory is certified), reason,
  /// one trajectory per robot from home back to home, the report (planning time, clearance, ...).
  types::PlanResult plan;
  std::string survey;  ///< the survey's name
  scene::SurveyPattern pattern = scene::SurveyPattern::CommonOffset;
  scene::SurveyMode mode = scene::SurveyMode::Continuous;
  int from_line = 0;
  std::vector<SurveyStation> stations;  ///< requested, acquisition order (from from_line on)
  std::vector<double> trigger_times;    ///< one per station, from the start of the plan [s]
  std::vector<SurveyTrace> traces;      ///< measured at the trigger times (when solved)
  std::vector<SurveyTransition> transitions;
  SurveyFigures figures;
  bool solved() const { return plan.solved(); }
};

/// Plans survey @p name of @p scene (see the file comment).
/// @throws multiarm::Error (naming the file, the survey, the key and the value) on bad input:
/// an unknown survey, a station or run-in an antenna cannot reach or that is not over the
/// surface, an offset the rig cannot hold without touching, a speed a joint cannot give, `home`
/// in collision, from_line out of range, the spline profile, bad plan options.
SurveyResult planSurvey(const scene::Scene& scene, const std::string& name, const SurveyOptions& options = {});

}  // namespace multiarm::planning::survey

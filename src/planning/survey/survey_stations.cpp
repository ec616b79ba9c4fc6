#include "multiarm/planning/survey/survey_stations.hpp"

namespace multiarm::planning::survey {

namespace {

Eigen::Vector3d axisVector(int axis) { return axis == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY(); }

}  // namespace

std::vector<SurveyLine> surveyLines(const scene::Survey& survey) {
  const double z = survey.surface_z + survey.height;
  const int n = survey.stationsPerLine();
  std::vector<SurveyLine> lines;
  int trace = 0;
  if (survey.pattern == scene::SurveyPattern::CommonOffset) {
    const Eigen::Vector3d along = axisVector(survey.line_axis);
    const Eigen::Vector3d across = axisVector(1 - survey.line_axis);
    const Eigen::Vector3d from(survey.from.x(), survey.from.y(), z);
    for (int i = 0; i < survey.line_count; ++i) {
      SurveyLine line;
      line.index = i;
      // Serpentine: even lines run towards +along from `from`, odd lines come back.
      const double sign = i % 2 == 0 ? 1.0 : -1.0;
      line.transmitter_direction = line.receiver_direction = sign * along;
      const Eigen::Vector3d first = from + i * survey.spacing * across + (i % 2 == 0 ? 0.0 : survey.length) * along;
      for (int k = 0; k < n; ++k) {
        const double d = k * survey.trace_spacing;
        const Eigen::Vector3d mid = first + sign * d * along;
        SurveyStation s;
        s.trace = trace++;
        s.line = i;
        s.midpoint = mid.head<2>();
        // The transmitter is on the + side of the midpoint along the line's axis, whichever way it runs.
        s.transmitter = mid + 0.5 * survey.offset * along;
        s.receiver = mid - 0.5 * survey.offset * along;
        s.offset = survey.offset;
        line.stations.push_back(s);
        line.along.push_back(d);
      }
      lines.push_back(std::move(line));
    }
    return lines;
  }
  const Eigen::Vector3d spread = axisVector(survey.spread_axis);
  const Eigen::Vector3d mid(survey.midpoint.x(), survey.midpoint.y(), z);
  SurveyLine line;
  line.transmitter_direction = spread;
  line.receiver_direction = -spread;
  for (int k = 0; k < n; ++k) {
    const double offset = survey.offset_from + k * survey.offset_step;
    SurveyStation s;
    s.trace = trace++;
    s.midpoint = mid.head<2>();
    s.transmitter = mid + 0.5 * offset * spread;
    s.receiver = mid - 0.5 * offset * spread;
    s.offset = offset;
    line.stations.push_back(s);
    line.along.push_back(0.5 * (offset - survey.offset_from));
  }
  lines.push_back(std::move(line));
  return lines;
}

}  // namespace multiarm::planning::survey

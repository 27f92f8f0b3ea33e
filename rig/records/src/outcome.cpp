#include "ldvrig/rig/records/outcome.hpp"

#include <algorithm>

namespace ldvrig::rig {

const char* to_string(MeasurementOutcome o) {
  switch (o) {
    case MeasurementOutcome::kPass: return "PASS";
    case MeasurementOutcome::kMarginal: return "MARGINAL";
    case MeasurementOutcome::kFail: return "FAIL";
    case MeasurementOutcome::kUnset: return "UNSET";
    case MeasurementOutcome::kSkipped: return "SKIPPED";
  }
  return "?";
}

const char* to_string(PhaseOutcome o) {
  switch (o) {
    case PhaseOutcome::kPass: return "PASS";
    case PhaseOutcome::kFail: return "FAIL";
    case PhaseOutcome::kSkip: return "SKIP";
    case PhaseOutcome::kError: return "ERROR";
  }
  return "?";
}

MeasurementOutcome measurement_outcome_from(const std::string& s) {
  for (auto o : {MeasurementOutcome::kPass, MeasurementOutcome::kMarginal, MeasurementOutcome::kFail, MeasurementOutcome::kUnset,
                 MeasurementOutcome::kSkipped})
    if (s == to_string(o)) return o;
  return MeasurementOutcome::kUnset;
}

PhaseOutcome phase_outcome_from(const std::string& s) {
  for (auto o : {PhaseOutcome::kPass, PhaseOutcome::kFail, PhaseOutcome::kSkip, PhaseOutcome::kError})
    if (s == to_string(o)) return o;
  return PhaseOutcome::kError;
}

const char* to_string(TestOutcome o) {
  switch (o) {
    case TestOutcome::kPass: return "PASS";
    case TestOutcome::kFail: return "FAIL";
    case TestOutcome::kError: return "ERROR";
    case TestOutcome::kTimeout: return "TIMEOUT";
    case TestOutcome::kAborted: return "ABORTED";
  }
  return "?";
}

MeasurementOutcome judge(double value, const Limit& l) {
  if (!(value == value)) return MeasurementOutcome::kFail;  // NaN
  if ((l.low && value < *l.low) || (l.high && value > *l.high)) return MeasurementOutcome::kFail;
  if ((l.marginal_low && value < *l.marginal_low) || (l.marginal_high && value > *l.marginal_high))
    return MeasurementOutcome::kMarginal;
  return MeasurementOutcome::kPass;
}

PhaseOutcome phase_outcome(const std::vector<Measurement>& ms) {
  const bool failed = std::any_of(ms.begin(), ms.end(), [](const Measurement& m) {
    return m.outcome == MeasurementOutcome::kFail || m.outcome == MeasurementOutcome::kUnset;
  });
  return failed ? PhaseOutcome::kFail : PhaseOutcome::kPass;
}

TestOutcome test_outcome(const std::vector<PhaseOutcome>& phases) {
  const auto has = [&](PhaseOutcome o) { return std::find(phases.begin(), phases.end(), o) != phases.end(); };
  if (has(PhaseOutcome::kError)) return TestOutcome::kError;
  if (std::all_of(phases.begin(), phases.end(), [](PhaseOutcome o) { return o == PhaseOutcome::kSkip; }))
    return TestOutcome::kError;
  return has(PhaseOutcome::kFail) ? TestOutcome::kFail : TestOutcome::kPass;
}

int exit_code(TestOutcome o) {
  switch (o) {
    case TestOutcome::kPass: return 0;
    case TestOutcome::kFail: return 1;
    case TestOutcome::kAborted: return 3;
    default: return 2;
  }
}

}  // namespace ldvrig::rig

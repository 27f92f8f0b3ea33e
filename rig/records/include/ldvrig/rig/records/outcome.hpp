#pragma once
// The outcome model of a test, as in OpenHTF: a measurement is PASS, MARGINAL (inside its limits
// but outside its marginal band: a pass to look at), FAIL, UNSET or SKIPPED; a phase is PASS,
// FAIL, SKIP or ERROR; a test is PASS, FAIL, ERROR, TIMEOUT or ABORTED. UNSET counts as FAIL, and a
// test whose phases all skipped is an ERROR.
#include <optional>
#include <string>
#include <vector>

namespace ldvrig::rig {

enum class MeasurementOutcome { kPass, kMarginal, kFail, kUnset, kSkipped };
enum class PhaseOutcome { kPass, kFail, kSkip, kError };
enum class TestOutcome { kPass, kFail, kError, kTimeout, kAborted };

const char* to_string(MeasurementOutcome o);
const char* to_string(PhaseOutcome o);
const char* to_string(TestOutcome o);
// The reverse, for what a results database holds: text it does not know reads as UNSET (a
// measurement) or ERROR (a phase), the outcomes that do not pass.
MeasurementOutcome measurement_outcome_from(const std::string& s);
PhaseOutcome phase_outcome_from(const std::string& s);

// Limits of one measurement, from a limits file: either side may be open.
struct Limit {
  std::string name, unit, description;
  std::optional<double> low, high;
  std::optional<double> marginal_low, marginal_high;
};

struct Measurement {
  std::string name, unit, phase;
  std::optional<double> value;
  std::optional<double> low, high;
  MeasurementOutcome outcome = MeasurementOutcome::kUnset;
};

MeasurementOutcome judge(double value, const Limit& limit);
// A phase fails when one of its measurements fails or stays unset.
PhaseOutcome phase_outcome(const std::vector<Measurement>& measurements);
// Over the phases: any ERROR makes an ERROR, then any FAIL a FAIL; all skipped is an ERROR.
TestOutcome test_outcome(const std::vector<PhaseOutcome>& phases);
// The exit code of ldvrig for a test outcome: 0 pass, 1 fail, 2 error or timeout, 3 aborted.
int exit_code(TestOutcome o);

}  // namespace ldvrig::rig

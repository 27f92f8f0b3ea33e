#pragma once
// A run as a CI server reads it: JUnit XML, one <testsuite> per run and one <testcase> per
// measurement or check, in the form that Jenkins' JUnit plugin, GitLab's test reports and Ant's
// JUnitReport share (docs/ci.md). The file validates against the Ant JUnit schema as Windy Road
// published it and against the Jenkins xUnit plugin's junit-10.xsd (tests/junit-schemas/). Text is
// escaped for XML; characters XML 1.0 cannot carry at all (most control characters) are written as
// \xNN, and bytes that are not UTF-8 as U+FFFD, so that no serial or operator name breaks a report.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ldvrig::rig {

struct JUnitCase {
  enum class Result { kPass, kFailure, kSkipped, kError };
  std::string classname, name;
  double time_s = 0.0;
  Result result = Result::kPass;
  std::string type;     // of a failure or an error: "FAIL", "UNSET", "ERROR", "TIMEOUT", "ABORTED"
  std::string message;  // one line: the value against its limits, the reason of a skip, the error
  std::string detail;   // the element's text, where there is more to say
};

struct JUnitSuite {
  std::string name;       // "fat LDV-0042"
  std::string timestamp;  // when the run began, UTC, "2026-12-23T19:12:50" (the schema takes no zone)
  std::string hostname;   // the station's id
  double time_s = 0.0;
  std::vector<std::pair<std::string, std::string>> properties;  // run id, operator, software, limits...
  std::vector<JUnitCase> cases;
  std::vector<std::string> system_out;  // lines: the record's and the report's paths, then attachments
  std::vector<std::filesystem::path> attachments;  // written as [[ATTACHMENT|path]] lines (Jenkins, GitLab)
};

std::string junit_xml(const JUnitSuite& suite);
// Whole or absent (a temporary name beside it, renamed when written).
void write_junit(const std::filesystem::path& file, const JUnitSuite& suite);
// A suite for work that ended before it could judge anything (the files refused, the bench busy):
// one testcase, an error of `type` with the message, so that the pipeline shows why.
JUnitSuite junit_of_error(const std::string& suite_name, const std::string& hostname, const std::string& classname,
                          const std::string& type, const std::string& message);
// UTC now in the schema's form, "2026-12-23T19:12:50".
std::string junit_timestamp_now();

}  // namespace ldvrig::rig

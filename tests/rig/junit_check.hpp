#pragma once
// A JUnit file held to the published schemas (tests/junit-schemas/) with xmllint, and read back
// with XPath, as a CI server would read it.
#include <filesystem>
#include <string>

#include "command_output.hpp"

namespace ldvrig::test {

// Empty when the file validates against every schema; else what xmllint said.
inline std::string junit_schema_problems(const std::filesystem::path& file) {
  std::string problems;
  for (const char* schema : {"windyroad-JUnit.xsd", "jenkins-xunit-junit-10.xsd"}) {
    const std::string said = output_of("xmllint --noout --schema '" + std::string(LDVRIG_JUNIT_SCHEMAS_DIR) + "/" + schema + "' '" +
                                       file.string() + "'");
    if (said.find(" validates") == std::string::npos) problems += std::string(schema) + ": " + said;
  }
  return problems;
}

// The string value of an XPath expression over the file ("" when it selects nothing).
inline std::string junit_xpath(const std::filesystem::path& file, const std::string& xpath) {
  std::string value = output_of("xmllint --xpath \"string(" + xpath + ")\" '" + file.string() + "' 2>/dev/null");
  if (!value.empty() && value.back() == '\n') value.pop_back();  // xmllint ends what it prints with a line
  return value;
}

}  // namespace ldvrig::test

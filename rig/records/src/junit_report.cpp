#include "ldvrig/rig/records/junit_report.hpp"

#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "ldvrig/base/utc_now.hpp"
#include "ldvrig/rig/files/whole_file.hpp"

namespace ldvrig::rig {

namespace {

// The next code point of UTF-8 text from i (advanced past it); -1 for a byte that starts no
// well-formed sequence (one byte is consumed).
long next_code_point(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = byte(i);
  int length = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || i + length > s.size()) {
    ++i;
    return -1;
  }
  long cp = length == 1 ? b : b & (0x7F >> length);
  for (int k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) {
      ++i;
      return -1;
    }
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  static constexpr long kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kLeast[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {  // overlong, too large, a surrogate
    ++i;
    return -1;
  }
  i += length;
  return cp;
}

bool allowed_in_xml(long cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) || (cp >= 0xE000 && cp <= 0xFFFD) ||
         (cp >= 0x10000 && cp <= 0x10FFFF);
}

// Text for an attribute's value (attribute = true: white space other than a blank kept as a
// character reference, which an attribute's normalisation would turn into blanks) or an element's.
std::string escaped(const std::string& s, bool attribute) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t start = i;
    const long cp = next_code_point(s, i);
    if (cp < 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
    } else if (!allowed_in_xml(cp)) {
      out += cp < 0x100 ? fmt::format("\\x{:02X}", cp) : fmt::format("\\u{{{:X}}}", cp);
    } else if (cp == '&') {
      out += "&amp;";
    } else if (cp == '<') {
      out += "&lt;";
    } else if (cp == '>') {
      out += "&gt;";
    } else if (attribute && cp == '"') {
      out += "&quot;";
    } else if (attribute && cp == '\'') {
      out += "&apos;";
    } else if (attribute && (cp == '\t' || cp == '\n' || cp == '\r')) {
      out += fmt::format("&#{};", cp);
    } else if (cp == '\r') {  // an element's text: a parser would turn a bare CR into a line feed
      out += "&#13;";
    } else {
      out.append(s, start, i - start);
    }
  }
  return out;
}

std::string attr(const std::string& s) { return escaped(s, true); }
std::string text(const std::string& s) { return escaped(s, false); }
// xs:decimal, never negative, never NaN.
std::string seconds(double s) { return fmt::format("{:.3f}", std::isfinite(s) && s > 0.0 ? s : 0.0); }
// xs:token and the schema's minLength 1: a name is never empty.
std::string name_or(const std::string& s, const char* otherwise) { return s.empty() ? otherwise : s; }

const char* element_of(JUnitCase::Result r) {
  switch (r) {
    case JUnitCase::Result::kFailure: return "failure";
    case JUnitCase::Result::kSkipped: return "skipped";
    case JUnitCase::Result::kError: return "error";
    case JUnitCase::Result::kPass: break;
  }
  return "";
}

}  // namespace

std::string junit_xml(const JUnitSuite& suite) {
  std::size_t failures = 0, errors = 0, skipped = 0;
  for (const JUnitCase& c : suite.cases) {
    failures += c.result == JUnitCase::Result::kFailure;
    errors += c.result == JUnitCase::Result::kError;
    skipped += c.result == JUnitCase::Result::kSkipped;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format("<testsuite name=\"{}\" timestamp=\"{}\" hostname=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" time=\"{}\">\n",
                   attr(name_or(suite.name, "ldvrig")), attr(suite.timestamp), attr(name_or(suite.hostname, "localhost")),
                   suite.cases.size(), failures, errors, skipped, seconds(suite.time_s));
  x += "  <properties>\n";
  for (const auto& [name, value] : suite.properties)
    x += fmt::format("    <property name=\"{}\" value=\"{}\"/>\n", attr(name), attr(value));
  x += "  </properties>\n";
  for (const JUnitCase& c : suite.cases) {
    x += fmt::format("  <testcase classname=\"{}\" name=\"{}\" time=\"{}\"", attr(name_or(c.classname, "ldvrig")), attr(name_or(c.name, "check")),
                     seconds(c.time_s));
    if (c.result == JUnitCase::Result::kPass) {
      x += "/>\n";
      continue;
    }
    const char* element = element_of(c.result);
    x += fmt::format(">\n    <{}", element);
    if (c.result != JUnitCase::Result::kSkipped) x += fmt::format(" type=\"{}\"", attr(name_or(c.type, element)));
    x += fmt::format(" message=\"{}\"", attr(c.message));
    x += c.detail.empty() ? "/>\n" : fmt::format(">{}</{}>\n", text(c.detail), element);
    x += "  </testcase>\n";
  }
  std::string out;
  for (const std::string& line : suite.system_out) out += line + "\n";
  for (const std::filesystem::path& file : suite.attachments) out += "[[ATTACHMENT|" + file.string() + "]]\n";
  x += "  <system-out>" + text(out) + "</system-out>\n";
  x += "  <system-err></system-err>\n";
  x += "</testsuite>\n";
  return x;
}

void write_junit(const std::filesystem::path& file, const JUnitSuite& suite) {
  const std::string xml = junit_xml(suite);
  write_file_whole(file, [&](std::FILE* f) { std::fwrite(xml.data(), 1, xml.size(), f); });
}

JUnitSuite junit_of_error(const std::string& suite_name, const std::string& hostname, const std::string& classname,
                          const std::string& type, const std::string& message) {
  JUnitSuite s;
  s.name = suite_name;
  s.timestamp = junit_timestamp_now();
  s.hostname = hostname;
  s.cases.push_back({classname, "run", 0.0, JUnitCase::Result::kError, type, message, ""});
  s.system_out.push_back("ldvrig: " + message);
  return s;
}

std::string junit_timestamp_now() { return base::utc_now_text(false); }

}  // namespace ldvrig::rig

#pragma once
// Text that reaches a record (JSON) or the results database must be UTF-8, or its readers fail.
#include <string_view>

namespace ldvrig::rig {

// Well-formed UTF-8 (RFC 3629): no overlong forms, no surrogates, nothing above U+10FFFF.
bool is_valid_utf8(std::string_view text);

}  // namespace ldvrig::rig

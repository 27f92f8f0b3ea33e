#include "ldvrig/rig/records/database_name.hpp"

#include <array>
#include <cctype>
#include <string_view>

namespace ldvrig::rig {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// libpq's connection keywords that a keyword=value string starts with in practice.
constexpr std::array<std::string_view, 8> kKeywords{"host", "hostaddr", "port", "dbname", "user", "service", "password", "sslmode"};

bool is_keyword_form(const std::string& db) {
  std::size_t i = 0;
  while (i < db.size() && std::isspace(static_cast<unsigned char>(db[i]))) ++i;
  const std::size_t start = i;
  while (i < db.size() && (std::isalnum(static_cast<unsigned char>(db[i])) || db[i] == '_')) ++i;
  const std::string_view word(db.data() + start, i - start);
  while (i < db.size() && db[i] == ' ') ++i;
  if (i >= db.size() || db[i] != '=') return false;
  for (std::string_view k : kKeywords)
    if (word == k) return true;
  return false;
}

// A URI's query without its password=... parameters.
std::string query_without_password(const std::string& query) {
  std::string out;
  std::size_t start = 0;
  while (start <= query.size()) {
    const std::size_t end = std::min(query.find('&', start), query.size());
    const std::string item = query.substr(start, end - start);
    if (!starts_with(item, "password=") && !item.empty()) out += (out.empty() ? "" : "&") + item;
    start = end + 1;
  }
  return out;
}

std::string uri_without_password(const std::string& db) {
  const std::size_t scheme_end = db.find("://") + 3;
  const std::size_t authority_end = std::min(db.find_first_of("/?", scheme_end), db.size());
  std::string authority = db.substr(scheme_end, authority_end - scheme_end);
  if (const std::size_t at = authority.rfind('@'); at != std::string::npos) {
    const std::size_t colon = authority.find(':');
    if (colon < at) authority.erase(colon, at - colon);
  }
  std::string rest = db.substr(authority_end);
  if (const std::size_t q = rest.find('?'); q != std::string::npos) {
    const std::string query = query_without_password(rest.substr(q + 1));
    rest = rest.substr(0, q) + (query.empty() ? "" : "?" + query);
  }
  return db.substr(0, scheme_end) + authority + rest;
}

// keyword=value pairs without password=...: a value is a word or a single-quoted string with
// backslash escapes, as libpq reads it.
std::string keywords_without_password(const std::string& db) {
  std::string out;
  std::size_t i = 0;
  while (i < db.size()) {
    while (i < db.size() && std::isspace(static_cast<unsigned char>(db[i]))) ++i;
    if (i >= db.size()) break;
    const std::size_t start = i;
    while (i < db.size() && db[i] != '=' && !std::isspace(static_cast<unsigned char>(db[i]))) ++i;
    const std::string key = db.substr(start, i - start);
    while (i < db.size() && std::isspace(static_cast<unsigned char>(db[i]))) ++i;
    if (i < db.size() && db[i] == '=') ++i;
    while (i < db.size() && std::isspace(static_cast<unsigned char>(db[i]))) ++i;
    const std::size_t value_start = i;
    if (i < db.size() && db[i] == '\'') {
      for (++i; i < db.size() && db[i] != '\''; ++i)
        if (db[i] == '\\') ++i;
      if (i < db.size()) ++i;
    } else {
      while (i < db.size() && !std::isspace(static_cast<unsigned char>(db[i]))) ++i;
    }
    if (key != "password") out += (out.empty() ? "" : " ") + key + "=" + db.substr(value_start, std::min(i, db.size()) - value_start);
  }
  return out;
}

}  // namespace

bool is_postgres_name(const std::string& db) {
  return starts_with(db, "postgresql://") || starts_with(db, "postgres://") || is_keyword_form(db);
}

std::string without_password(const std::string& db) {
  if (starts_with(db, "postgresql://") || starts_with(db, "postgres://")) return uri_without_password(db);
  if (is_keyword_form(db)) return keywords_without_password(db);
  return db;
}

}  // namespace ldvrig::rig

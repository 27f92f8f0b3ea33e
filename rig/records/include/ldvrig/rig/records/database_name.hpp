#pragma once
// What --db and the station's [results] db name: a SQLite file, or a PostgreSQL database in
// libpq's own syntax (postgresql://user@host/db?..., or keyword=value pairs such as
// "service=factory"). Wherever such a name is shown or kept (a record, a log line, the sync log,
// the command line in ps), it is shown without its password.
#include <string>

namespace ldvrig::rig {

// postgresql:// or postgres://, or libpq's keyword=value form (host=, dbname=, service=, ...).
bool is_postgres_name(const std::string& db);

// The name without a password: the URI's user:password@ becomes user@, a password=... parameter
// or keyword goes. Anything else is returned as it was.
std::string without_password(const std::string& db);

}  // namespace ldvrig::rig

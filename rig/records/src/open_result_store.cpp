#include "ldvrig/rig/records/database_name.hpp"
#include "ldvrig/rig/records/result_store.hpp"

namespace ldvrig::rig {

std::unique_ptr<ResultStore> open_result_store(const std::string& db) {
  return is_postgres_name(db) ? open_postgres_store(db) : open_sqlite_store(db);
}

}  // namespace ldvrig::rig

#include "db/sqlite_info.h"

#include <sqlite3.h>

namespace fracmap::db {

std::string sqlite_version() { return sqlite3_libversion(); }

}  // namespace fracmap::db

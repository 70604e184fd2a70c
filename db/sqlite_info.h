#pragma once
#include <string>

namespace fracmap::db {

// Version of the SQLite library linked at run time.
std::string sqlite_version();

}  // namespace fracmap::db

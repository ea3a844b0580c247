#include "stratview/colmap/sqlite_info.h"

#include <sqlite3.h>

namespace stratview::colmap {

std::string SqliteVersion() { return sqlite3_libversion(); }

}  // namespace stratview::colmap

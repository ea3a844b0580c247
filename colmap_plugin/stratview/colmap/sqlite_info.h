// stratview::colmap — adapters for COLMAP's formats (sparse models, database.db). Databases are
// always opened read-only. Later issues add model_io, database, camera_models, import, export.
#pragma once

#include <string>

namespace stratview::colmap {

// The SQLite library version linked in (e.g. "3.40.1").
std::string SqliteVersion();

}  // namespace stratview::colmap

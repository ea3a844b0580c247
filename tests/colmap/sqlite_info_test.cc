#include "stratview/colmap/sqlite_info.h"

#include <gtest/gtest.h>

TEST(SqliteVersion, IsSqliteThree) {
  EXPECT_EQ(stratview::colmap::SqliteVersion().substr(0, 2), "3.");
}

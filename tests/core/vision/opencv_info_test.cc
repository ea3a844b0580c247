#include "stratview/vision/opencv_info.h"

#include <gtest/gtest.h>

TEST(OpenCvVersion, IsTheMajorVersionFour) {
  EXPECT_EQ(stratview::vision::OpenCvVersion().substr(0, 2), "4.");
}

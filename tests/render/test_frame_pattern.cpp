#include "frame_pattern.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace staples::render {
namespace {

TEST(FramePattern, FormatsZeroPaddedNumbers) {
    EXPECT_EQ(FramePattern("frames/frame_%05d.png").format(42), "frames/frame_00042.png");
    EXPECT_EQ(FramePattern("f%d.png").format(7), "f7.png");
    EXPECT_EQ(FramePattern("100%%_%3d.png").format(5), "100%_  5.png");
}

TEST(FramePattern, RejectsMissingOrExtraFields) {
    EXPECT_THROW(FramePattern("frame.png"), std::invalid_argument);
    EXPECT_THROW(FramePattern("%d_%d.png"), std::invalid_argument);
    EXPECT_THROW(FramePattern("%s.png"), std::invalid_argument);
    EXPECT_THROW(FramePattern("%05.png"), std::invalid_argument);
}

}  // namespace
}  // namespace staples::render

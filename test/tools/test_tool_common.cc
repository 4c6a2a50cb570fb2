#include "tool_common.h"

#include <gflags/gflags.h>
#include <gtest/gtest.h>

#include "common/errors.h"

DEFINE_bool(test_switch, true, "A flag for the tests.");
DEFINE_int32(test_count, 3, "A flag for the tests.");

namespace pdlvo::tools {
namespace {

TEST(ToolCommon, FlagWasGivenEvenWithTheDefaultValue) {
  EXPECT_FALSE(FlagWasGiven("test_switch"));
  EXPECT_FALSE(FlagWasGiven("test_count"));
  char program[] = "t", given[] = "--test_switch=true";
  char* args[] = {program, given, nullptr};
  int argc = 2;
  char** argv = args;
  gflags::ParseCommandLineFlags(&argc, &argv, /*remove_flags=*/true);
  EXPECT_TRUE(FLAGS_test_switch);
  EXPECT_TRUE(FlagWasGiven("test_switch"));
  EXPECT_FALSE(FlagWasGiven("test_count"));
}

TEST(ToolCommon, ParsesListsAndRejectsMalformedOnes) {
  EXPECT_EQ(ParseIntList("1,2,5", "cameras"), (std::vector<int>{1, 2, 5}));
  EXPECT_EQ(ParseDoubleList("0.5,-2,1e3", "x"), (std::vector<double>{0.5, -2, 1e3}));
  for (const std::string bad : {"", "1,", ",1", "1,,2", "1.5", "a", "1 2"}) {
    EXPECT_THROW(ParseIntList(bad, "cameras"), InputError) << "'" << bad << "'";
  }
  for (const std::string bad : {"", "1,", "nan", "inf", "1x"}) {
    EXPECT_THROW(ParseDoubleList(bad, "x"), InputError) << "'" << bad << "'";
  }
  try {
    ParseIntList("1,x", "cameras");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--cameras"), std::string::npos);
  }
}

TEST(ToolCommon, RunToolTurnsExceptionsIntoExitCodeOne) {
  EXPECT_EQ(RunTool("t", [] { return 0; }), 0);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunTool("t", []() -> int { throw InputError("a.yaml: bad\nthing"); }), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "t: error: a.yaml: bad thing\n");
}

}  // namespace
}  // namespace pdlvo::tools

#pragma once
// The read-only shared data some tests read (real KITTI and PandaSet pieces,
// published calibration and trajectory files): PDLVO_SHARED_DIR/data, where
// PDLVO_SHARED_DIR is set by CMake (-DPDLVO_SHARED_DIR, by default ../shared
// beside the project). A test that needs some of it starts with
//   PDLVO_NEEDS_SHARED_DATA("trajectories/KITTI_00_gt.txt", ...);
// without them it is skipped with a line naming the first missing path,
// instead of failing on an unreadable file.
#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <string>

namespace pdlvo::testing {

inline std::string SharedDataPath(const std::string& relative) {
  return std::string(PDLVO_SHARED_DIR) + "/data/" + relative;
}

// The first of `relatives` (paths under data/) that does not exist, or "".
inline std::string FirstMissingSharedData(std::initializer_list<std::string> relatives) {
  for (const std::string& relative : relatives)
    if (!std::filesystem::exists(SharedDataPath(relative))) return SharedDataPath(relative);
  return "";
}

}  // namespace pdlvo::testing

#define PDLVO_NEEDS_SHARED_DATA(...)                                                                          \
  if (const std::string missing_shared_data = ::pdlvo::testing::FirstMissingSharedData({__VA_ARGS__});      \
      !missing_shared_data.empty())                                                                           \
  GTEST_SKIP() << "needs the shared data " << missing_shared_data                                            \
               << ", which is absent (configure with -DPDLVO_SHARED_DIR=<the folder that holds data/>)"

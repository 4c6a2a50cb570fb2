#include "io/nclt_ground_truth.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "geometry/se3.h"
#include "geometry/xyz_rpy_pose.h"

namespace pdlvo {

std::vector<NcltPose> ReadNcltGroundTruth(const std::string& path, int* skipped_rows) {
  std::ifstream in(path);
  if (!in)
    throw FileError(
        path, std::filesystem::exists(path) ? "cannot open ground-truth file" : "ground-truth file does not exist");
  std::vector<NcltPose> poses;
  *skipped_rows = 0;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    std::istringstream items(line);
    std::vector<std::string> tokens;
    for (std::string token; std::getline(items, token, ',');) tokens.push_back(token);
    if (tokens.size() != 7) throw FileError(path, where + "expected 'utime,x,y,z,roll,pitch,yaw'");
    NcltPose pose;
    Vector6d x;
    try {
      std::size_t used = 0;
      pose.utime = std::stoll(tokens[0], &used);
      if (tokens[0].find_first_not_of(" \t\r", used) != std::string::npos) throw std::invalid_argument("utime");
      for (int i = 0; i < 6; ++i) {
        x[i] = std::stod(tokens[i + 1], &used);
        if (tokens[i + 1].find_first_not_of(" \t\r", used) != std::string::npos) throw std::invalid_argument("value");
      }
    } catch (const std::exception&) {
      throw FileError(path, where + "not numbers: '" + line + "'");
    }
    if (!x.allFinite()) {
      ++*skipped_rows;
      continue;
    }
    if (!poses.empty() && pose.utime <= poses.back().utime) throw FileError(path, where + "utime does not increase");
    pose.T_local_body = XyzRpyToIsometry(x);
    poses.push_back(pose);
  }
  if (poses.empty()) throw FileError(path, "no ground-truth poses");
  return poses;
}

std::optional<Eigen::Isometry3d> InterpolateNcltPose(const std::vector<NcltPose>& poses, std::int64_t utime) {
  if (poses.empty() || utime < poses.front().utime || utime > poses.back().utime) return std::nullopt;
  const auto after = std::lower_bound(poses.begin(), poses.end(), utime,
                                      [](const NcltPose& pose, std::int64_t t) { return pose.utime < t; });
  if (after->utime == utime) return after->T_local_body;
  const NcltPose& a = *(after - 1);
  const NcltPose& b = *after;
  const double alpha = static_cast<double>(utime - a.utime) / static_cast<double>(b.utime - a.utime);
  const Eigen::Quaterniond qa(a.T_local_body.linear()), qb(b.T_local_body.linear());
  const Eigen::Vector3d t = (1.0 - alpha) * a.T_local_body.translation() + alpha * b.T_local_body.translation();
  return MakeIsometry(qa.slerp(alpha, qb), t);
}

}  // namespace pdlvo

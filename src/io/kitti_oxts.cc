#include "io/kitti_oxts.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/parse_number.h"
#include "geometry/xyz_rpy_pose.h"

namespace pdlvo {
namespace {

constexpr int kOxtsValues = 30;
constexpr double kEarthRadius = 6378137.0;  // metres, as in the devkit

Eigen::Isometry3d MercatorPose(const OxtsPacket& packet, double scale) {
  const double x = scale * kEarthRadius * packet.lon_deg * M_PI / 180.0;
  const double y = scale * kEarthRadius * std::log(std::tan((90.0 + packet.lat_deg) * M_PI / 360.0));
  return MakeIsometry(RpyRotation(packet.roll, packet.pitch, packet.yaw), Eigen::Vector3d(x, y, packet.alt_m));
}

}  // namespace

OxtsPacket ReadOxtsPacket(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, std::filesystem::exists(path) ? "cannot open OXTS file" : "OXTS file does not exist");
  std::vector<double> values;
  for (std::string token; in >> token;) {
    const std::optional<double> value = ParseFiniteNumber(token);
    if (!value) throw FileError(path, "'" + token + "' is not a finite number");
    values.push_back(*value);
  }
  if (values.size() != kOxtsValues)
    throw FileError(path, "expected " + std::to_string(kOxtsValues) + " numbers (an OXTS packet), found " +
                              std::to_string(values.size()));
  if (std::abs(values[0]) >= 90.0) throw FileError(path, "latitude out of range");
  OxtsPacket packet;
  packet.lat_deg = values[0];
  packet.lon_deg = values[1];
  packet.alt_m = values[2];
  packet.roll = values[3];
  packet.pitch = values[4];
  packet.yaw = values[5];
  return packet;
}

std::vector<Eigen::Isometry3d> OxtsImuPoses(const std::vector<OxtsPacket>& packets) {
  std::vector<Eigen::Isometry3d> poses;
  if (packets.empty()) return poses;
  const double scale = std::cos(packets.front().lat_deg * M_PI / 180.0);
  const Eigen::Isometry3d T_0_inv = MercatorPose(packets.front(), scale).inverse();
  for (const OxtsPacket& packet : packets) poses.push_back(T_0_inv * MercatorPose(packet, scale));
  return poses;
}

}  // namespace pdlvo

#pragma once
// KITTI raw GPS/IMU (OXTS) packets and their conversion to poses.
//
// oxts/data/<number>.txt holds one line of 30 numbers: lat, lon (degrees), alt
// (m), roll, pitch, yaw (radians; the IMU frame is x forward, y left, z up,
// yaw 0 = east), then velocities, accelerations, rates and status fields that
// we do not use.
//
// Poses follow the KITTI devkit (convertOxtsToPose.m): a Mercator projection
// with the scale s = cos(lat_0) of the first packet,
//   x = s * r * lon * pi / 180,   y = s * r * ln(tan((90 + lat) * pi / 360)),
//   z = alt,                      r = 6378137 m (WGS84 equatorial radius),
// and R = Rz(yaw) * Ry(pitch) * Rx(roll); the pose of packet i is that of the
// IMU relative to the first packet's IMU: T_imu0_imu_i = T_0^-1 * T_i.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pdlvo {

struct OxtsPacket {
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

// Raises InputError naming the file when it is missing or is not one line of
// 30 finite numbers.
OxtsPacket ReadOxtsPacket(const std::string& path);

// T_imu0_imu_i for every packet (the first is the identity).
std::vector<Eigen::Isometry3d> OxtsImuPoses(const std::vector<OxtsPacket>& packets);

}  // namespace pdlvo

#include "odometry/keyframe_map.h"

#include "core/lidar_scan_io.h"

namespace pdlvo {

std::size_t WriteKeyframeMap(const std::vector<Keyframe>& keyframes, const std::string& path) {
  LidarScan map;
  for (const Keyframe& keyframe : keyframes) {
    for (const KeyframePoint& point : keyframe.points) {
      const Eigen::Vector3d p_w = keyframe.T_w_b * point.p_b.cast<double>();
      pcl::PointXYZI p;
      p.x = static_cast<float>(p_w.x());
      p.y = static_cast<float>(p_w.y());
      p.z = static_cast<float>(p_w.z());
      p.intensity = point.intensity;
      map.points.push_back(p);
    }
  }
  WritePcdScan(map, path);
  return map.size();
}

}  // namespace pdlvo

#include "io/nclt_reader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "io/nclt_ground_truth.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

constexpr std::size_t kRecordBytes = 8;
constexpr double kLidarScale = 0.005;    // metres per raw unit
constexpr double kLidarOffset = -100.0;  // metres at raw 0
constexpr int kLadybugCameras = 6;       // Cam0 (looking up) .. Cam5

double Metres(const unsigned char* bytes) {
  const int raw = bytes[0] | (bytes[1] << 8);  // little-endian uint16
  return raw * kLidarScale + kLidarOffset;
}

bool AllDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// The session's name, e.g. "2012-01-08", also when `dir` ends with a slash.
std::string SessionName(const std::string& dir) {
  fs::path path = fs::path(dir).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  return path.filename().string();
}

std::string FindCalibDir(const std::string& dir, const std::string& calib_dir) {
  if (!calib_dir.empty()) {
    if (!fs::is_directory(calib_dir)) throw FileError(calib_dir, "calibration folder does not exist");
    return calib_dir;
  }
  for (const fs::path& candidate :
       {fs::path(dir) / "cam_params", fs::path(dir).lexically_normal().parent_path() / "cam_params"})
    if (fs::is_directory(candidate)) return candidate.string();
  throw FileError(dir,
                  "no cam_params folder in this folder or its parent (give the calibration folder with "
                  "U2D_Cam<k>_*.txt, K_cam<k>.csv, x_lb3_c<k>.csv)");
}

}  // namespace

LidarScan ReadNcltVelodyneSync(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, fs::exists(path) ? "cannot open scan file" : "scan file does not exist");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseNcltVelodyneSync(bytes, path);
}

LidarScan ParseNcltVelodyneSync(const std::string& bytes, const std::string& path) {
  if (bytes.size() % kRecordBytes != 0)
    throw FileError(path,
                    "truncated velodyne_sync scan: " + std::to_string(bytes.size()) +
                        " bytes is not a whole number of 8-byte records (uint16 x y z, uint8 intensity, laser id)");
  LidarScan scan;
  scan.points.reserve(bytes.size() / kRecordBytes);
  for (std::size_t offset = 0; offset < bytes.size(); offset += kRecordBytes) {
    const auto* record = reinterpret_cast<const unsigned char*>(bytes.data()) + offset;
    pcl::PointXYZI p;
    p.x = static_cast<float>(Metres(record));
    p.y = static_cast<float>(Metres(record + 2));
    p.z = static_cast<float>(Metres(record + 4));
    p.intensity = record[6] / 255.0f;
    scan.points.push_back(p);
  }
  return scan;
}

NcltReader::NcltReader(const std::string& dir, const NcltOptions& options) : dir_(dir), options_(options) {
  if (!fs::is_directory(dir)) throw FileError(dir, "NCLT session folder does not exist");
  if (options.downscale != 1 && options.downscale != 2)
    throw InputError("NCLT downscale must be 1 or 2, not " + std::to_string(options.downscale));
  if (options.cameras.empty()) throw FileError(dir, "no NCLT camera chosen");
  for (int k : options.cameras) {
    if (k < 0 || k >= kLadybugCameras)
      throw FileError(dir, "Ladybug3 camera " + std::to_string(k) + " does not exist (cameras are 0..5)");
    if (std::count(options.cameras.begin(), options.cameras.end(), k) > 1)
      throw FileError(dir, "Ladybug3 camera " + std::to_string(k) + " is asked for twice");
    const fs::path folder = fs::path(dir) / "lb3" / ("Cam" + std::to_string(k));
    if (!fs::is_directory(folder)) throw FileError(folder.string(), "camera folder does not exist");
  }
  if (options.end_utime != 0 && options.end_utime < options.start_utime)
    throw InputError("the NCLT utime window ends (" + std::to_string(options.end_utime) + ") before it starts (" +
                     std::to_string(options.start_utime) + ")");
  ReadCalibration(FindCalibDir(dir, options.calib_dir));
  ListFrames();
  const std::string gt = options.ground_truth_file.empty()
                             ? (fs::path(dir) / ("groundtruth_" + SessionName(dir) + ".csv")).string()
                             : options.ground_truth_file;
  if (!options.ground_truth_file.empty() || fs::exists(gt)) ReadGroundTruth(gt);
  if (stamps_.empty()) throw FileError(dir, "no frame left to read (see the warnings above)");
}

void NcltReader::ReadCalibration(const std::string& calib_dir) {
  const fs::path folder(calib_dir);
  for (int k : options_.cameras) {
    const std::string name = std::to_string(k);
    NcltUndistortionMap map = ReadNcltUndistortionMap(FindNcltUndistortionMap(calib_dir, k));
    const PinholeCamera undistorted =
        ReadNcltIntrinsics((folder / ("K_cam" + name + ".csv")).string(), map.map_u.cols, map.map_u.rows);
    const Eigen::Isometry3d T_lb3_c = ReadNcltCameraPose((folder / ("x_lb3_c" + name + ".csv")).string());
    RigCamera camera;
    camera.name = "lb3_cam" + name;
    camera.intrinsics = NcltOutputCamera(undistorted, options_.downscale, options_.upright);
    camera.T_cam_body = NcltOutputExtrinsic(NcltBodyFromLadybug() * T_lb3_c, options_.upright).inverse();
    camera.mask = NcltOutputMask(map, options_.downscale, options_.upright);
    rig_.cameras.push_back(camera);
    maps_.push_back(std::move(map));
  }
  rig_.description = "NCLT Ladybug3 cameras (undistorted" + std::string(options_.downscale == 2 ? ", halved" : "") +
                     (options_.upright ? ", upright" : "") +
                     "); body = NCLT body frame (x forward, y right, z down); LiDAR = body (velodyne_sync)";
}

void NcltReader::ListFrames() {
  const fs::path scans = fs::path(dir_) / "velodyne_sync";
  if (!fs::is_directory(scans)) throw FileError(scans.string(), "scan folder does not exist");
  std::vector<std::int64_t> all;
  for (const auto& entry : fs::directory_iterator(scans)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() == ".bin" && AllDigits(stem) && stem.size() < 19) all.push_back(std::stoll(stem));
  }
  std::sort(all.begin(), all.end());
  if (all.empty()) throw FileError(scans.string(), "no scans (<utime>.bin)");
  int skipped = 0;
  std::string first_missing;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::int64_t utime = all[i];
    if (utime < options_.start_utime || (options_.end_utime != 0 && utime > options_.end_utime)) continue;
    bool complete = true;
    for (int c = 0; c < rig_.num_cameras() && complete; ++c) {
      const std::string image = ImagePath(c, utime);
      complete = fs::exists(image);
      if (!complete && first_missing.empty()) first_missing = image;
    }
    if (!complete) {
      ++skipped;
      continue;
    }
    utimes_.push_back(utime);
    stamps_.push_back(FrameStamp{static_cast<int>(i), static_cast<double>(utime) / 1e6});
  }
  if (skipped > 0)
    warnings_.push_back("skipped " + std::to_string(skipped) + " scan(s) without an image of every camera (first: no " +
                        first_missing + ")");
  if (stamps_.empty()) throw FileError(dir_, "no scan in the utime window has an image of every chosen camera");
}

void NcltReader::ReadGroundTruth(const std::string& path) {
  int skipped_rows = 0;
  const std::vector<NcltPose> poses = ReadNcltGroundTruth(path, &skipped_rows);
  if (skipped_rows > 0)
    warnings_.push_back(path + ": skipped " + std::to_string(skipped_rows) + " row(s) with non-finite numbers");
  std::vector<FrameStamp> stamps;
  std::vector<std::int64_t> utimes;
  std::vector<Eigen::Isometry3d> T_local_body;
  for (std::size_t i = 0; i < utimes_.size(); ++i) {
    const std::optional<Eigen::Isometry3d> pose = InterpolateNcltPose(poses, utimes_[i]);
    if (!pose) continue;
    stamps.push_back(stamps_[i]);
    utimes.push_back(utimes_[i]);
    T_local_body.push_back(*pose);
  }
  if (stamps.size() < stamps_.size())
    warnings_.push_back("skipped " + std::to_string(stamps_.size() - stamps.size()) +
                        " frame(s) outside the time span of " + path + " (utime " +
                        std::to_string(poses.front().utime) + ".." + std::to_string(poses.back().utime) + ")");
  stamps_ = stamps;
  utimes_ = utimes;
  if (stamps_.empty()) return;
  Trajectory trajectory;
  const Eigen::Isometry3d T_first_local = T_local_body.front().inverse();
  for (std::size_t i = 0; i < stamps_.size(); ++i)
    trajectory.push_back(StampedPose{stamps_[i].timestamp, T_first_local * T_local_body[i]});
  ground_truth_ = trajectory;
  ground_truth_source_ = fs::path(path).filename().string();
}

std::string NcltReader::ImagePath(int camera, std::int64_t utime) const {
  return (fs::path(dir_) / "lb3" / ("Cam" + std::to_string(options_.cameras.at(camera))) /
          (std::to_string(utime) + ".tiff"))
      .string();
}

std::string NcltReader::ScanPath(std::int64_t utime) const {
  return (fs::path(dir_) / "velodyne_sync" / (std::to_string(utime) + ".bin")).string();
}

Frame NcltReader::ReadFrameTolerant(int i) const {
  CheckFramePosition(dir_, i, num_frames());
  Frame frame;
  frame.index = stamps_[i].index;
  frame.timestamp = stamps_[i].timestamp;
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    frame.images.push_back(LoadOrRecordFault(
        [&] {
          const std::string path = ImagePath(c, utimes_[i]);
          const ImageF raw = ReadGrayImage(path);
          const cv::Mat1f& map_u = maps_[c].map_u;
          if (raw.cols != map_u.cols || raw.rows != map_u.rows)
            throw FileError(path, "image is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                                      " but its undistortion map is " + std::to_string(map_u.cols) + "x" +
                                      std::to_string(map_u.rows));
          return NcltOutputImage(raw, maps_[c], options_.downscale, options_.upright);
        },
        &frame.faults));
  }
  frame.scan = LoadOrRecordFault([&] { return ReadNcltVelodyneSync(ScanPath(utimes_[i])); }, &frame.faults);
  return frame;
}

std::string NcltReader::Description() const {
  const PinholeCamera& K = rig_.cameras.front().intrinsics;
  std::string cameras;
  for (int k : options_.cameras) cameras += (cameras.empty() ? "Cam" : ",") + std::to_string(k);
  return "NCLT " + dir_ + ": " + std::to_string(num_frames()) + " frames (utime " + std::to_string(utimes_.front()) +
         ".." + std::to_string(utimes_.back()) + "), cameras " + cameras + " at " + std::to_string(K.width) + "x" +
         std::to_string(K.height) + (options_.downscale == 2 ? " (halved" : " (full size") +
         (options_.upright ? ", upright)" : ", as recorded)") + ", " +
         (ground_truth_ ? "ground truth " + ground_truth_source_ + " interpolated to the frames" : "no ground truth") +
         ", body = NCLT body frame";
}

}  // namespace pdlvo

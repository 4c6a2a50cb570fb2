#include "io/ford_reader.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "common/errors.h"
#include "geometry/xyz_rpy_pose.h"
#include "image/image.h"
#include "io/ford_calibration.h"
#include "io/ford_scan_mat.h"
#include "lidar/lidar_scan_io.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

constexpr int kLadybugCameras = 6;  // Cam0..Cam4 around, Cam5 looking up

// The numbers n of the files <prefix>%04d<extension> in `folder`, sorted.
std::vector<int> NumberedFiles(const fs::path& folder, const std::string& prefix, const std::string& extension) {
  std::vector<int> numbers;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() + extension.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        entry.path().extension() != extension)
      continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - extension.size());
    if (digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
      continue;
    const int number = std::stoi(digits);
    if (FordNumber(number) == digits) numbers.push_back(number);
  }
  std::sort(numbers.begin(), numbers.end());
  return numbers;
}

std::string MatrixFile(const fs::path& folder, int n) {
  for (const std::string& name : {"x_lb3_c" + std::to_string(n) + ".csv", "ford_x_lb3_c" + std::to_string(n) + ".csv"})
    if (fs::exists(folder / name)) return (folder / name).string();
  return "";
}

std::string CameraList(const std::vector<int>& numbers) {
  std::string text;
  for (int k : numbers) text += (text.empty() ? "Cam" : ",Cam") + std::to_string(k);
  return text;
}

}  // namespace

std::string FordNumber(int number) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%04d", number);
  return buffer;
}

FordReader::FordReader(const std::string& dir, const FordOptions& options) : dir_(dir), options_(options) {
  if (!fs::is_directory(dir)) throw FileError(dir, "Ford sequence folder does not exist");
  if (options.cameras.empty()) throw FileError(dir, "no Ford camera chosen");
  for (int k : options.cameras) {
    if (k < 0 || k >= kLadybugCameras)
      throw FileError(dir, "Ladybug3 camera " + std::to_string(k) + " does not exist (cameras are 0..5)");
    if (std::count(options.cameras.begin(), options.cameras.end(), k) > 1)
      throw FileError(dir, "Ladybug3 camera " + std::to_string(k) + " is asked for twice");
    const fs::path folder = fs::path(dir) / "IMAGES" / ("Cam" + std::to_string(k));
    if (!fs::is_directory(folder)) throw FileError(folder.string(), "camera folder does not exist");
  }
  if (options_.calibration.empty())
    for (int k : options.cameras) options_.calibration.push_back(k + 1);
  if (options_.calibration.size() != options.cameras.size())
    throw InputError("Ford: " + std::to_string(options_.calibration.size()) + " calibration numbers for " +
                     std::to_string(options.cameras.size()) + " cameras");
  if (options.first_scan >= 0 && options.last_scan >= 0 && options.last_scan < options.first_scan)
    throw InputError("the Ford scan window ends (" + std::to_string(options.last_scan) + ") before it starts (" +
                     std::to_string(options.first_scan) + ")");

  const fs::path pcd = fs::path(dir) / "pcd", scans = fs::path(dir) / "SCANS";
  if (options.scans == "auto") {
    mat_ = fs::is_directory(scans) && (FordMatSupported() || !fs::is_directory(pcd));
    if (!mat_ && !fs::is_directory(pcd)) throw FileError(dir, "no scan folder (pcd/%04d.pcd or SCANS/Scan%04d.mat)");
  } else if (options.scans == "pcd" || options.scans == "mat") {
    mat_ = options.scans == "mat";
    const fs::path folder = mat_ ? scans : pcd;
    if (!fs::is_directory(folder)) throw FileError(folder.string(), "scan folder does not exist");
  } else {
    throw InputError("Ford scans must be auto, pcd or mat, not '" + options.scans + "'");
  }
  if (mat_ && !FordMatSupported())
    throw FileError(scans.string(),
                    "this pdlvo was built without libmatio and cannot read Scan%04d.mat (install libmatio-dev and "
                    "rebuild, or convert the scans to pcd/%04d.pcd with fields x y z)");

  ReadCalibration();
  if (mat_)
    ListMatFrames();
  else
    ListPcdFrames();
  if (stamps_.empty()) throw FileError(dir, "no frame left to read (see the warnings above)");

  // The recorded images' size, from the first frame, gives the rig's pinholes.
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    const std::string path = ImagePath(c, image_numbers_.front());
    const ImageF first = ReadGrayImage(path);
    recorded_[c].width = first.cols;
    recorded_[c].height = first.rows;
    const PinholeCamera full = rig_.cameras[c].intrinsics;  // of the full-size images
    rig_.cameras[c].intrinsics = FordImageCamera(full, first.cols, first.rows, options_.double_rows, path);
    if (!maps_.empty()) {
      const cv::Mat1f& map_u = maps_[c].map_u;
      if (map_u.cols != full.width || map_u.rows != full.height)
        throw FileError(FindNcltUndistortionMap(options_.undistortion_dir, options_.cameras[c]),
                        "undistortion map is " + std::to_string(map_u.cols) + "x" + std::to_string(map_u.rows) +
                            " but the intrinsics are for " + std::to_string(full.width) + "x" +
                            std::to_string(full.height));
      if (rig_.cameras[c].intrinsics.height != full.height)
        throw InputError(path + ": undistortion maps are for full-size images; double the rows of these " +
                         std::to_string(first.cols) + "x" + std::to_string(first.rows) + " images (--ford_double_rows)");
      rig_.cameras[c].mask = NcltOutputMask(maps_[c], 1, false);
    }
  }
}

void FordReader::ReadCalibration() {
  const int first_matrix = options_.calibration.front();
  if (!options_.calib_dir.empty()) {
    if (!fs::is_directory(options_.calib_dir))
      throw FileError(options_.calib_dir, "calibration folder does not exist");
    calib_dir_ = options_.calib_dir;
  } else {
    std::vector<fs::path> candidates = {fs::path(dir_), fs::path(dir_).lexically_normal().parent_path()};
    if (!options_.default_calib_dir.empty()) candidates.emplace_back(options_.default_calib_dir);
    for (const fs::path& candidate : candidates)
      if (calib_dir_.empty() && !MatrixFile(candidate, first_matrix).empty()) calib_dir_ = candidate.string();
    if (calib_dir_.empty())
      throw FileError(dir_, "no x_lb3_c" + std::to_string(first_matrix) +
                                ".csv (or ford_x_lb3_c<n>.csv) in this folder, its parent" +
                                (options_.default_calib_dir.empty() ? "" : " or " + options_.default_calib_dir) +
                                " (give the calibration folder)");
  }
  const std::string intrinsics_file = options_.intrinsics_file.empty()
                                          ? (fs::path(calib_dir_) / "ford_intrinsics.txt").string()
                                          : options_.intrinsics_file;
  if (!fs::exists(intrinsics_file))
    throw FileError(intrinsics_file,
                    "intrinsics file does not exist (Ford gives K per camera in PARAM.mat; write one line "
                    "'k width height fx fy cx cy' per camera and give it with --ford_intrinsics)");
  const std::map<int, PinholeCamera> intrinsics = ReadFordIntrinsics(intrinsics_file);

  for (std::size_t c = 0; c < options_.cameras.size(); ++c) {
    const int k = options_.cameras[c];
    const std::string matrix = MatrixFile(calib_dir_, options_.calibration[c]);
    if (matrix.empty())
      throw FileError((fs::path(calib_dir_) / ("x_lb3_c" + std::to_string(options_.calibration[c]) + ".csv")).string(),
                      "camera matrix file does not exist");
    const auto found = intrinsics.find(k);
    if (found == intrinsics.end())
      throw FileError(intrinsics_file, "no line for camera " + std::to_string(k));
    RigCamera camera;
    camera.name = "lb3_cam" + std::to_string(k);
    camera.intrinsics = found->second;  // made the output images' pinhole once their size is known
    camera.T_cam_body = ReadFordCameraMatrix(matrix);
    rig_.cameras.push_back(camera);
    recorded_.push_back(PinholeCamera{});
    if (!options_.undistortion_dir.empty())
      maps_.push_back(ReadNcltUndistortionMap(FindNcltUndistortionMap(options_.undistortion_dir, k)));
  }
  rig_.description = "Ford Campus Ladybug3 cameras (" + CameraList(options_.cameras) +
                     (maps_.empty() ? "" : ", undistorted") +
                     "); body = the LiDAR frame of the scans (z up); extrinsics from " + calib_dir_;
}

void FordReader::ListPcdFrames() {
  const std::string log = (fs::path(dir_) / "Timestamp.log").string();
  if (!fs::exists(log)) throw FileError(log, "timestamp log does not exist (the times of the pcd/ scans)");
  const std::map<int, double> times_us = ReadFordTimestampLog(log, options_.timestamp_column);
  const fs::path folder = fs::path(dir_) / "pcd";
  const std::vector<int> numbers = NumberedFiles(folder, "", ".pcd");
  if (numbers.empty()) throw FileError(folder.string(), "no scans (%04d.pcd)");
  int no_time = 0;
  for (int number : numbers) {
    if ((options_.first_scan >= 0 && number < options_.first_scan) ||
        (options_.last_scan >= 0 && number > options_.last_scan))
      continue;
    const auto time = times_us.find(number);
    if (time == times_us.end()) {
      ++no_time;
      continue;
    }
    AddFrame(number, number, time->second / 1e6 + options_.camera_time_offset, std::nullopt);
  }
  if (no_time > 0)
    warnings_.push_back("skipped " + std::to_string(no_time) + " scan(s) whose number has no record in " + log);
  FinishListing(std::nullopt);
}

void FordReader::ListMatFrames() {
  const fs::path folder = fs::path(dir_) / "SCANS";
  const std::vector<int> numbers = NumberedFiles(folder, "Scan", ".mat");
  if (numbers.empty()) throw FileError(folder.string(), "no scans (Scan%04d.mat)");
  int without_pose = 0;
  for (int number : numbers) {
    if ((options_.first_scan >= 0 && number < options_.first_scan) ||
        (options_.last_scan >= 0 && number > options_.last_scan))
      continue;
    const FordMatScan scan = ReadFordMatScan(ScanPath(number), false);
    if (!scan.x_wv) ++without_pose;
    AddFrame(number, scan.image_index, scan.timestamp_camera_us / 1e6, scan.x_wv);
  }
  FinishListing(without_pose == 0 ? std::optional<std::string>("SCAN.X_wv") : std::nullopt);
  if (without_pose > 0)
    warnings_.push_back("no ground truth: " + std::to_string(without_pose) + " scan(s) have no SCAN.X_wv");
}

void FordReader::AddFrame(int scan, int image, double time_s, const std::optional<Vector6d>& x_wv) {
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    const std::string path = ImagePath(c, image);
    if (!fs::exists(path)) {
      if (first_missing_.empty()) first_missing_ = path;
      ++skipped_missing_;
      return;
    }
  }
  if (!stamps_.empty() && time_s <= stamps_.back().timestamp) {
    ++skipped_time_;
    return;
  }
  stamps_.push_back(FrameStamp{scan, time_s});
  image_numbers_.push_back(image);
  if (x_wv) poses_.push_back(*x_wv);
}

void FordReader::FinishListing(const std::optional<std::string>& pose_source) {
  if (skipped_missing_ > 0)
    warnings_.push_back("skipped " + std::to_string(skipped_missing_) +
                        " scan(s) without an image of every camera (first: no " + first_missing_ + ")");
  if (skipped_time_ > 0)
    warnings_.push_back("skipped " + std::to_string(skipped_time_) +
                        " scan(s) whose image time is not after the previous frame's (an image used twice)");
  if (!pose_source || stamps_.empty() || poses_.size() != stamps_.size()) return;
  const Eigen::Isometry3d T_vehicle_lidar = XyzRpyToIsometry(options_.x_vehicle_lidar);
  const Eigen::Isometry3d T_first_w = (XyzRpyToIsometry(poses_.front()) * T_vehicle_lidar).inverse();
  Trajectory trajectory;
  for (std::size_t i = 0; i < stamps_.size(); ++i)
    trajectory.push_back(StampedPose{stamps_[i].timestamp, T_first_w * XyzRpyToIsometry(poses_[i]) * T_vehicle_lidar});
  ground_truth_ = trajectory;
  ground_truth_source_ = *pose_source;
}

std::string FordReader::ImagePath(int camera, int image_number) const {
  return (fs::path(dir_) / "IMAGES" / ("Cam" + std::to_string(options_.cameras.at(camera))) /
          ("image" + FordNumber(image_number) + ".ppm"))
      .string();
}

std::string FordReader::ScanPath(int scan_number) const {
  return mat_ ? (fs::path(dir_) / "SCANS" / ("Scan" + FordNumber(scan_number) + ".mat")).string()
              : (fs::path(dir_) / "pcd" / (FordNumber(scan_number) + ".pcd")).string();
}

ImageF FordReader::OutputImage(int camera, const ImageF& recorded, const std::string& path) const {
  if (recorded.cols != recorded_[camera].width || recorded.rows != recorded_[camera].height)
    throw FileError(path, "image is " + std::to_string(recorded.cols) + "x" + std::to_string(recorded.rows) +
                              " but the first frame's of this camera is " + std::to_string(recorded_[camera].width) +
                              "x" + std::to_string(recorded_[camera].height));
  const PinholeCamera& out = rig_.cameras[camera].intrinsics;
  ImageF image = recorded;
  if (out.height == 2 * recorded.rows) {
    // Pixel centres stay at (v_recorded + 0.5) * 2 - 0.5, the pyramid convention's inverse.
    cv::resize(recorded, image, cv::Size(recorded.cols, out.height), 0.0, 0.0, cv::INTER_LINEAR);
  }
  if (!maps_.empty()) image = NcltOutputImage(image, maps_[camera], 1, false);
  CheckImageSize(image, rig_.cameras[camera], path);
  return image;
}

Frame FordReader::ReadFrameTolerant(int i) const {
  CheckFramePosition(dir_, i, num_frames());
  Frame frame;
  frame.index = stamps_[i].index;
  frame.timestamp = stamps_[i].timestamp;
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    const std::string path = ImagePath(c, image_numbers_[i]);
    frame.images.push_back(LoadOrRecordFault([&] { return OutputImage(c, ReadGrayImage(path), path); }, &frame.faults));
  }
  const std::string scan = ScanPath(frame.index);
  frame.scan = LoadOrRecordFault(
      [&] { return mat_ ? ReadFordMatScan(scan, true).scan : ReadPcdScan(scan, PcdIntensity::kOptional); },
      &frame.faults);
  return frame;
}

std::string FordReader::Description() const {
  const PinholeCamera& K = rig_.cameras.front().intrinsics;
  const PinholeCamera& recorded = recorded_.front();
  const std::string size = std::to_string(K.width) + "x" + std::to_string(K.height);
  const std::string how = K.height == recorded.height ? "as recorded" : "rows doubled from " +
                                                                            std::to_string(recorded.width) + "x" +
                                                                            std::to_string(recorded.height);
  return "Ford Campus " + dir_ + ": " + std::to_string(num_frames()) + " frames (scans " +
         FordNumber(stamps_.front().index) + ".." + FordNumber(stamps_.back().index) + ", " +
         (mat_ ? "SCANS/*.mat" : "pcd/*.pcd") + "), cameras " + CameraList(options_.cameras) + " at " + size + " (" +
         how + (maps_.empty() ? "" : ", undistorted") + "), extrinsics " + calib_dir_ + ", " +
         (ground_truth_ ? "ground truth " + ground_truth_source_ : std::string("no ground truth")) +
         ", body = LiDAR frame";
}

}  // namespace pdlvo

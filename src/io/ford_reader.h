#pragma once
// Reader of a Ford Campus Vision and LiDAR sequence ("ijrr", Pandey, McBride and
// Eustice, IJRR 2011), e.g. IJRR-Dataset-1/:
//   IMAGES/Cam<k>/image%04d.ppm   Ladybug3 images, k = 0..5 (gray or colour; -> gray)
//   pcd/%04d.pcd                  scans as the paper's code reads them (fields x y z, intensity optional)
//   SCANS/Scan%04d.mat            or the dataset's own scans (ford_scan_mat.h; needs matio)
//   Timestamp.log                 the images' times (needed with pcd/)
// plus the calibration: x_lb3_c<n>.csv (3x4 [R | t], LiDAR -> camera) in the
// calibration folder and an intrinsics file (ford_calibration.h).
//
// What is established, and from where:
//  - Folder and file names: Ford's own scripts (create_ijrr_dataset.m writes
//    SCANS/Scan%04d.mat; project_3D_pointcloud_to_images.m reads
//    IMAGES/Cam%i/image%04d.ppm) and the paper's code (github
//    ZikangYuan/panoramic_lidar_dso, main_dso_pangolin.cpp: <seq>/pcd/%04d.pcd,
//    <seq>/IMAGES/Cam<k>/image%04d.ppm, <seq>/Timestamp.log).
//  - The 3x4 matrices map the scan's points into the camera: the paper's code
//    reads x_lb3_c<n>.csv as T_c_lidar (loadSensorPrameters_ijrr), and Ford's
//    script projects K [R | t] SCAN.XYZ. Their camera centres lie on a 4 cm ring
//    0.42 m above the scan origin, optical axes 72 degrees apart and horizontal:
//    the scans' frame has z up.
//  - Which camera goes with which matrix: Ford's scripts pair PARAM(i) (and
//    SCAN.Cam(i)) with IMAGES/Cam<i-1>, i = 1..5 (create_ijrr_dataset.m loops
//    camindex = 0:4 over PARAM(camindex+1); project_3D_pointcloud_to_images.m
//    reads Cam<i-1> with PARAM(i)); Cam5 is the Ladybug3's upward camera. The
//    paper's code pairs Cam<n> with x_lb3_c<n> (cam_idx_array = {5,4,3,2,1}).
//    ASSUMED: x_lb3_c<n> is Ford's PARAM(n) (5 files, numbered from 1 as MATLAB
//    does; c1 looks along the scan's +y, which Ford's X_bl below makes the
//    vehicle's forward axis, where a Ladybug3's camera 0 is usually put). So the
//    default is FordOptions::cameras = 0..4 with x_lb3_c<k+1>; the paper's pairing
//    is cameras = 1..5, calibration = 1..5.
//  - Image size: the PPMs have half the sensor's rows, 1616 x 616; the
//    intrinsics (PARAM.K) are for 1616 x 1232. Ford's scripts resize to
//    [1232, 1616] before projecting ("for half res images ([1616 x 616])": K's
//    second row halved), the paper's code doubles the rows (cv::resize, linear).
//    FordOptions::double_rows chooses between the two (FordImageCamera).
//  - Distortion: the paper (Sec. IV) undistorts with Ford's distortion
//    parameters, and its code remaps the row-doubled images with
//    U2D_Cam<k>_1616X1232.txt maps (NCLT's format). Ford's scripts project with K
//    alone. So undistortion is optional (FordOptions::undistortion_dir, NCLT's
//    U2D format, nclt_calibration.h); without it the images are used as recorded.
//  - Timestamp.log: one header line, then 4 numbers per image, the first the
//    image's number (create_ijrr_dataset.m: fscanf '%d %g %g %g'). Ford's script
//    and the paper's code take the time from column 3 (microseconds); Ford's
//    script then subtracts 85 ms (deltat = 0.085) to get the camera time it
//    stores in SCAN.timestamp_camera. One user script takes column 2 instead:
//    FordOptions::timestamp_column (default 3) and camera_time_offset (default
//    -0.085 s) make both overridable.
//  - SCAN.mat: the fields of ford_scan_mat.h. SCAN.image_index is the image
//    paired with the scan; Ford's script gives every scan before the first image
//    image 1, so scans whose image time does not increase are skipped (warning).
//  - Ground truth: SCAN.X_wv, the vehicle pose (Applanix) at the image's time, an
//    SSC pose (Ford's authors compose it with ssc_head2tail). The LiDAR's pose on
//    the vehicle, X_bl = [2.4, -0.01, -2.3, pi, 0, pi/2] (Ford paper Eq. 1, as
//    two users' scripts quote it): T_w_body = SSC(X_wv) * SSC(X_bl), re-expressed
//    relative to the first frame. FordOptions::x_vehicle_lidar overrides X_bl.
//    With pcd/ scans there is no ground truth (Pose-Applanix.log is a binary
//    struct dump this reader does not read).
//  - Pairing with pcd/: scan %04d goes with images image%04d (the same number)
//    and the Timestamp.log record of that number, as in the paper's code.
//    ASSUMED to hold for the user's converted pcd/ folder.
//
// Frames: the scans (within the number window) whose images exist for every
// chosen camera and whose time is known and increases; the others are skipped
// with a warning. A frame's index is its scan number; its time the image's
// (seconds since 1970). Body frame = the LiDAR frame of the scans
// (T_body_lidar = identity; z up); camera k's extrinsic is its 3x4 matrix.
// Rig camera names: lb3_cam<k>.
#include <optional>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "io/nclt_calibration.h"

namespace pdlvo {

struct FordOptions {
  std::vector<int> cameras = {0, 1, 2, 3, 4};  // IMAGES/Cam<k> numbers, in rig order
  std::vector<int> calibration;                // x_lb3_c<n> number of each camera; empty = k + 1
  std::string calib_dir;          // folder of x_lb3_c<n>.csv (or ford_x_lb3_c<n>.csv); empty = search:
  std::string default_calib_dir;  // <dir>, <dir>/.., then this one (when not empty)
  std::string intrinsics_file;    // empty = ford_intrinsics.txt in the calibration folder
  std::string undistortion_dir;   // empty = none; else U2D_Cam<k>_<W>X<H>.txt per camera
  bool double_rows = true;        // half-row PPMs: double the rows (true) or halve the pinhole's (false)
  std::string scans = "auto";     // auto (SCANS/ when this build reads .mat, else pcd/), pcd, mat
  int timestamp_column = 3;       // Timestamp.log column of the time (pcd/ scans)
  double camera_time_offset = -0.085;  // seconds added to Timestamp.log's times
  Vector6d x_vehicle_lidar = (Vector6d() << 2.4, -0.01, -2.3, 3.14159265358979323846, 0.0,
                              1.57079632679489661923).finished();  // X_bl, SSC, metres and radians
  int first_scan = -1;            // first scan number to use; -1 = from the start
  int last_scan = -1;             // last scan number to use; -1 = to the end
};

class FordReader final : public Dataset {
 public:
  // Reads the calibration and the first image of each camera (for its size),
  // lists the frames; with SCANS/ it reads every .mat in the window once (their
  // pairing, times and poses live there).
  // Raises InputError naming the file or folder on anything missing or bad.
  FordReader(const std::string& dir, const FordOptions& options);

  const std::string& dir() const override { return dir_; }
  const Rig& rig() const override { return rig_; }
  const std::vector<FrameStamp>& stamps() const override { return stamps_; }
  const std::optional<Trajectory>& ground_truth() const override { return ground_truth_; }
  Frame ReadFrameTolerant(int i) const override;
  std::string Description() const override;
  std::vector<std::string> Warnings() const override { return warnings_; }

  bool reads_mat() const { return mat_; }
  const std::string& calib_dir() const { return calib_dir_; }
  // The image number of frame i (the scan number is stamps()[i].index).
  int image_number(int i) const { return image_numbers_.at(i); }
  // camera = rig index.
  std::string ImagePath(int camera, int image_number) const;
  std::string ScanPath(int scan_number) const;

 private:
  void ReadCalibration();
  void ListPcdFrames();
  void ListMatFrames();
  // Keeps the scan as a frame when every camera has its image and its time is
  // after the previous frame's; counts it as skipped otherwise.
  void AddFrame(int scan, int image, double time_s, const std::optional<Vector6d>& x_wv);
  // Warnings about the skipped scans; the ground truth when every frame has a pose.
  void FinishListing(const std::optional<std::string>& pose_source);
  ImageF OutputImage(int camera, const ImageF& recorded, const std::string& path) const;

  std::string dir_;
  FordOptions options_;
  bool mat_ = false;
  std::string calib_dir_;
  Rig rig_;
  std::vector<PinholeCamera> recorded_;    // the recorded images' size per rig camera (width, height only)
  std::vector<NcltUndistortionMap> maps_;  // per rig camera, when undistorting
  std::vector<FrameStamp> stamps_;
  std::vector<int> image_numbers_;
  std::vector<Vector6d> poses_;  // X_wv per frame (SCANS/ only)
  int skipped_missing_ = 0, skipped_time_ = 0;
  std::string first_missing_;
  std::optional<Trajectory> ground_truth_;
  std::string ground_truth_source_;
  std::vector<std::string> warnings_;
};

// Scan %04d, frame number %04d, as Ford's files are named.
std::string FordNumber(int number);

}  // namespace pdlvo

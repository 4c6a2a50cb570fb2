#include "synthetic/scenario.h"

#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "common/read_file.h"
#include "common/yaml_util.h"

namespace pdlvo::synthetic {
namespace {

double Radians(double degrees) { return degrees * M_PI / 180.0; }

MotionSegment ReadSegment(const YAML::Node& node, const std::string& where) {
  StrictYamlMap map(node, where);
  MotionSegment s;
  const std::string kind = map.GetString("type");
  if (kind == "straight") {
    s.kind = MotionSegment::Kind::kStraight;
    s.length_m = map.GetDouble("length_m");
    s.speed_mps = map.GetDouble("speed_mps");
    if (s.length_m <= 0 || s.speed_mps <= 0) throw InputError(where + ": length_m and speed_mps must be positive");
  } else if (kind == "turn") {
    s.kind = MotionSegment::Kind::kTurn;
    s.angle_rad = Radians(map.GetDouble("angle_deg"));
    s.radius_m = map.GetDouble("radius_m");
    s.speed_mps = map.GetDouble("speed_mps");
    if (s.radius_m <= 0 || s.speed_mps <= 0 || s.angle_rad == 0)
      throw InputError(where + ": a turn needs a non-zero angle_deg and positive radius_m, speed_mps");
  } else if (kind == "turn_in_place") {
    s.kind = MotionSegment::Kind::kTurnInPlace;
    s.angle_rad = Radians(map.GetDouble("angle_deg"));
    s.yaw_rate_rad_s = Radians(map.GetDouble("rate_deg_s"));
    if (s.yaw_rate_rad_s <= 0 || s.angle_rad == 0)
      throw InputError(where + ": turn_in_place needs a non-zero angle_deg and positive rate_deg_s");
  } else if (kind == "stop") {
    s.kind = MotionSegment::Kind::kStop;
    s.duration_s = map.GetDouble("duration_s");
    if (s.duration_s <= 0) throw InputError(where + ": duration_s must be positive");
  } else {
    throw InputError(where + ": unknown segment type '" + kind + "' (straight, turn, turn_in_place, stop)");
  }
  map.RejectUnknownKeys();
  return s;
}

Eigen::Isometry3d PoseFromXyzRpyDegrees(const std::vector<double>& v) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(Radians(v[5]), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(Radians(v[4]), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(Radians(v[3]), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return MakeIsometry(R, Eigen::Vector3d(v[0], v[1], v[2]));
}

}  // namespace

double Scenario::ExposureFactor(int camera, int frame) const {
  double factor = 1.0;
  for (const CameraEffect& e : effects) {
    if (e.camera != camera || frame < e.first_frame || frame > e.last_frame) continue;
    factor *= e.kind == CameraEffect::Kind::kBlackout ? 0.0 : e.factor;
  }
  return factor;
}

Scenario ReadScenarioYaml(const std::string& path) {
  return ParseScenarioYaml(ReadFileBytes(path), path, std::filesystem::path(path).parent_path().string());
}

Scenario ParseScenarioYaml(const std::string& text, const std::string& path, const std::string& folder) {
  const YAML::Node root = ParseYamlText(text, path);
  try {
    StrictYamlMap map(root, path);
    Scenario sc;
    sc.name = map.GetString("name");
    sc.seed = static_cast<unsigned>(map.GetInt("seed"));
    sc.frames = map.GetInt("frames");
    sc.rate_hz = map.GetDouble("rate_hz");
    if (sc.frames < 1 || sc.rate_hz <= 0) throw InputError(path + ": frames and rate_hz must be positive");
    sc.rig_file = (std::filesystem::path(folder) / map.GetString("rig")).lexically_normal().string();
    sc.rig = ReadRigYaml(sc.rig_file);

    {
      StrictYamlMap body(map.GetNode("body"), path + ": body");
      const std::string convention = body.GetString("convention");
      if (convention != "frd" && convention != "flu")
        throw InputError(path + ": body: convention must be frd or flu");
      sc.motion.body = convention == "frd" ? BodyConvention::kFrd : BodyConvention::kFlu;
      sc.motion.body_height_m = body.GetDouble("height_m");
      body.RejectUnknownKeys();
    }
    {
      StrictYamlMap motion(map.GetNode("motion"), path + ": motion");
      sc.motion.filter_time_constant_s = motion.GetDouble("filter_time_constant_s", sc.motion.filter_time_constant_s);
      sc.motion.vibration_rad = Radians(motion.GetDouble("vibration_deg", 0.2));
      sc.motion.bob_m = motion.GetDouble("bob_m", sc.motion.bob_m);
      const YAML::Node segments = motion.GetNode("segments");
      if (!segments.IsSequence() || segments.size() == 0)
        throw InputError(path + ": motion: segments must be a non-empty list");
      for (std::size_t i = 0; i < segments.size(); ++i)
        sc.motion.segments.push_back(ReadSegment(segments[i], path + ": motion: segments[" + std::to_string(i) + "]"));
      motion.RejectUnknownKeys();
      sc.motion.seed = sc.seed;
    }
    {
      StrictYamlMap world(map.GetNode("world"), path + ": world");
      const std::string kind = world.GetString("type");
      if (kind != "campus" && kind != "indoor") throw InputError(path + ": world: type must be campus or indoor");
      WorldOptions& w = sc.world;
      w.kind = kind == "campus" ? WorldOptions::Kind::kCampus : WorldOptions::Kind::kIndoor;
      w.seed = sc.seed;
      w.road_half_width_m = world.GetDouble("road_half_width_m", w.road_half_width_m);
      w.min_setback_m = world.GetDouble("min_setback_m", w.min_setback_m);
      w.max_setback_m = world.GetDouble("max_setback_m", w.max_setback_m);
      w.building_gap_m = world.GetDouble("building_gap_m", w.building_gap_m);
      w.tree_spacing_m = world.GetDouble("tree_spacing_m", w.tree_spacing_m);
      w.pole_spacing_m = world.GetDouble("pole_spacing_m", w.pole_spacing_m);
      w.car_probability = world.GetDouble("car_probability", w.car_probability);
      w.glossy_fraction = world.GetDouble("glossy_fraction", w.glossy_fraction);
      if (world.Has("blank_ranges_m")) {
        const std::vector<double> ranges = world.GetDoubles("blank_ranges_m");
        if (ranges.size() % 2 != 0) throw InputError(path + ": world: blank_ranges_m needs pairs [from, to, ...]");
        for (std::size_t i = 0; i < ranges.size(); i += 2) w.blank_ranges_m.emplace_back(ranges[i], ranges[i + 1]);
      }
      if (w.road_half_width_m <= 0 || w.min_setback_m < 0 || w.max_setback_m < w.min_setback_m ||
          w.tree_spacing_m <= 0 || w.pole_spacing_m <= 0)
        throw InputError(path + ": world: sizes and spacings must be positive, max_setback_m >= min_setback_m");
      world.RejectUnknownKeys();
    }
    {
      StrictYamlMap lidar(map.GetNode("lidar"), path + ": lidar");
      const std::string model = lidar.GetString("model");
      if (model == "hdl32e") {
        sc.lidar = LidarModel::Hdl32e();
      } else if (model == "hdl64e") {
        sc.lidar = LidarModel::Hdl64e();
      } else {
        throw InputError(path + ": lidar: model must be hdl32e or hdl64e");
      }
      sc.lidar.range_noise_m = lidar.GetDouble("range_noise_m", sc.lidar.range_noise_m);
      sc.lidar.dropout_probability = lidar.GetDouble("dropout", sc.lidar.dropout_probability);
      sc.lidar_sweep.motion_distortion = lidar.GetBool("motion_distortion", false);
      sc.T_body_lidar_sensor = PoseFromXyzRpyDegrees(lidar.GetDoubles("mount_xyz_rpy_deg", 6));
      lidar.RejectUnknownKeys();
    }
    {
      StrictYamlMap camera(map.GetNode("camera"), path + ": camera");
      sc.render.supersampling = camera.GetInt("supersampling", sc.render.supersampling);
      sc.exposure_time_s = camera.GetDouble("exposure_time_s", sc.exposure_time_s);
      sc.blur_samples = camera.GetInt("blur_samples", sc.blur_samples);
      SensorOptions& s = sc.sensor;
      s.target_brightness = camera.GetDouble("target_brightness", s.target_brightness);
      s.ae_rate = camera.GetDouble("ae_rate", s.ae_rate);
      s.ae_spread = camera.GetDouble("ae_spread", s.ae_spread);
      s.vignetting = camera.GetDouble("vignetting", s.vignetting);
      s.gamma = camera.GetDouble("gamma", s.gamma);
      s.read_noise_dn = camera.GetDouble("read_noise_dn", s.read_noise_dn);
      s.shot_noise = camera.GetDouble("shot_noise", s.shot_noise);
      if (sc.render.supersampling < 1 || sc.render.supersampling > 4)
        throw InputError(path + ": camera: supersampling must be 1..4");
      if (sc.blur_samples < 1 || sc.blur_samples % 2 == 0) throw InputError(path + ": camera: blur_samples must be odd");
      camera.RejectUnknownKeys();
    }
    {
      StrictYamlMap light(map.GetNode("light"), path + ": light");
      const double elevation = Radians(light.GetDouble("sun_elevation_deg"));
      const double azimuth = Radians(light.GetDouble("sun_azimuth_deg"));
      sc.render.light.sun_direction = Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                      std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      sc.render.light.sun = light.GetDouble("sun");
      sc.render.light.ambient = light.GetDouble("ambient");
      sc.render.light.sky = light.GetDouble("sky");
      light.RejectUnknownKeys();
    }
    if (map.Has("effects")) {
      const YAML::Node effects = map.GetNode("effects");
      if (!effects.IsSequence()) throw InputError(path + ": effects must be a list");
      for (std::size_t i = 0; i < effects.size(); ++i) {
        const std::string where = path + ": effects[" + std::to_string(i) + "]";
        StrictYamlMap e(effects[i], where);
        CameraEffect effect;
        const std::string kind = e.GetString("type");
        if (kind == "overexpose") {
          effect.kind = CameraEffect::Kind::kOverexpose;
        } else if (kind == "underexpose") {
          effect.kind = CameraEffect::Kind::kUnderexpose;
        } else if (kind == "blackout") {
          effect.kind = CameraEffect::Kind::kBlackout;
        } else {
          throw InputError(where + ": type must be overexpose, underexpose or blackout");
        }
        effect.camera = e.GetInt("camera");
        effect.first_frame = e.GetInt("first_frame");
        effect.last_frame = e.GetInt("last_frame");
        effect.factor = e.GetDouble("factor", effect.kind == CameraEffect::Kind::kUnderexpose ? 0.1 : 8.0);
        if (effect.camera < 0 || effect.camera >= sc.rig.num_cameras())
          throw InputError(where + ": camera " + std::to_string(effect.camera) + " is not in the rig");
        if (effect.last_frame < effect.first_frame || effect.factor <= 0)
          throw InputError(where + ": needs first_frame <= last_frame and a positive factor");
        e.RejectUnknownKeys();
        sc.effects.push_back(effect);
      }
    }
    map.RejectUnknownKeys();
    return sc;
  } catch (const YAML::Exception& e) {
    throw FileError(path, std::string("malformed scenario: ") + e.what());
  }
}

}  // namespace pdlvo::synthetic

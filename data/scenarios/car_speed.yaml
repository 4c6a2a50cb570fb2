# Car-like motion at about 10 m/s with an HDL-64E, as on Ford Campus.
name: car_speed
seed: 17
frames: 300
rate_hz: 10
rig: ../rigs/nclt_ladybug3_ds2.yaml
body: {convention: frd, height_m: 1.2}
motion:
  filter_time_constant_s: 0.5
  vibration_deg: 0.15
  segments:
    - {type: straight, length_m: 120, speed_mps: 10}
    - {type: turn, angle_deg: 90, radius_m: 25, speed_mps: 7}
    - {type: straight, length_m: 150, speed_mps: 11}
    - {type: turn, angle_deg: -45, radius_m: 40, speed_mps: 9}
world:
  type: campus
  road_half_width_m: 5.0
lidar:
  model: hdl64e
  mount_xyz_rpy_deg: [0.0, 0.0, -1.2, 180, 0, 0]
  motion_distortion: true
camera: {supersampling: 2, exposure_time_s: 0.004, blur_samples: 3}
light: {sun_elevation_deg: 35, sun_azimuth_deg: 250, sun: 1.0, ambient: 0.45, sky: 1.5}

# Dim light at dusk: low sun, long exposure (motion blur), strong noise.
name: campus_evening
seed: 12
frames: 300
rate_hz: 5
rig: ../rigs/nclt_ladybug3_ds2.yaml
body: {convention: frd, height_m: 1.0}
motion:
  vibration_deg: 0.3
  segments:
    - {type: straight, length_m: 30, speed_mps: 1.6}
    - {type: turn, angle_deg: -90, radius_m: 9, speed_mps: 1.3}
    - {type: straight, length_m: 25, speed_mps: 1.8}
    - {type: turn, angle_deg: 75, radius_m: 10, speed_mps: 1.4}
    - {type: straight, length_m: 20, speed_mps: 1.5}
world: {type: campus}
lidar:
  model: hdl32e
  mount_xyz_rpy_deg: [0.0, 0.0, -0.9, 180, 0, 0]
camera:
  supersampling: 2
  exposure_time_s: 0.06
  blur_samples: 3
  target_brightness: 0.25
  read_noise_dn: 3.0
  shot_noise: 0.9
light: {sun_elevation_deg: 6, sun_azimuth_deg: 200, sun: 0.35, ambient: 0.12, sky: 0.35}

# Turns in place at 45-90 degrees/s at 5 frames/s: consecutive images of the
# same camera overlap little (9-18 degrees of rotation per frame).
name: fast_turns
seed: 15
frames: 300
rate_hz: 5
rig: ../rigs/nclt_ladybug3_ds2.yaml
body: {convention: frd, height_m: 1.0}
motion:
  filter_time_constant_s: 0.1
  segments:
    - {type: straight, length_m: 10, speed_mps: 1.5}
    - {type: turn_in_place, angle_deg: 180, rate_deg_s: 60}
    - {type: straight, length_m: 8, speed_mps: 1.5}
    - {type: turn_in_place, angle_deg: -135, rate_deg_s: 90}
    - {type: straight, length_m: 12, speed_mps: 1.5}
    - {type: turn, angle_deg: 90, radius_m: 2, speed_mps: 1.6}
    - {type: turn_in_place, angle_deg: 90, rate_deg_s: 45}
world: {type: campus}
lidar:
  model: hdl32e
  mount_xyz_rpy_deg: [0.0, 0.0, -0.9, 180, 0, 0]
camera: {supersampling: 2}
light: {sun_elevation_deg: 50, sun_azimuth_deg: 60, sun: 1.0, ambient: 0.45, sky: 1.5}

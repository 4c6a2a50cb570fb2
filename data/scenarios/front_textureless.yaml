# The forward camera faces blank walls: facades along 20-110 m are blank, and
# at each turn in place inside that stretch a blank wall stands 4 m ahead.
name: front_textureless
seed: 14
frames: 300
rate_hz: 5
rig: ../rigs/nclt_ladybug3_ds2.yaml
body: {convention: frd, height_m: 1.0}
motion:
  segments:
    - {type: straight, length_m: 30, speed_mps: 1.5}
    - {type: stop, duration_s: 4}
    - {type: turn_in_place, angle_deg: 90, rate_deg_s: 20}
    - {type: straight, length_m: 30, speed_mps: 1.5}
    - {type: stop, duration_s: 4}
    - {type: turn_in_place, angle_deg: -90, rate_deg_s: 20}
    - {type: straight, length_m: 40, speed_mps: 1.5}
world:
  type: campus
  blank_ranges_m: [20, 110]
lidar:
  model: hdl32e
  mount_xyz_rpy_deg: [0.0, 0.0, -0.9, 180, 0, 0]
camera: {supersampling: 2}
light: {sun_elevation_deg: 40, sun_azimuth_deg: 120, sun: 1.0, ambient: 0.45, sky: 1.5}

# Corridors at small scale: tiled floor with glossy patches, ceiling lamps
# that saturate, doors and posters.
name: indoor
seed: 16
frames: 300
rate_hz: 5
rig: ../rigs/nclt_ladybug3_ds2.yaml
body: {convention: frd, height_m: 0.9}
motion:
  segments:
    - {type: straight, length_m: 15, speed_mps: 1.0}
    - {type: turn, angle_deg: 90, radius_m: 2.5, speed_mps: 0.8}
    - {type: straight, length_m: 12, speed_mps: 1.0}
    - {type: turn, angle_deg: -90, radius_m: 2.5, speed_mps: 0.8}
    - {type: straight, length_m: 15, speed_mps: 1.1}
world:
  type: indoor
  road_half_width_m: 1.5
  glossy_fraction: 0.25
lidar:
  model: hdl32e
  range_noise_m: 0.015
  mount_xyz_rpy_deg: [0.0, 0.0, -0.9, 180, 0, 0]
camera: {supersampling: 2, target_brightness: 0.35}
light: {sun_elevation_deg: 90, sun_azimuth_deg: 0, sun: 0.5, ambient: 0.5, sky: 0.2}

# The forward camera (rig camera 4 = Ladybug camera 5, looking along body +x)
# is saturated for a long stretch, as when driving into a low sun.
name: front_overexposed
seed: 13
frames: 300
rate_hz: 5
rig: ../rigs/nclt_ladybug3_ds2.yaml
body: {convention: frd, height_m: 1.0}
motion:
  segments:
    - {type: straight, length_m: 40, speed_mps: 1.5}
    - {type: turn, angle_deg: 90, radius_m: 10, speed_mps: 1.3}
    - {type: straight, length_m: 40, speed_mps: 1.6}
world: {type: campus}
lidar:
  model: hdl32e
  mount_xyz_rpy_deg: [0.0, 0.0, -0.9, 180, 0, 0]
camera: {supersampling: 2}
light: {sun_elevation_deg: 12, sun_azimuth_deg: 0, sun: 1.2, ambient: 0.45, sky: 1.6}
effects:
  - {type: overexpose, camera: 4, first_frame: 40, last_frame: 220, factor: 12}

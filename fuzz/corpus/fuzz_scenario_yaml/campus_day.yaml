# Nominal: a Segway-like drive through a campus on a sunny day.
name: campus_day
seed: 11
frames: 300
rate_hz: 5
rig: ../rigs/nclt_ladybug3_ds2.yaml
body:
  convention: frd      # the NCLT body frame: x forward, y right, z down
  height_m: 1.0
motion:
  vibration_deg: 0.2
  segments:
    - {type: straight, length_m: 25, speed_mps: 1.5}
    - {type: turn, angle_deg: 90, radius_m: 8, speed_mps: 1.2}
    - {type: straight, length_m: 20, speed_mps: 1.8}
    - {type: stop, duration_s: 3}
    - {type: turn, angle_deg: -60, radius_m: 10, speed_mps: 1.5}
    - {type: straight, length_m: 30, speed_mps: 1.6}
    - {type: turn, angle_deg: 120, radius_m: 12, speed_mps: 1.4}
world:
  type: campus
lidar:
  model: hdl32e
  mount_xyz_rpy_deg: [0.0, 0.0, -0.9, 180, 0, 0]   # on the mast, sensor z up (body z is down)
camera:
  supersampling: 2
light:
  sun_elevation_deg: 45
  sun_azimuth_deg: 30
  sun: 1.0
  ambient: 0.45
  sky: 1.5

description: one forward camera
cameras:
  - name: front
    width: 64
    height: 48
    fx: 50
    fy: 50
    cx: 31.5
    cy: 23.5
    T_body_cam: [0, 0, 1, 0.1, -1, 0, 0, 0, 0, -1, 0, 0.5, 0, 0, 0, 1]
lidar:
  T_body_lidar: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1.2, 0, 0, 0, 1]

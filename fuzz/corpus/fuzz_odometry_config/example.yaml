tracking:
  loss: cauchy
  loss_scale: 7
  cross_view: false
  cameras: [0, 2]
selection:
  target_total: 1000
ba_points_per_keyframe: 150
window_size: 7
run_ba: true
keyframe:
  min_inlier_fraction: 0.8

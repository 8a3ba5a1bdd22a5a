# Collision with the plate is the only constraint of §4.1.4 (plus rollout_diverged):
# points along the upper arm, elbow, forearm, wrist and flange keep 3 cm from the plate.
table:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: table
  d_min: 0.03     # m
  points:
    - {frame: lwr_dh_2, offset: [0.0, 0.0, 0.2]}     # middle of the upper arm
    - {frame: lwr_dh_3}                              # elbow
    - {frame: lwr_dh_4, offset: [0.0, 0.0, 0.195]}   # middle of the forearm
    - {frame: lwr_dh_5}                              # wrist
    - {frame: lwr_ee}                                # flange

# Collision with the plate is the only constraint of §4.1.4 (plus rollout_diverged); the LWR's
# joint limits are not among them (docs/results/kuka.md: the learned reaches exceed them). Links 1, 3, 5
# and 7 (the others have no length in the DH model) are capsules of radius 6 cm along their
# axes (the links are ~12 cm thick; no mesh ships with the LWR); each keeps
# 1 cm from the plate at every control step (as verify checks; the thesis' framework sampled its
# constraints every 10th step, which lets a link cross the plate between two samples); a link inside
# the plate is graded by its depth. Check points on the link axes (7 cm, the preset before) missed a
# GHC best whose forearm cut the plate's edge by 3.2 mm between them (verify, 20-seed study).
table:
  _target_: wbopt.objectives.LinkClearance
  obstacle: table
  clearance: 0.01     # m
  stride: 1           # control steps
  capsule_radius: 0.06   # m, as verify's full-geometry check

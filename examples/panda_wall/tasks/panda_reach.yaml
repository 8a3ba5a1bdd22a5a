# Three tasks, as on the Jaco (thesis §4.1): the hand's tool point to the goal behind the wall,
# the elbow (link 4) out to the side of the wall's edge, and the start posture.
ee:
  _target_: wbopt.tasks.FramePositionTask
  frame: panda_hand_tcp
  goal: [0.6, 0.1, 0.45]      # m, 14 cm behind the wall, 15 cm inside its edge
  kp: 20.0                    # 1/s²; kd = 2 sqrt(kp)
  kd: null
elbow:
  _target_: wbopt.tasks.FramePositionTask
  frame: panda_link4
  goal: [0.3, -0.25, 0.55]    # m, beside the wall's edge
  kp: 10.0
  kd: null
posture:
  _target_: wbopt.tasks.JointPostureTask
  goal_deg: [0, -45, 0, -135, 0, 90, 45]   # the Panda's "ready" pose (the start)
  kp: 5.0
  kd: null

# Franka Emika Panda, 7 DoF, from example-robot-data's URDF (wbopt ships no Panda config).
# The two prismatic finger joints are locked closed, so q holds the 7 arm joints.
# World frame = the URDF's root panda_link0 (base at the origin, z up).
_target_: wbopt.robots.load_reduced_urdf_robot
name: panda
urdf: panda_description/urdf/panda.urdf
distribution: example-robot-data
keep_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
locked_deg:
  panda_finger_joint1: 0
  panda_finger_joint2: 0
world_frame: null
position_limits_deg: null   # URDF limits
effort_limits: null         # URDF: 87 N m (joints 1-4), 12 N m (5-7)
velocity_limits_deg: null

# iCub upper body, 17 DoF, fixed base, from example-robot-data's iCub URDF (32 joints) reduced
# with pinocchio: legs and neck locked at 0 deg (standing straight, head looking ahead).
# World frame = l_sole at that posture (the thesis' framework puts the world at the left sole):
# origin under the left foot, x forward, y to the robot's left, z up (gravity -9.81 z).
# NB the URDF's root (base_link, pelvis) has x backward and y to the right; see docs/icub.md.
# Joint order (= q, and every per-joint vector): torso_pitch, torso_roll, torso_yaw,
# left arm (shoulder pitch/roll/yaw, elbow, wrist prosup/pitch/yaw), right arm (same).
_target_: wbopt.robots.load_reduced_urdf_robot
name: icub
urdf: icub_description/robots/icub.urdf
distribution: example-robot-data
keep_joints: [torso_pitch, torso_roll, torso_yaw,
              l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, l_wrist_prosup, l_wrist_pitch, l_wrist_yaw,
              r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_prosup, r_wrist_pitch, r_wrist_yaw]
locked_deg:   # deg; any joint not kept and not listed is locked at 0
  l_hip_pitch: 0
  l_hip_roll: 0
  l_hip_yaw: 0
  l_knee: 0
  l_ankle_pitch: 0
  l_ankle_roll: 0
  r_hip_pitch: 0
  r_hip_roll: 0
  r_hip_yaw: 0
  r_knee: 0
  r_ankle_pitch: 0
  r_ankle_roll: 0
  neck_pitch: 0
  neck_roll: 0
  neck_yaw: 0
world_frame: l_sole
position_limits_deg: null   # [[lo, hi], ...] per kept joint, overrides the URDF
effort_limits: null         # N m per kept joint, overrides the URDF
velocity_limits_deg: null   # deg/s per kept joint

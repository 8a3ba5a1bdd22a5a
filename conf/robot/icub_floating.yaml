# iCub with a free-flyer root (thesis §3.3, §4.3): the 23 torque-controlled joints of the
# stand-up (torso 3, arms 4 + 4, legs 6 + 6); wrists and neck locked at 0. Massive links with
# (near) zero inertia in example-robot-data's URDF get a solid sphere's of 3 cm (both engines).
_target_: wbopt.robots.load_floating_urdf_robot
name: icub_floating
urdf: icub_description/robots/icub.urdf
distribution: example-robot-data
keep_joints: [l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll,
              r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll,
              torso_pitch, torso_roll, torso_yaw,
              l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow,
              r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow]
inertia_radius: 0.03   # m
# Contact patches under the thighs (the URDF has none; robotology's stand-up model adds them
# too): at the seated posture of experiment/icub_standup_handtuned.yaml they are level with the
# left sole's axes and lie on the thigh collision mesh's underside, 10 cm behind the sole frame
# (x = -0.10 m, where that experiment's seat bar is), z = 0.1935 m above the floor (tested).
extra_frames:
  - {name: l_thigh, body: l_upper_leg, xyz: [-0.0503, -0.0583, -0.0008], rpy: [-1.5708, 0.0, -1.6034]}
  - {name: r_thigh, body: r_upper_leg, xyz: [-0.0503, -0.0583, 0.0008], rpy: [-1.5708, 0.0, -1.6034]}

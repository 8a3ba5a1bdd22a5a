# @package _global_
# Thesis §4.3's hand-tuned baseline: the iCub stands up from a chair under the momentum-based
# balance controller, driven by a port of robotology's 4-state stand-up machine (seated, lean,
# feet, rise; wbopt/sim/standup.py), simulated by MuJoCo (1 ms physics, 10 ms control).
# One evaluation of the demo's constants (optimizer=handtuned); the tables hold the constraint
# values (constraints.csv) and the trajectory, standup.png the CoM, ZMP, forces and torques.
# The CoM error and `not_standing` are measured against q_st's CoM on the feet (0.036, 0.480) m.
defaults:
  - override /robot: icub_floating
  - override /controller: momentum
  - override /optimizer: handtuned
experiment_name: icub_standup_handtuned
budget: 1
# [CoM forward while leaning (m), CoM rise x, z (m), lean and rise durations (s)]: the demo's
baseline: [0.0867, 0.03, 0.17, 2.5, 4.0]
sim:
  dt: 0.01            # s, control
  physics_dt: 0.001   # s, MuJoCo
  duration: 12.0      # s (thesis: the hand-tuned motion takes 11 s)
  q0_deg: null        # the seated posture below
standup:
  _target_: wbopt.objectives.StandUpProblem
  dt: ${sim.dt}
  physics_dt: ${sim.physics_dt}
  duration: ${sim.duration}
  # Seated: robotology's icub_standup_world posture (rad there) with the hip rolls at 0, so that
  # the feet stand parallel, as at q_st (its hip roll 0.2141 splays them by 24.5°); torso upright.
  seated_deg:
    {l_hip_pitch: 91.146, l_knee: -104.141, l_ankle_pitch: -12.273,
     r_hip_pitch: 91.146, r_knee: -104.141, r_ankle_pitch: -12.273,
     l_shoulder_pitch: -39.998, l_shoulder_roll: 11.998, l_shoulder_yaw: 80.002, l_elbow: 32.0,
     r_shoulder_pitch: -39.998, r_shoulder_roll: 11.998, r_shoulder_yaw: 80.002, r_elbow: 32.0}
  # Thesis Table 4.1: q_si, the end of the sitting phase (left side given; the right mirrored)
  intermediate_deg:
    {torso_pitch: 60.0, torso_roll: 0.62, torso_yaw: 0.40,
     l_shoulder_pitch: -67.2, l_shoulder_roll: 34.1, l_shoulder_yaw: 4.8, l_elbow: 43.2,
     r_shoulder_pitch: -67.2, r_shoulder_roll: 34.1, r_shoulder_yaw: 4.8, r_elbow: 43.2,
     l_hip_pitch: 84.3, l_hip_roll: 0.8, l_hip_yaw: 0.1, l_knee: -99.2, l_ankle_pitch: -15.8, l_ankle_roll: 0.1,
     r_hip_pitch: 84.3, r_hip_roll: 0.8, r_hip_yaw: 0.1, r_knee: -99.2, r_ankle_pitch: -15.8, r_ankle_roll: 0.1}
  # Thesis Table 4.1: q_st, standing
  standing_deg:
    {torso_pitch: -10.0, l_shoulder_pitch: -20.0, l_shoulder_roll: 30.0, l_elbow: 45.0,
     r_shoulder_pitch: -20.0, r_shoulder_roll: 30.0, r_elbow: 45.0,
     l_hip_pitch: 25.5, l_knee: -18.5, l_ankle_pitch: -5.5, r_hip_pitch: 25.5, r_knee: -18.5, r_ankle_pitch: -5.5}
  # The seat: a bar as robotology's chair model (0.05 m deep, 0.75 m wide, 0.025 m thick) under
  # the thigh patches, its top at their height (0.1935 m; the Gazebo chair's top is 0.2075 m).
  seat: {center: [-0.10, -0.068, 0.181], half_size: [0.025, 0.375, 0.0125]}
  # φ_co (Eq. 4.3): weights 1.3 (CoM error), 1 (effort), 3 (backward motion); the thesis does not
  # give its normalizers: these put the hand-tuned terms near the middle of [0, 1] (docs/standup.md).
  weights: [1.3, 1.0, 3.0]
  eps_max: 320.0      # m·steps (a mean CoM error of 0.27 m over 12 s; hand-tuned: 144)
  u_max: 6.6e5        # N²m² (hand-tuned: 3.3e5)
  b_max: 0.05         # m of backward CoM motion (hand-tuned: 7.5 mm)
  fall_fitness: -1.0  # l̂: a fall scores the floor of φ and is infeasible

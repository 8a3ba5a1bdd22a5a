# KUKA LWR4+ (7 DoF), standard DH parameters as in the learnOptimWBC framework, model
# MdlLBR4p (Peter Corke's Robotics Toolbox conventions):
#   T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),   theta_i = q_i (no offsets).
# DH frame i is the frame at the END of T_i; frame 0 is the base (z up, q = 0 stretched upward).
# com and inertia are expressed in DH frame i (Corke convention); the inertia is about the COM.
# Regenerate the URDF after editing:
#   python -m wbopt.robots.dh_urdf wbopt/robots/urdf/lwr4p_dh.yaml > wbopt/robots/urdf/lwr4p.urdf
robot: lwr4p
prefix: lwr                 # names: lwr_link_0..7, lwr_joint_1..7, lwr_dh_1..7, lwr_ee
links:
  # d: m, a: m, alpha_deg: deg, mass: kg, com: m [x, y, z],
  # inertia: kg m^2 [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (tensor elements, Corke order),
  # lower_deg / upper_deg: deg, effort: N m, velocity_deg: deg/s
  - {d: 0.31, a: 0.0, alpha_deg: -90, mass: 2.7,
     com: [0.00134, -0.087777, -0.02622],
     inertia: [0.016341, 0.005026, 0.016173, 3.03e-6, 0.003533, -7.09e-7],
     lower_deg: -170, upper_deg: 170, effort: 320, velocity_deg: 110}
  - {d: 0.0, a: 0.0, alpha_deg: 90, mass: 2.7,
     com: [0.00134, -0.02622, 0.087777],
     inertia: [0.016341, 0.016173, 0.005026, -7.09e-7, 0.003533, 3.03e-6],
     lower_deg: -120, upper_deg: 120, effort: 320, velocity_deg: 110}
  - {d: 0.40, a: 0.0, alpha_deg: -90, mass: 2.7,
     com: [-0.00134, 0.087777, -0.02622],
     inertia: [0.016341, 0.005026, 0.016173, -3.03e-6, -0.003533, -7.08e-7],
     lower_deg: -170, upper_deg: 170, effort: 176, velocity_deg: 128}
  - {d: 0.0, a: 0.0, alpha_deg: 90, mass: 2.7,
     com: [-0.00134, 0.02622, 0.087777],
     inertia: [0.016341, 0.016173, 0.005026, -7.09e-7, -0.003533, -3.03e-6],
     lower_deg: -120, upper_deg: 120, effort: 176, velocity_deg: 128}
  - {d: 0.39, a: 0.0, alpha_deg: -90, mass: 1.7,
     com: [-0.000993, -0.11165, -0.026958],
     inertia: [0.009818, 0.003708, 0.009092, -1.33e-6, 0.003094, 7.6e-7],
     lower_deg: -170, upper_deg: 170, effort: 110, velocity_deg: 204}
  - {d: 0.0, a: 0.0, alpha_deg: 90, mass: 1.6,
     com: [-0.000259, -0.005956, -0.005328],
     inertia: [0.003012, 0.003023, 0.003414, 5.0e-9, -1.93e-5, -1.16e-7],
     lower_deg: -120, upper_deg: 120, effort: 40, velocity_deg: 184}
  - {d: 0.078, a: 0.0, alpha_deg: 0, mass: 0.3,
     com: [0.0, 0.0, 0.063],
     inertia: [1.0172e-4, 1.0172e-4, 1.5844e-4, 0.0, 0.0, 0.0],
     lower_deg: -170, upper_deg: 170, effort: 40, velocity_deg: 184}

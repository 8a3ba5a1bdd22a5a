# Momentum-based balance (thesis Eq. 3.29-3.33, after Nava et al. 2016) for the floating-base
# iCub (robot=icub_floating). Gains and contact limits of robotology's stand-up demo
# (torqueBalancing gains.m): CoM Kp 50 (Kd 2√Kp here), angular momentum damping 2,
# friction 1, torsional 2/150, minimum normal force 10 N, Hessian regularization 1e-2.
# Contacts: the soles (±0.07 × ±0.03 m) and the thigh patches on the seat (±0.025 × ±0.005 m).
_target_: wbopt.controllers.MomentumBalance
contacts:
  - {frame: l_sole, half_x: 0.07, half_y: 0.03}
  - {frame: r_sole, half_x: 0.07, half_y: 0.03}
  - {frame: l_thigh, half_x: 0.025, half_y: 0.005}
  - {frame: r_thigh, half_x: 0.025, half_y: 0.005}
com_kp: 50.0               # 1/s²
com_kd: null               # null: 2 sqrt(com_kp)
angular_kd: 2.0            # 1/s
posture_kp: 10.0           # 1/s² (an acceleration, scaled by the joints' inertia)
posture_kd: null
friction: 1.0
torsional_friction: 0.013333333333333334   # 2/150
min_normal_force: 10.0     # N
wrench_regularization: 0.01
solver: daqp

# placo's DynamicsSolver (Rhoban's PlaCo 0.10.2): one QP over accelerations and torques per
# step, the learned priorities α_i(t) as soft task weights (w_i = α_i + min_weight), torque
# limits as constraints; a joint-damping task keeps all-zero priorities idle (holding the arm).
_target_: wbopt.controllers.PlacoDynamics
torque_cost: 0.0       # c on ‖τ‖²; placo's default 1e-3 costs gravity compensation: the LWR then
                       # sags and, with α = 0, falls (measured); the damping task regularizes instead
min_weight: 0.0        # added to every α; > 0 lets a task act a little even at α = 0
rest_weight: 0.001     # weight of the damping task
joint_damping: 5.0     # 1/s: its reference is −joint_damping · q̇

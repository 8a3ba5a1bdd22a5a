# Generalized Hierarchical Control (Liu, Tan & Padois 2016) as one QP per step (thesis §4.1.4).
# Learns k(k-1) pairwise priorities α_ij(t) (task i projected into task j's null space).
_target_: wbopt.controllers.GHC
regularization: 0.01          # λ on the task accelerations q̈_j (the thesis' framework: 0.01)
torque_regularization: null   # λ_τ on τ; null = λ (the paper's λ‖χ‖²)
gram_schmidt_tol: 0.002       # rows of residual norm <= this are dropped (framework: 0.002)
solver: daqp                  # daqp | proxqp | quadprog | osqp (see analysis/bench_qp.py)
velocity_horizon: null        # s; set (e.g. to sim.dt) to bound |q̇ + h q̈| by the velocity limits

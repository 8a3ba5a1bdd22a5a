# φ = -1/2 (Σ‖p - p*‖/ε_max + max ‖u‖_∞/u_max), each term capped at 1 (thesis §4.1.4);
# a collision makes the rollout infeasible, which the death-penalty CMA-ES scores φ = -1.
_target_: wbopt.objectives.ReachingFitness
frame: ${tasks.ee.frame}
goal: ${tasks.ee.goal}
effort: max_abs
eps_max: 1000.0   # m·steps: a mean error of 1 m over 10 s at 10 ms
u_max: 1000.0     # N m (the largest torque limit is 320 N m)
error_weight: 1.0  # weight of the error terms against the effort: 1 = the thesis text (Eq. 4.1/4.2)

# φ = -1/2 (min(1, Σ‖p - p*‖/ε_max) + min(1, Σ‖u‖²/u_max)) over the 2000 steps of 20 s at 10 ms
# (the thesis' framework: L1 error capped at 4000, Σ τ² capped at 1e7, over 2000 samples).
_target_: wbopt.objectives.ReachingFitness
frame: ${tasks.ee.frame}
goal: ${tasks.ee.goal}
effort: sum_squares
eps_max: 2000.0   # m·steps: a mean error of 1 m
u_max: 1.0e7      # N²m²
error_weight: 1.0  # weight of the error terms against the effort: 1 = the thesis text (Eq. 4.1/4.2)

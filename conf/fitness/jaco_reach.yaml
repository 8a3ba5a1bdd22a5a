# φ = -1/2 (min(1, Σ‖p - p*‖/ε_max) + min(1, Σ‖u‖²/u_max)), thesis §4.1.1.
_target_: wbopt.objectives.ReachingFitness
frame: ${tasks.ee.frame}
goal: ${tasks.ee.goal}
eps_max: 1000.0    # m·steps: an average error of 0.5 m over 20 s at 10 ms
u_max: 5.0e6      # N²m² summed over steps (holding the start pose costs 3.2e5)
error_weight: 1.0  # weight of the error terms against the effort: 1 = the thesis text (Eq. 4.1/4.2)

# Thesis Eq. 4.1 form: φ = -1/2 (min(1, Σ‖p - p*‖/ε_max) + min(1, Σ‖τ‖²/u_max)).
_target_: wbopt.objectives.ReachingFitness
frame: ${tasks.ee.frame}
goal: ${tasks.ee.goal}
eps_max: 500.0     # m·steps: a mean error of 0.5 m over 10 s at 10 ms
u_max: 1.0e6       # N²m² summed over the steps

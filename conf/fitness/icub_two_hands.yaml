# Thesis Eq. 4.2: φ = -1/2 (min(1, E_r/ε_max) + min(1, E_l/ε_max) + min(1, Σ‖u‖²/u_max)) ∈ [-1.5, 0],
# with ε_max = 600 m·steps and u_max = 3.5e5 N²m² as in the one-hand experiment (see there).
_target_: wbopt.objectives.MultiReachingFitness
targets:
  - {frame: '${tasks.r_hand.frame}', goal: '${tasks.r_hand.goal}'}
  - {frame: '${tasks.l_hand.frame}', goal: '${tasks.l_hand.goal}'}
effort: sum_squares
eps_max: 600.0   # m·steps
u_max: 3.5e5
error_weight: 1.0  # weight of the error terms against the effort: 1 = the thesis text (Eq. 4.1/4.2)

# Thesis Eq. 4.1: φ = -1/2 (min(1, Σ‖p_r - p_r*‖/ε_max) + min(1, Σ‖u‖²/u_max)), summed over the
# 2000 control steps of 20 s at 10 ms (the framework summed its 1 ms signals every 10th sample:
# the same 2000 samples). u_max = 3.5e5 as in the thesis: holding q* costs 0.13 of effort.
# ε_max: the thesis' 120 m·steps is a mean hand error of 6 cm, which every rollout here exceeds
# (the hand starts 0.28 m from its goal, behind a wall), so the term would sit at its cap of 1
# and φ would only see the effort. 600 m·steps (a mean error of 0.3 m) keeps it informative:
# holding the start scores 0.92.
# The error is weighted 3:1 against the effort, as the thesis' framework does for the iCub
# (φ = −(3·err + effort)/4; Eq. 4.1 in the text weighs them 1:1). The reaching pose holds the
# torso bent, which costs effort: at 1:1, φ ranked some motions hovering 7-10 cm from the goal
# above ones that end on it; at 3:1, 4 of 10 seeds end within 3 cm instead of 2 (docs/results/icub_reach.md).
_target_: wbopt.objectives.ReachingFitness
frame: ${tasks.r_hand.frame}
goal: ${tasks.r_hand.goal}
effort: sum_squares
eps_max: 600.0    # m·steps
u_max: 3.5e5      # N²m²
error_weight: 3.0

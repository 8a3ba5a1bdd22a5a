# cca_gp held to its screen (wbopt's own): no candidate the constraint GPs give P(feasible) < 0.5
# is rolled out, the local ECI step included (else a screened CCA step); when all max_screened
# draws are screened out, the most probably feasible one is; the constraint GPs' prior mean is
# the boundary g = 0, so an unexplored point reads as P(g_j ≤ 0) ≈ ½, not as feasible as the
# points seen. Chosen on jaco_wall seeds 5-12 (300 rollouts; docs/optimizers.md, §3.7): median infeasible share
# 41 % (cca_gp) → 26 % (the screen alone) → 12 % (with the boundary mean), at a best φ as good.
defaults:
  - cca_gp
  - _self_

name: cca_gp_safe
make:
  screen_below: 0.5
  screen_eci: true
  when_all_screened: most_feasible
  constraint_mean: boundary

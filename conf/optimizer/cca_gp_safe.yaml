# cca_gp held to its screen (wbopt's own): no candidate the constraint GPs give P(feasible) < 0.5
# is rolled out, the local ECI step included (else a screened CCA step); when all max_screened
# draws are screened out, the most probably feasible one is. README §3.7: on jaco_wall the
# infeasible share falls from cca_gp's 45 % to 28 % at the same best φ (seeds 5-12, 300 rollouts).
defaults:
  - cca_gp
  - _self_

name: cca_gp_safe
make:
  screen_below: 0.5
  screen_eci: true
  when_all_screened: most_feasible

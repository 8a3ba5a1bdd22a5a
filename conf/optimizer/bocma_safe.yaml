# bocma held to cca_gp_safe's screen (wbopt's own, beyond the thesis): no particle candidate the
# constraint GPs give P(feasible) < 0.5 is rolled out, nor an ECI maximizer (a screened particle
# step instead); the constraint GPs' prior mean is the boundary g = 0, so an unexplored point
# reads as P(g_j ≤ 0) ≈ ½. The initialization, bootstrapping and deploy steps are the thesis'.
defaults:
  - bocma
  - _self_

name: bocma_safe
make:
  screen_below: 0.5
  screen_eci: true
  when_all_screened: most_feasible
  constraint_mean: boundary

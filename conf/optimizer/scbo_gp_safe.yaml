# scbo_gp held to a margin screen whose β adapts (adaptive conformal inference, Gibbs & Candès
# 2021) so that about target_infeasible of the rollouts are infeasible, whatever the constraint
# models' calibration: a candidate is drawn from only if μ_j + β σ_j ≤ 0 for every constraint
# seen violated. 0.1 is the bar it was made for. Measured on jaco_wall (docs/optimizers.md, §3.7): it holds the share
# (11-13 % over 4 pilot seeds at 0.1, 15 % at 0.15, 30-31 % at 0.3) but the φ it reaches in 300
# rollouts is worse than scbo_gp's, whose own Thompson draws roll out ~80 % infeasible candidates.
defaults:
  - scbo_gp
  - _self_

name: scbo_gp_safe
make:
  margin_sd: 1.0
  target_infeasible: 0.1
  margin_step: 0.5

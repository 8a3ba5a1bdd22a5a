# @package _global_
# Thesis §4.1.4: learned soft priorities under the UF against the GHC on the KUKA LWR;
# run with controller=uf or controller=ghc (2 priorities each, × 5 RBFs = 10 parameters).
# The thesis ran CMA-ES from random parameters (optimizer=cmaes optimizer.x0=random: exploration 0.1, 80
# generations of pycma's default 10); with check points along the whole links it finds no
# collision-free candidate in 800 rollouts (seeds 1, 2), so the default is the safe cca. The
# UF starts from the hand task pulsed on at t ≈ 2.5 s (start/lwr_table_uf.yaml), the GHC and
# placo from their idle profiles (optimizer.x0=idle: GHC all α_ij = 1, every task in the
# other's null space). From the GHC's all-zero profile (both tasks at once: the forearm hits
# the plate) cca found no feasible point in 10 of 10 runs.
defaults:
  - override /robot: lwr
  - override /scene: lwr_table
  - override /tasks: lwr_table
  - override /fitness: lwr_table
  - override /constraints: lwr_table
experiment_name: lwr_table
budget: 800
baseline: null
optimizer:
  x0: idle
sim:
  dt: 0.01
  duration: 10.0     # s, the framework's tf
  q0_deg: [-90, 90, 0, -90, 0, 90, 0]   # the framework's qz (MdlLBR4p "ready pose"), at rest
# A collision is infeasible: cca (the default) never keeps it, death-penalty cmaes (optimizer=cmaes)
# ranks it last, as the thesis' φ = -1 does, and the analysis scores a run whose best collides φ = -1.

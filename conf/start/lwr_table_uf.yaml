# @package optimizer
# The UF's start on lwr_table (experiment/lwr_table.yaml; the GHC and placo start idle): the
# hand task pulsed on around the second RBF centre (α_ee 0.75 at 1.5 s, 0.97 at 2.5 s, 0.01 at
# 5 s), the posture off: the flange is pushed to p* (within 5 mm by 3.5 s) and stays, under joint
# damping, with no task acting. Of the thesis' two tasks the posture alone lifts the flange
# above the plate's near edge and both at once stop it above the plate. Infeasible as it is (the
# wrist's capsule clips the plate's edge by 1.75 cm); cca's feasibility phase mends it. Before,
# from the idle start (all α = 0) 1 of 10 seeds found the way under the plate, and from four
# random starts with the goal as a constraint 1 of 4 (docs/results/kuka.md).
x0: [0, 12, 0, 0, 0,   0, 0, 0, 0, 0]   # ee_w0..w4, posture_w0..w4

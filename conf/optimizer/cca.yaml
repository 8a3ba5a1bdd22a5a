name: cca
x0: lower        # lower (all weights at the box's lower end), center, random, idle (the controller's
                 # holding priorities: UF all 0, GHC all 1), baseline, or a list
make:
  _target_: wbopt.optim.OnePlusOneCCA
  _partial_: true
  sigma0: 0.1    # exploration rate: fraction of the box width
  feasibility_cost_weight: 0.0   # > 0: the feasible-start phase minimizes Σmax(0,g) + w·cost (wbopt's option)

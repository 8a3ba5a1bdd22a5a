# wbopt's root config. Groups mirror the layers; an experiment preset (experiment/)
# selects and overrides them. Knobs for every experiment: seed, budget, sim.dt, sim.duration.
defaults:
  - robot: jaco
  - scene: jaco_wall
  - tasks: jaco_reach
  - controller: uf
  - parametrization: rbf
  - fitness: jaco_reach
  - constraints: jaco_wall
  - optimizer: cca
  - _self_
  - experiment: jaco_wall
  # An experiment's start per controller (start/<experiment>_<controller>.yaml, merged into
  # optimizer), where the controllers' parameters mean different things; none: the preset's x0.
  - optional start: ${experiment}_${controller}

experiment_name: ???
seed: 1
budget: 200          # rollouts the optimizer may spend
baseline: null       # hand-tuned parameters (one per RBF weight), set by the experiment
video: true          # robot runs end by rendering their best motion: best.mp4, best_filmstrip.png (wbopt.run.replay)
optimizer:           # merged into every optimizer/ choice
  restarts: 1        # independent restarts within the budget (1 = none); best feasible kept
  restart_schedule: split   # split: equal budgets; increasing: doubling budgets
  restart_start: random     # later restarts start at a uniform point of the box, or x0
sim:
  dt: 0.01           # s, control step (torque held over it: zero-order hold)
  physics_dt: null   # s, integration sub-step dividing dt; null = dt (one step per control step)
  duration: 20.0     # s
  integrator: semi_implicit_euler   # or rk4
  max_velocity: 20.0 # rad/s; faster joints end the rollout as diverged
  workers: 1         # processes evaluating an asked batch in parallel; results are the same for any number
  q0_deg: ???        # start configuration, degrees, at rest

hydra:
  # One folder per run, named by what was run: <experiment>/<controller>-<optimizer>-seed<k>
  # (analytic problems: <optimizer>-seed<k>), then ",key=value,..." for any other override, so
  # that sweeps into the same folder never collide and a rerun resumes its own folders.
  run:
    dir: runs/${experiment_name}/${wbopt_run_name:${hydra:runtime.choices.controller},${oc.select:problem,null},${optimizer.name},${seed}}${wbopt_suffix:${hydra.job.override_dirname}}
  sweep:
    dir: runs
    subdir: ${experiment_name}/${wbopt_run_name:${hydra:runtime.choices.controller},${oc.select:problem,null},${optimizer.name},${seed}}${wbopt_suffix:${hydra.job.override_dirname}}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [experiment, controller, optimizer, seed, sim.workers, video]

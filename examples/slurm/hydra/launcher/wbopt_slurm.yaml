# A SLURM launcher for wbopt sweeps (pip install -e ".[cluster]"): one array job per sweep, one
# task per run. Use it with -cd examples/slurm hydra/launcher=wbopt_slurm (or copy it into your
# own config folder) and set partition, account and limits for your cluster on the command line.
defaults:
  - submitit_slurm

partition: null          # your cluster's partition, e.g. hydra.launcher.partition=cpu
timeout_min: 240         # per run; a run cut off by the limit resumes from its checkpoint when rerun
cpus_per_task: 2         # match sim.workers (processes per run) when the optimizer asks batches
mem_gb: 4
tasks_per_node: 1
array_parallelism: 64    # runs at once
setup: []                # shell lines before each task, e.g. ["source ~/venvs/wbopt/bin/activate"]

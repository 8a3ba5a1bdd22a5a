"""Parallel rollouts inside a run (`sim.workers=N`): persistent worker processes, each holding
the experiment built once from the run's config, evaluate an asked batch.

An evaluation is a pure function of the parameters (BLAS single-threaded in every process),
so the batch's results, returned in the order asked, are the same for any N: the tables of a
run do not depend on it (wall-clock times aside), and neither does its run id. Only methods
that ask several candidates at once (the CMA-ES variants, pycma's AL) gain; the (1+1)
methods ask one. Workers start with the `spawn` method (no state copied from the parent
but the config) and die with the process that started them.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

_problem = None  # the worker's built experiment


def _start_worker(config: dict, parent: int) -> None:
    global _problem
    from omegaconf import OmegaConf
    from threadpoolctl import threadpool_limits

    from wbopt.run.build import build_experiment
    from wbopt.run.lifetime import die_with_parent
    from wbopt.run.validate import validate_config

    die_with_parent(parent)
    threadpool_limits(limits=1)  # as the runner's own process: the same rounding, the same tables
    cfg = OmegaConf.create(config)
    validate_config(cfg)
    _problem = build_experiment(cfg).problem


def timed_evaluate(problem, x: np.ndarray):
    """(Evaluation, wall-clock seconds) of one candidate."""
    t0 = time.perf_counter()
    ev = problem.evaluate(x)
    return ev, time.perf_counter() - t0


def _evaluate(x: np.ndarray):
    return timed_evaluate(_problem, x)


class EvaluationPool:
    """`evaluate(X)` → [(Evaluation, wall-clock seconds)] for the rows of X, in order."""

    def __init__(self, config: dict, workers: int):
        import os

        self.workers = int(workers)
        if multiprocessing.get_start_method(allow_none=True) not in (None, *multiprocessing.get_all_start_methods()):
            # Inside a loky worker (hydra/launcher=joblib) the global start method is "loky", which a
            # spawned child cannot set: it would die before running any code. The pool's own
            # context is spawn either way; the global one only reaches the children's start-up.
            multiprocessing.set_start_method("spawn", force=True)
        self.executor = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                            initializer=_start_worker, initargs=(config, os.getpid()))

    def evaluate(self, X) -> list:
        X = np.atleast_2d(X)
        chunk = max(1, len(X) // (2 * self.workers))  # fewer round trips; two chunks a worker keep the load even
        return list(self.executor.map(_evaluate, X, chunksize=chunk))

    def close(self) -> None:
        self.executor.shutdown(wait=True, cancel_futures=True)

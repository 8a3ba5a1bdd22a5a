"""Ask/tell optimizers (pycma's contract) for constrained black boxes.

The registry names every method with its family and its origin: `thesis` for the methods Modugno
(2017) runs (CMA-ES with death penalty, vanilla and adaptive penalties, (1+1)-CMA-ES with CCA,
fmincon's SQP as `slsqp`, CBO, BO-CMA-ES, the bootstrap), `library` for other libraries' methods
run as comparisons, `wbopt` for this project's own variants. A class is imported when it is first
used (`REGISTRY[name].cls`, or `wbopt.optim.Name`), so that reading a config does not load every
method's dependencies.
"""

import importlib

from wbopt.optim.base import OptimResult, Optimizer, derive_seed
from wbopt.optim.registry import OptimizerEntry, OptimizerRegistry

# public name → module that defines it (imported on first access, PEP 562)
_LAZY = {
    "BOCMA": "bocma", "BootstrapCCA": "bootstrap_cca", "ConstrainedBO": "cbo", "OnePlusOneCCA": "cca",
    "CCAThenAL": "cca_al", "SurrogateScreenedCCA": "cca_gp",
    "CMAESDeathPenalty": "cmaes_death", "CMAESAdaptivePenalty": "cmaes_penalty",
    "CMAESVanillaPenalty": "cmaes_penalty", "COBYQABaseline": "cobyqa", "OnePlusOneCMA": "oneplusone",
    "OptunaGP": "optuna_gp", "PycmaAugmentedLagrangian": "pycma_al", "PycmaALIPOP": "pycma_al_ipop",
    "Restarts": "restarts", "SCBO": "scbo", "SCBOOnGP": "scbo_gp", "SLSQPBaseline": "slsqp",
    "SingleEvaluation": "single_evaluation", "Stage": "stages", "Stages": "stages",
    "MinimizeResult": "minimize", "minimize": "minimize",
}


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'wbopt.optim' has no attribute '{name}'")
    value = getattr(importlib.import_module(f"wbopt.optim.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


REGISTRY = OptimizerRegistry()
for _name, _cls, _family, _origin, _kw in [
    ("cca", "OnePlusOneCCA", "evolution strategy", "thesis", {}),
    ("cmaes", "CMAESDeathPenalty", "evolution strategy", "thesis", {}),
    ("cmaes_vc", "CMAESVanillaPenalty", "evolution strategy", "thesis", {}),
    ("cmaes_ac", "CMAESAdaptivePenalty", "evolution strategy", "thesis", {}),
    ("oneplusone", "OnePlusOneCMA", "evolution strategy", "wbopt", {}),
    ("slsqp", "SLSQPBaseline", "local", "thesis", {"deterministic": True}),
    ("pycma_al", "PycmaAugmentedLagrangian", "evolution strategy", "library", {}),
    ("bootstrap_cca", "BootstrapCCA", "hybrid", "thesis", {}),
    ("cobyqa", "COBYQABaseline", "local", "library", {"deterministic": True}),
    ("cca_al", "CCAThenAL", "hybrid", "wbopt", {}),
    ("pycma_al_ipop", "PycmaALIPOP", "evolution strategy", "wbopt", {}),
    ("cca_al_sqp", "CCAThenAL", "hybrid", "wbopt", {"defaults": {"polish_below": 1e-3}}),  # SLSQP polish on
    # model-based: GPs updated every evaluation (seconds per ask at a few hundred points)
    ("cbo", "ConstrainedBO", "Bayesian", "thesis", {"model_based": True}),
    ("bocma", "BOCMA", "Bayesian", "thesis", {"model_based": True}),
    ("cca_gp", "SurrogateScreenedCCA", "Bayesian", "wbopt", {"model_based": True}),
    ("scbo_gp", "SCBOOnGP", "Bayesian", "wbopt", {"model_based": True}),
    # optional (the bo extra): refused in one line where it is not installed (OptunaGP.missing())
    ("optuna_gp", "OptunaGP", "Bayesian", "library", {"model_based": True}),
    ("scbo", "SCBO", "Bayesian", "library", {"model_based": True}),
    ("handtuned", "SingleEvaluation", "baseline", "thesis", {"baseline": True, "deterministic": True}),
]:
    REGISTRY.register(_name, f"wbopt.optim.{_LAZY[_cls]}.{_cls}", family=_family, origin=_origin, **_kw)
del _name, _cls, _family, _origin, _kw

__all__ = ["REGISTRY", "OptimResult", "Optimizer", "OptimizerEntry", "OptimizerRegistry", "derive_seed",
           *sorted(_LAZY)]

"""Ask/tell optimizers (pycma's contract) for constrained black boxes."""

from wbopt.optim.base import OptimResult, Optimizer, derive_seed
from wbopt.optim.bocma import BOCMA
from wbopt.optim.bootstrap_cca import BootstrapCCA
from wbopt.optim.cbo import ConstrainedBO
from wbopt.optim.cca import OnePlusOneCCA
from wbopt.optim.cca_al import CCAThenAL
from wbopt.optim.cca_al_sqp import CCAThenALThenSQP
from wbopt.optim.cca_gp import SurrogateScreenedCCA
from wbopt.optim.cmaes_death import CMAESDeathPenalty
from wbopt.optim.cmaes_penalty import CMAESAdaptivePenalty, CMAESVanillaPenalty
from wbopt.optim.cobyqa import COBYQABaseline
from wbopt.optim.oneplusone import OnePlusOneCMA
from wbopt.optim.optuna_gp import OptunaGP
from wbopt.optim.pycma_al import PycmaAugmentedLagrangian
from wbopt.optim.pycma_al_ipop import PycmaALIPOP
from wbopt.optim.restarts import Restarts
from wbopt.optim.scbo import SCBO
from wbopt.optim.scbo_gp import SCBOOnGP
from wbopt.optim.slsqp import SLSQPBaseline
from wbopt.optim.single_evaluation import SingleEvaluation
from wbopt.optim.stages import Stage, Stages

from wbopt.optim.registry import OptimizerEntry, OptimizerRegistry

from wbopt.optim.minimize import MinimizeResult, minimize  # noqa: E402 (uses REGISTRY lazily)

# Tolerances on f − f* after 3000 evaluations of min ‖x‖² s.t. x_1 ≥ 1 in 10-D (tests/test_optim.py).
# The (1+1)-CMA-ES that only rejects infeasible candidates stalls on the active constraint (the
# failure Arnold & Hansen's CCA was made for). Penalty methods rank slightly infeasible points
# well, so their best *feasible* point lags; the adaptive penalty also penalizes g ∈ [−ε, 0].
REGISTRY = OptimizerRegistry()
REGISTRY.register("cca", OnePlusOneCCA, halfspace_tolerance=1e-6)
REGISTRY.register("cmaes", CMAESDeathPenalty, halfspace_tolerance=1e-6)
REGISTRY.register("cmaes_vc", CMAESVanillaPenalty, halfspace_tolerance=5e-4)
REGISTRY.register("cmaes_ac", CMAESAdaptivePenalty, halfspace_tolerance=3e-3)
REGISTRY.register("oneplusone", OnePlusOneCMA, halfspace_tolerance=2e-3)
REGISTRY.register("slsqp", SLSQPBaseline, deterministic=True, halfspace_tolerance=1e-6)
REGISTRY.register("pycma_al", PycmaAugmentedLagrangian, halfspace_tolerance=1e-6)
REGISTRY.register("bootstrap_cca", BootstrapCCA, halfspace_tolerance=1e-6)
REGISTRY.register("cobyqa", COBYQABaseline, deterministic=True, halfspace_tolerance=1e-6)
REGISTRY.register("cca_al", CCAThenAL, halfspace_tolerance=1e-6)
REGISTRY.register("pycma_al_ipop", PycmaALIPOP, halfspace_tolerance=1e-6)
REGISTRY.register("cca_al_sqp", CCAThenALThenSQP, halfspace_tolerance=1e-6)
# Model-based: GPs updated every evaluation, so the tests give them 150, not 3000, evaluations
# (measured on the half-space sphere at 150, seeds 1-5: cbo f − f* ≤ 0.020, bocma ≤ 0.67, cca_gp ≤ 0.94).
REGISTRY.register("cbo", ConstrainedBO, halfspace_tolerance=0.03, model_based=True)
REGISTRY.register("bocma", BOCMA, halfspace_tolerance=1.0, model_based=True)
REGISTRY.register("cca_gp", SurrogateScreenedCCA, halfspace_tolerance=1.5, model_based=True)
REGISTRY.register("scbo_gp", SCBOOnGP, halfspace_tolerance=0.03, model_based=True)
# Optional (the bo extra): skipped by the tests where it is not installed (OptunaGP.missing()).
REGISTRY.register("optuna_gp", OptunaGP, halfspace_tolerance=0.03, model_based=True)
REGISTRY.register("scbo", SCBO, halfspace_tolerance=0.03, model_based=True)
REGISTRY.register("handtuned", SingleEvaluation, baseline=True, deterministic=True)

__all__ = ["REGISTRY", "BOCMA", "BootstrapCCA", "CCAThenAL", "CCAThenALThenSQP", "COBYQABaseline", "ConstrainedBO", "Stage", "Stages", "OptimizerEntry", "OptimizerRegistry", "CMAESAdaptivePenalty", "CMAESDeathPenalty", "CMAESVanillaPenalty", "MinimizeResult",
           "OnePlusOneCCA", "OnePlusOneCMA", "OptimResult", "OptunaGP", "Optimizer", "PycmaALIPOP", "PycmaAugmentedLagrangian",
           "Restarts", "SCBO", "SCBOOnGP", "SLSQPBaseline", "SingleEvaluation", "SurrogateScreenedCCA", "derive_seed", "minimize"]

"""Fitness and named constraints g_j ≤ 0 of a rollout, and the black-box problem they make."""

from wbopt.objectives.constraints import (Constraint, ConstraintSet, JointPositionLimits, JointVelocityLimits,
                                          GoalReached, ObstacleDistance, TorqueLimits)
from wbopt.objectives.fitness import MultiReachingFitness, ReachingFitness
from wbopt.objectives.link_clearance import LinkClearance
from wbopt.objectives.link_collision import LinkCollisionCheck, LinkCollisionResult
from wbopt.objectives.problem import BestRecord, BlackBox, Evaluation, RolloutProblem, scene_table
from wbopt.objectives.standup_problem import StandUpProblem

__all__ = ["BestRecord", "BlackBox", "Constraint", "ConstraintSet", "Evaluation", "JointPositionLimits",
           "GoalReached", "JointVelocityLimits", "LinkClearance", "LinkCollisionCheck", "LinkCollisionResult", "MultiReachingFitness", "ObstacleDistance", "ReachingFitness", "RolloutProblem", "StandUpProblem", "scene_table",
           "TorqueLimits"]

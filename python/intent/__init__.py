"""intent: infer what a person wants from very little evidence, and plan with it.

The C++ core of intent for Python: tabular MDPs from numpy or scipy.sparse,
the soft-Bellman solver (soft value iteration, visitation, the MaxEnt loss, its
gradient and exact Hessian-vector product, batched over rewards), MaxEnt IRL
with tabular, linear and mlp rewards, grid worlds and planning; and, loaded on
first use (they bring LibTorch), MandRIL reward priors and FLO goal classifiers.

Bad input raises ValueError (intent.IntentError) with the message the CLI prints.
"""

from ._intent import (
    MDP,
    Demos,
    IntentError,
    IrlResult,
    Plan,
    Scene,
    Solver,
    Task,
    Tasks,
    World,
    __isa__,
    __march__,
    __version__,
    apply_reward,
    maxent_hvp,
    maxent_irl,
    maxent_loss,
    plan,
    reward_sd,
    risk_averse_reward,
    scenes,
)

__all__ = [
    "MDP",
    "Demos",
    "IntentError",
    "IrlResult",
    "Plan",
    "Scene",
    "Solver",
    "Task",
    "Tasks",
    "World",
    "apply_reward",
    "maxent_hvp",
    "maxent_irl",
    "maxent_loss",
    "plan",
    "reward_sd",
    "risk_averse_reward",
    "scenes",
    "RewardPrior",
    "GoalClassifier",
    "eval_irl",
    "eval_plan",
    "goal_eval",
    "meta_train",
]

_LEARNED_MODELS = ("RewardPrior", "GoalClassifier", "eval_irl", "eval_plan", "goal_eval", "meta_train")


def __getattr__(name):
    # The learned models live in a module of their own, linked with LibTorch,
    # imported the first time one is asked for.
    if name in _LEARNED_MODELS:
        from . import _intent_torch

        return getattr(_intent_torch, name)
    raise AttributeError(f"module 'intent' has no attribute {name!r}")

"""Double DQN trajectory correction (paper sections 2.2 and 3.2).

Importing this package needs numpy and scipy only: torch is imported by the
training modules (:mod:`.network`, :mod:`.training`), gymnasium by the
environment module (:mod:`.env`), registered as :data:`ENV_ID` by ``import elastolab``.
``ElasticHandlingEnv`` is loaded on first access.
"""

from .dynamics import ACTIONS, CorrectionDynamics
from .vector_env import VectorElasticHandling

ENV_ID = "elastolab/ElasticHandling-v0"
"""Gymnasium id of :class:`~elastolab.designs.dqn.env.ElasticHandlingEnv` (registered by ``import elastolab``)."""

__all__ = ["ACTIONS", "CorrectionDynamics", "ElasticHandlingEnv", "VectorElasticHandling", "ENV_ID"]


def __getattr__(name):
    if name == "ElasticHandlingEnv":  # imports gymnasium, so only when asked for
        from .env import ElasticHandlingEnv

        return ElasticHandlingEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

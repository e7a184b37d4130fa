"""Double DQN trajectory correction (paper sections 2.2 and 3.2).

Importing this package imports neither gymnasium nor torch: the Gymnasium
environment lives in :mod:`.env` (registered as :data:`ENV_ID` when
``elastolab`` is imported with gymnasium installed), training in
:mod:`.training` (needs the ``learning`` extra).
"""

ENV_ID = "elastolab/ElasticHandling-v0"
"""Gymnasium id of :class:`.env.ElasticHandlingEnv`."""

__all__ = ["ENV_ID"]

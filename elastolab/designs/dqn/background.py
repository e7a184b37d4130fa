"""Validation beside training: the greedy rollouts on the held-out cases in a second process.

Training runs torch on one thread (:data:`~elastolab.designs.dqn.training.TORCH_THREADS`), so
on a machine with two cores the second one is idle.  Every ``validate_every`` episodes
training hands a copy of its networks to :class:`Validations`, goes on learning, and takes
the results back in the order it handed them over.  The worker computes exactly what
validation in the training process computes (the same numpy code on the same arrays), so the
delivered network, its readout and the log are the same bit for bit; only the wall time
changes.  With ``background=False`` the same work runs in the training process.

Examples
--------
>>> from elastolab.designs.dqn.config import DQN
>>> from elastolab.designs.dqn.network import QNetwork
>>> validations = Validations(DQN, 1, background=False)
>>> validations.submit(QNetwork(1, seeds=[0]).numpy_views(), {"episode": 5})
>>> [(info["episode"], outcome.score.shape) for info, _, outcome in validations.collect()]
[(5, (1,))]
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
from collections import deque
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from ...model.load import TESTBED, ElasticLoad
from .policy import greedy
from .validation import Validator, residual_map, validation_cases
from .vector_env import VectorElasticHandling, rollout

__all__ = ["Outcome", "ValidationJob", "Validations"]


@dataclass(frozen=True)
class Outcome:
    """One validation of ``count`` networks: per network the best score over the readouts, the
    width that scored it, the residuals (cases, count) read out with it, and the greedy
    policy's reduction at the training case (logged, never used to choose)."""

    score: np.ndarray
    width: np.ndarray
    residuals: np.ndarray
    training_case_reduction: np.ndarray


class ValidationJob:
    """What one validation computes, for ``count`` networks trained with ``config`` on ``load``."""

    def __init__(self, config, count: int, load: ElasticLoad = TESTBED):
        c = config
        self.validator = Validator(validation_cases(c.time_fraction, load.mass, c.duration), count,
                                   load, c.env_options, c.smoothing, c.distance, c.control_step,
                                   c.settling_time, c.readout_widths)
        self.training_case = residual_map(c.duration, load, tuple(sorted(c.smoothing.items())),
                                          c.distance, c.control_step)
        self.training_envs = VectorElasticHandling(count, load, c.duration, c.distance,
                                                   c.control_step, c.settling_time,
                                                   **c.env_options)

    def __call__(self, weights: dict) -> Outcome:
        score, width, residuals = self.validator.best(self.validator.residuals(weights))
        corrections = rollout(lambda o: greedy(weights, o[:, None, :], tuple(width))[:, 0],
                              self.training_envs)
        training = self.training_case(corrections) / self.training_case.solid
        return Outcome(score, width, residuals, 1.0 - training)


_WORKER = {}   # the worker process's job, built once by _start


def _start(config, count, load) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the training process's to handle
    _WORKER["job"] = ValidationJob(config, count, load)


def _validate(weights: dict) -> Outcome:
    return _WORKER["job"](weights)


class Validations:
    """Validations handed over in order and taken back in that order.

    Parameters
    ----------
    config, count, load
        As :class:`ValidationJob`.
    background : bool
        Validate in one worker process, else in this process, at once.  The worker is
        forked (on Linux, where that is safe; elsewhere, or with a single core, validation
        stays in this process): it needs none of torch, and a spawned one would run the
        calling script's ``__main__`` again.  It is forked at once, before training starts
        its threads (the progress bar's).
    """

    def __init__(self, config, count: int, load: ElasticLoad = TESTBED, background: bool = True):
        self.pending = deque()   # (info, weights, future or outcome), in the order handed over
        if background and sys.platform.startswith("linux") and len(os.sched_getaffinity(0)) > 1:
            self.job = None
            self.pool = ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork"),
                                            initializer=_start, initargs=(config, count, load))
            self.pool.submit(int)   # fork the worker now (it builds its job meanwhile)
        else:
            self.job, self.pool = ValidationJob(config, count, load), None

    def submit(self, weights: dict, info: dict) -> None:
        """Validate ``weights`` (copies: training goes on changing its own); ``info`` comes back
        with the outcome."""
        work = self.pool.submit(_validate, weights) if self.pool else self.job(weights)
        self.pending.append((info, weights, work))

    def collect(self, wait: bool = True):
        """(info, weights, Outcome) of the validations handed over, oldest first: all of them,
        or with ``wait=False`` those that have finished before the first unfinished one."""
        while self.pending:
            info, weights, work = self.pending[0]
            if self.pool is not None:
                if not (wait or work.done()):
                    return
                work = work.result()
            self.pending.popleft()
            yield info, weights, work

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)

"""The greedy policy of a trained Q-network, in numpy: what deployment needs (no torch).

The network of the paper (sec. 3.2) has 2 inputs, 48 hidden neurons (ReLU)
and 101 outputs, one Q-value per action.  Its greedy action is two matrix
products and an argmax (with ``dqn``'s readout, of Q averaged over neighbouring
actions).  Weights are plain arrays with a leading axis over networks (one per
seed): ``w1`` (count, inputs, 48), ``b1`` (count, 1, 48), ``w2`` (count, 48, 101),
``b2`` (count, 1, 101) -- the layout of
:class:`elastolab.designs.dqn.network.QNetwork`, which trains them in torch.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["HIDDEN", "PARAMETERS", "q_values", "neighbour_mean", "averaging_matrix", "greedy",
           "checked_weights"]

HIDDEN = 48
"""Neurons of the hidden layer."""

PARAMETERS = ("w1", "b1", "w2", "b2")
"""Names of the weight arrays."""


def q_values(weights: dict, obs: np.ndarray) -> np.ndarray:
    """Q(s, .) for observations (count, batch, inputs): shape (count, batch, actions).

    Examples
    --------
    >>> w = {"w1": np.ones((1, 2, 3)), "b1": np.zeros((1, 1, 3)),
    ...      "w2": np.eye(3)[None], "b2": np.zeros((1, 1, 3))}
    >>> q_values(w, np.array([[[1.0, -2.0]]])).tolist()
    [[[0.0, 0.0, 0.0]]]
    """
    obs = np.asarray(obs).astype(weights["w1"].dtype, copy=False)  # float32, as trained
    hidden = np.maximum(obs @ weights["w1"] + weights["b1"], 0.0)
    return hidden @ weights["w2"] + weights["b2"]


def neighbour_mean(q: np.ndarray, width) -> np.ndarray:
    """``q`` averaged over ``width`` (odd) neighbouring actions along its last axis, the values of
    the first and last action repeated beyond the ends (shape and dtype unchanged).

    The average is linear in ``q``: one product with :func:`averaging_matrix`.  ``width``
    is one odd integer, or a tuple of them, one per network, for ``q`` of shape
    (count, batch, actions).

    Examples
    --------
    >>> neighbour_mean(np.array([0.0, 3.0, 0.0, 0.0]), 3).tolist()
    [1.0, 1.0, 1.0, 0.0]
    """
    q = np.asarray(q)
    if isinstance(width, (int, np.integer)):
        return q @ averaging_matrix((int(width),), q.shape[-1], q.dtype.str)[0]
    return q @ averaging_matrix(tuple(width), q.shape[-1], q.dtype.str)


@functools.lru_cache(maxsize=64)
def averaging_matrix(widths: tuple, actions: int, dtype: str = "<f8") -> np.ndarray:
    """M (len(widths), actions, actions) with ``q @ M[i]`` the average of ``q`` over
    ``widths[i]`` neighbouring actions, the end values repeated (read-only, cached).

    Examples
    --------
    >>> averaging_matrix((3,), 3)[0] * 3
    array([[2., 1., 0.],
           [1., 1., 1.],
           [0., 1., 2.]])
    """
    matrix = np.zeros((len(widths), actions, actions))
    for i, width in enumerate(widths):
        if width < 1 or width % 2 != 1:
            raise ValueError(f"readout width must be an odd integer >= 1; got {width!r}")
        for offset in range(-(width // 2), width // 2 + 1):  # output a reads q[clip(a + offset)]
            source = np.clip(np.arange(actions) + offset, 0, actions - 1)
            np.add.at(matrix[i], (source, np.arange(actions)), 1.0 / width)
    matrix = matrix.astype(dtype)
    matrix.setflags(write=False)
    return matrix


def greedy(weights: dict, obs: np.ndarray, readout_width=1) -> np.ndarray:
    """argmax_a Q(s, a) for observations (count, batch, inputs): action indices (count, batch).

    With ``readout_width`` > 1 (odd), the argmax of Q averaged over that many neighbouring
    actions (:func:`neighbour_mean`): a reading of the network that small differences between
    neighbouring actions' values do not move.  One width for every network, or a tuple of
    ``count`` widths, one per network.

    Examples
    --------
    >>> w = {"w1": np.zeros((2, 1, 1)), "b1": np.ones((2, 1, 1)),
    ...      "w2": np.array([[[0.0, 3.0, 0.0, 0.0, 2.0, 2.0, 2.0, 0.0]]] * 2),
    ...      "b2": np.zeros((2, 1, 8))}
    >>> greedy(w, np.zeros((2, 1, 1)), readout_width=(1, 3)).tolist()  # 3: the broad top wins
    [[1], [5]]
    """
    q = q_values(weights, obs)
    if (readout_width if isinstance(readout_width, (int, np.integer)) else max(readout_width)) > 1:
        q = neighbour_mean(q, readout_width)
    return q.argmax(axis=-1)


def checked_weights(state, source: str, actions: int = 101) -> dict:
    """``state`` as float32 arrays after checking names, shapes and values; else ValueError.

    ``source`` names where the weights came from (a file) in the message.
    """
    if not hasattr(state, "keys") or set(state.keys()) != set(PARAMETERS):
        keys = sorted(state.keys()) if hasattr(state, "keys") else type(state).__name__
        raise ValueError(f"{source} must hold exactly the arrays w1, b1, w2, b2; got {keys}")
    arrays = {name: np.asarray(state[name]) for name in PARAMETERS}
    w1 = arrays["w1"]
    if w1.ndim != 3 or w1.shape[0] < 1 or w1.shape[1] < 1:
        raise ValueError(f"{source}: w1 must have shape (count, inputs, {HIDDEN}); got {w1.shape}")
    count, inputs = w1.shape[:2]
    shapes = {"w1": (count, inputs, HIDDEN), "b1": (count, 1, HIDDEN),
              "w2": (count, HIDDEN, actions), "b2": (count, 1, actions)}
    for name, shape in shapes.items():
        if arrays[name].shape != shape:
            raise ValueError(f"{source}: {name} must have shape {shape}; got {arrays[name].shape}")
        if arrays[name].dtype.kind != "f" or not np.all(np.isfinite(arrays[name])):
            raise ValueError(f"{source}: {name} must hold finite floating-point numbers")
    return {name: a.astype(np.float32) for name, a in arrays.items()}

"""The Q-network of the paper (sec. 3.2): 2 inputs, 48 hidden neurons (ReLU), 101 outputs.

The network is small enough that a deep-learning framework's per-call
overhead is the whole cost of a gradient step (measured here: 2-3 ms for a
torch step on the shared CPU).  So the network, its gradient and Adam are
written out in numpy -- a two-layer perceptron's back-propagation is four
lines -- and all parameters live in one flat vector, so Adam is a handful of
vector operations.  ``QNetwork(count)`` holds ``count`` independent networks
(one per seed) evaluated in the same batched matrix products; each is
initialised from its own seed as ``torch.nn.Linear`` would be (uniform in
+-1/sqrt(fan_in)), so a seed's run does not depend on the seeds beside it.
Checkpoints are torch ``state_dict``-style tensors (see :mod:`.agent`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["QNetwork", "Adam", "double_dqn_target", "LAYERS"]

LAYERS = (2, 48, 101)
"""Inputs, hidden neurons, outputs (actions)."""


class QNetwork:
    """``count`` fully connected networks obs (2) -> ReLU(48) -> Q-values (101), float32.

    Parameters
    ----------
    count : int
        Number of independent networks (seeds) evaluated together.
    seeds : sequence of int, optional
        Initialisation seed of every network (default 0..count-1).

    Attributes
    ----------
    theta : ndarray
        All parameters, one flat vector; ``w1`` (count, 2, 48), ``b1``
        (count, 1, 48), ``w2`` (count, 48, 101), ``b2`` (count, 1, 101) are views.

    Examples
    --------
    >>> q = QNetwork(count=3)
    >>> q(np.zeros((3, 5, 2), np.float32)).shape        # (networks, batch, actions)
    (3, 5, 101)
    """

    def __init__(self, count: int = 1, seeds=None):
        seeds = list(range(count)) if seeds is None else [int(s) for s in seeds]
        if len(seeds) != count:
            raise ValueError(f"seeds must hold one seed per network ({count}); got {len(seeds)}")
        inputs, hidden, outputs = LAYERS
        self.shapes = {"w1": (inputs, hidden), "b1": (1, hidden),
                       "w2": (hidden, outputs), "b2": (1, outputs)}
        self.theta = np.zeros(count * sum(a * b for a, b in self.shapes.values()), np.float32)
        self._bind(self, self.theta, count)
        fan_in = {"w1": inputs, "b1": inputs, "w2": hidden, "b2": hidden}
        for i, seed in enumerate(seeds):
            rng = np.random.default_rng(seed)
            for name in self.shapes:
                bound = 1.0 / np.sqrt(fan_in[name])
                getattr(self, name)[i] = rng.uniform(-bound, bound, self.shapes[name])

    def _bind(self, owner, flat: np.ndarray, count: int) -> None:
        """Set ``owner.w1`` ... as views into ``flat`` (used for parameters and gradients)."""
        offset = 0
        for name, (a, b) in self.shapes.items():
            size = count * a * b
            setattr(owner, name, flat[offset:offset + size].reshape(count, a, b))
            offset += size

    @property
    def count(self) -> int:
        return self.w1.shape[0]

    def hidden(self, obs: np.ndarray) -> np.ndarray:
        """Pre-activation of the hidden layer for obs (count, batch, 2)."""
        return obs @ self.w1 + self.b1

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Q(s, .) for observations (count, batch, 2): shape (count, batch, 101)."""
        return np.maximum(self.hidden(obs), 0.0) @ self.w2 + self.b2

    def gradient(self, obs, actions, targets) -> tuple[np.ndarray, np.ndarray]:
        """Loss mean_b (Q(s, a) - U)^2 per network and its gradient d loss / d theta.

        ``obs`` (count, batch, 2), ``actions`` (count, batch) int, ``targets`` (count, batch).
        """
        z = self.hidden(obs)
        h = np.maximum(z, 0.0)
        q = h @ self.w2 + self.b2
        error = np.take_along_axis(q, actions[..., None], -1)[..., 0] - targets
        grad = np.zeros_like(self.theta)
        g = _Views()
        self._bind(g, grad, self.count)
        dq = np.zeros_like(q)
        np.put_along_axis(dq, actions[..., None], (2.0 / error.shape[1]) * error[..., None], -1)
        np.matmul(h.transpose(0, 2, 1), dq, out=g.w2)
        g.b2[:, 0] = dq.sum(axis=1)
        dz = (dq @ self.w2.transpose(0, 2, 1)) * (z > 0.0)
        np.matmul(obs.transpose(0, 2, 1), dz, out=g.w1)
        g.b1[:, 0] = dz.sum(axis=1)
        return (error**2).mean(axis=1), grad

    def copy_from(self, other: "QNetwork") -> None:
        """theta <- other.theta (the target-network update)."""
        np.copyto(self.theta, other.theta)

    def clone(self) -> "QNetwork":
        twin = QNetwork.__new__(QNetwork)
        twin.shapes = self.shapes
        twin.theta = self.theta.copy()
        twin._bind(twin, twin.theta, self.count)
        return twin

    def select(self, index: int) -> "QNetwork":
        """Network ``index`` alone, as a QNetwork of count 1 (a copy)."""
        single = QNetwork.__new__(QNetwork)
        single.shapes = self.shapes
        single.theta = np.concatenate([getattr(self, n)[index].ravel() for n in self.shapes])
        single._bind(single, single.theta, 1)
        return single

    def state_dict(self) -> dict:
        """{name: array (count, ...)} of the parameters."""
        return {name: getattr(self, name).copy() for name in self.shapes}

    @classmethod
    def from_state_dict(cls, state: dict) -> "QNetwork":
        """Rebuild from :meth:`state_dict` (arrays or tensors); bad shapes raise ValueError."""
        network = cls.__new__(cls)
        inputs, hidden, outputs = LAYERS
        network.shapes = {"w1": (inputs, hidden), "b1": (1, hidden),
                          "w2": (hidden, outputs), "b2": (1, outputs)}
        if not isinstance(state, dict) or set(state) != set(network.shapes):
            keys = sorted(state) if isinstance(state, dict) else type(state).__name__
            raise ValueError(f"state must hold exactly w1, b1, w2, b2; got {keys}")
        arrays = {k: np.asarray(v, dtype=np.float32) for k, v in state.items()}
        count = arrays["w1"].shape[0] if arrays["w1"].ndim == 3 else 0
        for name, shape in network.shapes.items():
            if arrays[name].shape != (count, *shape) or count < 1:
                raise ValueError(
                    f"state[{name!r}] must have shape (count, {', '.join(map(str, shape))}); "
                    f"got {arrays[name].shape}")
            if not np.all(np.isfinite(arrays[name])):
                raise ValueError(f"state[{name!r}] must be finite")
        network.theta = np.concatenate([arrays[n].ravel() for n in network.shapes])
        network._bind(network, network.theta, count)
        return network


class _Views:
    """Holder of gradient views (w1, b1, w2, b2) into a flat gradient vector."""


class Adam:
    """Adam (Kingma and Ba) on a flat parameter vector, in place.

    Examples
    --------
    >>> x = np.array([1.0, -2.0])
    >>> opt = Adam(x, learning_rate=0.1)
    >>> opt.step(2.0 * x); x.round(3).tolist()     # one step moves each entry by ~lr
    [0.9, -1.9]
    """

    def __init__(self, theta: np.ndarray, learning_rate: float = 1e-3, betas=(0.9, 0.999),
                 eps: float = 1e-8):
        self.theta, self.learning_rate, self.betas, self.eps = theta, learning_rate, betas, eps
        self.m = np.zeros_like(theta)
        self.v = np.zeros_like(theta)
        self.t = 0

    def step(self, grad: np.ndarray) -> None:
        b1, b2 = self.betas
        self.t += 1
        self.m *= b1
        self.m += (1.0 - b1) * grad
        self.v *= b2
        self.v += (1.0 - b2) * grad * grad
        size = self.learning_rate * np.sqrt(1.0 - b2**self.t) / (1.0 - b1**self.t)
        self.theta -= size * self.m / (np.sqrt(self.v) + self.eps)


def double_dqn_target(online: QNetwork, target: QNetwork, reward: np.ndarray,
                      next_obs: np.ndarray, discount: np.ndarray) -> np.ndarray:
    """U = R + discount * Q(S', argmax_a Q(S', a; theta); theta^-)  (eq. 6).

    The online network picks the action, the target network values it.
    ``discount`` is gamma^n for an n-step return R and 0 where S' is terminal.
    Shapes: reward and discount (count, batch), next_obs (count, batch, 2).

    Examples
    --------
    >>> q = QNetwork(1)
    >>> double_dqn_target(q, q, np.ones((1, 3)), np.zeros((1, 3, 2), np.float32), np.zeros((1, 3)))
    array([[1., 1., 1.]])
    """
    best = online(next_obs).argmax(axis=-1)[..., None]
    value = np.take_along_axis(target(next_obs), best, -1)[..., 0]
    return reward + discount * value

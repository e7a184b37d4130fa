"""The Q-network of the paper (sec. 3.2) in torch, ``count`` independent copies at once.

``QNetwork(count)`` holds ``count`` networks inputs -> ReLU(48) -> 101
Q-values with stacked parameters, evaluated by batched matrix products
(:func:`torch.baddbmm`): one network per seed, trained side by side by one
optimiser without influencing each other (the loss is a sum over networks).
Each network is initialised from its own seed as :class:`torch.nn.Linear`
would be (uniform in +-1/sqrt(fan_in)), so a seed's start does not depend on
the seeds beside it (its later steps do, in their last bits: see ``train``).
:func:`elastolab.designs.dqn.policy.q_values` is the same forward pass in
numpy, for deployment.
"""

from __future__ import annotations

import torch
from torch import nn

from .dynamics import ACTIONS
from .policy import HIDDEN, PARAMETERS

__all__ = ["QNetwork", "double_dqn_target"]


class QNetwork(nn.Module):
    """``count`` fully connected networks obs (inputs) -> ReLU(48) -> Q-values (101).

    Parameters
    ----------
    count : int
        Number of independent networks (seeds) evaluated together.
    seeds : sequence of int
        Initialisation seed of every network.
    inputs : int
        Size of the observation (2 for eq. 17).
    zero_output : bool
        Start the output layer at zero, every action valued 0 in every state:
        above every (negative) return, so an action nobody tried looks best
        until it has been tried (optimistic initialisation).  Default False.

    Examples
    --------
    >>> q = QNetwork(3, seeds=[0, 1, 2], inputs=2)
    >>> q(torch.zeros(3, 5, 2)).shape        # (networks, batch, actions)
    torch.Size([3, 5, 101])
    """

    def __init__(self, count: int, seeds, inputs: int = 2, zero_output: bool = False):
        super().__init__()
        seeds = [int(s) for s in seeds]
        if len(seeds) != count:
            raise ValueError(f"seeds must hold one seed per network ({count}); got {len(seeds)}")
        shapes = {"w1": (inputs, HIDDEN), "b1": (1, HIDDEN),
                  "w2": (HIDDEN, ACTIONS.size), "b2": (1, ACTIONS.size)}
        fan_in = {"w1": inputs, "b1": inputs, "w2": HIDDEN, "b2": HIDDEN}
        generators = [torch.Generator().manual_seed(seed) for seed in seeds]
        for name in PARAMETERS:
            bound = fan_in[name] ** -0.5
            values = torch.stack([(torch.rand(shapes[name], generator=g) * 2.0 - 1.0) * bound
                                  for g in generators])
            if zero_output and name in ("w2", "b2"):
                values = torch.zeros_like(values)
            self.register_parameter(name, nn.Parameter(values))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Q(s, .) for observations (count, batch, inputs): shape (count, batch, 101)."""
        hidden = torch.relu(torch.baddbmm(self.b1, obs, self.w1))
        return torch.baddbmm(self.b2, hidden, self.w2)

    def numpy_views(self) -> dict:
        """The parameters as numpy arrays sharing their memory (they follow every update)."""
        return {name: getattr(self, name).detach().numpy() for name in PARAMETERS}


def double_dqn_target(online: QNetwork, target: QNetwork, reward: torch.Tensor,
                      next_obs: torch.Tensor, discount: torch.Tensor) -> torch.Tensor:
    """U = R + discount * Q(S', argmax_a Q(S', a; theta); theta^-)  (eq. 6).

    The online network picks the action, the target network values it.
    ``discount`` is gamma^n for an n-step return R and 0 where S' is terminal.
    Shapes: reward and discount (count, batch), next_obs (count, batch, inputs).

    Examples
    --------
    >>> q = QNetwork(1, seeds=[0])
    >>> double_dqn_target(q, q, torch.ones(1, 3), torch.zeros(1, 3, 2), torch.zeros(1, 3))
    tensor([[1., 1., 1.]])
    """
    with torch.no_grad():
        best = online(next_obs).argmax(dim=-1, keepdim=True)
        return reward + discount * target(next_obs).gather(-1, best).squeeze(-1)

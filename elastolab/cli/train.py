"""``python -m elastolab train``: train a Double DQN and write a checkpoint directory.

Only argparse is imported here; the training code loads when the command runs.
"""

from __future__ import annotations

__all__ = ["add_train_command"]


def add_train_command(commands) -> None:
    """Register the ``train`` subcommand on an argparse subparsers object."""
    p = commands.add_parser("train", help="train the Double DQN (writes agent.pt, config, log)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random source")
    p.add_argument("--episodes", type=int, default=None,
                   help="episodes per environment (default: the configuration's)")
    p.add_argument("--config", default="recipe", help="'recipe' (default) or 'table1'")
    p.add_argument("--out", default="dqn-agent", help="output directory")
    p.set_defaults(run=_train, show=_print)


def _train(args) -> dict:
    from .. import _validation as check
    from ..designs.dqn.agent import save
    from ..designs.dqn.training import CONFIGS, train

    config = CONFIGS[check.choice("config", args.config, CONFIGS)]
    if args.episodes is not None:
        config = config.replace(episodes=check.integer_at_least("episodes", args.episodes, 1))
    result = train(config, seeds=[args.seed], progress=True)
    directory = save(result, args.out)
    last = result.log[-1]
    return {"out": str(directory), "config": config.name, "seed": args.seed,
            "wall_time_s": result.wall_time,
            "final_smoothed_reduction": last["smoothed_reduction"][0],
            "best_smoothed_reduction": last["best_smoothed_reduction"][0]}


def _print(result: dict) -> None:
    print(f"trained {result['config']} seed {result['seed']} in {result['wall_time_s']:.1f} s: "
          f"smoothed reduction final {100 * result['final_smoothed_reduction']:.1f} %, "
          f"best {100 * result['best_smoothed_reduction']:.1f} %; written to {result['out']}")

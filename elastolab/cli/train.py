"""``python -m elastolab train``: train a Double DQN and write a checkpoint directory.

Only argparse-level code is imported here; torch loads when the command runs.
The output directory is checked before training starts; Ctrl-C saves the
best validated network so far and exits with code 130.
"""

from __future__ import annotations

import sys

__all__ = ["add_train_command", "INTERRUPTED"]

INTERRUPTED = 130
"""Exit code after Ctrl-C (128 + SIGINT), as shells report it."""


def add_train_command(commands) -> None:
    """Register the ``train`` subcommand on an argparse subparsers object."""
    p = commands.add_parser("train", help="train a Double DQN agent (weights, config, log)")
    p.add_argument("--method", default="dqn",
                   help="'dqn' (eq. 17 state, default), 'dqn_markov' (+ y_ref'') or 'table1' "
                        "(the paper's Table 1 settings)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random source, >= 0")
    p.add_argument("--episodes", type=int, default=None,
                   help="episodes per environment copy, >= 1 (default: the method's)")
    p.add_argument("--out", required=True, help="output directory (must not exist)")
    p.add_argument("--force", action="store_true", help="replace an existing output directory")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=_train, show=_print)


def _train(args) -> dict:
    from .. import _validation as check
    from .._output import check_output
    from ..designs.dqn.agent import save
    from ..designs.dqn.config import CONFIGS

    config = CONFIGS[check.choice("--method", args.method, CONFIGS)]
    check.integer_at_least("--seed", args.seed, 0)
    if args.episodes is not None:
        config = config.replace(episodes=check.integer_at_least("--episodes", args.episodes, 1))
    out = check_output(args.out, "--out", args.force)  # before any work
    try:
        from ..designs.dqn.training import train

        result = train(config, seeds=[args.seed], progress=not args.quiet)
    except KeyboardInterrupt:  # during start-up, before the training loop
        print("interrupted before training began; nothing written", file=sys.stderr)
        raise SystemExit(INTERRUPTED) from None
    if result.interrupted and not result.log:
        print("interrupted before the first validation; nothing written", file=sys.stderr)
        raise SystemExit(INTERRUPTED)
    directory = save(result, out, force=args.force)
    last = result.log[-1]
    summary = {"out": str(directory), "method": config.name, "seed": args.seed,
               "wall_time_s": result.wall_time, "episodes": last["episode"],
               "best_validation_score": min(e["validation_score"][0] for e in result.log),
               "readout_width": result.readout_widths[0], "interrupted": result.interrupted}
    if result.interrupted:
        print(f"interrupted after {last['episode']} episodes: saved the best validated network "
              f"so far with its log to {directory}", file=sys.stderr)
        raise SystemExit(INTERRUPTED)
    return summary


def _print(result: dict) -> None:
    print(f"trained {result['method']} seed {result['seed']} for {result['episodes']} episodes "
          f"in {result['wall_time_s']:.1f} s: best validation score "
          f"{result['best_validation_score']:.3f} (< 1 meets the target on every held-out case), "
          f"read out over {result['readout_width']} neighbouring action(s); "
          f"written to {result['out']}")

"""``python -m elastolab residual``: the residual acceleration of one design method."""

from __future__ import annotations

import argparse

from ..designs.registry import METHODS, design
from ..evaluation.metrics import reduction, residual_acceleration, residual_floor
from ..model.load import ElasticLoad
from ..model.scenario import PAPER
from ..model.trajectory import rest_to_rest
from .options import options

__all__ = ["add_residual_parser", "loads_from_args"]


def _add_load_options(parser: argparse.ArgumentParser) -> None:
    defaults = PAPER.load
    for name, unit, default in (
        ("mass", "kg", defaults.mass),
        ("stiffness", "N/m", defaults.stiffness),
        ("damping", "N s/m", defaults.damping),
    ):
        parser.add_argument(f"--{name}", type=float, default=default, help=f"plant {name} in {unit}")
        parser.add_argument(
            f"--design-{name}", type=float, default=None,
            help=f"{name} the design believes, in {unit} (default: the plant's)",
        )


_LOAD_FIELDS = ("mass", "stiffness", "damping")


def loads_from_args(args) -> tuple[ElasticLoad, ElasticLoad]:
    """(plant, design load) from parsed ``--mass``/``--design-mass``-style options."""
    with options({name: f"--{name}" for name in _LOAD_FIELDS}):
        plant = ElasticLoad(mass=args.mass, stiffness=args.stiffness, damping=args.damping)
    believed = {name: getattr(args, f"design_{name}") for name in _LOAD_FIELDS}
    with options({name: f"--design-{name}" for name in _LOAD_FIELDS}):
        believed = ElasticLoad(**{name: getattr(plant, name) if value is None else value
                                  for name, value in believed.items()})
    return plant, believed


def run_residual(args) -> dict:
    plant, believed = loads_from_args(args)
    with options({"distance": "--distance", "duration": "--duration"}):
        reference = rest_to_rest(distance=args.distance, duration=args.duration)
    with options({"method": "--method", "agent": "--agent"}):
        if args.agent is None:
            u = design(args.method, reference, believed)
        else:  # a trained agent instead of the shipped one
            from ..designs.dqn.agent import agent_for

            u = agent_for(args.method, args.agent).design(reference, believed)
    with options({"window": "--window"}):
        value = residual_acceleration(u, plant=plant, window=args.window)
    baseline = residual_acceleration(reference, plant=plant, window=args.window)
    floor, solid_floor = residual_floor(u, plant), residual_floor(reference, plant)
    below, solid_below = value <= floor, baseline <= solid_floor
    return {
        "method": args.method,
        "agent": args.agent,
        "residual_acceleration": value,
        "floor": floor,
        "below_floor": below,
        "solid_residual_acceleration": baseline,
        "solid_floor": solid_floor,
        "solid_below_floor": solid_below,
        "reduction": None if (below or solid_below) else reduction(value, baseline),
        "duration": reference.duration,
        "distance": args.distance,
        "window": args.window,
        "plant": vars(plant),
        "design_load": vars(believed),
        "units": {"acceleration": "m/s^2", "time": "s", "length": "m",
                  "mass": "kg", "stiffness": "N/m", "damping": "N s/m"},
    }


def show_residual(result: dict) -> None:
    def value(key, below):
        if result[below]:
            floor = result["floor" if key == "residual_acceleration" else "solid_floor"]
            return f"below the numerical floor ({floor:.2g} m/s^2)"
        return f"{result[key]:.4g} m/s^2"

    ratio = ("no reduction stated: a residual is below the numerical floor" if result["reduction"] is None
             else f"reduction {100 * result['reduction']:.1f} %")
    print(
        f"{result['method']}: residual acceleration {value('residual_acceleration', 'below_floor')} "
        f"over {result['window']:g} s after arrival "
        f"(solid: {value('solid_residual_acceleration', 'solid_below_floor')}, {ratio})"
    )


def add_residual_parser(commands) -> None:
    """Register ``python -m elastolab residual`` on the CLI's subcommands."""
    p = commands.add_parser("residual", help="residual acceleration of one design method")
    p.add_argument("--method", default="fbc_damping", help=f"one of {', '.join(METHODS)}")
    p.add_argument("--duration", type=float, default=PAPER.duration, help="motion time T in s")
    p.add_argument("--distance", type=float, default=PAPER.distance, help="travel in m")
    p.add_argument("--window", type=float, default=PAPER.window, help="window after arrival in s")
    p.add_argument("--agent", default=None,
                   help="checkpoint directory of a trained agent (written by 'train') for --method "
                        "dqn or dqn_markov (default: the shipped agent)")
    _add_load_options(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run_residual, show=show_residual)

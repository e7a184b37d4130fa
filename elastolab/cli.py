"""Command line: ``python -m elastolab <command> ...``; every value in SI units.

Errors in the arguments print one line on stderr and exit with code 2.
"""

from __future__ import annotations

import argparse
import json
import sys

from . import experiments
from .design import METHODS, design
from .dqn.command import add_train_command
from .load import ElasticLoad
from .metrics import reduction, residual_acceleration, residual_floor
from .trajectory import rest_to_rest

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message (exit code 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _add_load_options(parser: argparse.ArgumentParser) -> None:
    defaults = ElasticLoad()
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


def loads_from_args(args) -> tuple[ElasticLoad, ElasticLoad]:
    """(plant, design load) from parsed ``--mass``/``--design-mass``-style options."""
    plant = ElasticLoad(mass=args.mass, stiffness=args.stiffness, damping=args.damping)
    believed = ElasticLoad(
        mass=plant.mass if args.design_mass is None else args.design_mass,
        stiffness=plant.stiffness if args.design_stiffness is None else args.design_stiffness,
        damping=plant.damping if args.design_damping is None else args.design_damping,
    )
    return plant, believed


def _residual(args) -> dict:
    plant, believed = loads_from_args(args)
    reference = rest_to_rest(distance=args.distance, duration=args.duration)
    u = design(args.method, reference, believed)
    value = residual_acceleration(u, plant=plant, window=args.window)
    baseline = residual_acceleration(reference, plant=plant, window=args.window)
    floor, solid_floor = residual_floor(u, plant), residual_floor(reference, plant)
    below, solid_below = value <= floor, baseline <= solid_floor
    return {
        "method": args.method,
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


def _print_residual(result: dict) -> None:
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


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m elastolab", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = commands.add_parser("residual", help="residual acceleration of one design method")
    p.add_argument("--method", default="fbc_damping", help=f"one of {', '.join(METHODS)}")
    p.add_argument("--duration", type=float, default=0.4, help="motion time T in s")
    p.add_argument("--distance", type=float, default=0.55, help="travel in m")
    p.add_argument("--window", type=float, default=1.0, help="window after arrival in s")
    _add_load_options(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=_residual, show=_print_residual)
    experiments.add_compare_parser(commands)
    add_train_command(commands)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        result = args.run(args)
    except ValueError as error:
        print(f"{parser.prog} {args.command}: error: {error}", file=sys.stderr)
        return 2
    if getattr(args, "json", False):
        print(json.dumps(result, indent=2))
    elif result is not None:
        args.show(result)
    return 0

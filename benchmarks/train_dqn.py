"""Benchmark: the Double DQN agents against their targets, Table 1, SB3 and the buffer ablation.

Run: ``.venv/bin/python benchmarks/train_dqn.py MODE [--seeds N] [--smoke]``, MODE one of

* ``--goal``: both methods (``dqn``, ``dqn_markov``) on seeds 0..4, each seed
  trained alone and timed alone (wall time of :func:`train`, torch already
  imported); the delivered agent is evaluated on the reported cases -- the
  training case, every motion time of the fine grid, the paper's masses -- on
  the ideal plant and on the virtual testbed (median of ``--runs`` runs), and
  compared with its target (:data:`elastolab.evaluation.generalisation.TARGETS`).  Prints a
  table per method and the medians over seeds; writes
  ``elastolab/data/<method>/goal_seeds.json`` (every seed's row) for chapter 3.
  ``--set FIELD=VALUE`` (repeatable, VALUE as JSON) trains a variant of the
  recipe instead (``--goal --method dqn --set initial_error=0.0005``) and writes
  its table to ``<method>_goal_seeds.json`` in the current folder.
* ``--table1``: the paper's Table 1 settings (delivered: the last network),
  seeds 0..2; writes ``elastolab/data/dqn/table1_log.json`` (learning curve
  of every seed, the final raw and smoothed corrections, how bang-bang they
  are) for chapter 3.
* ``--sb3-recipe``: Stable-Baselines3's DQN with the ``dqn`` settings it can
  express, on the same Gymnasium environment (same random starts), side by
  side with elastolab's run on the same seeds, both without ``mirror`` (SB3
  learns only from the transitions it collects); both validated every
  ``validate_every`` episodes on the same held-out cases.  Prints the wall time
  each needs to reach the same validation score and the ratio.  SB3 2.9.2 uses
  the vanilla target of eq. (5), not Double DQN's eq. (6).
* ``--ablation``: ``dqn_markov`` (or ``--method dqn``) with Table 1's replay
  buffer (1e6) against the recipe's (5,000), seeds trained together as one
  batched network; writes ``elastolab/data/<method>/buffer_ablation.json``.
* ``--selection``: ``dqn`` on seeds 0..4, every validated network kept, and every
  (network, readout width) pair scored on validation's cases and on the reported ones
  (ideal plant): how many pairs meet the whole target, and where validation ranks them,
  and what a choice that sees the reported motion times on 0.5 and 0.6 m moves would pick;
  writes ``elastolab/data/dqn/selection.json`` for chapter 3
  (:mod:`elastolab.evaluation.selection`).
* ``--threads``: one gradient step with torch on 1 and on 2 threads.
* ``--sweep``: the shipped agents, FBC, FBC damping, the linear feedback and
  solid over every reported motion time and mass, on the ideal plant and on
  the virtual testbed (median of ``--runs`` runs); writes
  ``elastolab/data/dqn/generalisation_{ideal,testbed}.json`` for the chapters
  and prints each agent against its target.

``--smoke`` runs the chosen modes for a few seconds (a handful of episodes,
one seed, files written to a temporary directory): what CI runs.  Wall times
depend on what else runs: the load average is printed before and after.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from elastolab.designs.dqn.agent import DATA, trained
from elastolab.designs.dqn.config import CONFIGS, DQN, DQN_MARKOV, TABLE1
from elastolab.evaluation.generalisation import PLANT_MASSES, SWEEP_METHODS, check_target, generalisation_sweep
from elastolab.designs.dqn.validation import FINE_TIMES, Validator, validation_cases
from elastolab.evaluation.testbed import VIRTUAL_TESTBED

GOAL_SECONDS = 60.0


def load_average() -> str:
    return f"{os.getloadavg()[0]:.2f} (1 min), {os.getloadavg()[1]:.2f} (5 min)"


def trained_agent(config, seed, progress=False):
    from elastolab.designs.dqn.training import train

    result = train(config, seeds=[seed], progress=progress)
    return trained(result), result


def goal(configs, seeds, runs, smoke, out, changes=None):
    """Every seed of every config trained alone, scored against its target; ``changes``: config
    fields to replace (a variant: its table goes to ``out``, not to the shipped data)."""
    rows = {}
    for config in configs:
        config = config.replace(**(changes or {}))
        if smoke:
            config = config.replace(episodes=4, learning_starts=0, validate_every=2, envs=2)
        print(f"\n{config.name}: {config.episodes} episodes x {config.envs} environments, "
              "delivered = best on the held-out validation cases"
              + "".join(f"; {k} = {v!r}" for k, v in (changes or {}).items()))
        print(" seed |  wall (cpu)   | readout | training | worst over T (ratio @ T) | masses: reduction vs solid"
              " (150, 200, 350, 450 g)  | target ideal | testbed: worst T, 350/450 g | target")
        rows[config.name] = []
        for seed in seeds:
            agent, result = trained_agent(config, seed)
            times = FINE_TIMES if not smoke else (0.4, 0.6)
            masses = PLANT_MASSES if not smoke else (0.35, 0.45)
            ideal = generalisation_sweep((config.name, "solid"), times, masses,
                                         agents={config.name: agent})
            bench = generalisation_sweep((config.name, "solid"), times, masses,
                                         testbed=VIRTUAL_TESTBED, runs=runs,
                                         agents={config.name: agent})
            a, b = check_target(ideal, config.name), check_target(bench, config.name)
            red = {m: 1.0 - r for m, r in a["mass_ratio"].items()}
            row = {"seed": seed, "wall_time_s": result.wall_time, "cpu_time_s": result.cpu_time,
                   "readout_width": agent.readout_width,
                   "training_reduction": a["training_reduction"],
                   "worst_time_ratio": a["worst_time_ratio"], "worst_time": a["worst_time"],
                   "mass_reduction": red, "met_ideal": a["met"],
                   "testbed_worst_time_ratio": b["worst_time_ratio"],
                   "testbed_mass_reduction": {m: 1.0 - r for m, r in b["mass_ratio"].items()},
                   "met_testbed": b["met"],
                   "within_time": result.wall_time <= GOAL_SECONDS}
            rows[config.name].append(row)
            shown = "  ".join(f"{100 * red[m]:6.1f}" for m in sorted(red) if m != 0.098
                              and m != 0.281)
            print(f" {seed:4d} | {result.wall_time:5.1f}s ({result.cpu_time:5.1f}s) "
                  f"| {agent.readout_width:7d} | {100 * a['training_reduction']:6.1f} % "
                  f"| {a['worst_time_ratio']:6.2f} @ {a['worst_time']:.2f} s          | {shown:>40} % "
                  f"| {'MET' if a['met'] else 'not met':>7}      | {b['worst_time_ratio']:5.2f}, "
                  + "/".join(f"{100 * (1 - b['mass_ratio'][m]):.0f}" for m in (0.35, 0.45)
                             if m in b['mass_ratio'])
                  + f" %        | {'MET' if b['met'] else 'not met'}")
        table = rows[config.name]
        med = lambda key: float(np.median([r[key] for r in table]))  # noqa: E731
        both = sum(r["met_ideal"] and r["met_testbed"] and r["within_time"] for r in table)
        print(f" median | {med('wall_time_s'):5.1f}s ({med('cpu_time_s'):5.1f}s) | "
              f"{100 * med('training_reduction'):6.1f} % | "
              f"{med('worst_time_ratio'):6.2f} | testbed worst {med('testbed_worst_time_ratio'):.2f}"
              f"; masses (median reduction): " + ", ".join(
                  f"{1e3 * m:.0f} g {100 * np.median([r['mass_reduction'][m] for r in table]):.1f} %"
                  for m in sorted(table[0]["mass_reduction"])))
        print(f" target met on the ideal plant and the testbed within {GOAL_SECONDS:g} s: "
              f"{both} of {len(table)} seeds (goal: >= 4 of 5)")
        path = (Path(out) / f"{config.name}_goal_seeds.json" if smoke or changes
                else DATA[config.name] / "goal_seeds.json")
        path.write_text(json.dumps(table, indent=1) + "\n")
        print(f"written to {path}")


def table1(seeds, smoke, out):
    from elastolab import TESTBED, rest_to_rest
    from elastolab.designs.dqn.training import train
    from elastolab.designs.dqn.validation import ResidualMap
    from elastolab.evaluation.metrics import residual_acceleration
    from elastolab.designs.dqn.smoothing import raw_profile, raw_residual
    from elastolab.designs.dqn.table1 import bang_bang

    config = TABLE1 if not smoke else TABLE1.replace(episodes=6, learning_starts=0,
                                                     validate_every=2)
    print(f"\nTable 1 settings: {config.episodes} episodes, gamma {config.gamma}, buffer "
          f"{config.buffer_size:,}, lr {config.learning_rate:g}, target copy every "
          f"{config.target_update}; delivered = the last network")
    result = train(config, seeds=list(seeds), progress=not smoke)
    reference = rest_to_rest(config.distance, config.duration)
    seeds_out = []
    for i, seed in enumerate(seeds):
        agent = trained(result, i)
        a = agent.corrections(reference, TESTBED)
        solid = residual_acceleration(reference, TESTBED)
        raw = float(raw_residual(raw_profile(reference, a, config.control_step), reference,
                                 TESTBED)[0])
        smoothed = float(ResidualMap(config.duration, TESTBED, config.smoothing)(a)[0])
        curve = [e["training_case_reduction"][i] for e in result.log]
        seeds_out.append({"seed": seed, "episode": [e["episode"] for e in result.log],
                          "training_case_reduction": curve, "corrections": a.tolist(),
                          "raw_reduction": 1 - raw / solid, "smoothed_reduction":
                          1 - smoothed / solid, **bang_bang(a)})
        s = seeds_out[-1]
        print(f" seed {seed}: final raw reduction {100 * s['raw_reduction']:7.1f} %, smoothed "
              f"{100 * s['smoothed_reduction']:7.1f} %, best smoothed during training "
              f"{100 * max(curve):6.1f} %; {100 * s['at_limits']:.0f} % of actions at +-3 cm, "
              f"{s['sign_changes']} sign changes, largest jump {s['largest_jump_mm']:.1f} mm")
    data = {"config": {k: getattr(config, k) for k in config.__dataclass_fields__},
            "wall_time_s": result.wall_time, "seeds": seeds_out}
    path = Path(out) / "table1_log.json"
    path.write_text(json.dumps(data, indent=1) + "\n")
    print(f"written to {path} ({result.wall_time:.0f} s of training)")


def sb3_recipe(seeds, smoke):
    """SB3 DQN and elastolab on the same settings; wall time to the same validation score."""
    import gymnasium as gym
    import torch
    from stable_baselines3 import DQN as SB3DQN
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.vec_env import DummyVecEnv

    from elastolab import TESTBED  # importing elastolab registers the environment
    from elastolab.designs.dqn.training import train

    config = DQN.replace(mirror=False)  # SB3 learns from the transitions it collects only
    if smoke:
        config = config.replace(episodes=4, learning_starts=0, validate_every=2, envs=2)
    steps = round(config.duration / config.control_step)
    budget = config.episodes * config.envs * steps
    final_lr = config.final_learning_rate or config.learning_rate
    validator = Validator(validation_cases(config.time_fraction), 1, TESTBED,
                          config.env_options, config.smoothing,
                          readout_widths=config.readout_widths)

    class Validate(BaseCallback):
        def __init__(self):
            super().__init__()
            self.log, self.start = [], time.perf_counter()

        def _on_step(self):
            if self.num_timesteps % (config.validate_every * steps * config.envs) == 0:
                layers = [m for m in self.model.q_net.q_net if isinstance(m, torch.nn.Linear)]
                w = {"w1": layers[0].weight.detach().numpy().T[None],
                     "b1": layers[0].bias.detach().numpy()[None, None],
                     "w2": layers[1].weight.detach().numpy().T[None],
                     "b2": layers[1].bias.detach().numpy()[None, None]}
                score = float(validator.best(validator.residuals(w))[0][0])
                self.log.append((time.perf_counter() - self.start, score))
            return True

    print(f"\nSB3 DQN (vanilla target, eq. 5) against elastolab (Double DQN, eq. 6), "
          f"{config.name} settings: {config.episodes} episodes x {config.envs} environments, "
          f"random starts |e| <= {1e3 * config.initial_error:g} mm, |e'| <= "
          f"{config.initial_rate:g} m/s")
    print(" seed | elastolab: wall, best score | SB3: wall, best score | level | time to level:"
          " elastolab, SB3 | ratio")
    ratios = []
    for seed in seeds:
        # Validated in this process, as SB3's callback validates: both clocks include it.
        ours = train(config, seeds=[seed], progress=False, background=False)
        ours_log = [(e["wall_time"], e["validation_score"][0]) for e in ours.log]
        torch.manual_seed(seed)
        kwargs = dict(initial_error=config.initial_error, initial_rate=config.initial_rate,
                      **config.env_options)
        env = DummyVecEnv([lambda: gym.make("elastolab/ElasticHandling-v0", **kwargs)]
                          * config.envs)
        decay = np.log(1.0 / config.exploration_min) / max(config.exploration_decay, 1e-12)
        model = SB3DQN("MlpPolicy", env, learning_rate=lambda p: final_lr + p * (
            config.learning_rate - final_lr), gamma=config.gamma, n_steps=config.n_step,
            buffer_size=config.buffer_size, batch_size=config.batch_size,
            learning_starts=config.learning_starts,
            target_update_interval=config.target_update * config.envs, train_freq=1,
            gradient_steps=config.updates_per_step, exploration_initial_eps=1.0,
            exploration_final_eps=config.exploration_min,
            exploration_fraction=min(1.0, decay / config.episodes),
            policy_kwargs=dict(net_arch=[48]), seed=seed, device="cpu", verbose=0)
        model.set_logger(Logger(folder=None, output_formats=[]))  # SB3's default makes /tmp/SB3-*
        callback = Validate()
        began = time.perf_counter()
        model.learn(total_timesteps=budget, callback=callback)
        sb3_wall = time.perf_counter() - began
        level = max(min(s for _, s in ours_log), min(s for _, s in callback.log))
        t_ours = next(t for t, s in ours_log if s <= level)
        t_sb3 = next(t for t, s in callback.log if s <= level)
        ratios.append(t_sb3 / t_ours)
        print(f" {seed:4d} | {ours.wall_time:6.1f} s, {min(s for _, s in ours_log):6.2f}      "
              f"| {sb3_wall:6.1f} s, {min(s for _, s in callback.log):6.2f} | {level:5.2f} | "
              f"{t_ours:6.1f} s, {t_sb3:6.1f} s | {ratios[-1]:4.1f}x")
    print(f"SB3 / elastolab wall time to the same validation score: median "
          f"{np.median(ratios):.1f}x (goal >= 3x)")


def ablation(method, seeds, smoke, out):
    from elastolab.designs.dqn.ablation import BUFFER_SIZES, last_third_median, run_buffer_ablation

    config = CONFIGS[method]
    if smoke:
        config = config.replace(episodes=6, learning_starts=0, validate_every=2, envs=2)
    data = run_buffer_ablation(config, seeds, BUFFER_SIZES, progress=not smoke)
    print(f"\nreplay buffer ablation, {config.name} otherwise: median over the last third of "
          "training of the training-case smoothed reduction, and best validation score")
    for size, curve in data["curves"].items():
        medians = last_third_median(curve["smoothed_reduction"])
        best = np.min(np.asarray(curve["validation_score"]), axis=0)
        print(f" buffer {int(size):>9,}: " + "  ".join(f"{100 * m:6.1f} %" for m in medians)
              + f"   >= 80 % on {int((medians >= 0.8).sum())} of {medians.size}; best scores "
              + " ".join(f"{b:.2f}" for b in best) + f"  ({curve['wall_time_s']:.0f} s)")
    path = Path(out) / "buffer_ablation.json"
    path.write_text(json.dumps(data, indent=1) + "\n")
    print(f"written to {path}")


def threads(smoke):
    import torch

    from elastolab.designs.dqn.network import QNetwork
    from elastolab.designs.dqn.training import td_loss

    n, warm_up = (20, 10) if smoke else (3000, 100)
    print("\none Double DQN gradient step (batch 128, 2-48-101), fused Adam")
    for count in (1, 5):
        for t in (1, 2):
            torch.set_num_threads(t)
            online, target = QNetwork(count, range(count)), QNetwork(count, range(count))
            optimizer = torch.optim.Adam(online.parameters(), lr=1e-3, fused=True)
            batch = (torch.randn(count, 128, 2), torch.randint(0, 101, (count, 128)),
                     torch.randn(count, 128), torch.randn(count, 128, 2),
                     torch.full((count, 128), 0.5))
            for i in range(n + warm_up):
                if i == warm_up:
                    began = time.perf_counter()
                loss = td_loss(online, target, batch)
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                optimizer.step()
            print(f" {count} network(s), {t} thread(s): "
                  f"{1e6 * (time.perf_counter() - began) / n:6.0f} us a step")


def selection(seeds, smoke, out):
    from elastolab.designs.dqn.training import train
    from elastolab.evaluation.selection import selection_study

    config = DQN if not smoke else DQN.replace(episodes=4, learning_starts=0, validate_every=2,
                                               envs=2)
    times = FINE_TIMES if not smoke else (0.4, 0.6)
    print(f"\nselection: {config.name}, every validated network x readout widths "
          f"{config.readout_widths}, on validation's cases and the reported ones (ideal plant)")
    print(" seed | pairs | meeting the target (networks) | validation's choice: meets, worst T"
          " | validation's rank of the best pair that meets | near-test choice: meets, worst T")
    rows = []
    for seed in seeds:
        kept = []
        train(config, seeds=[seed], progress=False, on_validation=kept.append)
        networks = {name: np.concatenate([k[name] for k in kept]) for name in kept[0]}
        row = selection_study(networks, config, times, seed)
        rows.append(row)
        print(f" {seed:4d} | {row['pairs']:5d} | {row['meeting']:5d} ({row['networks_meeting']:3d})"
              f"                  | {'yes' if row['picked_meets'] else 'no':>3}, "
              f"{row['picked_worst_time_ratio']:.2f}                 | {row['best_rank_meeting']!s:45}"
              f" | {'yes' if row['near_picked_meets'] else 'no':>3}, "
              f"{row['near_picked_worst_time_ratio']:.2f} | meeting on the near moves too: "
              f"{row['meeting_on_near']}")
    path = Path(out) / "selection.json"
    path.write_text(json.dumps(rows, indent=1) + "\n")
    print(f"written to {path}")


def sweep(runs, smoke, out):
    times = FINE_TIMES if not smoke else (0.4, 0.6)
    masses = PLANT_MASSES if not smoke else (0.2, 0.45)
    methods = SWEEP_METHODS if not smoke else ("fbc", "linear_feedback", "solid")
    for name, testbed in (("ideal", None), ("testbed", VIRTUAL_TESTBED)):
        began = time.perf_counter()
        result = generalisation_sweep(methods, times, masses, testbed=testbed, runs=runs)
        path = result.save(Path(out) / f"generalisation_{name}.json")
        print(f"\n{name} ({time.perf_counter() - began:.0f} s), written to {path}")
        for method in ("dqn", "dqn_markov"):
            if method in methods:
                r = check_target(result, method)
                print(f" {method:10s}: training case {100 * r['training_reduction']:.1f} %, worst "
                      f"motion time {r['worst_time_ratio']:.2f} x allowance at {r['worst_time']:.2f}"
                      " s; masses " + ", ".join(f"{1e3 * m:.0f} g {100 * (1 - v):.0f} %"
                                                 for m, v in r["mass_ratio"].items())
                      + f"; target {'MET' if r['met'] else 'not met'}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for mode in ("goal", "table1", "sb3-recipe", "ablation", "threads", "sweep", "selection"):
        parser.add_argument(f"--{mode}", action="store_true")
    parser.add_argument("--seeds", type=int, default=None, help="number of seeds (from 0)")
    parser.add_argument("--runs", type=int, default=10, help="testbed runs a case (--goal)")
    parser.add_argument("--smoke", action="store_true", help="a few seconds: what CI runs")
    parser.add_argument("--method", default=None, choices=("dqn", "dqn_markov"),
                        help="only this agent in --goal; the agent of --ablation "
                             "(default: both in --goal, dqn_markov in --ablation)")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="--goal with a config field changed (repeatable; VALUE as JSON, "
                             "e.g. initial_error=0.0005); the table is written to the current "
                             "folder, not to the shipped data")
    args = parser.parse_args(argv)
    changes = {}
    for item in args.set:
        field, _, value = item.partition("=")
        if field not in DQN.__dataclass_fields__ or field == "name" or not value:
            parser.error(f"--set needs FIELD=VALUE with FIELD a DQNConfig field other than "
                         f"name; got {item!r}")
        try:
            changes[field] = json.loads(value)
        except json.JSONDecodeError:
            changes[field] = value
    modes = [m for m in ("goal", "table1", "sb3_recipe", "ablation", "threads", "sweep",
                         "selection") if getattr(args, m)]
    if not modes:
        parser.error("choose at least one of --goal, --table1, --sb3-recipe, --ablation, "
                     "--threads, --sweep, --selection")
    if changes and "goal" not in modes:
        parser.error("--set changes the configs of --goal only")
    try:
        for config in (DQN, DQN_MARKOV):
            config.replace(**changes)
    except (TypeError, ValueError) as error:
        parser.error(f"--set: {error}")
    print(f"cores: {os.cpu_count()}, load average before: {load_average()}")
    scratch = tempfile.TemporaryDirectory() if args.smoke else None
    outputs = {"goal": Path(scratch.name) if scratch else Path("."),
               "table1": Path(scratch.name) if scratch else DATA["dqn"],
               "ablation": Path(scratch.name) if scratch else DATA[args.method or "dqn_markov"]}
    count = args.seeds or (1 if args.smoke else None)
    runs = 2 if args.smoke else args.runs
    if "goal" in modes:
        goal([CONFIGS[args.method]] if args.method else [DQN, DQN_MARKOV], range(count or 5),
             runs, args.smoke, outputs["goal"], changes)
    if "table1" in modes:
        table1(range(count or 3), args.smoke, outputs["table1"])
    if "sb3_recipe" in modes:
        sb3_recipe(range(count or 3), args.smoke)
    if "ablation" in modes:
        ablation(args.method or "dqn_markov", range(count or 5), args.smoke, outputs["ablation"])
    if "threads" in modes:
        threads(args.smoke)
    if "sweep" in modes:
        sweep(runs, args.smoke, outputs["table1"])
    if "selection" in modes:
        selection(range(count or 5), args.smoke, outputs["table1"])
    print(f"load average after: {load_average()}")
    if scratch:
        scratch.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())

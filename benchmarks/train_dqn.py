"""Benchmark: elastolab's Double DQN against Stable-Baselines3's DQN, and the course's goal.

Run: ``.venv/bin/python benchmarks/train_dqn.py [--goal] [--table1] [--sb3] [--sb3-recipe]
[--ablation] [--seeds N]`` (no flag: the first three).

* ``--goal``: the RECIPE configuration on seeds 0..4, each seed trained alone,
  timed alone; prints the delivered agent's smoothed reduction (re-evaluated),
  the wall time to the first validation >= 90 %, the median smoothed reduction
  of the validations in the last third of training, and whether the goal is met
  (>= 90 % after smoothing on >= 4 of 5 seeds, each <= 60 s, median of the
  last third >= 80 %).
* ``--table1``: the paper's Table 1 settings, same figures.
* ``--sb3``: Stable-Baselines3's DQN on the same Gymnasium environment with
  the same settings and environment-step budget as ``--table1``.  Note: SB3's
  DQN uses the *vanilla* target of eq. (5) (max of the target network), not
  the Double DQN target of eq. (6).  Its greedy policy is validated every 10
  episodes exactly as elastolab's (smoothed reduction); prints the same
  figures and the wall-time ratio SB3 / elastolab for the same steps.
* ``--sb3-recipe``: Stable-Baselines3's DQN with the RECIPE settings it can
  express (see :func:`run_sb3`), to tell the settings from the rest of the recipe.
* ``--ablation``: the RECIPE with Table 1's replay buffer (1e6 transitions)
  against its own (5,000), seeds trained together as one batched network;
  prints the median of the last third per seed and writes
  ``elastolab/data/dqn/buffer_ablation.json`` (chapter 3 plots it).

Wall times depend on what else runs: the load average is printed; the
targets are for 2 cores.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from elastolab.designs.dqn.ablation import ABLATION_FILE, last_third_median, run_buffer_ablation
from elastolab.designs.dqn.training import RECIPE, TABLE1, evaluate, score_corrections, train
from elastolab.model.trajectory import rest_to_rest

GOAL_REDUCTION, GOAL_SEEDS, GOAL_SECONDS, GOAL_MEDIAN = 0.90, 4, 60.0, 0.80


def summarise(log, wall_time, delivered_reduction):
    """Figures of one run from its validation log (lists of dicts with per-seed entries)."""
    reductions = np.array([entry["smoothed_reduction"] for entry in log])
    times = np.array([entry["wall_time"] for entry in log])
    hit = np.flatnonzero(reductions >= GOAL_REDUCTION)
    return {"wall_time": wall_time, "time_to_90": times[hit[0]] if hit.size else None,
            "final": reductions[-1], "best": reductions.max(), "delivered": delivered_reduction,
            "median_last_third": float(last_third_median(reductions))}


def print_row(label, figures):
    t90 = figures["time_to_90"]
    t90 = f"{t90:6.1f} s" if t90 is not None else "not reached"
    print(f"{label:>10} | {figures['wall_time']:6.1f} s | {t90:>11} | {100 * figures['final']:6.1f} % "
          f"| {100 * figures['best']:6.1f} % | {100 * figures['delivered']:6.1f} % "
          f"| {100 * figures['median_last_third']:6.1f} %")


HEADER = ("      seed |   wall   | time to 90% |  final  |  best   | deliv.  | median last third\n"
          + "-" * 88)


def run_elastolab(config, seeds):
    rows = []
    for seed in seeds:
        result = train(config, seeds=[seed], progress=False)
        log = [{k: (v[0] if isinstance(v, list) else v) for k, v in e.items()} for e in result.log]
        delivered = float(evaluate(result.network)["smoothed_reduction"][0])  # re-evaluated
        rows.append(summarise(log, result.wall_time, delivered))
        print_row(seed, rows[-1])
    return rows


def goal_verdict(rows):
    ok = [r["delivered"] >= GOAL_REDUCTION and r["wall_time"] <= GOAL_SECONDS for r in rows]
    median_ok = [r["median_last_third"] >= GOAL_MEDIAN for r in rows]
    print(f"seeds with >= 90 % after smoothing within {GOAL_SECONDS:g} s: {sum(ok)} of {len(rows)}; "
          f"median of the last third >= 80 %: {sum(median_ok)} of {len(rows)}; "
          f"goal {'MET' if sum(ok) >= GOAL_SEEDS and all(median_ok) else 'NOT met'}")


def run_sb3(config, seeds):
    """SB3 DQN (vanilla target) with the settings of ``config`` that SB3 can express.

    Same environment, lock-step copies (a vectorised env of ``config.envs``), one gradient step
    per lock-step round, n-step returns, the Adam step-size schedule, target copies counted in
    gradient steps, buffer, batch, gamma.  Not expressible: exploration local to the greedy
    action (SB3 explores uniformly; its eps decays linearly to the same floor at the same
    episode) and delivering the best validated network (SB3 delivers the last; "best" is printed).
    SB3 also uses a Huber loss and clips gradients at norm 10 (its defaults).
    """
    import gymnasium as gym
    import torch
    from stable_baselines3 import DQN
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv

    import elastolab.designs.dqn  # noqa: F401  (registers the environment)
    from elastolab.designs.dqn.dynamics import ACTIONS

    reference = rest_to_rest(config.distance, config.duration)
    steps_per_episode = round(config.duration / config.control_step)
    budget = config.episodes * config.envs * steps_per_episode  # environment steps
    final_lr = config.final_learning_rate or config.learning_rate
    rows = []

    def learning_rate(progress_remaining):  # SB3 counts progress from 1 down to 0
        return final_lr + progress_remaining * (config.learning_rate - final_lr)

    class Validate(BaseCallback):
        def __init__(self):
            super().__init__()
            self.log, self.start = [], time.perf_counter()

        def _on_step(self):
            if self.num_timesteps % (config.validate_every * steps_per_episode * config.envs) == 0:
                env = gym.make("elastolab/ElasticHandling-v0").unwrapped
                obs, _ = env.reset()
                corrections = []
                for _ in range(steps_per_episode):
                    with torch.no_grad():
                        q = self.model.q_net(torch.as_tensor(obs[None]))
                    action = int(q.argmax())
                    corrections.append(ACTIONS[action])
                    obs, *_ = env.step(action)
                score = score_corrections(np.array(corrections), reference, env.model.load)
                self.log.append({"wall_time": time.perf_counter() - self.start,
                                 "smoothed_reduction": float(score["smoothed_reduction"][0])})
            return True

    for seed in seeds:
        torch.manual_seed(seed)
        env = DummyVecEnv([lambda: gym.make("elastolab/ElasticHandling-v0")] * config.envs)
        decay_episodes = np.log(1.0 / config.exploration_min) / config.exploration_decay
        model = DQN("MlpPolicy", env, learning_rate=learning_rate, gamma=config.gamma,
                    n_steps=config.n_step, buffer_size=config.buffer_size,
                    batch_size=config.batch_size, learning_starts=config.learning_starts,
                    target_update_interval=config.target_update * config.envs,  # in env steps
                    train_freq=1, gradient_steps=config.updates_per_step,
                    exploration_initial_eps=1.0, exploration_final_eps=config.exploration_min,
                    exploration_fraction=min(1.0, decay_episodes / config.episodes),
                    policy_kwargs=dict(net_arch=[48]), seed=seed, device="cpu", verbose=0)
        callback = Validate()
        began = time.perf_counter()
        model.learn(total_timesteps=budget, callback=callback)
        wall = time.perf_counter() - began
        rows.append(summarise(callback.log, wall, callback.log[-1]["smoothed_reduction"]))
        print_row(seed, rows[-1])
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goal", action="store_true")
    parser.add_argument("--table1", action="store_true")
    parser.add_argument("--sb3", action="store_true")
    parser.add_argument("--sb3-recipe", action="store_true")
    parser.add_argument("--ablation", action="store_true")
    parser.add_argument("--seeds", type=int, default=None, help="number of seeds")
    args = parser.parse_args()
    every = not (args.goal or args.table1 or args.sb3 or args.sb3_recipe or args.ablation)
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()[0]:.2f}")
    if args.goal or every:
        print(f"\nRECIPE configuration ({RECIPE.episodes} episodes x {RECIPE.envs} environments, "
              "delivered = best validated network)\n" + HEADER)
        goal_verdict(run_elastolab(RECIPE, range(args.seeds or 5)))
    table1_rows = None
    if args.table1 or args.sb3 or every:
        print(f"\nTABLE1 configuration, elastolab Double DQN ({TABLE1.episodes} episodes, "
              "delivered = last network)\n" + HEADER)
        table1_rows = run_elastolab(TABLE1, range(args.seeds or 3))
    if args.sb3 or every:
        print("\nTABLE1 settings, Stable-Baselines3 DQN (vanilla target, eq. 5), same environment "
              "and step budget\n" + HEADER)
        sb3_rows = run_sb3(TABLE1, range(args.seeds or 3))
        ratio = np.mean([r["wall_time"] for r in sb3_rows]) / np.mean(
            [r["wall_time"] for r in table1_rows])
        print(f"\nwall time SB3 / elastolab for the same {TABLE1.episodes * 40} steps: {ratio:.1f}x")
    if args.sb3_recipe:
        print("\nRECIPE settings that SB3 can express, Stable-Baselines3 DQN (vanilla target, uniform "
              "exploration, last network delivered)\n" + HEADER)
        run_sb3(RECIPE, range(args.seeds or 3))
    if args.ablation:
        ablation = run_buffer_ablation(range(args.seeds or 5))
        print("\nreplay buffer ablation, RECIPE otherwise (median smoothed reduction, last third)")
        for size, curve in ablation["curves"].items():
            medians = last_third_median(curve["smoothed_reduction"])
            print(f"buffer {int(size):>9,}: " + "  ".join(f"{100 * m:5.1f} %" for m in medians)
                  + f"   >= 80 % on {int((medians >= GOAL_MEDIAN).sum())} of {medians.size}")
        ABLATION_FILE.write_text(json.dumps(ablation, indent=1) + "\n")
        print(f"written to {ABLATION_FILE}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

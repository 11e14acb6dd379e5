"""Training steps per second: sacnav's SAC against Stable-Baselines3's, side by side.

Both train on the same env with the thesis settings (512-256-128 MLPs, batch 128, buffer 50 000,
gamma 0.995, lr 1e-4, one gradient step per env step) and the same torch thread count. After a
warm-up that fills the buffer past ``learning_starts``, the two are timed in alternating blocks of
``--steps`` env steps (``--repeats`` each), so machine noise hits both alike; medians and their
ratio are printed. A second table times the gradient update alone.

    python benchmarks/sac_throughput.py            # needs the bench extra: pip install -e ".[bench]"
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time

import gymnasium as gym
import torch

import sacnav  # noqa: F401  (registers the envs)
from sacnav.agents.sac import SACConfig
from sacnav.config import env_config_from_dict
from sacnav.training import HeldOutEvalConfig, LoggingConfig, RunConfig, TrainConfig, Workspace

THESIS = {"hidden": [512, 256, 128], "lr": 1e-4, "buffer_size": 50_000, "batch_size": 128, "gamma": 0.995}


def make_ours(world: str, hz: float, learning_starts: int, threads: int, run_dir: str) -> Workspace:
    agent = SACConfig(hidden=THESIS["hidden"], actor_lr=THESIS["lr"], critic_lr=THESIS["lr"], alpha_lr=THESIS["lr"],
                      buffer_size=THESIS["buffer_size"], batch_size=THESIS["batch_size"], gamma=THESIS["gamma"],
                      learning_starts=learning_starts)
    train = TrainConfig(total_steps=10**9, threads=threads, checkpoint_every=10**9,
                        eval=HeldOutEvalConfig(every=0, episodes=0),
                        logging=LoggingConfig(tensorboard=False, progress=False))
    return Workspace(RunConfig(train, env_config_from_dict(world=world, control_hz=hz), agent), run_dir)


def make_sb3(world: str, hz: float, learning_starts: int):
    from stable_baselines3 import SAC as SB3SAC

    env = gym.make(f"sacnav/{''.join(w.title() for w in world.split('_'))}-v0", control_hz=hz)
    return SB3SAC("MlpPolicy", env, learning_rate=THESIS["lr"], buffer_size=THESIS["buffer_size"],
                  batch_size=THESIS["batch_size"], gamma=THESIS["gamma"], learning_starts=learning_starts,
                  train_freq=1, gradient_steps=1, policy_kwargs={"net_arch": THESIS["hidden"]}, device="cpu",
                  seed=0, verbose=0)


def time_ours(ws: Workspace, steps: int) -> float:
    t = time.perf_counter()
    ws.train_steps(steps)
    return steps / (time.perf_counter() - t)


def time_sb3(model, steps: int) -> float:
    t = time.perf_counter()
    model.learn(total_timesteps=steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - t)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="two_rooms")
    parser.add_argument("--control-hz", type=float, default=5.0)
    parser.add_argument("--steps", type=int, default=1500, help="env steps per timed block")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--learning-starts", type=int, default=1000)
    parser.add_argument("--matmul-precision", nargs="+", default=["highest", "medium"],
                        choices=["highest", "high", "medium"],
                        help="torch.set_float32_matmul_precision settings to time; SB3 runs under each too")
    parser.add_argument("--json", help="write the results to this file")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)

    precisions = args.matmul_precision
    with tempfile.TemporaryDirectory() as run_dir:
        ours = make_ours(args.world, args.control_hz, args.learning_starts, args.threads, run_dir)
        sb3 = make_sb3(args.world, args.control_hz, args.learning_starts)
        # Warm-up: fill the buffers and run the first updates.
        ours.train_steps(args.learning_starts + 200)
        sb3.learn(total_timesteps=args.learning_starts + 200)
        samples: dict[str, list[float]] = {}
        upd: dict[str, list[float]] = {}
        n = 200
        for _ in range(args.repeats):
            for p in precisions:
                # The setting is process-wide: both implementations run under it.
                torch.set_float32_matmul_precision(p)
                samples.setdefault(f"sacnav/{p}", []).append(time_ours(ours, args.steps))
                samples.setdefault(f"sb3/{p}", []).append(time_sb3(sb3, args.steps))
                # The gradient update alone, from the same filled buffers.
                t = time.perf_counter()
                for _ in range(n):
                    ours.agent.update(ours.buffer.sample(THESIS["batch_size"]))
                upd.setdefault(f"sacnav/{p}", []).append(n / (time.perf_counter() - t))
                t = time.perf_counter()
                sb3.train(gradient_steps=n, batch_size=THESIS["batch_size"])
                upd.setdefault(f"sb3/{p}", []).append(n / (time.perf_counter() - t))

    def ratio(table, p):
        pairs = zip(table[f"sacnav/{p}"], table[f"sb3/{p}"], strict=True)
        return statistics.median(a / b for a, b in pairs)

    print(f"{args.world} at {args.control_hz:g} Hz, {args.threads} torch threads, blocks of {args.steps} steps, "
          f"{args.repeats} repeats, interleaved")
    print("| matmul precision | sacnav steps/s | SB3 steps/s | ratio (median of paired blocks) | "
          "sacnav updates/s | SB3 updates/s | update ratio |")
    print("|---|---|---|---|---|---|---|")
    for p in precisions:
        med = {k: statistics.median(v) for k, v in samples.items()}
        umed = {k: statistics.median(v) for k, v in upd.items()}
        print(f"| {p} | {med[f'sacnav/{p}']:.1f} | {med[f'sb3/{p}']:.1f} | {ratio(samples, p):.2f} | "
              f"{umed[f'sacnav/{p}']:.1f} | {umed[f'sb3/{p}']:.1f} | {ratio(upd, p):.2f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), "train_sps": samples, "update_per_s": upd}, f, indent=2)


if __name__ == "__main__":
    main()

"""Sensory frames per second, end to end, in one process.

A frame is one ``KheperaEnv.step``: the motor command, pymunk's collision check, the ray
cast, rendering the omnidirectional image with noise and lighting, the polar unwrap, the
opponent colour transform and the receptive fields.  The baseline runs the same steps with
the numba ray caster swapped for one pymunk ``segment_query_first`` per ray; both runs see
the same seed and commands, so their observations must agree (checked and printed).

    .venv/bin/python benchmarks/bench_frames.py [--frames 5000] [--baseline-frames 1000]

Prints figures only; nothing is asserted (the aim for ours is >= 3 000 frames/s).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from mcng.env import KheperaEnv
from mcng.raycast import PymunkRayCaster


def make_env(baseline: bool) -> KheperaEnv:
    env = KheperaEnv(terminate_on_collision=False)
    if baseline:
        cam = env.camera
        cam.caster = PymunkRayCaster(env.robot.space, env.robot.shape_heights, cam.azimuths,
                                     cam.config.max_range)
    return env


def run(env: KheperaEnv, actions: np.ndarray, seed: int) -> tuple[float, np.ndarray]:
    """Frames per second over ``actions``, and the observations."""
    obs, _ = env.reset(seed=seed)
    out = np.empty((actions.size, obs.size), dtype=np.float32)
    start = time.perf_counter()
    for t, a in enumerate(actions):
        out[t] = env.step(int(a))[0]
    return actions.size / (time.perf_counter() - start), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=5000)
    parser.add_argument("--baseline-frames", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    actions = np.random.default_rng(args.seed).integers(0, 3, args.frames)

    ours_env, base_env = make_env(False), make_env(True)
    run(ours_env, actions[:200], args.seed)  # warm up: numba dispatch, caches
    run(base_env, actions[:50], args.seed)
    ours_fps, ours_obs = run(ours_env, actions, args.seed)
    n_base = min(args.baseline_frames, args.frames)
    base_fps, base_obs = run(base_env, actions[:n_base], args.seed)

    rays = ours_env.camera.config.n_azimuth
    print(f"frames/s, end to end (move, collision check, {rays} rays, render, unwrap, "
          "colour transform, receptive fields):")
    print(f"  ours (numba ray caster)            {ours_fps:10,.0f}   ({args.frames} frames)")
    print(f"  baseline (pymunk query per ray)    {base_fps:10,.0f}   ({n_base} frames)")
    print(f"  ratio ours / baseline              {ours_fps / base_fps:10.1f}")
    same = np.array_equal(ours_obs[:n_base], base_obs)
    print(f"  identical observations             {same!s:>10}")


if __name__ == "__main__":
    main()

"""Sensory frames per second, end to end, in one process, against two same-run baselines.

A frame is one ``KheperaEnv.step``: the motor command, pymunk's collision check, the ray
cast, rendering the omnidirectional image with noise and lighting, the polar unwrap
(``cv2.remap``), the opponent colour transform (``cv2.transform``) and the receptive fields.
Baselines, run on the same seed and commands in the same process:

- *straightforward camera*: the camera kept in ``tests/unit/camera_reference.py`` (every
  pixel rendered with NumPy, ``rng.integers`` noise, both opponent maps), which the
  optimised one must equal bit for bit;
- *pymunk rays*: the optimised camera with the numba ray caster swapped for one pymunk
  ``segment_query_first`` per ray.

Observations must agree byte for byte with both (checked and printed).  Also printed: the
camera alone (``OmniCamera.observe`` at the poses of the run).

    .venv/bin/python benchmarks/bench_frames.py [--frames 10000] [--baseline-frames 2000]

Prints figures only; nothing is asserted (the aims: >= 10 000 frames/s end to end,
``KheperaEnv.step`` >= 6 000/s).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

# As in the workflow's jobs (workflow/rules/common.smk): OpenCV's second thread only competes
# on frames this small.  Set before cv2 is first imported.
os.environ.setdefault("OPENCV_FOR_THREADS_NUM", "1")

import numpy as np

from mcng.world.env import KheperaEnv
from mcng.world.raycast import PymunkRayCaster

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "unit"))
from camera_reference import reference_observe


def make_env(baseline: str | None) -> KheperaEnv:
    env = KheperaEnv(terminate_on_collision=False)
    cam = env.camera
    if baseline == "pymunk":
        cam.caster = PymunkRayCaster(env.robot.space, env.robot.shape_heights, cam.azimuths,
                                     cam.config.max_range)
    elif baseline == "straightforward":
        cam.observe = lambda pose, rng=None: reference_observe(cam, pose, rng)
    return env


def run(env: KheperaEnv, actions: np.ndarray, seed: int
        ) -> tuple[float, float, np.ndarray, np.ndarray]:
    """Frames per wall second and per CPU second over ``actions``, observations and poses."""
    obs, _ = env.reset(seed=seed)
    out = np.empty((actions.size, obs.size), dtype=np.float32)
    poses = np.empty((actions.size, 3))
    start, start_cpu = time.perf_counter(), time.process_time()
    for t, a in enumerate(actions):
        out[t] = env.step(int(a))[0]
        poses[t] = env.robot.pose
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    return actions.size / wall, actions.size / cpu, out, poses


def camera_rate(env: KheperaEnv, poses: np.ndarray) -> float:
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for pose in poses:
        env.camera.observe(pose, rng)
    return len(poses) / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--baseline-frames", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    actions = np.random.default_rng(args.seed).integers(0, 3, args.frames)
    n_base = min(args.baseline_frames, args.frames)

    envs = {name: make_env(name) for name in (None, "straightforward", "pymunk")}
    for env in envs.values():
        run(env, actions[:100], args.seed)  # warm up: numba dispatch, caches
    ours_fps, ours_cpu, ours_obs, poses = run(envs[None], actions, args.seed)
    cam_fps = camera_rate(envs[None], poses)
    rows = []
    for name, title in (("straightforward", "straightforward camera (tests' reference)"),
                        ("pymunk", "pymunk query per ray")):
        fps, cpu, obs, _ = run(envs[name], actions[:n_base], args.seed)
        rows.append((title, fps, cpu, np.array_equal(obs, ours_obs[:n_base])))

    rays = envs[None].camera.config.n_azimuth
    print(f"frames/s, end to end (move, collision check, {rays} rays, render, unwrap, "
          "colour transform, receptive fields); per wall second and per CPU second (the "
          "second hides other processes' load):")
    print(f"  ours: KheperaEnv.step              {ours_fps:10,.0f} wall {ours_cpu:10,.0f} CPU"
          f"   ({args.frames} frames)")
    print(f"  ours: the camera alone (observe)   {cam_fps:10,.0f} wall")
    for title, fps, cpu, same in rows:
        print(f"  baseline: {title:42s} {fps:8,.0f} wall {cpu:8,.0f} CPU ({n_base} frames)"
              f"  ours {ours_cpu / cpu:4.1f}x (CPU), identical observations: {same}")
    best = max(ours_fps, ours_cpu)
    print(f"aims (on the better of wall and CPU): >= 10,000 frames/s end to end: "
          f"{'met' if best >= 1e4 else 'NOT met'}; KheperaEnv.step >= 6,000/s: "
          f"{'met' if best >= 6e3 else 'NOT met'}")


if __name__ == "__main__":
    main()

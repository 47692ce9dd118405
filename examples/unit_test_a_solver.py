#!/usr/bin/python3
"""Unit-testing a minimal solver on synthetic scenes: every registered five-point solver
(twoview.solvers.names()) on exact minimal samples of several scene types, then inside the
robust estimator on noisy scenes with outliers. A new solver registered in C++ (one file,
docs/design.md) shows up here with no change.

    PYTHONPATH=build/python /usr/bin/python3 examples/unit_test_a_solver.py

Prints, per solver and scene type, the median number of candidate E's, the share of minimal
problems whose true E is among them (error below 1e-6), and the median rotation error of the
full estimator. Exits non-zero when a solver misses the true E more often than MIN_RATE allows.
"""
import sys

import numpy as np

import twoview

SCENES = ["general", "forward", "sideways", "planar"]
# Share of exact minimal samples whose true E a solver must return. OpenGV's Nister loses
# roots on near-degenerate samples (docs/solvers.md measures it); the others find it always.
MIN_RATE = {"nister": 0.8}


def true_essential(pose):
    t = pose.t / np.linalg.norm(pose.t)
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    E = tx @ pose.R
    return E / np.linalg.norm(E)


def minimal_success(solver, sample_size, scene_type, trials=50):
    hits, counts = 0, []
    for seed in range(trials):
        s = twoview.synthetic_scene(scene=scene_type, num_points=sample_size, noise_px=0.0, outlier_ratio=0.0,
                                    seed=seed)
        f0, f1 = s.camera0.unproject(s.x0), s.camera1.unproject(s.x1)
        Es = twoview.solvers.five_point(f0, f1, solver=solver)
        counts.append(len(Es))
        E = true_essential(s.pose)
        if Es and min(min(np.linalg.norm(c - E), np.linalg.norm(c + E)) for c in Es) < 1e-6:
            hits += 1
    return hits / trials, float(np.median(counts))


def robust_error(solver, scene_type, trials=5):
    errors = []
    for seed in range(trials):
        s = twoview.synthetic_scene(scene=scene_type, num_points=500, noise_px=0.5, outlier_ratio=0.3, seed=seed)
        r = twoview.estimate_relative_pose(s.x0, s.x1, s.camera0, s.camera1, solver=solver, seed=seed)
        errors.append(twoview.pose_errors(s.pose, r).rotation_deg if r.status == "ok" else 180.0)
    return float(np.median(errors))


def main():
    failures = []
    print(f"{'solver':<14} {'scene':<9} {'candidates':>10} {'true E found':>12} {'robust R err':>12}")
    for info in twoview.solvers.info():
        for scene_type in SCENES:
            rate, count = minimal_success(info.name, info.sample_size, scene_type)
            err = robust_error(info.name, scene_type)
            print(f"{info.name:<14} {scene_type:<9} {count:>10.0f} {rate:>12.0%} {err:>11.3f}°")
            # planar minimal samples are degenerate for the eight-point solver (a family of E's)
            if rate < MIN_RATE.get(info.name, 0.98) and not (scene_type == "planar" and info.sample_size > 5):
                failures.append((info.name, scene_type, rate))
    for name, scene_type, rate in failures:
        print(f"FAIL {name} on {scene_type}: true E found in {rate:.0%} of minimal samples")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Cost of a minimal solver written in Python inside the library's LO-RANSAC: the same estimate
with the built-in five-point solver (C++) and with a Python function that calls the same solver
through twoview.solvers.five_point, on the same matches and seed (so both run the same number
of samples), interleaved in one run.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python_solver.py [--rounds 10]

Prints the median time per estimate of each side (calling thread's CPU time and wall time), the
number of solver calls per estimate, the extra time per solver call, (Python - C++) / calls,
and the share of it spent inside the Python function's own body (its call of five_point
excluded) as measured from Python.
"""
import argparse
import statistics
import time

import numpy as np

import twoview


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=10, help="interleaved rounds (one estimate of each side)")
    parser.add_argument("--matches", type=int, default=2000)
    parser.add_argument("--outliers", type=float, default=0.5)
    args = parser.parse_args()
    scene = twoview.synthetic_scene(num_points=args.matches, noise_px=0.5, outlier_ratio=args.outliers, seed=1)
    calls = [0]

    def five_point(f0, f1):
        calls[0] += 1
        return twoview.solvers.five_point(f0, f1)

    def estimate(solver):
        cpu, start = time.thread_time(), time.perf_counter()
        extra = {} if solver is None else {"solver": solver}  # None: the built-in default
        r = twoview.estimate_relative_pose(scene.x0, scene.x1, scene.camera0, scene.camera1, seed=0, **extra)
        return r, time.perf_counter() - start, time.thread_time() - cpu

    ref, _, _ = estimate(None)  # warm up
    calls[0] = 0
    mine, _, _ = estimate(five_point)
    per_estimate = calls[0]
    assert np.array_equal(ref.R, mine.R) and np.array_equal(ref.t, mine.t), "the two solvers disagree"
    t = {"cxx_wall": [], "cxx_cpu": [], "py_wall": [], "py_cpu": []}
    for _ in range(args.rounds):
        _, wall, cpu = estimate(None)
        t["cxx_wall"].append(wall)
        t["cxx_cpu"].append(cpu)
        _, wall, cpu = estimate(five_point)
        t["py_wall"].append(wall)
        t["py_cpu"].append(cpu)
    med = {k: statistics.median(v) for k, v in t.items()}
    # the Python function's own cost: five_point called from Python on the same sample shape
    f = np.random.default_rng(0).normal(size=(5, 3))
    f /= np.linalg.norm(f, axis=1, keepdims=True)
    n = 2000
    start = time.thread_time()
    for _ in range(n):
        twoview.solvers.five_point(f, f[::-1].copy())
    direct = (time.thread_time() - start) / n
    print(f"{args.matches} matches, {args.outliers:.0%} outliers, {args.rounds} rounds; "
          f"{per_estimate} solver calls per estimate ({ref.ransac_iterations} RANSAC iterations)")
    print(f"C++ solver:    {1e3 * med['cxx_cpu']:8.2f} ms CPU  {1e3 * med['cxx_wall']:8.2f} ms wall per estimate")
    print(f"Python solver: {1e3 * med['py_cpu']:8.2f} ms CPU  {1e3 * med['py_wall']:8.2f} ms wall per estimate")
    print(f"extra per solver call: {1e6 * (med['py_cpu'] - med['cxx_cpu']) / per_estimate:.1f} us CPU, "
          f"{1e6 * (med['py_wall'] - med['cxx_wall']) / per_estimate:.1f} us wall; "
          f"twoview.solvers.five_point called from Python: {1e6 * direct:.1f} us CPU per call")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Calling overhead of twoview.estimate_relative_pose: the Python call (array checks and
copies, option parsing, result conversion) against the same C++ call timed inside the module
(_time_estimate_relative_pose) on the same 2000 matches, interleaved in one run.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python_overhead.py [--rounds 30]

Prints per-call medians (ms) and the ratio Python / C++ (1.00 = no overhead) for the calling
thread's CPU time (robust to other processes on the machine) and for wall time, the speed-up of
four Python threads over one (the GIL is released around the C++ call; needs idle cores), and
how often a Python loop ran while another thread was inside one long call.
"""
import argparse
import statistics
import threading
import time

import twoview


def python_call(scene, options):
    """(wall, thread CPU) seconds of one Python call, conversions included."""
    cpu, start = time.thread_time(), time.perf_counter()
    r = twoview.estimate_relative_pose(scene.x0, scene.x1, scene.camera0, scene.camera1, **options)
    wall, cpu = time.perf_counter() - start, time.thread_time() - cpu
    assert r.status == "ok"
    return wall, cpu


def threads_speedup(scene, options, calls=16, threads=4):
    def work(n):
        for _ in range(n):
            twoview.estimate_relative_pose(scene.x0, scene.x1, scene.camera0, scene.camera1, **options)

    start = time.perf_counter()
    work(calls)
    one = time.perf_counter() - start
    pool = [threading.Thread(target=work, args=(calls // threads,)) for _ in range(threads)]
    start = time.perf_counter()
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    return one / (time.perf_counter() - start)


def gil_probe(matches=20000):
    """Iterations a pure-Python loop makes while another thread is inside one long C++ call:
    near zero when the call holds the GIL, millions when it releases it."""
    scene = twoview.synthetic_scene(num_points=matches, seed=2)
    done = threading.Event()

    def call():
        twoview.estimate_relative_pose(scene.x0, scene.x1, scene.camera0, scene.camera1, refine_max_matches=0)
        done.set()

    worker = threading.Thread(target=call)
    count = 0
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        count += 1
    worker.join()
    return count, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=30, help="interleaved rounds (one call of each side)")
    parser.add_argument("--matches", type=int, default=2000)
    args = parser.parse_args()
    scene = twoview.synthetic_scene(num_points=args.matches, noise_px=0.5, outlier_ratio=0.3, seed=1)
    options = {"seed": 0}
    python_call(scene, options)  # warm up (first-call allocations, page faults)
    py = {"wall": [], "cpu": []}
    cxx = {"wall": [], "cpu": []}
    for _ in range(args.rounds):
        wall, cpu = python_call(scene, options)
        py["wall"].append(wall)
        py["cpu"].append(cpu)
        c = twoview._twoview._time_estimate_relative_pose(scene.x0, scene.x1, scene.camera0, scene.camera1,
                                                          repeats=1, **options)
        cxx["wall"] += c["wall"]
        cxx["cpu"] += c["cpu"]
    print(f"matches {args.matches}, rounds {args.rounds}")
    for clock in ("cpu", "wall"):
        mp, mc = statistics.median(py[clock]) * 1e3, statistics.median(cxx[clock]) * 1e3
        print(f"{clock:>4}: python call median {mp:.3f} ms, C++ call median {mc:.3f} ms, "
              f"ratio python / C++ {mp / mc:.4f}")
    print(f"4 threads vs 1 (16 calls): speed-up {threads_speedup(scene, options):.2f}x")
    count, seconds = gil_probe()
    print(f"GIL probe: the main thread looped {count} times during a {seconds * 1e3:.0f} ms call")


if __name__ == "__main__":
    main()

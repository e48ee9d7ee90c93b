"""ipbench.run() of impulse_1N with the eight built-in (C++) controllers (default isolation) against the ipbench program's
`run` of the same scenario, timed alternately in one session; prints the medians and their ratios.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_run.py [--repeats N]

The program writes its output folder; ipbench.run is timed both without files and with out= (the same files),
so the ratio with out= is the like-for-like one. The target: within 1.05x of the program's time."""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import ipbench

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
SCENARIO = os.path.join(ROOT, "scenarios", "impulse_1N.yaml")
CLI = os.environ.get("IPBENCH_CLI", os.path.join(ROOT, "build", "ipbench"))
CONTROLLERS = ["lqr", "pid", "fuzzy", "fsmc", "hinf", "smc", "blqg", "kfmpc"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    times = {"cli": [], "python": [], "python_out": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats + 1):
            t0 = time.perf_counter()
            subprocess.run([CLI, "run", SCENARIO, "--out", os.path.join(tmp, "cli")] +
                           [a for c in CONTROLLERS for a in ("--controller", c)], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            t1 = time.perf_counter()
            ipbench.run(SCENARIO, controllers=CONTROLLERS)
            t2 = time.perf_counter()
            ipbench.run(SCENARIO, controllers=CONTROLLERS, out=os.path.join(tmp, "py"))
            t3 = time.perf_counter()
            if i == 0:
                continue  # warm-up: page cache, first imports
            times["cli"].append(t1 - t0)
            times["python"].append(t2 - t1)
            times["python_out"].append(t3 - t2)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"impulse_1N, 8 controllers, {args.repeats} repeats, medians: ipbench run {med['cli']:.3f} s, "
          f"ipbench.run {med['python']:.3f} s, ipbench.run(out=) {med['python_out']:.3f} s")
    print(f"ratio ipbench.run / ipbench run = {med['python'] / med['cli']:.3f}; "
          f"with out= = {med['python_out'] / med['cli']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Runs the NumPy LQR of lqr_numpy.py beside the built-in controllers on impulse_1N and prints a table of their
metrics; with --plot FILE.png also saves theta(t) of every controller.

    PYTHONPATH=build/python:examples/python /usr/bin/python3 examples/python/compare.py --preset ctms
"""
import argparse
import os
import sys

import ipbench
import lqr_numpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
COLUMNS = [("max_abs_theta_rad", "peak |theta| [rad]"), ("settling_time_s", "settling [s]"),
           ("max_abs_u", "peak |u| [N]"), ("control_energy", "energy [N^2 s]")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--preset", default="ctms", choices=["paper", "ctms"])
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "impulse_1N.yaml"))
    parser.add_argument("--plot", help="write theta(t) of every controller to this PNG")
    args = parser.parse_args()

    name = lqr_numpy.register()
    builtins = [c for c in ipbench.controllers() if c != name]
    result = ipbench.run(args.scenario, preset=args.preset, controllers=builtins[:8] + [name])
    print(f"| controller | {' | '.join(label for _, label in COLUMNS)} | failed |")
    print("|---" * (len(COLUMNS) + 2) + "|")
    for c in result.names:
        m = result.metrics[c]
        cells = ["-" if m[k] is None else f"{m[k]:.4g}" for k, _ in COLUMNS]
        print(f"| {c} | {' | '.join(cells)} | {m['failure_reason'] or ''} |")
    lqr, mine = result.metrics["lqr"], result.metrics[name]
    print(f"\n{name} against the C++ lqr: peak |theta| differs by {abs(lqr['max_abs_theta_rad'] - mine['max_abs_theta_rad']):.2e} rad")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 4))
        for c in result.names:
            t = result.trace(c)
            ax.plot(t["t"], t["theta"], label=c, linestyle="--" if c == name else "-")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("theta [rad]")
        ax.set_title(f"{os.path.basename(args.scenario)}, preset {args.preset}")
        ax.legend(ncol=3, fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print(f"wrote {args.plot}")
    return 1 if result.failed else 0


if __name__ == "__main__":
    sys.exit(main())

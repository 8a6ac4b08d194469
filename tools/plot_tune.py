#!/usr/bin/python3
"""The convergence plot of a tune: every evaluation's objective (feasible ones as dots,
infeasible ones as crosses on the lower axis), the best feasible objective so far as a line, and
the start of each NLopt phase.

    plot_tune.py TUNE_DIR [--out DIR]      (default: TUNE_DIR/plots)

Reads TUNE_DIR/history.csv. Exit 0: plots/convergence.png written; 2: bad input; 3: matplotlib is
missing (run it with Debian's /usr/bin/python3 and python3-matplotlib)."""
import argparse
import csv
import math
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tune_dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    history = os.path.join(a.tune_dir, "history.csv")
    if not os.path.isfile(history):
        print(f"plot_tune.py: no history.csv in {a.tune_dir}", file=sys.stderr)
        return 2
    with open(history, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"plot_tune.py: {history} has no evaluations", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_tune.py: no plots: matplotlib is not available to {sys.executable} ({e})",
              file=sys.stderr)
        return 3
    out = a.out or os.path.join(a.tune_dir, "plots")
    os.makedirs(out, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4))
    ok = [(int(r["evaluation"]), float(r["objective"])) for r in rows if r["feasible"] == "1"]
    bad = [int(r["evaluation"]) for r in rows if r["feasible"] != "1"]
    if ok:
        ax.plot([e for e, _ in ok], [v for _, v in ok], ".", color="tab:blue", label="feasible")
        best, line = math.inf, []
        for r in rows:
            if r["feasible"] == "1":
                best = min(best, float(r["objective"]))
            line.append(best if math.isfinite(best) else math.nan)
        ax.step(range(len(rows)), line, where="post", color="tab:orange", label="best so far")
    if bad:
        low = min(v for _, v in ok) if ok else 0.0
        ax.plot(bad, [low] * len(bad), "x", color="tab:red", label="infeasible")
    phase = None
    for r in rows:
        if r["phase"] != phase:
            phase = r["phase"]
            ax.axvline(int(r["evaluation"]), color="0.6", lw=0.8)
            ax.annotate(phase, (int(r["evaluation"]), 1.0), xycoords=("data", "axes fraction"),
                        xytext=(3, -12), textcoords="offset points", fontsize=8, color="0.3")
    if ok and min(v for _, v in ok) > 0:
        ax.set_yscale("log")  # objectives span decades as a tune converges
    ax.set_xlabel("evaluation")
    ax.set_ylabel("objective")
    ax.set_title(f"tune: {os.path.basename(os.path.abspath(a.tune_dir))}")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    path = os.path.join(out, "convergence.png")
    tmp = os.path.join(out, ".convergence.tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    os.replace(tmp, path)
    return 0


if __name__ == "__main__":
    sys.exit(main())

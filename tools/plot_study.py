#!/usr/bin/python3
"""Plots of a finished study: each metric against each swept parameter per controller (mean,
with the range of the runs), and box plots of each metric per controller.

    plot_study.py STUDY_DIR [--out DIR]      (default: STUDY_DIR/plots)

Reads STUDY_DIR/results.csv. Exit 0: plots written; 2: bad input; 3: matplotlib is missing
(run it with Debian's /usr/bin/python3 and python3-matplotlib)."""
import argparse
import csv
import math
import os
import sys

METRICS = [("rms_Lh_e_m", "RMS of Lh_e [m]"), ("rms_phi_e_rad", "RMS of phi_e [rad]"),
           ("tv_w_cmd_radps_per_s", "TV of w_cmd [rad/s per s]")]
FIXED = {"run_id", "base", "controller", "sample", "seed", "status", "reason", "warnings"}


def save(fig, path):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    results = os.path.join(a.study_dir, "results.csv")
    if not os.path.isfile(results):
        print(f"plot_study.py: no results.csv in {a.study_dir}", file=sys.stderr)
        return 2
    with open(results, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"plot_study.py: {results} has no runs", file=sys.stderr)
        return 2
    header = list(rows[0].keys())
    metric_names = [m for m, _ in METRICS if m in header]
    first_metric = header.index("rms_Lh_e_m") if "rms_Lh_e_m" in header else len(header)
    params = [h for h in header[:first_metric] if h not in FIXED]
    # the swept parameters are the keys of the summary's sweep points (Monte-Carlo ones are not)
    import json
    swept = set()
    try:
        with open(os.path.join(a.study_dir, "summary.json")) as f:
            for g in json.load(f).get("groups", []):
                swept.update(g.get("point", {}).keys())
    except (OSError, ValueError):
        swept = set(params)
    params = [p for p in params if p in swept]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_study.py: no plots: matplotlib is not available to {sys.executable} ({e})",
              file=sys.stderr)
        return 3
    out = a.out or os.path.join(a.study_dir, "plots")
    os.makedirs(out, exist_ok=True)
    ok = [r for r in rows if r["status"] == "ok"]
    controllers = sorted({r["controller"] for r in rows}, key=lambda c: [r["controller"] for r in rows].index(c))

    def value(r, m):
        try:
            x = float(r[m])
        except ValueError:
            return math.nan
        return x

    # metric against each swept parameter (a parameter with more than one value)
    for p in params:
        # numbers on a numeric axis; words (robot.backend: bullet, mujoco) as categories in the
        # study's order
        texts = list(dict.fromkeys(r[p] for r in rows))
        try:
            values = sorted({float(t) for t in texts})
            position = {t: float(t) for t in texts}
            ticks = None
        except ValueError:
            values = list(range(len(texts)))
            position = {t: float(i) for i, t in enumerate(texts)}
            ticks = texts
        if len(values) < 2:
            continue
        for m, label in METRICS:
            if m not in header:
                continue
            fig, ax = plt.subplots(figsize=(6, 4))
            for c in controllers:
                xs, mean, lo, hi = [], [], [], []
                for v in values:
                    ys = [value(r, m) for r in ok if r["controller"] == c and position[r[p]] == v]
                    ys = [y for y in ys if math.isfinite(y)]
                    if not ys:
                        continue
                    xs.append(v)
                    mean.append(sum(ys) / len(ys))
                    lo.append(mean[-1] - min(ys))
                    hi.append(max(ys) - mean[-1])
                ax.errorbar(xs, mean, yerr=[lo, hi], marker="o", capsize=3, label=c)
            ax.set_xlabel(p)
            if ticks is not None:
                ax.set_xticks(values)
                ax.set_xticklabels(ticks)
            ax.set_ylabel(label)
            finite = [y for y in mean if y > 0]
            if finite and max(finite) / min(finite) > 30:
                ax.set_yscale("log")
            ax.grid(True, alpha=0.3)
            ax.legend()
            safe = p.replace("[", "_").replace("]", "").replace(".", "_")
            save(fig, os.path.join(out, f"{m}_vs_{safe}.png"))
            plt.close(fig)
    # box plots per controller
    for m, label in METRICS:
        if m not in header:
            continue
        data = [[y for y in (value(r, m) for r in ok if r["controller"] == c) if math.isfinite(y)]
                for c in controllers]
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.boxplot(data, labels=controllers)
        ax.set_ylabel(label)
        ax.grid(True, axis="y", alpha=0.3)
        save(fig, os.path.join(out, f"box_{m}.png"))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())

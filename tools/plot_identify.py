#!/usr/bin/python3
"""The measured against the predicted velocities of `twistbench identify`.

    plot_identify.py DIR

Reads DIR/identify.csv (and DIR/identify.json for the title) and writes DIR/plots/identify.png:
v and w against time, each with its command, the measurement and the fitted model's
prediction, the held-out part shaded. Written to a temporary name and renamed into place.
Exit codes: 0 written; 1 not written; 2 bad input; 3 matplotlib is not available to this Python.
Run it with /usr/bin/python3 (Debian's python3-matplotlib); matplotlib uses the Agg backend.
"""

import csv
import json
import os
import sys

EXIT_OK, EXIT_WRITE, EXIT_INPUT, EXIT_NO_MATPLOTLIB = 0, 1, 2, 3


def main(argv):
    if len(argv) != 2:
        print(__doc__.splitlines()[2].strip(), file=sys.stderr)
        return EXIT_INPUT
    folder = argv[1]
    try:
        with open(os.path.join(folder, "identify.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"{folder}/identify.csv: {e.strerror}", file=sys.stderr)
        return EXIT_INPUT
    if not rows:
        print(f"{folder}/identify.csv: no rows", file=sys.stderr)
        return EXIT_INPUT
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"no plots: matplotlib is not available to {sys.executable} ({e})")
        return EXIT_NO_MATPLOTLIB
    title = "identified velocity model"
    try:
        with open(os.path.join(folder, "identify.json")) as f:
            j = json.load(f)
        title = (f"tau_v {j['tau_v_s']:.3f} s, gain {j['gain_v']:.3f}; "
                 f"tau_w {j['tau_w_s']:.3f} s, gain {j['gain_w']:.3f}")
    except (OSError, ValueError, KeyError):
        pass
    t = [float(r["t_s"]) for r in rows]
    held = [float(r["t_s"]) for r in rows if r["part"] == "holdout"]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, ch, unit in ((axes[0], "v", "m/s"), (axes[1], "w", "rad/s")):
        suffix = "mps" if ch == "v" else "radps"
        ax.step(t, [float(r[f"{ch}_cmd_{suffix}"]) for r in rows], where="post", color="0.6",
                lw=0.8, label="command")
        ax.plot(t, [float(r[f"{ch}_{suffix}"]) for r in rows], color="tab:blue", lw=1.2,
                label="measured")
        ax.plot(t, [float(r[f"{ch}_pred_{suffix}"]) for r in rows], color="tab:red", lw=1.0,
                ls="--", label="model")
        if held:
            ax.axvspan(held[0], held[-1], color="0.92", zorder=0, label="held out")
        ax.set_ylabel(f"{ch} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(title, fontsize=10)
    axes[1].set_xlabel("t [s]")
    fig.tight_layout()
    out_dir = os.path.join(folder, "plots")
    try:
        os.makedirs(out_dir, exist_ok=True)
        tmp = os.path.join(out_dir, ".identify.png.tmp")
        fig.savefig(tmp, dpi=110, format="png")
        os.replace(tmp, os.path.join(out_dir, "identify.png"))
    except OSError as e:
        print(f"{out_dir}/identify.png: {e.strerror}", file=sys.stderr)
        return EXIT_WRITE
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv))

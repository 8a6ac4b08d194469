#!/usr/bin/python3
"""Plots of a twistbench run like the paper's Figs. 5-11, or two runs overlaid.

    plot_run.py RUN_DIR [--out DIR]
    plot_run.py --overlay RUN_A RUN_B [--labels A B] --out DIR

Reads RUN_DIR/log.csv (and RUN_DIR/metrics.json for titles and labels, if present) and writes
PNGs into DIR (default RUN_DIR/plots):
  trajectory.png     desired path, true path, odometry (Fig. 5)
  error_Lh.png       Lh_e against time (Fig. 6)
  error_phi.png      phi_e against time (Fig. 7)
  velocity_v.png     v command against the robot's v (Fig. 8)
  velocity_w.png     w command against the robot's w (Fig. 9)
  sliding_s.png      s1, s2 (Fig. 10)
  sliding_sigma.png  sigma1, sigma2 (Fig. 11)
With --overlay the same figures, named overlay_*.png, show both runs (e.g. STSMC against SMC).

Each file is written to a temporary name in DIR and renamed into place.
Exit codes: 0 plots written; 1 a plot could not be written; 2 bad input (usage, a missing or
unreadable log.csv, missing columns); 3 matplotlib is not available to this Python (the reason
is printed; the run itself is unaffected).
Run it with /usr/bin/python3 (Debian's python3-matplotlib); matplotlib uses the Agg backend.
"""

import argparse
import csv
import json
import math
import os
import sys

EXIT_OK, EXIT_WRITE, EXIT_INPUT, EXIT_NO_MATPLOTLIB = 0, 1, 2, 3

REQUIRED = ["t_s", "x_m", "y_m", "xd_m", "yd_m", "Lh_e_m", "phi_e_rad", "s1", "s2", "sigma1",
            "sigma2", "v_cmd_mps", "w_cmd_radps", "v_robot_mps", "w_robot_radps"]
OPTIONAL = ["x_odom_m", "y_odom_m"]

# colours: desired (black), true (blue), odometry (orange); a second run in red
C_DESIRED, C_TRUE, C_ODOM, C_SECOND = "0.15", "tab:blue", "tab:orange", "tab:red"


class InputError(Exception):
    pass


def prog():
    return os.path.basename(sys.argv[0]) or "plot_run.py"


def read_run(run_dir):
    """{column: [float]} of RUN_DIR/log.csv (required and optional columns) and its metrics."""
    path = os.path.join(run_dir, "log.csv")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if not header:
                raise InputError(f"{path}: empty file")
            index = {name.strip(): i for i, name in enumerate(header)}
            missing = [c for c in REQUIRED if c not in index]
            if missing:
                raise InputError(f"{path}: missing columns {', '.join(missing)}")
            wanted = REQUIRED + [c for c in OPTIONAL if c in index]
            cols = {c: [] for c in wanted}
            for line_no, row in enumerate(reader, start=2):
                if not row:
                    continue
                for c in wanted:
                    i = index[c]
                    try:
                        cols[c].append(float(row[i]) if i < len(row) and row[i] != "" else math.nan)
                    except ValueError:
                        raise InputError(f"{path}:{line_no}: {c}: not a number (got {row[i]!r})")
    except OSError as e:
        raise InputError(f"{path}: {e.strerror or e}")
    if not cols["t_s"]:
        raise InputError(f"{path}: no rows")
    metrics = {}
    try:
        with open(os.path.join(run_dir, "metrics.json"), encoding="utf-8") as f:
            metrics = json.load(f)
    except (OSError, ValueError):
        pass
    return {"dir": run_dir, "cols": cols, "metrics": metrics}


def run_label(run, fallback):
    m = run["metrics"]
    if isinstance(m, dict) and m.get("controller"):
        return str(m["controller"])
    return fallback or os.path.basename(os.path.normpath(run["dir"]))


def run_title(run):
    """"scenario (controller)" from metrics.json, else the run folder's name."""
    m = run["metrics"] if isinstance(run["metrics"], dict) else {}
    name = m.get("scenario") or os.path.basename(os.path.normpath(run["dir"]))
    return f"{name} ({m['controller']})" if m.get("controller") else str(name)


def save(fig, out_dir, name, written):
    """Writes fig to out_dir/name through a temporary file and a rename."""
    final = os.path.join(out_dir, name)
    tmp = os.path.join(out_dir, f".{name}.{os.getpid()}.tmp")
    try:
        fig.savefig(tmp, format="png", dpi=110)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, final)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    written.append(final)


def plot_single(plt, run, out_dir):
    c = run["cols"]
    t = c["t_s"]
    title = run_title(run)
    written = []

    # Fig. 5: the trajectory in the plane
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    ax.plot(c["xd_m"], c["yd_m"], "--", color=C_DESIRED, lw=1.4, label="desired")
    ax.plot(c["x_m"], c["y_m"], color=C_TRUE, lw=1.4, label="true")
    if "x_odom_m" in c and "y_odom_m" in c:
        ax.plot(c["x_odom_m"], c["y_odom_m"], ":", color=C_ODOM, lw=1.4, label="odometry")
    ax.plot(c["x_m"][:1], c["y_m"][:1], "o", color=C_TRUE, ms=5)
    ax.set(xlabel="x [m]", ylabel="y [m]", title=f"trajectory: {title}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.4)
    ax.legend(loc="best")
    save(fig, out_dir, "trajectory.png", written)
    plt.close(fig)

    # Figs. 6-11: time series
    series = [
        ("error_Lh.png", "$L_{h,e}$ [m]", [("Lh_e_m", "$L_{h,e}$", C_TRUE, "-")]),
        ("error_phi.png", r"$\varphi_e$ [rad]", [("phi_e_rad", r"$\varphi_e$", C_TRUE, "-")]),
        ("velocity_v.png", "v [m/s]", [("v_cmd_mps", "command $v_c$", C_TRUE, "-"),
                                      ("v_robot_mps", "robot $v$", C_ODOM, "--")]),
        ("velocity_w.png", r"$\omega$ [rad/s]", [("w_cmd_radps", r"command $\omega_c$", C_TRUE, "-"),
                                                 ("w_robot_radps", r"robot $\omega$", C_ODOM, "--")]),
        ("sliding_s.png", "s", [("s1", "$s_1$", C_TRUE, "-"), ("s2", "$s_2$", C_ODOM, "-")]),
        ("sliding_sigma.png", r"$\sigma$", [("sigma1", r"$\sigma_1$", C_TRUE, "-"),
                                            ("sigma2", r"$\sigma_2$", C_ODOM, "-")]),
    ]
    for name, ylabel, lines in series:
        fig, ax = plt.subplots(figsize=(7.0, 3.6))
        for col, label, colour, style in lines:
            ax.plot(t, c[col], style, color=colour, lw=1.2, label=label)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set(xlabel="t [s]", ylabel=ylabel, title=title)
        ax.grid(True, alpha=0.4)
        ax.legend(loc="best")
        fig.tight_layout()
        save(fig, out_dir, name, written)
        plt.close(fig)
    return written


def plot_overlay(plt, runs, labels, out_dir):
    a, b = runs
    la, lb = labels
    written = []
    colours = (C_TRUE, C_SECOND)

    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    ax.plot(a["cols"]["xd_m"], a["cols"]["yd_m"], "--", color=C_DESIRED, lw=1.4, label="desired")
    for run, label, colour in ((a, la, colours[0]), (b, lb, colours[1])):
        ax.plot(run["cols"]["x_m"], run["cols"]["y_m"], color=colour, lw=1.3, label=label)
    ax.set(xlabel="x [m]", ylabel="y [m]", title=f"trajectory: {la} against {lb}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.4)
    ax.legend(loc="best")
    save(fig, out_dir, "overlay_trajectory.png", written)
    plt.close(fig)

    # one panel per channel where a figure has two (s1/s2, sigma1/sigma2); velocities show the
    # command of each run over the first run's robot velocity
    series = [
        ("overlay_error_Lh.png", [("Lh_e_m", "$L_{h,e}$ [m]")]),
        ("overlay_error_phi.png", [("phi_e_rad", r"$\varphi_e$ [rad]")]),
        ("overlay_velocity_v.png", [("v_cmd_mps", "$v_c$ [m/s]")]),
        ("overlay_velocity_w.png", [("w_cmd_radps", r"$\omega_c$ [rad/s]")]),
        ("overlay_sliding_s.png", [("s1", "$s_1$"), ("s2", "$s_2$")]),
        ("overlay_sliding_sigma.png", [("sigma1", r"$\sigma_1$"), ("sigma2", r"$\sigma_2$")]),
    ]
    for name, panels in series:
        fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, 3.2 * len(panels)), sharex=True,
                                 squeeze=False)
        for ax, (col, ylabel) in zip(axes[:, 0], panels):
            for run, label, colour in ((a, la, colours[0]), (b, lb, colours[1])):
                ax.plot(run["cols"]["t_s"], run["cols"][col], color=colour, lw=1.1, label=label,
                        alpha=0.9)
            ax.axhline(0.0, color="0.6", lw=0.8)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.4)
            ax.legend(loc="best")
        axes[-1, 0].set_xlabel("t [s]")
        axes[0, 0].set_title(f"{la} against {lb}")
        fig.tight_layout()
        save(fig, out_dir, name, written)
        plt.close(fig)
    return written


def main(argv):
    ap = argparse.ArgumentParser(prog=prog(),
                                 description="Plots of twistbench runs (paper Figs. 5-11).")
    ap.add_argument("run_dir", nargs="?", help="a run's folder (holds log.csv)")
    ap.add_argument("--overlay", nargs=2, metavar=("RUN_A", "RUN_B"), help="overlay two runs")
    ap.add_argument("--labels", nargs=2, metavar=("A", "B"), help="legend labels for --overlay")
    ap.add_argument("--out", help="output folder (default RUN_DIR/plots; required with --overlay)")
    args = ap.parse_args(argv)
    if bool(args.run_dir) == bool(args.overlay):
        ap.error("give either RUN_DIR or --overlay RUN_A RUN_B")
    if args.overlay and not args.out:
        ap.error("--overlay needs --out DIR")
    if args.labels and not args.overlay:
        ap.error("--labels goes with --overlay")

    try:
        runs = [read_run(d) for d in (args.overlay or [args.run_dir])]
    except InputError as e:
        print(f"{prog()}: {e}", file=sys.stderr)
        return EXIT_INPUT
    # then matplotlib: without it there is nothing to do, and the caller wants to know why
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except Exception as e:  # ImportError, or a broken installation
        print(f"{prog()}: no plots: matplotlib is not available to {sys.executable} ({e}); "
              "install python3-matplotlib", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB

    out_dir = args.out or os.path.join(args.run_dir, "plots")
    try:
        os.makedirs(out_dir, exist_ok=True)
        if args.overlay:
            labels = args.labels or [run_label(r, os.path.basename(os.path.normpath(r["dir"])))
                                     for r in runs]
            if labels[0] == labels[1] and not args.labels:
                labels = [f"{labels[0]} (A)", f"{labels[1]} (B)"]
            written = plot_overlay(plt, runs, labels, out_dir)
        else:
            written = plot_single(plt, runs[0], out_dir)
    except OSError as e:
        print(f"{prog()}: cannot write plots to {out_dir}: {e.strerror or e}", file=sys.stderr)
        return EXIT_WRITE
    print(f"wrote {len(written)} plots to {out_dir}")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

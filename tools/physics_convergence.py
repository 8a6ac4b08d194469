#!/usr/bin/python3
"""How fine must the Bullet robot's physics be? Runs the validation manoeuvres at physics rates
500 .. 4000 Hz and 4, 10 and 20 solver iterations, compares each with the finest setting
(4000 Hz, 20 iterations), and writes docs/physics_convergence.md and its plot.

    PYTHONPATH=build/python /usr/bin/python3 tools/physics_convergence.py [--jobs 2]
        [--out docs/physics_convergence.md] [--plot docs/images/physics_convergence.png]

250 Hz is not in the study: the gyro samples at 100 Hz, and the physics rate must be a whole
multiple of it. Accuracy is the difference from the finest setting, period by period: the true
pose (position and heading), the odometry's pose, and the metrics. Cost is the wall time per
simulated second of one run, on one core each (--jobs runs at a time), measured in this run:
the machine is shared, so the ratios between settings mean more than the absolute figures.
"""
import argparse
import concurrent.futures
import math
import pathlib
import sys
import time

import numpy as np

import twistbench

from physics_manoeuvres import MANOEUVRES, OVERRIDES, ROOT, default_rate_hz
from doc_output import write_atomically

RATES = [500, 1000, 2000, 4000]
ITERATIONS = [4, 10, 20]
FINEST = (4000, 20)
DEFAULT = (default_rate_hz(), 10)  # the model's: the default rate, 10 solver iterations
METRICS = ["rms_Lh_e_m", "max_Lh_e_m", "rms_phi_e_rad", "tv_w_cmd_radps_per_s"]
# the tolerance a setting must keep against the finest one: 1 mm RMS of the true position (a
# twentieth of the paper-path tracking error, 17 mm) and, on each metric above, 1 % or an
# absolute floor below which a difference means nothing (0.5 mm, 1 mrad, 0.005 rad/s per s):
# the spin's RMS Lh_e is 2.4 mm, and 1 % of it is 24 um
TOL_POSE_M, TOL_METRIC = 1e-3, 0.01
FLOORS = {"rms_Lh_e_m": 5e-4, "max_Lh_e_m": 5e-4, "rms_phi_e_rad": 1e-3, "tv_w_cmd_radps_per_s": 5e-3}
# the defaults' tolerance, what a study needs: 3.5 mm RMS of the true position (a fifth of the
# paper path's 17 mm tracking error, and under the 6.1 mm that separates the closest two laws in
# the tables of docs/results.md, stsmc and smc_bl on the Bullet robot, so that no comparison of laws turns
# on it) and each metric within 2 % or 1 mm, 2 mrad, 0.01 rad/s per s. The cheapest setting
# within it is what the default should be (docs/bullet.md says where it stands)
TOL_STUDY_POSE_M, TOL_STUDY_METRIC = 3.5e-3, 0.02
STUDY_FLOORS = {"rms_Lh_e_m": 1e-3, "max_Lh_e_m": 1e-3, "rms_phi_e_rad": 2e-3, "tv_w_cmd_radps_per_s": 1e-2}


def one(manoeuvre, rate, iterations):
    started = time.perf_counter()
    overrides = {"physics_rate_hz": rate, "robot.bullet.solver_iterations": iterations}
    overrides.update(OVERRIDES.get(manoeuvre, {}))
    r = twistbench.run(MANOEUVRES[manoeuvre], overrides)
    wall = time.perf_counter() - started
    return manoeuvre, rate, iterations, r, wall


def compare(r, ref):
    a, b = r.log, ref.log
    n = min(len(a["t_s"]), len(b["t_s"]))
    d = np.hypot(a["x_m"][:n] - b["x_m"][:n], a["y_m"][:n] - b["y_m"][:n])
    dth = np.abs(np.angle(np.exp(1j * (a["theta_rad"][:n] - b["theta_rad"][:n]))))
    do = np.hypot(a["x_odom_m"][:n] - b["x_odom_m"][:n], a["y_odom_m"][:n] - b["y_odom_m"][:n])
    rel, within, within_study = [], True, True
    for m in METRICS:
        x, y = r.metrics[m], ref.metrics[m]
        rel.append(abs(x - y) / abs(y) if y else (0.0 if x == y else math.inf))
        within &= abs(x - y) <= max(TOL_METRIC * abs(y), FLOORS[m])
        within_study &= abs(x - y) <= max(TOL_STUDY_METRIC * abs(y), STUDY_FLOORS[m])
    return {"pose_rms": float(np.sqrt(np.mean(d ** 2))), "pose_max": float(d.max()),
            "heading_max": float(dth.max()), "odom_rms": float(np.sqrt(np.mean(do ** 2))),
            "metric_max": max(rel), "metrics_within": within,
            "metrics_within_study": within_study, "status": r.status,
            "same_status": r.status == ref.status}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "docs" / "physics_convergence.md"))
    ap.add_argument("--plot", default=str(ROOT / "docs" / "images" / "physics_convergence.png"))
    a = ap.parse_args()

    jobs = [(m, rate, its) for m in MANOEUVRES for rate in RATES for its in ITERATIONS]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for m, rate, its, r, wall in pool.map(lambda j: one(*j), jobs):
            results[m, rate, its] = (r, wall)
            print(f"{m} {rate} Hz {its} it: {r.status}, {wall:.2f} s", file=sys.stderr)

    rows = {}
    for (m, rate, its), (r, _) in results.items():
        ref = results[(m,) + FINEST][0]
        rows[m, rate, its] = compare(r, ref)
    durations = {m: results[(m,) + FINEST][0].log["t_s"][-1] for m in MANOEUVRES}
    for (m, rate, its), c in rows.items():
        c["wall_per_sim_s"] = results[m, rate, its][1] / durations[m]

    # per setting: the worst over the manoeuvres, and the mean cost
    setting_rows = []
    for rate in RATES:
        for its in ITERATIONS:
            cs = [rows[m, rate, its] for m in MANOEUVRES]
            worst_pose = max(c["pose_rms"] for c in cs)
            worst_metric = max(c["metric_max"] for c in cs)
            cost = sum(rows[m, rate, its]["wall_per_sim_s"] for m in MANOEUVRES) / len(MANOEUVRES)
            same = all(c["same_status"] for c in cs)
            within = worst_pose <= TOL_POSE_M and all(c["metrics_within"] for c in cs) and same
            study = (worst_pose <= TOL_STUDY_POSE_M and
                     all(c["metrics_within_study"] for c in cs) and same)
            setting_rows.append((rate, its, worst_pose, max(c["pose_max"] for c in cs),
                                 max(c["odom_rms"] for c in cs), worst_metric, cost, within, study))
    default_cost = next(r[6] for r in setting_rows if (r[0], r[1]) == DEFAULT)
    cheapest = min((r for r in setting_rows if r[7]), key=lambda r: r[6], default=None)
    cheapest_study = min((r for r in setting_rows if r[8]), key=lambda r: r[6], default=None)

    md = ["# Physics convergence: how fine the Bullet robot must be solved", "",
          "Written by `tools/physics_convergence.py` (`PYTHONPATH=build/python /usr/bin/python3 "
          "tools/physics_convergence.py`); the numbers are one run on this project's 2-core "
          "shared machine. Every setting of the physics rate (`physics_rate_hz`) and the solver "
          "iterations (`robot.bullet.solver_iterations`) runs the six manoeuvres below with the "
          "paper's STSMC behind the real firmware, and is compared period by period with the "
          "finest setting, 4000 Hz and 20 iterations.", "",
          "Manoeuvres: " + ", ".join(f"`{m}` (`{p.relative_to(ROOT)}`)" for m, p in MANOEUVRES.items()) + ".", "",
          f"Tolerance: {TOL_POSE_M * 1000:g} mm RMS of the true position (a twentieth of the "
          f"paper path's 17 mm tracking error) and, on each of "
          + ", ".join(f"`{m}`" for m in METRICS) + f", {TOL_METRIC:.0%} or an absolute floor "
          "below which a difference means nothing (0.5 mm, 1 mrad, 0.005 rad/s per s), on every "
          "manoeuvre, with the same status. `friction_patch` runs at friction 0.02: the bundled "
          "0.2 never limits the traction behind the firmware's ramps.", "",
          f"The defaults' tolerance, what a study needs: {TOL_STUDY_POSE_M * 1000:g} mm RMS of the "
          "true position (a fifth of the paper path's tracking error, and under the 6.1 mm that "
          "separates the closest two laws in the tables of [results.md](results.md), so that no comparison of laws "
          f"turns on it) and each metric within {TOL_STUDY_METRIC:.0%} or 1 mm, 2 mrad, 0.01 rad/s "
          "per s. The cheapest setting within it is what the default should be "
          "([bullet.md](bullet.md#convergence-how-fine-the-physics-must-be) says where the "
          "default stands).", "",
          "## Per setting: the worst manoeuvre", "",
          "| rate [Hz] | iterations | true position RMS [mm] | true position max [mm] | odometry RMS [mm] | worst relative metric difference | wall per simulated s [ms] | cost against the default | within 1 mm | within the defaults' tolerance |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for rate, its, pose, pose_max, odom, metric, cost, within, study in setting_rows:
        md.append(f"| {rate} | {its} | {pose * 1000:.3f} | {pose_max * 1000:.3f} | {odom * 1000:.3f} | "
                  f"{metric:.2%} | {cost * 1000:.2f} | {cost / default_cost:.2f} | {'yes' if within else 'no'} | "
                  f"{'yes' if study else 'no'} |")
    md += ["", f"## Per manoeuvre: the default ({DEFAULT[0]} Hz, {DEFAULT[1]} iterations) against the finest", "",
           "| manoeuvre | status | true position RMS [mm] | max [mm] | heading max [mrad] | odometry RMS [mm] | worst metric difference |",
           "|---|---|---|---|---|---|---|"]
    for m in MANOEUVRES:
        c = rows[(m,) + DEFAULT]
        md.append(f"| {m} | {c['status']} | {c['pose_rms'] * 1000:.3f} | {c['pose_max'] * 1000:.3f} | "
                  f"{c['heading_max'] * 1000:.2f} | {c['odom_rms'] * 1000:.3f} | {c['metric_max']:.2%} |")
    md += ["", "## What it says", ""]
    if cheapest is None:
        md.append("No setting but the finest keeps the tolerance on every manoeuvre.")
    else:
        md.append(f"The cheapest setting within 1 mm is {cheapest[0]} Hz with {cheapest[1]} "
                  f"iterations, at {cheapest[6] / default_cost:.2f} times the default's cost "
                  f"(worst RMS position difference {cheapest[2] * 1000:.3f} mm).")
    if cheapest_study is not None:
        md.append(f"The cheapest setting within the defaults' tolerance is {cheapest_study[0]} Hz "
                  f"with {cheapest_study[1]} iterations (worst RMS position difference "
                  f"{cheapest_study[2] * 1000:.3f} mm)"
                  + (": the default." if (cheapest_study[0], cheapest_study[1]) == DEFAULT else
                     f", at {cheapest_study[6] / default_cost:.2f} times the default's cost: the "
                     "defaults should move to it."))
    d = next(r for r in setting_rows if (r[0], r[1]) == DEFAULT)
    md.append(f"The default ({DEFAULT[0]} Hz, {DEFAULT[1]} iterations) is {'within' if d[7] else 'outside'} 1 mm "
              f"and {'within' if d[8] else 'outside'} the defaults' tolerance: worst RMS position "
              f"difference {d[2] * 1000:.3f} mm.")
    md += ["", f"![accuracy against cost](images/{pathlib.Path(a.plot).name})", ""]
    out = pathlib.Path(a.out)
    write_atomically(out, "\n".join(md))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    markers = {4: "s", 10: "o", 20: "^"}
    for its in ITERATIONS:
        pts = [(r[6] * 1000, max(r[2] * 1000, 1e-6), r[0]) for r in setting_rows if r[1] == its and (r[0], r[1]) != FINEST]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=markers[its], label=f"{its} iterations")
        for x, y, rate in pts:
            ax.annotate(f"{rate} Hz", (x, y), xytext=(4, 4), textcoords="offset points", fontsize=7)
    ax.axhline(TOL_POSE_M * 1000, color="tab:red", lw=0.8, ls="--", label="tolerance (1 mm)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per simulated second [ms] (mean over the manoeuvres)")
    ax.set_ylabel("worst RMS position difference [mm]\nfrom 4000 Hz, 20 iterations")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    plot = pathlib.Path(a.plot)
    tmp = plot.with_name("." + plot.name + ".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    tmp.replace(plot)
    print(f"wrote {out} and {plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

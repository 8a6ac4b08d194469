#!/usr/bin/python3
"""How fine must each robot's physics be? Runs the validation manoeuvres on every backend at its
physics rates (and on Bullet at 4, 10 and 20 solver iterations), compares each with the backend's
finest setting, and writes docs/physics_convergence.md and its plot.

    PYTHONPATH=build/python /usr/bin/python3 tools/physics_convergence.py [--jobs 2]
        [--backends bullet,mujoco,dynamic,kinematic]
        [--out docs/physics_convergence.md] [--plot docs/images/physics_convergence.png]

Accuracy is the difference from the finest setting, period by period: the true pose (position
and heading), the odometry's pose, and the metrics. Cost is the wall time per simulated second of
one run, on one core each (--jobs runs at a time), measured in this run: the machine is shared,
so the ratios between settings mean more than the absolute figures.
"""
import argparse
import concurrent.futures
import math
import pathlib
import sys
import time

import numpy as np

import twistbench

from physics_manoeuvres import MANOEUVRES, OVERRIDES, ROOT
from doc_output import write_atomically

# each backend's settings: physics rates, and for Bullet its solver iterations (None: the
# backend has no such setting), each rate a whole number of the firmware's 5 ms cycles (at
# 500 Hz it is 2.5 steps, which the firmware rounds to 3: a 6 ms cycle, so that row measures a
# different firmware as well as a coarser step); `extra` adds single settings between the grid's
# rates, where the cheapest within the defaults' tolerance may lie. The finest is what the others
# are compared with. MuJoCo's finest is 8 kHz: its contact stiffens with the step, and against
# 4 kHz a 2 kHz push looks closer than it is. The kinematic and dynamic robots start at the
# firmware's 200 Hz cycle.
BACKENDS = {
    "bullet": {"rates": [500, 1000, 2000, 4000], "iterations": [4, 10, 20], "extra": [(1200, 10), (1400, 10), (1600, 10)],
               "finest": (4000, 20)},
    "mujoco": {"rates": [500, 1000, 2000, 3000, 4000, 8000], "iterations": [None], "extra": [],
               "finest": (8000, None)},
    "dynamic": {"rates": [200, 500, 1000, 2000, 4000], "iterations": [None], "extra": [],
                "finest": (4000, None)},
    "kinematic": {"rates": [200, 1000, 2000, 4000], "iterations": [None], "extra": [],
                  "finest": (4000, None)},
}
NAMES = {"bullet": "Bullet", "mujoco": "MuJoCo", "dynamic": "Dynamic", "kinematic": "Kinematic"}
BULLET_ITERATIONS = 10  # robot.bullet.solver_iterations' default
METRICS = ["rms_Lh_e_m", "max_Lh_e_m", "rms_phi_e_rad", "tv_w_cmd_radps_per_s"]
# the tolerance a setting must keep against the finest one: 1 mm RMS of the true position (a
# twentieth of the paper-path tracking error, 17 mm) and, on each metric above, 1 % or an
# absolute floor below which a difference means nothing (0.5 mm, 1 mrad, 0.005 rad/s per s):
# the spin's RMS Lh_e is 2.4 mm, and 1 % of it is 24 um
TOL_POSE_M, TOL_METRIC = 1e-3, 0.01
FLOORS = {"rms_Lh_e_m": 5e-4, "max_Lh_e_m": 5e-4, "rms_phi_e_rad": 1e-3, "tv_w_cmd_radps_per_s": 5e-3}
# the defaults' tolerance, what a study needs: 3.5 mm RMS of the true position (a fifth of the
# paper path's 17 mm tracking error, and under the 5.9 mm that separates the closest two laws in
# the tables of docs/results.md, stsmc and smc_bl on the Bullet robot, so that no comparison of laws turns
# on it) and each metric within 2 % or 1 mm, 2 mrad, 0.01 rad/s per s. The cheapest setting
# within it is what the default should be (docs/bullet.md says where it stands)
TOL_STUDY_POSE_M, TOL_STUDY_METRIC = 3.5e-3, 0.02
STUDY_FLOORS = {"rms_Lh_e_m": 1e-3, "max_Lh_e_m": 1e-3, "rms_phi_e_rad": 2e-3, "tv_w_cmd_radps_per_s": 1e-2}


def settings(backend):
    b = BACKENDS[backend]
    return sorted([(rate, its) for rate in b["rates"] for its in b["iterations"]] + b["extra"])


def overrides_of(backend, manoeuvre, rate, iterations):
    o = {"robot.backend": backend}
    if rate is not None:
        o["physics_rate_hz"] = rate
    if iterations is not None:
        o["robot.bullet.solver_iterations"] = iterations
    o.update(OVERRIDES.get(manoeuvre, {}))
    return o


def default_of(backend):
    """The backend's default setting: the rate the loader gives a file that names none."""
    sc = twistbench.load_scenario(str(MANOEUVRES["spin"]), {"robot.backend": backend})
    rate = int(round(sc.physics_rate_hz))
    return rate, (BULLET_ITERATIONS if backend == "bullet" else None)


def accepted(backend, manoeuvre):
    """The manoeuvres a backend can run: the kinematic and dynamic robots take no forces and
    no terrain, and the loader refuses them."""
    try:
        twistbench.load_scenario(str(MANOEUVRES[manoeuvre]), overrides_of(backend, manoeuvre, None, None))
        return True
    except twistbench.ScenarioError:  # the loader's refusal: the backend cannot honour the manoeuvre's keys
        return False


def one(backend, manoeuvre, rate, iterations):
    started = time.perf_counter()
    r = twistbench.run(MANOEUVRES[manoeuvre], overrides_of(backend, manoeuvre, rate, iterations))
    wall = time.perf_counter() - started
    return backend, manoeuvre, rate, iterations, r, wall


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


def within_study(c):
    """One manoeuvre within the defaults' tolerance."""
    return c["pose_rms"] <= TOL_STUDY_POSE_M and c["metrics_within_study"] and c["same_status"]


def label(rate, its):
    return f"{rate} Hz" + ("" if its is None else f", {its} iterations")


def summarise(backend, manoeuvres, rows):
    """Per setting of a backend: the worst over its manoeuvres, and the mean cost."""
    out = []
    for rate, its in settings(backend):
        cs = [rows[backend, m, rate, its] for m in manoeuvres]
        worst_pose = max(c["pose_rms"] for c in cs)
        same = all(c["same_status"] for c in cs)
        out.append({
            "rate": rate, "its": its, "pose": worst_pose, "pose_max": max(c["pose_max"] for c in cs),
            "odom": max(c["odom_rms"] for c in cs), "metric": max(c["metric_max"] for c in cs),
            "cost": sum(c["wall_per_sim_s"] for c in cs) / len(cs),
            "within": worst_pose <= TOL_POSE_M and all(c["metrics_within"] for c in cs) and same,
            "study": (worst_pose <= TOL_STUDY_POSE_M and all(c["metrics_within_study"] for c in cs)
                      and same)})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--backends", default=",".join(BACKENDS),
                    help="comma-separated, of " + ", ".join(BACKENDS))
    ap.add_argument("--out", default=str(ROOT / "docs" / "physics_convergence.md"))
    ap.add_argument("--plot", default=str(ROOT / "docs" / "images" / "physics_convergence.png"))
    a = ap.parse_args()
    backends = [b for b in a.backends.split(",") if b]
    for b in backends:
        if b not in BACKENDS:
            raise SystemExit(f"--backends: no backend {b!r} (of {', '.join(BACKENDS)})")

    runs = {b: [m for m in MANOEUVRES if accepted(b, m)] for b in backends}
    defaults = {b: default_of(b) for b in backends}
    jobs = [(b, m, rate, its) for b in backends for m in runs[b] for rate, its in settings(b)]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for b, m, rate, its, r, wall in pool.map(lambda j: one(*j), jobs):
            results[b, m, rate, its] = (r, wall)
            print(f"{b} {m} {label(rate, its)}: {r.status}, {wall:.2f} s", file=sys.stderr)

    rows = {}
    for (b, m, rate, its), (r, wall) in results.items():
        ref = results[(b, m) + BACKENDS[b]["finest"]][0]
        rows[b, m, rate, its] = compare(r, ref)
        rows[b, m, rate, its]["wall_per_sim_s"] = wall / ref.log["t_s"][-1]
    per_setting = {b: summarise(b, runs[b], rows) for b in backends}

    md = ["# Physics convergence: how fine each robot must be solved", "",
          "Written by `tools/physics_convergence.py` (`PYTHONPATH=build/python /usr/bin/python3 "
          "tools/physics_convergence.py`); the numbers are one run on this project's 2-core "
          "shared machine. On each backend, every setting of the physics rate (`physics_rate_hz`), "
          "and on Bullet of the solver iterations (`robot.bullet.solver_iterations`), runs the "
          "manoeuvres below with the paper's STSMC behind the real firmware, and is compared "
          "period by period with the backend's finest setting: "
          + "; ".join(f"{NAMES[b]} {label(*BACKENDS[b]['finest'])}" for b in backends) + ".", "",
          "Manoeuvres: " + ", ".join(f"`{m}` (`{p.relative_to(ROOT)}`)" for m, p in MANOEUVRES.items())
          + ". The kinematic and dynamic robots take no forces and no terrain, so they run the first "
          "four.", "",
          f"Tolerance: {TOL_POSE_M * 1000:g} mm RMS of the true position (a twentieth of the "
          f"paper path's 17 mm tracking error) and, on each of "
          + ", ".join(f"`{m}`" for m in METRICS) + f", {TOL_METRIC:.0%} or an absolute floor "
          "below which a difference means nothing (0.5 mm, 1 mrad, 0.005 rad/s per s), on every "
          "manoeuvre, with the same status. `friction_patch` runs at friction 0.02: the bundled "
          "0.2 never limits the traction behind the firmware's ramps.", "",
          f"The defaults' tolerance, what a study needs: {TOL_STUDY_POSE_M * 1000:g} mm RMS of the "
          "true position (a fifth of the paper path's tracking error, and under the 5.9 mm that "
          "separates the closest two laws in the tables of [results.md](results.md), so that no "
          f"comparison of laws turns on it) and each metric within {TOL_STUDY_METRIC:.0%} or 1 mm, "
          "2 mrad, 0.01 rad/s per s. The cheapest setting within it is what a backend's default "
          "should be ([bullet.md](bullet.md#convergence-how-fine-the-physics-must-be) says where "
          "Bullet's stands).", "",
          "## Each backend's default", "",
          "| backend | default | worst true position RMS at the default [mm] | within the defaults' tolerance | cheapest setting within it | its cost against the default | wall per simulated s at the default [ms] |",
          "|---|---|---|---|---|---|---|"]
    verdicts = []
    for b in backends:
        d = next(r for r in per_setting[b] if (r["rate"], r["its"]) == defaults[b])
        cheapest = min((r for r in per_setting[b] if r["study"]), key=lambda r: r["cost"], default=None)
        # a setting within 5 % of the default's cost is the same cost on this machine: the default
        # stands for it
        same_cost = cheapest is not None and cheapest["cost"] >= 0.95 * d["cost"]
        if same_cost and d["study"]:
            cheapest = d
        md.append(f"| {b} | {label(*defaults[b])} | {d['pose'] * 1000:.3f} | {'yes' if d['study'] else 'no'} | "
                  + (f"{label(cheapest['rate'], cheapest['its'])} | {cheapest['cost'] / d['cost']:.2f}"
                     if cheapest else "none but the finest | -")
                  + f" | {d['cost'] * 1000:.2f} |")
        if not d["study"]:
            out = [m for m in runs[b] if not within_study(rows[(b, m) + defaults[b]])]
            by_rate = "; ".join(
                f"`{m}`: " + ", ".join(f"{rows[b, m, rate, its]['pose_rms'] * 1000:.1f} mm at {rate} Hz"
                                       for rate, its in settings(b) if (rate, its) != BACKENDS[b]["finest"])
                for m in out)
            verdicts.append(f"{NAMES[b]}'s default ({label(*defaults[b])}) is outside the defaults' "
                            f"tolerance on {', '.join(f'`{m}`' for m in out)}: worst RMS position "
                            f"difference {d['pose'] * 1000:.3f} mm. From the finest setting, by rate: "
                            f"{by_rate}.")
        elif cheapest and (cheapest["rate"], cheapest["its"]) != defaults[b] and not same_cost:
            verdicts.append(f"{NAMES[b]}'s default ({label(*defaults[b])}) is within the defaults' "
                            f"tolerance, but {label(cheapest['rate'], cheapest['its'])} is too, at "
                            f"{cheapest['cost'] / d['cost']:.2f} times its cost.")
        else:
            verdicts.append(f"{NAMES[b]}'s default ({label(*defaults[b])}) is the cheapest setting "
                            f"within the defaults' tolerance (worst RMS position difference "
                            f"{d['pose'] * 1000:.3f} mm).")
    md += ["", "## What it says", ""] + verdicts
    for b in backends:
        fin = BACKENDS[b]["finest"]
        has_its = BACKENDS[b]["iterations"] != [None]
        md += ["", f"## {NAMES[b]}: per setting, the worst manoeuvre", "",
               "| rate [Hz] | " + ("iterations | " if has_its else "")
               + "true position RMS [mm] | true position max [mm] | odometry RMS [mm] | worst relative metric difference | wall per simulated s [ms] | cost against the default | within 1 mm | within the defaults' tolerance |",
               "|---|" + ("---|" if has_its else "") + "---|---|---|---|---|---|---|---|"]
        dcost = next(r["cost"] for r in per_setting[b] if (r["rate"], r["its"]) == defaults[b])
        for r in per_setting[b]:
            md.append(f"| {r['rate']} | " + (f"{r['its']} | " if has_its else "")
                      + f"{r['pose'] * 1000:.3f} | {r['pose_max'] * 1000:.3f} | {r['odom'] * 1000:.3f} | "
                      f"{r['metric']:.2%} | {r['cost'] * 1000:.2f} | {r['cost'] / dcost:.2f} | "
                      f"{'yes' if r['within'] else 'no'} | {'yes' if r['study'] else 'no'} |")
        md += ["", f"## {NAMES[b]}: per manoeuvre, the default ({label(*defaults[b])}) against {label(*fin)}", "",
               "| manoeuvre | status | true position RMS [mm] | max [mm] | heading max [mrad] | odometry RMS [mm] | worst metric difference |",
               "|---|---|---|---|---|---|---|"]
        for m in runs[b]:
            c = rows[(b, m) + defaults[b]]
            md.append(f"| {m} | {c['status']} | {c['pose_rms'] * 1000:.3f} | {c['pose_max'] * 1000:.3f} | "
                      f"{c['heading_max'] * 1000:.2f} | {c['odom_rms'] * 1000:.3f} | {c['metric_max']:.2%} |")
    md += ["", f"![accuracy against cost](images/{pathlib.Path(a.plot).name})", ""]
    out = pathlib.Path(a.out)
    write_atomically(out, "\n".join(md))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    markers = {4: "s", 10: "o", 20: "^", None: "D"}
    for b in backends:
        for its in BACKENDS[b]["iterations"]:
            pts = [(r["cost"] * 1000, max(r["pose"] * 1000, 1e-6), r["rate"]) for r in per_setting[b]
                   if r["its"] == its and (r["rate"], r["its"]) != BACKENDS[b]["finest"]]
            name = NAMES[b] + ("" if its is None else f", {its} iterations")
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=markers[its], label=name)
            for x, y, rate in pts:
                ax.annotate(f"{rate} Hz", (x, y), xytext=(4, 4), textcoords="offset points", fontsize=7)
    ax.axhline(TOL_POSE_M * 1000, color="tab:red", lw=0.8, ls="--", label="tolerance (1 mm)")
    ax.axhline(TOL_STUDY_POSE_M * 1000, color="tab:red", lw=0.8, ls=":", label="defaults' tolerance (3.5 mm)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per simulated second [ms] (mean over the manoeuvres)")
    ax.set_ylabel("worst RMS position difference [mm]\nfrom the backend's finest setting")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    plot = pathlib.Path(a.plot)
    tmp = plot.with_name("." + plot.name + ".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    tmp.replace(plot)
    print(f"wrote {out} and {plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

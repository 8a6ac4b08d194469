#!/usr/bin/python3
"""Do Bullet and MuJoCo agree on the robot? Runs the validation manoeuvres on both engines (the
same model file, firmware, controller and disturbances), compares them period by period, and
writes the cross-engine section of docs/validation.md.

    PYTHONPATH=build/python /usr/bin/python3 tools/cross_engine.py [--jobs 2] [--check]

Each manoeuvre also runs at 4000 Hz on each engine: the difference of an engine's run at the
default rate from its own 4000 Hz run is its numerical error, so a difference between the engines well above both
is a difference in what they simulate (contact and friction models), not in how finely.
--check regenerates the section in memory and fails (exit 1) when the committed doc differs (the
runs are deterministic: the section holds no wall time).
"""
import argparse
import concurrent.futures
import math
import sys

import numpy as np

import twistbench
from doc_output import write_or_check

from physics_manoeuvres import MANOEUVRES as VALIDATION, OVERRIDES, ROOT

DOC = ROOT / "docs" / "validation.md"
BEGIN, END = "<!-- cross-engine: begin (tools/cross_engine.py) -->", "<!-- cross-engine: end -->"
# the validation manoeuvres, and the two disturbances that change the bodies (a payload, terrain)
MANOEUVRES = dict(VALIDATION, payload=ROOT / "scenarios" / "disturbances" / "payload.yaml",
                  ramp=ROOT / "scenarios" / "disturbances" / "ramp.yaml")
ENGINES = ["bullet", "mujoco"]
# both engines at one rate, so that a difference is in what they simulate: MuJoCo's default
# (Bullet's, 1600 Hz, is coarser); and at 4 kHz, where each one's numerical error is measured
RATE, FINE = 2000, 4000
METRICS = [("rms_Lh_e_m", "RMS Lh_e [mm]", 1000), ("max_Lh_e_m", "max Lh_e [mm]", 1000),
           ("rms_phi_e_rad", "RMS phi_e [mrad]", 1000), ("tv_w_cmd_radps_per_s", "TV w_cmd [rad/s per s]", 1)]
# The engines agree when their true paths are within 5 mm RMS of each other and every metric
# above within 5 % (or 1 mm, 2 mrad, 0.01 rad/s per s, below which a difference means nothing).
# 5 mm is above either engine's own numerical error at the default rate (the doc says how much
# it is), so a difference beyond it is a difference in what the engines simulate, not in how
# finely; and it is under a third of the paper path's 17 mm tracking error, the size of the
# differences between control laws that studies report
TOL_POSE_M, TOL_METRIC = 0.005, 0.05
FLOORS = {"rms_Lh_e_m": 1e-3, "max_Lh_e_m": 1e-3, "rms_phi_e_rad": 2e-3, "tv_w_cmd_radps_per_s": 0.01}


def one(manoeuvre, engine, rate):
    overrides = {"robot.backend": engine, "physics_rate_hz": rate}
    overrides.update(OVERRIDES.get(manoeuvre, {}))
    return (manoeuvre, engine, rate), twistbench.run(MANOEUVRES[manoeuvre], overrides)


def pose_difference(a, b):
    n = min(len(a.log["t_s"]), len(b.log["t_s"]))
    d = np.hypot(a.log["x_m"][:n] - b.log["x_m"][:n], a.log["y_m"][:n] - b.log["y_m"][:n])
    dth = np.abs(np.angle(np.exp(1j * (a.log["theta_rad"][:n] - b.log["theta_rad"][:n]))))
    return float(np.sqrt(np.mean(d ** 2))), float(d.max()), float(dth.max())


def odometry_drift(r):
    """The odometry's RMS distance from the true position: what the tyres' slip costs."""
    d = np.hypot(r.log["x_odom_m"] - r.log["x_m"], r.log["y_odom_m"] - r.log["y_m"])
    return float(np.sqrt(np.mean(d ** 2)))


def fmt(x, scale=1, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x * scale:.{digits}f}"


def section(results):
    numerical = max(pose_difference(results[m, e, RATE], results[m, e, FINE])[0]
                    for m in MANOEUVRES for e in ENGINES)
    md = [BEGIN, "", "## Bullet against MuJoCo", "",
          "Written by `tools/cross_engine.py` (`PYTHONPATH=build/python /usr/bin/python3 "
          "tools/cross_engine.py`; the ctest `CrossEngineIsCurrent` fails when this section is "
          "stale). Each manoeuvre runs on both engines from the same model file, with the real "
          f"firmware and the paper's STSMC on odometry, at {RATE} Hz (MuJoCo's default; Bullet's is "
          f"1600 Hz: [physics_convergence.md](physics_convergence.md)); and at {FINE} Hz "
          f"on each engine, whose difference from the {RATE} Hz run is that engine's numerical "
          "error.", "",
          f"Tolerance: the true positions within {TOL_POSE_M * 1000:g} mm RMS of each other and "
          f"each metric within {TOL_METRIC:.0%} (or 1 mm, 2 mrad, 0.01 rad/s per s), with the same "
          f"status. 5 mm is above either engine's own numerical error at {RATE} Hz (at most "
          f"{numerical * 1000:.1f} mm RMS against its {FINE} Hz run), so that a difference beyond it is in what the engines "
          "simulate, not in how finely, and under a third of the paper path's 17 mm tracking "
          "error, the size of the differences between control laws that studies report. Looser "
          "than the convergence study's 1 mm ([physics_convergence.md](physics_convergence.md)): "
          "the engines model contact differently by design (Bullet: a hard contact and a friction "
          "pyramid; MuJoCo: a stiffened soft contact and a Coulomb cone).", "",
          f"| manoeuvre | status bullet / mujoco | true position RMS diff [mm] | max [mm] | heading max [mrad] | RMS diff at {FINE} Hz [mm] | numerical error bullet / mujoco [mm RMS] | odometry drift bullet / mujoco [mm RMS] | within |",
          "|---|---|---|---|---|---|---|---|---|"]
    rows = {}
    for m in MANOEUVRES:
        b, j = results[m, "bullet", RATE], results[m, "mujoco", RATE]
        rms, mx, th = pose_difference(b, j)
        nb = pose_difference(b, results[m, "bullet", FINE])[0]
        nj = pose_difference(j, results[m, "mujoco", FINE])[0]
        fine = pose_difference(results[m, "bullet", FINE], results[m, "mujoco", FINE])[0]
        within = rms <= TOL_POSE_M and b.status == j.status
        for key, _, _ in METRICS:
            x, y = b.metrics[key], j.metrics[key]
            within &= abs(x - y) <= max(TOL_METRIC * abs(x), FLOORS[key])
        rows[m] = within
        md.append(f"| {m} | {b.status} / {j.status} | {fmt(rms, 1000)} | {fmt(mx, 1000)} | {fmt(th, 1000)} | "
                  f"{fmt(fine, 1000)} | {fmt(nb, 1000, 3)} / {fmt(nj, 1000, 3)} | {fmt(odometry_drift(b), 1000)} / "
                  f"{fmt(odometry_drift(j), 1000)} | {'yes' if within else '**no**'} |")
    md += ["", "The metrics side by side (bullet / mujoco):", "",
           "| manoeuvre | " + " | ".join(label for _, label, _ in METRICS) + " |",
           "|---|" + "---|" * len(METRICS)]
    for m in MANOEUVRES:
        b, j = results[m, "bullet", RATE], results[m, "mujoco", RATE]
        cells = []
        for key, _, scale in METRICS:
            x, y = b.metrics[key], j.metrics[key]
            rel = abs(x - y) / abs(x) if x else 0.0
            cells.append(f"{fmt(x, scale, 2 if scale > 1 else 3)} / {fmt(y, scale, 2 if scale > 1 else 3)} ({rel:.1%})")
        md.append(f"| {m} | " + " | ".join(cells) + " |")
    agree = [m for m in MANOEUVRES if rows[m]]
    differ = [m for m in MANOEUVRES if not rows[m]]
    md += ["", f"Within tolerance: {len(agree)} of {len(MANOEUVRES)} manoeuvres"
           + (f"; outside: {', '.join(differ)}." if differ else "."), "", END]
    return "\n".join(md)


def splice(doc, text):
    if BEGIN in doc and END in doc:
        return doc[:doc.index(BEGIN)] + text + doc[doc.index(END) + len(END):]
    return doc.rstrip("\n") + "\n\n" + text + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    jobs = [(m, e, rate) for m in MANOEUVRES for e in ENGINES for rate in (RATE, FINE)]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for key, r in pool.map(lambda j: one(*j), jobs):
            results[key] = r
    doc = DOC.read_text()
    new = splice(doc, section(results))
    return write_or_check({DOC: new}, a.check, "tools/cross_engine.py")


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Measures each claim of the seed paper on the ideal unicycle (the paper's simulation) and on
the Bullet robot with the real firmware (its experiment), and writes docs/paper_claims.md.

    PYTHONPATH=build/python /usr/bin/python3 tools/paper_claims.py [--out docs/paper_claims.md]
                                                                    [--check] [--jobs N]

The studies are scenarios/claims/*.yaml (initial errors, parameter errors, a push); the paper's
path itself is run once per controller and plant for the logs (chattering spectrum, commanded
against real velocities). Every number and verdict is computed here from those runs, never
written by hand; the same code and seeds give the same file, byte for byte. --check writes
nothing and exits 1 when the file on disk differs (a verdict or a number changed): ctest's
PaperClaimsAreCurrent.
"""
import argparse
import math
import pathlib
import sys
import tempfile

import numpy as np

import twistbench

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
LAWS = ["stsmc", "smc", "smc_bl", "fl"]
PLANTS = {"ideal": ("the ideal unicycle (the paper's simulation)", SCENARIOS / "paper_path_ideal.yaml"),
          "bullet": ("the Bullet robot with the real firmware (its experiment)",
                     SCENARIOS / "paper_path_bullet.yaml")}
# chattering: the sign law held for one period switches at most every Ts = 0.1 s, a square wave
# of period 2 Ts (5 Hz); the reference's own content is below 0.2 Hz (a corner takes seconds at
# 0.5 rad/s^2). Energy of w_cmd above 1 Hz is therefore the controller's switching, not the path.
HF_HZ = 1.0
# "in the vicinity of zero": an RMS formation error under a tenth of the formation distance
# Lh_d = 0.3 m, and a heading error under 0.1 rad (5.7 deg), after the 10 s transient
NEAR_LH_M, NEAR_PHI_RAD = 0.03, 0.1
V_LIMIT = 0.5  # m/s, the paper's "maximum linear speed"
# a sharp turn: the virtual robot turning faster than 0.2 rad/s
TURN_RADPS = 0.2


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "never"
    return f"{x:.{digits}f}"


def number(row, key):
    v = row.get(key)
    if v is None:
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def by_law(rows):
    out = {law: [] for law in LAWS}
    for r in rows:
        out[r["controller"]].append(r)
    return out


def median_time(rows, key):
    """The median over runs of a time that may be never (NaN): never counts as +inf."""
    values = sorted(math.inf if math.isnan(number(r, key)) else number(r, key) for r in rows)
    if not values:
        return math.nan
    n = len(values)
    mid = values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2])
    return mid


def hf_fraction(t, w):
    """Share of w's energy (about its mean) above HF_HZ, from its discrete Fourier transform."""
    w = np.asarray(w, float) - np.mean(w)
    dt = float(t[1] - t[0])
    spectrum = np.abs(np.fft.rfft(w)) ** 2
    freq = np.fft.rfftfreq(len(w), dt)
    total = spectrum[1:].sum()
    return float(spectrum[freq > HF_HZ].sum() / total) if total > 0 else 0.0


def run_studies(jobs, work):
    studies = {}
    for name in ["initial_errors_ideal", "initial_errors_bullet", "robustness_ideal",
                 "robustness_bullet"]:
        result = twistbench.batch(SCENARIOS / "claims" / f"{name}.yaml", jobs=jobs,
                                  out=work / name)
        studies[name] = by_law(result.rows)
    return studies


def run_paths():
    paths = {}
    for plant, (_, scenario) in PLANTS.items():
        for law in LAWS:
            paths[plant, law] = twistbench.run(scenario, {"controller.type": law})
    return paths


def verdict(yes, no):
    return "confirmed" if yes and not no else "refuted" if no and not yes else "depends"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "paper_claims.md"))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--jobs", type=int, default=0)
    a = ap.parse_args()

    with tempfile.TemporaryDirectory(prefix="twistbench-claims-") as tmp:
        studies = run_studies(a.jobs, pathlib.Path(tmp))
    paths = run_paths()
    md = []
    rows = []  # the summary table: claim, test, STSMC, SMC, verdict

    # 1. reaching and settling times decrease against conventional SMC
    section = ["## 1. Reaching and settling times decrease against conventional SMC", "",
               "Abstract: *\"improved performance ... in terms of a decrease in the reaching and "
               "settling times ... as compared to the conventional sliding mode controller\"*.",
               "",
               "Reaching time: the first entry of s into its band that lasts `metrics.dwell_s` "
               "(2 s); settling time: the same on e (docs/metrics.md). Median over the initial "
               "errors of `scenarios/claims/initial_errors_*.yaml` (never = infinite).", "",
               "| plant | law | runs | reaching s1 [s] | reaching s2 [s] | settling Lh_e [s] | settling phi_e [s] |",
               "|---|---|---|---|---|---|---|"]
    keys = ["reaching_time_s1_s", "reaching_time_s2_s", "settling_time_Lh_e_s", "settling_time_phi_e_s"]
    better = worse = 0
    cells = {}
    per_plant = {}
    for plant in PLANTS:
        group = studies[f"initial_errors_{plant}"]
        for law in LAWS:
            medians = [median_time(group[law], k) for k in keys]
            cells[plant, law] = medians
            section.append(f"| {plant} | {law} | {len(group[law])} | " +
                           " | ".join(fmt(m, 1) for m in medians) + " |")
        b = sum(x < y for x, y in zip(cells[plant, "stsmc"], cells[plant, "smc"]))
        w = sum(x > y for x, y in zip(cells[plant, "stsmc"], cells[plant, "smc"]))
        per_plant[plant] = verdict(b == 4, w == 4)
        better += b
        worse += w
    v1 = verdict(better == 8, worse == 8)
    if v1 == "depends":
        v1 = "depends on the plant: " + ", ".join(f"{per_plant[p]} on {p}" for p in PLANTS)
    section += ["", f"STSMC's median is shorter than SMC's in {better} of the 8 (plant, time) "
                f"pairs and longer in {worse}: **{v1}**."]
    md += section + [""]
    rows.append(("reaching and settling times decrease against SMC",
                 "`initial_errors_{ideal,bullet}`, median times",
                 f"{better} of 8 shorter", f"{worse} of 8 shorter", v1))

    # 2. chattering is eliminated
    section = ["## 2. Chattering is eliminated", "",
               "Conclusion: *\"the super-twisting control algorithm proved to be able to eliminate "
               "the chattering problem\"*.", "",
               f"On the paper's path: the total variation of w_cmd per second (and its median over "
               f"the initial errors of `initial_errors_*`), the sign changes of "
               f"s per second, and the share of w_cmd's energy above {HF_HZ:g} Hz (the sign law "
               f"held for a period switches at up to 5 Hz; the path's own content is below "
               f"0.2 Hz).", "",
               "| plant | law | TV of w_cmd [rad/s per s] | median over the initial errors | sign changes s1, s2 [1/s] | energy above 1 Hz |",
               "|---|---|---|---|---|---|"]
    ratio_ok = True
    tv = {}
    for plant in PLANTS:
        for law in LAWS:
            r = paths[plant, law]
            m = r.metrics
            hf = hf_fraction(r.log["t_s"], r.log["w_cmd_radps"])
            med = float(np.median([number(x, "tv_w_cmd_radps_per_s") for x in studies[f"initial_errors_{plant}"][law]]))
            tv[plant, law] = (m["tv_w_cmd_radps_per_s"], hf, med)
            section.append(f"| {plant} | {law} | {fmt(m['tv_w_cmd_radps_per_s'])} | {fmt(med)} | "
                           f"{fmt(m['sign_changes_s1_per_s'], 2)}, {fmt(m['sign_changes_s2_per_s'], 2)} | "
                           f"{100 * hf:.2f} % |")
        s, c = tv[plant, "stsmc"], tv[plant, "smc"]
        ratio_ok &= bool(s[0] <= 0.5 * c[0] and s[1] <= 0.5 * c[1] and s[2] <= 0.5 * c[2])
    # eliminated: no more high-frequency energy than fl, a law without a switching term, has on
    # the same path (the corners' own share), within a quarter
    eliminated = all(tv[p, "stsmc"][1] <= 1.25 * tv[p, "fl"][1] for p in PLANTS)
    v2 = "confirmed" if ratio_ok and eliminated else "depends" if ratio_ok else "refuted"
    section += ["", "Reduced when STSMC's TV (on the path and over the initial errors) and "
                "high-frequency share are at most half of SMC's "
                f"on both plants ({'yes' if ratio_ok else 'no'}); eliminated when STSMC's share "
                f"above {HF_HZ:g} Hz is no more than 1.25 times fl's, a law with no switching "
                f"term, on both ({'yes' if eliminated else 'no'}): "
                f"**{v2}**" + ("" if v2 == "confirmed" else
                               " (reduced, not eliminated)" if ratio_ok else "") + "."]
    md += section + [""]
    rows.append(("chattering is eliminated", "paper's path, TV and energy above 1 Hz of w_cmd",
                 ", ".join(f"{p} {fmt(tv[p, 'stsmc'][0])} / {100 * tv[p, 'stsmc'][1]:.1f} %" for p in PLANTS),
                 ", ".join(f"{p} {fmt(tv[p, 'smc'][0])} / {100 * tv[p, 'smc'][1]:.1f} %" for p in PLANTS), v2))

    # 3. robustness to parameter uncertainties and external disturbances
    section = ["## 3. Robustness to parameter uncertainties and external disturbances", "",
               "Abstract: *\"robustness to disturbances as compared to the conventional sliding "
               "mode controller\"*.", "",
               "Monte-Carlo: `robustness_ideal` (wheel radius +-3 %, track +-5 %) and "
               "`robustness_bullet` (wheel radius +-2 %, mass -10 .. +30 %, a push of 0 .. 100 N "
               "for 0.2 s): the share of runs that end ok, and percentiles of the RMS formation "
               "error over them.", "",
               "| plant | law | runs | ok | RMS Lh_e median [m] | p95 [m] | max [m] |",
               "|---|---|---|---|---|---|---|"]
    wins = losses = 0
    summary = {}
    for plant in PLANTS:
        group = studies[f"robustness_{plant}"]
        for law in LAWS:
            runs = group[law]
            ok = [r for r in runs if r["status"] == "ok"]
            e = np.array([number(r, "rms_Lh_e_m") for r in ok])
            p50, p95, mx = (np.percentile(e, 50), np.percentile(e, 95), e.max()) if len(e) else (math.nan,) * 3
            summary[plant, law] = (len(ok) / len(runs), p95)
            section.append(f"| {plant} | {law} | {len(runs)} | {len(ok)} | {fmt(p50, 4)} | "
                           f"{fmt(p95, 4)} | {fmt(mx, 4)} |")
        s, c = summary[plant, "stsmc"], summary[plant, "smc"]
        wins += int(s[0] >= c[0]) + int(s[1] <= c[1])  # int: numpy's bools add as "or"
        losses += int(s[0] < c[0]) + int(s[1] > c[1])
    v3 = verdict(losses == 0, wins == 0)
    section += ["", f"STSMC at least as good as SMC (share ok, p95 of the RMS error) in {wins} of "
                f"4 comparisons, worse in {losses}: **{v3}**."]
    md += section + [""]
    rows.append(("robust to parameter uncertainties and disturbances",
                 "`robustness_{ideal,bullet}`, share ok and p95 RMS Lh_e",
                 ", ".join(f"{p} {100 * summary[p, 'stsmc'][0]:.0f} % / {fmt(summary[p, 'stsmc'][1], 4)} m" for p in PLANTS),
                 ", ".join(f"{p} {100 * summary[p, 'smc'][0]:.0f} % / {fmt(summary[p, 'smc'][1], 4)} m" for p in PLANTS), v3))

    # 4. tracking errors in the vicinity of zero on a path with sharp turns
    section = ["## 4. Tracking errors in the vicinity of zero on a path with sharp turns", "",
               "Conclusion: *\"reducing the tracking errors which are situated in the vicinity of "
               "zero\"* (for the simulation).", "",
               f"RMS after the 10 s transient on the paper's path from the bundled start, and the "
               f"worst over the initial errors of `initial_errors_*`; near zero: RMS Lh_e under "
               f"{NEAR_LH_M} m (a tenth of Lh_d) and RMS phi_e under {NEAR_PHI_RAD} rad in every "
               f"one of those runs, each ending ok.", "",
               "| plant | law | RMS Lh_e [m] | max Lh_e [m] | RMS phi_e [rad] | RMS Lh_e, worst initial error [m] | RMS phi_e, worst initial error [rad] | near zero |",
               "|---|---|---|---|---|---|---|---|"]
    near = {}
    for plant in PLANTS:
        for law in LAWS:
            m = paths[plant, law].metrics
            runs = studies[f"initial_errors_{plant}"][law]
            worst_lh = float(np.nanmax([number(x, "rms_Lh_e_m") for x in runs]))
            worst_phi = float(np.nanmax([number(x, "rms_phi_e_rad") for x in runs]))
            near[plant, law] = bool(m["rms_Lh_e_m"] < NEAR_LH_M and m["rms_phi_e_rad"] < NEAR_PHI_RAD and
                                    worst_lh < NEAR_LH_M and worst_phi < NEAR_PHI_RAD and
                                    all(x["status"] == "ok" for x in runs))
            section.append(f"| {plant} | {law} | {fmt(m['rms_Lh_e_m'], 4)} | {fmt(m['max_Lh_e_m'], 4)} | "
                           f"{fmt(m['rms_phi_e_rad'], 4)} | {fmt(worst_lh, 4)} | {fmt(worst_phi, 4)} | "
                           f"{'yes' if near[plant, law] else 'no'} |")
    v4 = verdict(all(near[p, "stsmc"] for p in PLANTS), not any(near[p, "stsmc"] for p in PLANTS))
    if v4 == "depends":
        v4 = "depends on the plant: " + ", ".join(
            f"{'confirmed' if near[p, 'stsmc'] else 'refuted'} on {p}" for p in PLANTS)
    section += ["", f"STSMC near zero on the ideal unicycle: {'yes' if near['ideal', 'stsmc'] else 'no'}; "
                f"on the Bullet robot: {'yes' if near['bullet', 'stsmc'] else 'no'}: **{v4}**."]
    md += section + [""]
    rows.append(("tracking errors near zero on sharp turns", "paper's path, RMS after 10 s",
                 ", ".join(f"{p} {fmt(paths[p, 'stsmc'].metrics['rms_Lh_e_m'], 4)} m" for p in PLANTS),
                 ", ".join(f"{p} {fmt(paths[p, 'smc'].metrics['rms_Lh_e_m'], 4)} m" for p in PLANTS), v4))

    # 5. 0.5 m/s is never exceeded
    section = ["## 5. The maximum linear speed of 0.5 m/s is not exceeded", "",
               "Conclusion: *\"The maximum linear speed equal to 0.5 m/s is not exceeded either "
               "in simulation or in real time implementation\"*.", "",
               "Peaks over the whole run, every initial error of `initial_errors_*` and the "
               "paper's path: the commanded speed v_cmd and the robot's speed v_robot.", "",
               "| plant | law | peak v_cmd [m/s] | peak v_robot [m/s] | runs above 0.5 m/s |",
               "|---|---|---|---|---|"]
    never = {}

    def peak_cmd_of(plant, law):
        """The peak v_cmd over every initial error and the paper's path."""
        return float(np.nanmax([number(r, "peak_v_cmd_mps") for r in studies[f"initial_errors_{plant}"][law]] +
                               [paths[plant, law].metrics["peak_v_cmd_mps"]]))

    for plant in PLANTS:
        for law in LAWS:
            logs = [paths[plant, law].log]
            peak_cmd = peak_cmd_of(plant, law)
            peak_robot = max(float(np.max(np.abs(l["v_robot_mps"]))) for l in logs)
            above = sum(number(r, "peak_v_cmd_mps") > V_LIMIT + 1e-9
                        for r in studies[f"initial_errors_{plant}"][law])
            above += paths[plant, law].metrics["peak_v_cmd_mps"] > V_LIMIT + 1e-9
            never[plant, law] = above == 0
            section.append(f"| {plant} | {law} | {fmt(peak_cmd)} | {fmt(peak_robot)} | {above} of "
                           f"{len(studies[f'initial_errors_{plant}'][law]) + 1} |")
    v5 = verdict(all(never[p, "stsmc"] for p in PLANTS), not any(never[p, "stsmc"] for p in PLANTS))
    section += ["", "v_robot is from the paper's path run (the studies keep metrics, not logs). "
                f"STSMC's command stays at or under 0.5 m/s in every run: **{v5}**. The reaching "
                "phase from an initial error asks for more; the firmware then caps the command "
                "at its TransVelMax (docs/bullet.md)."]
    md += section + [""]
    rows.append(("0.5 m/s is never exceeded", "peak v_cmd over every run",
                 ", ".join(f"{p} {fmt(peak_cmd_of(p, 'stsmc'))} m/s" for p in PLANTS),
                 ", ".join(f"{p} {fmt(peak_cmd_of(p, 'smc'))} m/s" for p in PLANTS), v5))

    # 6. finite-time convergence of s and its derivative
    import re
    gains = re.search(r"^  k: \[([^\]]*)\]", twistbench.load_scenario(PLANTS["ideal"][1]).effective_yaml, re.M)
    k = [float(x) for x in gains.group(1).split(",")]
    cond = (abs(k[1] ** 2 - 2 * k[3]) < 1e-12, abs(4 * k[0] ** 2 - 2.5 * k[2]) < 1e-12)
    section = ["## 6. Finite-time convergence of s", "",
               "Introduction: *\"super-twisting sliding mode control allows finite time convergence "
               "of the sliding variable as well as its derivative to zero\"*.", "",
               "The share of the initial errors from which s1 and s2 enter their bands and stay "
               "(the reaching time exists), and the slowest of those times.", "",
               "| plant | law | runs | s1 reaches | s2 reaches | slowest s1 [s] | slowest s2 [s] |",
               "|---|---|---|---|---|---|---|"]
    share = {}
    for plant in PLANTS:
        group = studies[f"initial_errors_{plant}"]
        for law in LAWS:
            runs = group[law]
            t1 = [number(r, "reaching_time_s1_s") for r in runs]
            t2 = [number(r, "reaching_time_s2_s") for r in runs]
            n1 = sum(not math.isnan(x) for x in t1)
            n2 = sum(not math.isnan(x) for x in t2)
            share[plant, law] = (n1 + n2) / (2 * len(runs))
            slow = lambda ts: max((x for x in ts if not math.isnan(x)), default=math.nan)
            section.append(f"| {plant} | {law} | {len(runs)} | {n1} | {n2} | {fmt(slow(t1), 1)} | {fmt(slow(t2), 1)} |")
    v6 = verdict(all(share[p, "stsmc"] == 1.0 for p in PLANTS), all(share[p, "stsmc"] < 0.5 for p in PLANTS))
    section += ["", f"The paper's Lyapunov conditions (eq. 17, k2^2 = 2 k4 and 4 k1^2 = 5/2 k3) hold "
                f"for its gains ({'yes' if all(cond) else 'no'}, checked here), but the paper gives "
                "no bound on the convergence time, so there is no bound to compare the measured "
                f"times with. STSMC's s reaches its band and stays from every initial error: **{v6}**."]
    md += section + [""]
    rows.append(("finite-time convergence of s", "`initial_errors_*`, the reaching time exists",
                 ", ".join(f"{p} {100 * share[p, 'stsmc']:.0f} %" for p in PLANTS),
                 ", ".join(f"{p} {100 * share[p, 'smc']:.0f} %" for p in PLANTS), v6))

    # 7. commanded against real velocities at sharp turns grow with the robot's dynamics
    section = ["## 7. Commanded and real velocities differ more on the real robot, at sharp turns", "",
               "Conclusion: *\"The differences between the linear and angular velocities are "
               "greater in case of the real time robot control. These differences are due to the "
               "robot dynamics (inertia and friction) when executing a sharp turn.\"*", "",
               f"RMS of v_cmd - v_robot and w_cmd - w_robot on the paper's path, each period's "
               f"command against the robot's velocity at the end of that period (on the ideal "
               f"unicycle they are equal), after the 10 s transient on the straights and in the "
               f"sharp turns (the virtual robot turning faster than {TURN_RADPS} rad/s), and in "
               f"the first 10 s.", "",
               "| plant | law | v: straights [m/s] | v: turns [m/s] | w: straights [rad/s] | w: turns [rad/s] | v: first 10 s [m/s] |",
               "|---|---|---|---|---|---|---|"]
    diff = {}
    for plant in PLANTS:
        for law in LAWS:
            log = paths[plant, law].log
            # a period's command against the velocity the robot has at the end of that period
            # (log.csv's v_robot is the one before the period's command); after the transient
            after = log["t_s"][:-1] >= 10.0
            turn = after & (np.abs(log["wd_radps"][:-1]) > TURN_RADPS)
            straight = after & ~turn
            dv = log["v_cmd_mps"][:-1] - log["v_robot_mps"][1:]
            dw = log["w_cmd_radps"][:-1] - log["w_robot_radps"][1:]
            rms = lambda x: float(np.sqrt(np.mean(x ** 2))) if len(x) else math.nan
            diff[plant, law] = (rms(dv[straight]), rms(dv[turn]), rms(dw[straight]), rms(dw[turn]),
                                rms(dv[~after]))
            section.append(f"| {plant} | {law} | " + " | ".join(fmt(x, 4) for x in diff[plant, law]) + " |")
    d = diff["bullet", "stsmc"]
    greater = d[1] > diff["ideal", "stsmc"][1] and d[3] > diff["ideal", "stsmc"][3]
    at_turns = d[1] > d[0] and d[3] > d[2]
    per_channel = ", ".join(f"{name} {'more' if d[turns] > d[straights] else 'not more'} in the turns"
                            for name, straights, turns in (("v", 0, 1), ("w", 2, 3)))
    v7 = ("confirmed" if greater and at_turns else "refuted" if not greater else
          f"depends: greater on the real robot; {per_channel} than on the straights")
    section += ["", f"With STSMC the differences in the turns are larger on the Bullet robot than on "
                f"the ideal unicycle ({'yes' if greater else 'no'}), and on the Bullet robot larger in "
                f"the turns than on the straights ({'yes' if at_turns else 'no'}): **{v7}**. The "
                f"largest differences are in the first 10 s (v: {fmt(d[4], 4)} m/s), where the "
                f"reaching phase asks for more than the firmware's caps and ramps pass."]
    md += section + [""]
    rows.append(("velocity differences grow with the dynamics at sharp turns",
                 "paper's path, RMS of command - robot in turns",
                 f"w: ideal {fmt(diff['ideal', 'stsmc'][3], 4)}, bullet {fmt(diff['bullet', 'stsmc'][3], 4)} rad/s",
                 f"w: ideal {fmt(diff['ideal', 'smc'][3], 4)}, bullet {fmt(diff['bullet', 'smc'][3], 4)} rad/s", v7))

    head = ["# The paper's claims, measured", "",
            "Generated by `tools/paper_claims.py` (`PYTHONPATH=build/python /usr/bin/python3 "
            "tools/paper_claims.py`); do not edit: ctest `PaperClaimsAreCurrent` regenerates it "
            "and fails when any number or verdict differs. Each claim is tested on "
            + " and on ".join(f"{desc} (`{path.relative_to(ROOT)}`)" for desc, path in PLANTS.values())
            + ", from several initial errors and Monte-Carlo draws (`scenarios/claims/`), with the "
            "paper's gains. smc_bl (SMC with a boundary layer) and fl (feedback linearisation) "
            "are references.", "",
            "| claim | test | STSMC | SMC | verdict |", "|---|---|---|---|---|"]
    head += [f"| {c} | {t} | {s} | {m} | **{v}** |" for c, t, s, m, v in rows]
    text = "\n".join(head + [""] + md).rstrip("\n") + "\n"
    out = pathlib.Path(a.out)
    if a.check:
        current = out.read_text() if out.exists() else ""
        if current != text:
            import difflib
            sys.stdout.writelines(difflib.unified_diff(current.splitlines(True), text.splitlines(True),
                                                       str(out), "regenerated"))
            print(f"{out} is not what tools/paper_claims.py measures now: regenerate it")
            return 1
        print(f"{out} is current ({len(rows)} claims)")
        return 0
    tmp = out.with_suffix(".md.tmp")
    tmp.write_text(text)
    tmp.replace(out)
    print(f"wrote {out}: " + "; ".join(f"{c}: {v}" for c, _, _, _, v in rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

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
import concurrent.futures
import math
import pathlib
import sys
import tempfile

import numpy as np

import twistbench
from doc_output import write_or_check

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
LAWS = ["stsmc", "smc", "smc_bl", "fl"]
PLANTS = {"ideal": ("the ideal unicycle (the paper's simulation)", SCENARIOS / "paper_path_ideal.yaml"),
          "bullet": ("the Bullet robot with the real firmware (its experiment)",
                     SCENARIOS / "paper_path_bullet.yaml")}
# claim 7 also asks the unicycle behind the same firmware (what MobileSim, the paper's
# simulator, is): the firmware's ramps are not the robot's dynamics
PLANTS_7 = {"ideal": PLANTS["ideal"],
            "kinematic": ("the unicycle behind the real firmware (MobileSim's kind)",
                          SCENARIOS / "paper_path.yaml"),
            "bullet": PLANTS["bullet"]}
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
# the paths of scenarios/claims/paths_*.yaml
FAMILIES = ["turns", "lane_change", "figure_eight"]
PATH_SEEDS = [1, 2, 3, 4]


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
    out["rows"] = rows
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
                 "robustness_bullet", "paths_kinematic", "paths_bullet",
                 "robustness_paths_kinematic", "robustness_paths_bullet",
                 "initial_errors_dynamic", "robustness_dynamic"]:
        result = twistbench.batch(SCENARIOS / "claims" / f"{name}.yaml", jobs=jobs,
                                  out=work / name)
        studies[name] = by_law(result.rows)
    return studies


def run_all(jobs):
    """The runs whose logs a claim reads: each law on the paper's path on every plant of claim 7,
    and STSMC on the 12 paths of scenarios/claims/paths_*.yaml, kinematic and Bullet. Each run
    is deterministic; the threads only change the order they finish in."""
    work = {(plant, law): (scenario, {"controller.type": law})
            for plant, (_, scenario) in PLANTS_7.items() for law in LAWS}
    for robot in ["kinematic", "bullet"]:
        for family in FAMILIES:
            for seed in PATH_SEEDS:
                work["path", robot, family, seed] = (
                    SCENARIOS / "path_family.yaml",
                    {"reference.path_family.family": family, "reference.path_family.path_seed": seed,
                     "reference.path_family.legs": 6, "robot.backend": robot})
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs or 2)) as pool:
        futures = {k: pool.submit(twistbench.run, scenario, overrides)
                   for k, (scenario, overrides) in work.items()}
        return {k: f.result() for k, f in futures.items()}


def velocity_differences(log):
    """RMS of command - robot velocity: v on the straights and in the turns after the transient,
    w on the same, and v in the first 10 s. A period's command is set against the velocity the
    robot has at the end of that period (log.csv's v_robot is the one before the command)."""
    after = log["t_s"][:-1] >= 10.0
    turn = after & (np.abs(log["wd_radps"][:-1]) > TURN_RADPS)
    straight = after & ~turn
    dv = log["v_cmd_mps"][:-1] - log["v_robot_mps"][1:]
    dw = log["w_cmd_radps"][:-1] - log["w_robot_radps"][1:]
    rms = lambda x: float(np.sqrt(np.mean(x ** 2))) if len(x) else math.nan
    return rms(dv[straight]), rms(dv[turn]), rms(dw[straight]), rms(dw[turn]), rms(dv[~after])


def verdict(yes, no):
    return "confirmed" if yes and not no else "refuted" if no and not yes else "depends"


LEVEL = 0.95  # every interval's two-sided level


def paired(group, a, b, key, seed):
    """A against B over the draws of one study (the same sample: the same seed and plant), as
    the study's summary compares them: the dict of twistbench.compare_paired."""
    ra = {r["sample"]: r for r in group[a]}
    rb = {r["sample"]: r for r in group[b]}
    samples = sorted(set(ra) & set(rb))
    return twistbench.compare_paired([number(ra[k], key) for k in samples],
                                     [number(rb[k], key) for k in samples],
                                     a_ok=[ra[k]["status"] == "ok" for k in samples],
                                     b_ok=[rb[k]["status"] == "ok" for k in samples],
                                     level=LEVEL, seed=seed)


def interval(i, digits=4):
    return f"{i['estimate']:.{digits}f} [{i['lo']:.{digits}f}, {i['hi']:.{digits}f}]"


def p_verdict(c):
    """From P(A better)'s interval: better above one half, worse below, else inconclusive (a
    time never reached ranks below every time reached, so this works where means cannot)."""
    i = c["p_better"]
    if c["draws"] >= 6 and i["lo"] > 0.5:
        return "better"
    if c["draws"] >= 6 and i["hi"] < 0.5:
        return "worse"
    return "inconclusive"


def settle(c):
    n = c["pairs_to_settle"]
    return f"; about {n} draws would settle it" if c["verdict"] == "inconclusive" and n > 0 else ""


def tally(verdicts):
    """A claim over several paired comparisons: confirmed when every one is better, refuted when
    every one is worse, inconclusive when none is decided, depends otherwise."""
    n = len(verdicts)
    b, w = verdicts.count("better"), verdicts.count("worse")
    if b == n:
        return "confirmed"
    if w == n:
        return "refuted"
    if b == 0 and w == 0:
        return "inconclusive"
    return "depends"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "paper_claims.md"))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--jobs", type=int, default=0)
    a = ap.parse_args()

    with tempfile.TemporaryDirectory(prefix="twistbench-claims-") as tmp:
        studies = run_studies(a.jobs, pathlib.Path(tmp))
    paths = run_all(a.jobs)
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
    cells = {}
    for plant in PLANTS:
        group = studies[f"initial_errors_{plant}"]
        for law in LAWS:
            medians = [median_time(group[law], k) for k in keys]
            cells[plant, law] = medians
            section.append(f"| {plant} | {law} | {len(group[law])} | " +
                           " | ".join(fmt(m, 1) for m in medians) + " |")
    section += ["", f"STSMC against SMC, paired by initial error: P(STSMC's time is shorter), a time "
                f"never reached counting as longer than any reached, with its {100 * LEVEL:g} % "
                "BCa interval; shorter when the interval lies above one half, longer when below, "
                "inconclusive otherwise.", "",
                "| plant | time | draws | P(STSMC shorter) | mean STSMC - SMC [s] (pairs where both reach) | verdict |",
                "|---|---|---|---|---|---|"]
    v1s = []
    for plant in PLANTS:
        group = studies[f"initial_errors_{plant}"]
        for i, k in enumerate(keys):
            c = paired(group, "stsmc", "smc", k, seed=100 + i)
            v = p_verdict(c)
            v1s.append(v)
            mean = interval(c["mean_diff"], 1) if c["pairs"] >= 2 else f"{c['pairs']} pairs"
            word = {"better": "shorter", "worse": "longer"}.get(v, "inconclusive")
            section.append(f"| {plant} | {k} | {c['draws']} | {interval(c['p_better'], 2)} | "
                           f"{mean} | {word} |")
    v1 = tally(v1s)
    section += ["", f"STSMC shorter in {v1s.count('better')} of the 8 (plant, time) pairs, longer in "
                f"{v1s.count('worse')}, inconclusive in {v1s.count('inconclusive')}: **{v1}**."]
    md += section + [""]
    rows.append(("reaching and settling times decrease against SMC",
                 "`initial_errors_{ideal,bullet}`, P(shorter) paired by initial error",
                 f"shorter in {v1s.count('better')} of 8", f"shorter in {v1s.count('worse')} of 8",
                 f"{v1} ({v1s.count('inconclusive')} of 8 inconclusive)"))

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
    # over the initial errors, paired: reduced against SMC; eliminated when STSMC's TV is within a
    # quarter of fl's, a law with no switching term (an equivalence margin on the interval)
    section += ["", f"The TV of w_cmd over the initial errors, paired by initial error, with "
                f"{100 * LEVEL:g} % BCa intervals: against SMC (reduced when the interval of the "
                "mean difference lies below zero), and against fl (eliminated when the interval "
                "lies within a quarter of fl's mean TV on either side: an equivalence margin).", "",
                "| plant | pairs | mean STSMC - SMC [rad/s per s] | verdict | mean STSMC - fl | margin | within |",
                "|---|---|---|---|---|---|---|"]
    reduced = eliminated = True
    for plant in PLANTS:
        group = studies[f"initial_errors_{plant}"]
        c = paired(group, "stsmc", "smc", "tv_w_cmd_radps_per_s", seed=200)
        f = paired(group, "stsmc", "fl", "tv_w_cmd_radps_per_s", seed=201)
        margin = 0.25 * f["b_mean"]
        within = bool(f["pairs"] >= 6 and -margin <= f["mean_diff"]["lo"] and f["mean_diff"]["hi"] <= margin)
        reduced &= c["verdict"] == "better" and ratio_ok
        eliminated &= within
        section.append(f"| {plant} | {c['pairs']} | {interval(c['mean_diff'])} | {c['verdict']}{settle(c)} | "
                       f"{interval(f['mean_diff'])} | +-{margin:.4f} | {'yes' if within else 'no'} |")
    v2 = "confirmed" if reduced and eliminated else "depends" if reduced else "refuted"
    section += ["", "Reduced when STSMC's TV on the path and high-frequency share are at most half "
                f"of SMC's on both plants ({'yes' if ratio_ok else 'no'}) and the paired interval "
                f"says lower on both ({'yes' if reduced else 'no'}); eliminated when STSMC's TV "
                f"is within the margin of fl's on both ({'yes' if eliminated else 'no'}): "
                f"**{v2}**" + ("" if v2 == "confirmed" else
                               " (reduced, not eliminated)" if reduced else "") + "."]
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
    section += ["", f"STSMC against SMC paired by draw (the same plant error and push), "
                f"{100 * LEVEL:g} % BCa intervals of the RMS Lh_e difference over the runs both "
                "ended ok; a run not ok counts against its law in P(STSMC better).", "",
                "| plant | draws | not ok: STSMC, SMC | mean STSMC - SMC [m] | median [m] | P(STSMC better) | d_z | verdict |",
                "|---|---|---|---|---|---|---|---|"]
    v3s = []
    robust = {}
    for plant in PLANTS:
        c = paired(studies[f"robustness_{plant}"], "stsmc", "smc", "rms_Lh_e_m", seed=300)
        robust[plant] = c
        # where a run is not ok, the study's verdict is already P(better)'s (docs/study.md)
        v = c["verdict"]
        v3s.append(v)
        section.append(f"| {plant} | {c['draws']} | {c['a_not_ok']}, {c['b_not_ok']} | "
                       f"{interval(c['mean_diff'])} | {interval(c['median_diff'])} | "
                       f"{interval(c['p_better'], 2)} | {c['effect_size']:.2f} | {v}{settle(c)} |")
    v3 = tally(v3s)
    section += ["", "Where a run did not end ok, the verdict is P(STSMC better)'s: its interval "
                "above one half is better, below is worse (a run not ok ranks below every ok one).",
                "", f"STSMC better than SMC on {v3s.count('better')} of 2 plants, worse on "
                f"{v3s.count('worse')}, inconclusive on {v3s.count('inconclusive')}: **{v3}**."]
    md += section + [""]
    rows.append(("robust to parameter uncertainties and disturbances",
                 "`robustness_{ideal,bullet}`, RMS Lh_e paired by draw: mean STSMC - SMC",
                 ", ".join(f"{p} {interval(robust[p]['mean_diff'])} m" for p in PLANTS),
                 ", ".join(f"{p}: {robust[p]['draws']} draws, {robust[p]['b_not_ok']} not ok (STSMC {robust[p]['a_not_ok']})" for p in PLANTS), v3))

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
    n_runs = {p: len(studies[f"initial_errors_{p}"]["stsmc"]) + 1 for p in PLANTS}
    n_above = {p: sum(number(r, "peak_v_cmd_mps") > V_LIMIT + 1e-9
                      for r in studies[f"initial_errors_{p}"]["stsmc"]) +
                  int(paths[p, "stsmc"].metrics["peak_v_cmd_mps"] > V_LIMIT + 1e-9) for p in PLANTS}
    section += ["", "v_robot is from the paper's path run (the studies keep metrics, not logs). "
                "STSMC's command exceeds 0.5 m/s in " +
                ", ".join(f"{n_above[p]} of {n_runs[p]} runs on {p}" for p in PLANTS) +
                f": **{v5}**." + (" The peaks come from the reaching phase from an initial error; "
                                  "the firmware caps the command at its TransVelMax "
                                  "(docs/bullet.md)." if v5 != "confirmed" else "")]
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
    # entering a band and staying there does not tell finite-time from exponential convergence
    # (smc_bl, linear inside its layer, passes too). What does: with a sampled controller the
    # steady band of s shrinks like Ts^2 for a second-order (super-twisting) sliding mode and
    # like Ts for a first-order one (Levant's accuracy of discrete sliding modes). Measured on a
    # straight line after a turn (step_turn.yaml, ideal unicycle, no firmware so the plant adds
    # no lag of its own), max |s| over the last 50 s of 200, at Ts and Ts / 2 and Ts / 4.
    order_runs = {}
    periods = [0.1, 0.05, 0.025]
    for law in ["stsmc", "smc", "smc_bl"]:
        bands = []
        for ts in periods:
            r = twistbench.run(SCENARIOS / "step_turn.yaml",
                               {"controller.type": law, "controller.period_s": ts,
                                "robot.firmware": "ideal", "duration_s": 200,
                                "metrics.transient_s": 10})
            t = np.asarray(r.log["t_s"])
            last = t >= 150.0
            bands.append([float(np.max(np.abs(np.asarray(r.log[c])[last]))) for c in ("s1", "s2")])
        b = np.array(bands)
        order = np.log2(b[:-1] / b[1:])  # per halving, per channel
        overall = np.log2(b[0] / b[-1]) / (len(periods) - 1)  # over the whole range, per channel
        order_runs[law] = (b, order, overall)
    section += ["", "Reaching a band does not tell finite-time from exponential convergence: smc_bl, "
                "linear inside its boundary layer, reaches too. The accuracy order does. With a "
                "sampled controller the steady band of s shrinks like Ts^2 for a second-order "
                "(super-twisting) sliding mode and like Ts for a first-order one. Measured: max |s| "
                "over t in [150, 200] s on `scenarios/step_turn.yaml` (a turn, then a straight line), "
                "ideal unicycle without firmware, at controller.period_s = 0.1, 0.05 and 0.025 s; "
                "the order is log2 of the band's ratio per halving of Ts. One of its runs: "
                "`build/tools/twistbench run scenarios/step_turn.yaml --set controller.type=stsmc "
                "--set controller.period_s=0.05 --set robot.firmware=ideal --set duration_s=200 "
                "--set metrics.transient_s=10`, then max |s1|, |s2| over t >= 150 s of its "
                "log.csv.", "",
                "| law | max \\|s1\\| at 0.1 / 0.05 / 0.025 s | max \\|s2\\| | order of s1: per halving, overall | order of s2 |",
                "|---|---|---|---|---|"]
    floorless = []
    for law, (b, order, overall) in order_runs.items():
        if np.max(b) < 1e-9:
            # no floor to measure: s goes to zero, to rounding, exponentially
            floorless.append(law)
            orders = ["none: s decays to rounding"] * 2
        else:
            orders = [", ".join(f"{x:.2f}" for x in order[:, c]) + f"; {overall[c]:.2f}" for c in (0, 1)]
        section.append(f"| {law} | " + " / ".join(f"{x:.3g}" for x in b[:, 0]) + " | " +
                       " / ".join(f"{x:.3g}" for x in b[:, 1]) + f" | {orders[0]} | {orders[1]} |")
    st_order = float(np.min(order_runs["stsmc"][2]))
    smc_order = float(np.max(order_runs["smc"][2]))
    second = st_order >= 1.5  # nearer second order than first over the range, on both channels
    v6 = verdict(all(share[p, "stsmc"] == 1.0 for p in PLANTS) and second,
                 not second or all(share[p, "stsmc"] < 0.5 for p in PLANTS))
    section += ["", f"The paper's Lyapunov conditions (eq. 17, k2^2 = 2 k4 and 4 k1^2 = 5/2 k3) hold "
                f"for its gains ({'yes' if all(cond) else 'no'}, checked here), but the paper gives "
                "no bound on the convergence time. STSMC's s reaches its band and stays from every "
                f"initial error ({'yes' if all(share[p, 'stsmc'] == 1.0 for p in PLANTS) else 'no'}); "
                f"over Ts from 0.1 to 0.025 s its accuracy order is {st_order:.2f} or more on both "
                f"channels, nearer the super-twisting's 2 than a first-order mode's 1 "
                f"({'yes' if second else 'no'}), while SMC's is {smc_order:.2f} at most" +
                (f"; {', '.join(floorless)} has no floor to measure, its s decaying to rounding on the "
                 "line (exponential convergence to the surface, which is not finite-time)"
                 if floorless else "") + f": **{v6}**."]
    md += section + [""]
    rows.append(("finite-time convergence of s",
                 "`initial_errors_*`, the reaching time exists; accuracy order of s in Ts",
                 ", ".join(f"{p} {100 * share[p, 'stsmc']:.0f} %" for p in PLANTS) + f"; order >= {st_order:.2f}",
                 ", ".join(f"{p} {100 * share[p, 'smc']:.0f} %" for p in PLANTS) + f"; order <= {smc_order:.2f}", v6))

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
    for plant in PLANTS_7:
        for law in LAWS:
            diff[plant, law] = velocity_differences(paths[plant, law].log)
            section.append(f"| {plant} | {law} | " + " | ".join(fmt(x, 4) for x in diff[plant, law]) + " |")
    d = diff["bullet", "stsmc"]
    # against the unicycle behind the same firmware: MobileSim, which the paper compared its
    # robot with, ramps as the firmware does
    k7 = diff["kinematic", "stsmc"]
    greater = d[1] > k7[1] and d[3] > k7[3]
    at_turns = d[1] > d[0] and d[3] > d[2]
    per_channel = ", ".join(f"{name} {'more' if d[turns] > d[straights] else 'not more'} in the turns"
                            for name, straights, turns in (("v", 0, 1), ("w", 2, 3)))
    v7 = ("confirmed" if greater and at_turns else "refuted" if not greater else
          f"depends: greater on the real robot; {per_channel} than on the straights")
    section += ["", f"The paper compared its robot with MobileSim, which ramps the commands as the "
                f"firmware does: the claim is tested against the unicycle behind the same firmware "
                f"(`scenarios/paper_path.yaml`), so what the firmware does is not ascribed to the "
                f"dynamics. With STSMC the differences in the turns are larger on the Bullet robot "
                f"than on that unicycle (v {fmt(d[1], 4)} against {fmt(k7[1], 4)} m/s, w "
                f"{fmt(d[3], 4)} against {fmt(k7[3], 4)} rad/s: {'yes' if greater else 'no'}), "
                f"and on the Bullet robot larger in "
                f"the turns than on the straights ({'yes' if at_turns else 'no'}): **{v7}**. "
                + (f"The largest differences are in the first 10 s (v: {fmt(d[4], 4)} m/s), where "
                   f"the reaching phase asks for more than the firmware's caps and ramps pass."
                   if d[4] > max(d[0], d[1]) else
                   f"In the first 10 s v differs by {fmt(d[4], 4)} m/s.")]
    md += section + [""]
    rows.append(("velocity differences grow with the dynamics at sharp turns",
                 "paper's path, RMS of command - robot in turns",
                 f"v: kinematic + firmware {fmt(k7[1], 4)}, bullet {fmt(d[1], 4)} m/s; w: {fmt(k7[3], 4)}, {fmt(d[3], 4)} rad/s",
                 f"v: {fmt(diff['kinematic', 'smc'][1], 4)}, {fmt(diff['bullet', 'smc'][1], 4)} m/s; w: {fmt(diff['kinematic', 'smc'][3], 4)}, {fmt(diff['bullet', 'smc'][3], 4)} rad/s", v7))

    # 8. the claims on paths the paper never tried
    families = FAMILIES
    section = ["## 8. The claims on paths the paper never tried", "",
               "A verdict on one path may be the path's. Twelve paths drawn from three families "
               "with sharp turns (`reference.path_family`, docs/scenario.md: turns, lane changes, "
               "figure-eights, 4 paths each), the paper's gains, formation and planner limits: "
               "`scenarios/claims/paths_kinematic.yaml` (the unicycle behind the real firmware, "
               "4 laws) and `paths_bullet.yaml` (the Bullet robot, STSMC and SMC). STSMC against "
               "SMC paired by path, stratified by family; on the Bullet robot the paper's own path "
               "is a fourth stratum, its draws the initial errors of `initial_errors_bullet`.", "",
               "| robot | law | paths | ok | ok with a warning | RMS Lh_e median [m] | max [m] | near zero (RMS Lh_e < 0.03 m) | TV of w_cmd median |",
               "|---|---|---|---|---|---|---|---|---|"]
    path_rows = {}
    for robot in ["kinematic", "bullet"]:
        group = studies[f"paths_{robot}"]
        for law in LAWS:
            runs = group[law]
            if not runs:
                continue
            ok = [r for r in runs if r["status"] == "ok"]
            flagged = sum(1 for r in ok if r.get("warnings"))
            e = [number(r, "rms_Lh_e_m") for r in ok]
            near_n = sum(1 for r in ok if number(r, "rms_Lh_e_m") < NEAR_LH_M)
            tvs = [number(r, "tv_w_cmd_radps_per_s") for r in ok]
            path_rows[robot, law] = (len(runs), len(ok), flagged, near_n)
            section.append(f"| {robot} | {law} | {len(runs)} | {len(ok)} | {flagged} | "
                           f"{fmt(float(np.median(e)) if e else math.nan, 4)} | "
                           f"{fmt(float(np.max(e)) if e else math.nan, 4)} | {near_n} of {len(runs)} | "
                           f"{fmt(float(np.median(tvs)) if tvs else math.nan)} |")

    def over_paths(robot, key, b="smc", seed=800):
        """STSMC against b over the paths, stratified by family (and the paper's path)."""
        rows_a = {(r["reference.path_family.family"], r["reference.path_family.path_seed"]): r
                  for r in studies[f"paths_{robot}"]["stsmc"]}
        rows_b = {(r["reference.path_family.family"], r["reference.path_family.path_seed"]): r
                  for r in studies[f"paths_{robot}"][b]}
        keys = sorted(set(rows_a) & set(rows_b), key=lambda k: (families.index(k[0]), k[1]))
        a = [rows_a[k] for k in keys]
        bb = [rows_b[k] for k in keys]
        strata = [families.index(k[0]) for k in keys]
        if robot == "bullet":
            ie = studies["initial_errors_bullet"]
            ra = {r["sample"]: r for r in ie["stsmc"]}
            rb = {r["sample"]: r for r in ie[b]}
            for k in sorted(set(ra) & set(rb)):
                a.append(ra[k])
                bb.append(rb[k])
                strata.append(len(families))
        return twistbench.compare_paired([number(r, key) for r in a], [number(r, key) for r in bb],
                                         strata=strata, a_ok=[r["status"] == "ok" for r in a],
                                         b_ok=[r["status"] == "ok" for r in bb], level=LEVEL,
                                         seed=seed)

    section += ["", f"Paired, {100 * LEVEL:g} % BCa intervals of the mean difference STSMC - SMC:", "",
                "| robot | metric | draws | strata | mean STSMC - SMC [interval] | P(STSMC better) | verdict |",
                "|---|---|---|---|---|---|---|"]
    v8 = {}
    for robot in ["kinematic", "bullet"]:
        for i, key in enumerate(["rms_Lh_e_m", "tv_w_cmd_radps_per_s"]):
            c = over_paths(robot, key, seed=800 + i)
            v8[robot, key] = c
            section.append(f"| {robot} | {key} | {c['draws']} | {c['strata']} | "
                           f"{interval(c['mean_diff'])} | {interval(c['p_better'], 2)} | "
                           f"{c['verdict']}{settle(c)} |")
    fl = over_paths("kinematic", "tv_w_cmd_radps_per_s", b="fl", seed=810)
    margin = 0.25 * fl["b_mean"]
    within = bool(fl["pairs"] >= 6 and -margin <= fl["mean_diff"]["lo"] and fl["mean_diff"]["hi"] <= margin)
    st = {r: path_rows[r, "stsmc"] for r in ["kinematic", "bullet"]}
    section += ["", f"Chattering: STSMC's TV of w_cmd against fl's over the kinematic paths, "
                f"{interval(fl['mean_diff'])} rad/s per s against a margin of +-{margin:.4f} "
                f"(a quarter of fl's mean): within, {'yes' if within else 'no'}. Tracking near "
                f"zero: STSMC on {st['kinematic'][3]} of {st['kinematic'][0]} kinematic paths and "
                f"{st['bullet'][3]} of {st['bullet'][0]} Bullet paths. Runs ok with a warning "
                f"(wound up): STSMC {st['kinematic'][2]} kinematic, {st['bullet'][2]} Bullet."]
    # the times, the speed limit and the reaching of s on the paths too
    section += ["", "Reaching and settling on the paths, STSMC against SMC paired by path: "
                "P(STSMC's time is shorter), a time never reached counting as longer; and the "
                "share of paths whose command exceeds 0.5 m/s, and on which s1 and s2 reach "
                "their bands and stay.", "",
                "| robot | time | draws | P(STSMC shorter) | verdict |", "|---|---|---|---|---|"]
    times8 = []
    for robot in ["kinematic", "bullet"]:
        for i, key in enumerate(keys):
            c = over_paths(robot, key, seed=820 + i)
            v = p_verdict(c)
            times8.append(v)
            word = {"better": "shorter", "worse": "longer"}.get(v, "inconclusive")
            section.append(f"| {robot} | {key} | {c['draws']} | {interval(c['p_better'], 2)} | {word} |")
    section += ["", "| robot | law | paths above 0.5 m/s | s1 reaches | s2 reaches |",
                "|---|---|---|---|---|"]
    for robot in ["kinematic", "bullet"]:
        for law in ["stsmc", "smc"]:
            runs = studies[f"paths_{robot}"][law]
            above = sum(number(r, "peak_v_cmd_mps") > V_LIMIT + 1e-9 for r in runs)
            n1 = sum(not math.isnan(number(r, "reaching_time_s1_s")) for r in runs)
            n2 = sum(not math.isnan(number(r, "reaching_time_s2_s")) for r in runs)
            section.append(f"| {robot} | {law} | {above} of {len(runs)} | {n1} of {len(runs)} | "
                           f"{n2} of {len(runs)} |")
    section += ["", f"On the paths STSMC's times are shorter in {times8.count('better')} of the 8 "
                f"(robot, time) pairs, longer in {times8.count('worse')}, inconclusive in "
                f"{times8.count('inconclusive')}: **{tally(times8)}**."]

    # claim 3 on the paths: each draw its own path, plant error and push
    def draw_key(r):
        return (r["reference.path_family.family"], r["reference.path_family.path_seed"], r["sample"])

    def over_draws(group, key, seed):
        """STSMC against SMC over a study's draws, paired by (path, sample), stratified by family."""
        ra = {draw_key(r): r for r in group["stsmc"]}
        rb = {draw_key(r): r for r in group["smc"]}
        ks = sorted(set(ra) & set(rb), key=lambda k: (families.index(k[0]), str(k[1]), k[2]))
        return twistbench.compare_paired([number(ra[k], key) for k in ks], [number(rb[k], key) for k in ks],
                                         strata=[families.index(k[0]) for k in ks],
                                         a_ok=[ra[k]["status"] == "ok" for k in ks],
                                         b_ok=[rb[k]["status"] == "ok" for k in ks], level=LEVEL, seed=seed)

    section += ["", "Robustness on the paths (`robustness_paths_kinematic`: wheel radius +-3 %, "
                "track +-5 %; `robustness_paths_bullet`: wheel radius +-2 %, mass -10 .. +30 %, a "
                "push of 0 .. 100 N for 0.2 s at 30 s): each draw a path of its own from one of the "
                "three families (4 per family) with its own plant error, STSMC against SMC paired by "
                "draw, stratified by family.", "",
                "| robot | metric | draws | not ok: STSMC, SMC | mean STSMC - SMC [interval] | P(STSMC better) | verdict |",
                "|---|---|---|---|---|---|---|"]
    v3p = {}
    for robot in ["kinematic", "bullet"]:
        for i, key in enumerate(["rms_Lh_e_m", "max_Lh_e_m"]):
            c = over_draws(studies[f"robustness_paths_{robot}"], key, seed=840 + 2 * (robot == "bullet") + i)
            v3p[robot, key] = c
            section.append(f"| {robot} | {key} | {c['draws']} | {c['a_not_ok']}, {c['b_not_ok']} | "
                           f"{interval(c['mean_diff'])} | {interval(c['p_better'], 2)} | "
                           f"{c['verdict']}{settle(c)} |")
    v3p_rms = [v3p[r, "rms_Lh_e_m"]["verdict"] for r in ["kinematic", "bullet"]]
    section += ["", f"On RMS Lh_e STSMC is better on {v3p_rms.count('better')} of the 2 robots, worse "
                f"on {v3p_rms.count('worse')}, inconclusive on {v3p_rms.count('inconclusive')}: "
                f"**{tally(v3p_rms)}**."]

    # claim 7 on the paths: STSMC's logs on each of the 12 paths, kinematic and Bullet
    pk = [FAMILIES.index(f) for f in FAMILIES for _ in PATH_SEEDS]
    d7 = {robot: [velocity_differences(paths["path", robot, f, k].log) for f in FAMILIES for k in PATH_SEEDS]
          for robot in ["kinematic", "bullet"]}

    def more(a, b, seed):
        """a - b > 0 over the paths, paired by path, stratified by family: more when the interval
        of the mean difference lies above zero (compare_paired's `worse`: lower is better)."""
        c = twistbench.compare_paired(a, b, strata=pk, level=LEVEL, seed=seed)
        word = {"worse": "more", "better": "less"}.get(c["verdict"], "inconclusive")
        return c, word

    section += ["", "Claim 7 on the paths: STSMC's RMS of command - robot velocity in the turns "
                "(the virtual robot turning faster than 0.2 rad/s) on the 12 paths, the Bullet "
                "robot against the unicycle behind the same firmware, and on the Bullet robot the "
                "turns against the straights; paired by path, stratified by family.", "",
                "| quantity | mean, Bullet [unit] | mean difference [interval] | verdict |",
                "|---|---|---|---|"]
    c7 = {}
    for i, (name, col, other, unit, label) in enumerate([
            ("v", 1, None, "m/s", "Bullet - kinematic, v in the turns"),
            ("w", 3, None, "rad/s", "Bullet - kinematic, w in the turns"),
            ("v", 1, 0, "m/s", "Bullet, v: turns - straights"),
            ("w", 3, 2, "rad/s", "Bullet, w: turns - straights")]):
        a7 = [x[col] for x in d7["bullet"]]
        b7 = [x[other] for x in d7["bullet"]] if other is not None else [x[col] for x in d7["kinematic"]]
        c, word = more(a7, b7, seed=860 + i)
        c7[i] = word
        section.append(f"| {label} | {float(np.mean(a7)):.4f} {unit} | {interval(c['mean_diff'])} | {word}{settle(c)} |")
    greater_p = c7[0] == "more" and c7[1] == "more"
    turns_p = c7[2] == "more" and c7[3] == "more"
    v7p = ("confirmed" if greater_p and turns_p else
           "refuted" if all(c7[i] == "less" for i in c7) else
           f"depends: {'greater' if greater_p else 'not greater'} on the Bullet robot; in the turns "
           f"than on the straights v {c7[2]}, w {c7[3]}")
    section += ["", f"Greater on the Bullet robot in v and w: {'yes' if greater_p else 'no'}; greater "
                f"in the turns than on the straights: {'yes' if turns_p else 'no'}: **{v7p}**."]
    md += section + [""]
    rows.append(("on 12 drawn paths: reaching and settling times decrease against SMC",
                 "`paths_{kinematic,bullet}`, P(shorter) paired by path",
                 f"shorter in {times8.count('better')} of 8", f"shorter in {times8.count('worse')} of 8",
                 f"{tally(times8)} ({times8.count('inconclusive')} of 8 inconclusive)"))
    rows.append(("on 12 drawn paths: robust to parameter uncertainties and disturbances",
                 "`robustness_paths_{kinematic,bullet}`, RMS Lh_e paired by draw, by family",
                 ", ".join(f"{r} {interval(v3p[r, 'rms_Lh_e_m']['mean_diff'])} m" for r in ["kinematic", "bullet"]),
                 ", ".join(f"{r}: {v3p[r, 'rms_Lh_e_m']['draws']} draws, {v3p[r, 'rms_Lh_e_m']['b_not_ok']} not ok (STSMC {v3p[r, 'rms_Lh_e_m']['a_not_ok']})" for r in ["kinematic", "bullet"]),
                 tally(v3p_rms)))
    rows.append(("on 12 drawn paths: velocity differences grow with the dynamics at sharp turns",
                 "STSMC on the 12 paths, RMS of command - robot in turns, paired by path",
                 f"Bullet against kinematic: v {c7[0]}, w {c7[1]}; turns against straights: v {c7[2]}, w {c7[3]}",
                 "not run (STSMC's logs only)", v7p))
    paths_track = tally([v8[r, "rms_Lh_e_m"]["verdict"] for r in ["kinematic", "bullet"]])
    paths_chat = tally([v8[r, "tv_w_cmd_radps_per_s"]["verdict"] for r in ["kinematic", "bullet"]])
    rows.append(("on 12 drawn paths: STSMC tracks better than SMC",
                 "`paths_{kinematic,bullet}`, RMS Lh_e paired by path, by family",
                 ", ".join(f"{r} {interval(v8[r, 'rms_Lh_e_m']['mean_diff'])} m" for r in ["kinematic", "bullet"]),
                 ", ".join(f"{r}: {v8[r, 'rms_Lh_e_m']['draws']} draws in {v8[r, 'rms_Lh_e_m']['strata']} strata" for r in ["kinematic", "bullet"]),
                 paths_track))
    rows.append(("on 12 drawn paths: STSMC chatters less than SMC",
                 "`paths_{kinematic,bullet}`, TV of w_cmd paired by path",
                 ", ".join(f"{r} {interval(v8[r, 'tv_w_cmd_radps_per_s']['mean_diff'], 3)}" for r in ["kinematic", "bullet"]),
                 f"within fl's margin: {'yes' if within else 'no'}", paths_chat))

    # 9. the claims on the velocity response identified on real Pioneers
    section = ["## 9. The claims on the velocity response identified on real Pioneers", "",
               "The `dynamic` robot is De La Cruz and Carelli's model with the published Pioneer "
               "3-DX set (tau_v 0.56 s, tau_w 0.20 s; docs/identify.md), behind the firmware's "
               "caps: a lag our other robots do not have. `initial_errors_dynamic` (the 12 "
               "initial errors of the ideal study) and `robustness_dynamic` (wheel radius +-3 %, "
               "track +-5 %, th1 and th2 drawn from 0.5 to 1.5 times the published ones, 12 "
               f"draws); STSMC against SMC paired by draw, {100 * LEVEL:g} % BCa intervals.", "",
               "| study | metric | draws | not ok: STSMC, SMC | mean STSMC - SMC [interval] | P(STSMC better) | verdict |",
               "|---|---|---|---|---|---|---|"]
    v9 = {}
    for i, (study, key) in enumerate([("initial_errors_dynamic", "rms_Lh_e_m"),
                                      ("initial_errors_dynamic", "tv_w_cmd_radps_per_s"),
                                      ("robustness_dynamic", "rms_Lh_e_m"),
                                      ("robustness_dynamic", "tv_w_cmd_radps_per_s")]):
        c = paired(studies[study], "stsmc", "smc", key, seed=900 + i)
        v9[study, key] = c
        section.append(f"| `{study}` | {key} | {c['draws']} | {c['a_not_ok']}, {c['b_not_ok']} | "
                       f"{interval(c['mean_diff'])} | {interval(c['p_better'], 2)} | "
                       f"{c['verdict']}{settle(c)} |")
    fl9 = paired(studies["initial_errors_dynamic"], "stsmc", "fl", "tv_w_cmd_radps_per_s", seed=910)
    margin9 = 0.25 * fl9["b_mean"]
    within9 = bool(fl9["pairs"] >= 6 and -margin9 <= fl9["mean_diff"]["lo"] and
                   fl9["mean_diff"]["hi"] <= margin9)
    chat9 = tally([v9[s9, "tv_w_cmd_radps_per_s"]["verdict"] for s9 in ("initial_errors_dynamic", "robustness_dynamic")])
    track9 = tally([v9[s9, "rms_Lh_e_m"]["verdict"] for s9 in ("initial_errors_dynamic", "robustness_dynamic")])
    worst9 = float(np.nanmax([number(r, "rms_Lh_e_m") for r in studies["initial_errors_dynamic"]["stsmc"]]))
    st9 = float(np.median([number(r, "rms_Lh_e_m") for r in studies["initial_errors_dynamic"]["stsmc"]]))
    sm9 = float(np.median([number(r, "rms_Lh_e_m") for r in studies["initial_errors_dynamic"]["smc"]]))
    section += ["", f"Chattering: STSMC's TV of w_cmd against fl's, {interval(fl9['mean_diff'])} "
                f"rad/s per s against a margin of +-{margin9:.4f} (a quarter of fl's mean): within, "
                f"{'yes' if within9 else 'no'}. Tracking: STSMC's median RMS Lh_e over the initial "
                f"errors {1000 * st9:.1f} mm against SMC's {1000 * sm9:.1f} mm, its worst "
                f"{1000 * worst9:.1f} mm (near zero below {1000 * NEAR_LH_M:g} mm: "
                f"{'yes' if worst9 < NEAR_LH_M else 'no'})."]
    md += section + [""]
    rows.append(("on the identified velocity response: STSMC chatters less than SMC",
                 "`initial_errors_dynamic`, `robustness_dynamic`, TV of w_cmd paired by draw",
                 ", ".join(f"{s9.split('_')[0]} {interval(v9[s9, 'tv_w_cmd_radps_per_s']['mean_diff'], 3)}"
                           for s9 in ("initial_errors_dynamic", "robustness_dynamic")),
                 f"within fl's margin: {'yes' if within9 else 'no'}", chat9))
    rows.append(("on the identified velocity response: robust, STSMC tracks better than SMC",
                 "`initial_errors_dynamic`, `robustness_dynamic`, RMS Lh_e paired by draw",
                 ", ".join(f"{s9.split('_')[0]} {interval(v9[s9, 'rms_Lh_e_m']['mean_diff'])} m"
                           for s9 in ("initial_errors_dynamic", "robustness_dynamic")),
                 f"median RMS Lh_e STSMC {1000 * st9:.1f} mm, SMC {1000 * sm9:.1f} mm", track9))

    head = ["# The paper's claims, measured", "",
            "Generated by `tools/paper_claims.py` (`PYTHONPATH=build/python /usr/bin/python3 "
            "tools/paper_claims.py`); do not edit: ctest `PaperClaimsAreCurrent` regenerates it "
            "and fails when any number or verdict differs. Each claim is tested on "
            + " and on ".join(f"{desc} (`{path.relative_to(ROOT)}`)" for desc, path in PLANTS.values())
            + ", from several initial errors and Monte-Carlo draws (`scenarios/claims/`), with the "
            "paper's gains. smc_bl (SMC with a boundary layer) and fl (feedback linearisation) "
            "are references. A verdict between STSMC and SMC comes from intervals of paired "
            f"differences (the same draw for both, {100 * LEVEL:g} % BCa bootstrap, 10000 "
            "resamples; docs/study.md, \"Paired comparisons\"), never from two point estimates; "
            "where an interval holds zero the comparison is inconclusive and says about how many "
            "draws would settle it. Section 8 asks the claims on 12 paths drawn from a family "
            "with sharp turns; section 9 on the velocity response identified on real Pioneers.", "",
            "| claim | test | STSMC | SMC | verdict |", "|---|---|---|---|---|"]
    head += [f"| {c} | {t} | {s} | {m} | **{v}** |" for c, t, s, m, v in rows]
    text = "\n".join(head + [""] + md).rstrip("\n") + "\n"
    out = pathlib.Path(a.out)
    if not a.check:
        print("; ".join(f"{c}: {v}" for c, _, _, _, v in rows))
    return write_or_check({out: text}, a.check, "tools/paper_claims.py")


if __name__ == "__main__":
    sys.exit(main())

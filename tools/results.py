#!/usr/bin/python3
"""Measures the figures of docs/results.md and writes its generated blocks.

    PYTHONPATH=build/python /usr/bin/python3 tools/results.py [--check] [--jobs N]
                                                               [--only B,...] [--skip B,...]

A block is the text between `<!-- generated: tools/results.py NAME -->` and
`<!-- end generated -->`. NAME is one of the measurements below (the runs and studies of the
bundled scenarios, run here through the Python module), or `table DOC "HEADING" N`: the Nth
table under that heading of another generated page (paper_claims.md, validation.md,
identify.md, physics_convergence.md), copied so that a figure has one source. The prose between
the blocks holds no measured figure. Every run is deterministic, so the same code gives the
same page, byte for byte, whatever --jobs is. --check writes nothing and exits 1 naming the
stale blocks. --only and --skip choose measured blocks by name (the copied tables go with every
run but an --only one): ctest's ResultsAreCurrent checks all but `engines`, whose study takes
half of the whole (90 s of 170 on 2 cores), and .ci/run checks `engines` after the suite.
"""
import argparse
import concurrent.futures
import math
import pathlib
import re
import sys
import tempfile

import twistbench
from doc_output import write_or_check

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DOC = ROOT / "docs" / "results.md"
LAWS = ["stsmc", "smc", "smc_bl", "fl"]
PLANTS = {"ideal": SCENARIOS / "paper_path_ideal.yaml", "kinematic": SCENARIOS / "paper_path.yaml",
          "bullet": SCENARIOS / "paper_path_bullet.yaml"}
UNLIMITED = {"reference.alpha_max_radps2": 1e9}  # the paper's reference: no angular-acceleration limit
RATES_HZ = [1000, 2000, 3000, 4000, 8000]
DISTURBANCES = [("push", "100 N, 0.2 s, +y"), ("wind", "random force, 3 N"),
                ("friction_patch", "friction 0.2"), ("ramp", "3 cm"), ("payload", "5 kg"),
                ("motor_fault", "right motor at 3 %"),
                ("command_delay", "1 period + 20 ms jitter"),
                ("sensor_faults", "encoder slip 5 %, gyro drift"),
                ("parameter_errors", "wheel radius +5 %")]
# the blocks that read a study read nothing else; every other measured block reads single runs
STUDY_OF_BLOCK = {"firmware": "firmware", "firmware_remedy": "firmware_remedy",
                  "wheel_radius": "wheel_radius", "engines": "engines"}
BLOCK = re.compile(r"(<!-- generated: tools/results.py ([^\n]*?) -->\n)(.*?)(<!-- end generated -->)",
                   re.S)


# ---- formatting -------------------------------------------------------------------------------

def g(x, digits=3):
    """x to `digits` significant digits, trailing zeros kept."""
    if x is None or not math.isfinite(x):
        return "never"
    return f"{x:#.{digits}g}"


def fixed(x, decimals):
    return "never" if x is None or not math.isfinite(x) else f"{x:.{decimals}f}"


def mm(x, decimals=1):
    return fixed(1000.0 * x, decimals)


def interval(i, scale=1.0, decimals=1):
    return (f"{scale * i['estimate']:.{decimals}f} [{scale * i['lo']:.{decimals}f}, "
            f"{scale * i['hi']:.{decimals}f}]")


def lost_at(reason):
    """The time a `lost` run was declared, from its reason ("... to t = 53.5 s)")."""
    m = re.search(r"to t = ([0-9.]+) s\)", reason or "")
    return float(m.group(1)) if m else math.nan


def wound_share(warnings):
    """The share of periods a wound-up run's command was beyond twice the caps, in %."""
    for w in warnings:
        m = re.search(r"in ([0-9.]+) % of the periods", w)
        if m:
            return float(m.group(1))
    return math.nan


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out) + "\n"


# ---- measuring --------------------------------------------------------------------------------

def measure(jobs, work_dir, blocks):
    """What the measured `blocks` read, keyed by what it is: the single runs when one of them
    reads runs, and the studies they name. Runs go on `jobs` threads (the module runs C++ without
    the GIL); studies one after another, each on `jobs` threads."""
    measured = {}
    runs = {}
    for plant, scenario in PLANTS.items():
        for law in LAWS:
            runs["path", plant, law] = (scenario, {"controller.type": law})
    for law in ["stsmc", "smc"]:
        runs["unlimited", "kinematic", law] = (PLANTS["kinematic"], {"controller.type": law, **UNLIMITED})
        for rate in [1000, 2000, 4000]:
            runs["unlimited", "bullet", law, rate] = (
                PLANTS["bullet"], {"controller.type": law, "physics_rate_hz": rate, **UNLIMITED})
        for rate in RATES_HZ:
            runs["rate", law, rate] = (PLANTS["bullet"], {"controller.type": law, "physics_rate_hz": rate})
    for name, _ in DISTURBANCES:
        runs["disturbance", name] = (SCENARIOS / "disturbances" / f"{name}.yaml", {})
    if any(b not in STUDY_OF_BLOCK for b in blocks):
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = {k: pool.submit(twistbench.run, s, o) for k, (s, o) in runs.items()}
            measured.update({k: f.result() for k, f in futures.items()})
    for name in sorted({STUDY_OF_BLOCK[b] for b in blocks if b in STUDY_OF_BLOCK}):
        measured["study", name] = twistbench.batch(SCENARIOS / "studies" / f"{name}.yaml", jobs=jobs,
                                                   out=work_dir / name)
    return measured


def reference_end_s(result):
    """When the planned reference stops: the last period its speed is above zero."""
    t, vd = result.log["t_s"], result.log["vd_mps"]
    moving = [ti for ti, v in zip(t, vd) if abs(v) > 1e-9]
    return moving[-1] if moving else math.nan


# ---- the blocks -------------------------------------------------------------------------------

def cell(status, reason, warnings, metrics, keys=("rms_Lh_e_m", "max_Lh_e_m", "tv_w_cmd_radps_per_s")):
    """`rms / max / tv`, `(wound up)` for an ok run with the warning, `**lost** (rms / max)`."""
    rms, mx, tv = (metrics[k] for k in keys)
    if status == "lost":
        return f"**lost** at {lost_at(reason):.1f} s ({fixed(rms, 3)} / {fixed(mx, 2)})"
    if status != "ok":
        return f"**{status}**"
    text = f"{fixed(rms, 3)} / {fixed(mx, 2)} / {fixed(tv, 2)}"
    return text + (" (wound up)" if warnings else "")


def study_cells(study, point_key):
    """{(robot, point, law): cell} of a firmware study, the robot read from the row's base."""
    out = {}
    for r in study.rows:
        robot = "bullet" if "bullet" in r["base"] else "kinematic"
        out[robot, r[point_key], r["controller"]] = cell(r["status"], r["reason"], r["warnings"], r)
    return out


def firmware_table(study):
    key = "reference.alpha_max_radps2"
    cells = study_cells(study, key)
    names = {1e9: "not limited (the paper's)", 1.0: "1.0 rad/s^2", 0.5: "0.5 rad/s^2 (bundled)"}
    rows = [[robot, names[alpha]] + [cells[robot, alpha, law] for law in LAWS]
            for robot in ["kinematic", "bullet"] for alpha in [1e9, 1.0, 0.5]]
    return table(["robot", "reference alpha_max"] + LAWS, rows)


def block_firmware(m):
    return firmware_table(m["study", "firmware"])


def block_firmware_remedy(m):
    return firmware_table(m["study", "firmware_remedy"])


def block_firmware_rates(m):
    """The paper's reference on the Bullet robot by physics rate, and what the unicycle commands."""
    rows = []
    for rate in [1000, 2000, 4000]:
        row = [f"{rate}"]
        for law in ["stsmc", "smc"]:
            r = m["unlimited", "bullet", law, rate]
            row.append(cell(r.status, r.reason, r.warnings, r.metrics))
        rows.append(row)
    out = table(["physics_rate_hz", "stsmc", "smc"], rows)
    k = {law: m["unlimited", "kinematic", law] for law in ["stsmc", "smc"]}
    b = m["unlimited", "bullet", "smc", 2000]
    out += ("\nWith the paper's reference, on the unicycle behind the firmware: STSMC commands up to "
            f"{k['stsmc'].metrics['peak_w_cmd_radps']:.1f} rad/s, SMC up to "
            f"{k['smc'].metrics['peak_w_cmd_radps']:.1f} rad/s, against RotVelMax 1.75 rad/s; on the "
            f"Bullet robot SMC's command is beyond twice the caps in {wound_share(b.warnings):.1f} % "
            "of the periods. The reference takes "
            f"{reference_end_s(k['stsmc']):.0f} s unlimited, "
            f"{reference_end_s(m['path', 'kinematic', 'stsmc']):.0f} s at 0.5 rad/s^2.\n")
    return out


def path_table(m, plant, extra):
    rows = []
    names = {"stsmc": "stsmc (the paper's gains)", "smc": "smc, K = 0.1",
             "smc_bl": "smc_bl, K = 0.1, Phi = 0.05", "fl": "fl (u1 = 0)"}
    for law in LAWS:
        x = m["path", plant, law].metrics
        rows.append([names[law], g(x["rms_Lh_e_m"]), g(x["max_Lh_e_m"], 2), g(x["rms_phi_e_rad"], 2),
                     fixed(x["tv_w_cmd_radps_per_s"], 2), fixed(x[extra], 2)])
    return table(["controller", "RMS Lh_e [m]", "max Lh_e [m]", "RMS phi_e [rad]",
                  "TV of w_cmd [rad/s per s]", "sign changes of s2 [1/s]"], rows)


def chatter_ratio(m, plant):
    x = {law: m["path", plant, law].metrics["tv_w_cmd_radps_per_s"] for law in ["stsmc", "smc"]}
    return x["smc"] / x["stsmc"]


def block_paper_path(m):
    return (path_table(m, "kinematic", "sign_changes_s2_per_s") +
            f"\nSMC's TV of w_cmd is {chatter_ratio(m, 'kinematic'):.1f} times STSMC's here, "
            f"{chatter_ratio(m, 'ideal'):.1f} times on the ideal unicycle, "
            f"{chatter_ratio(m, 'bullet'):.1f} times on the Bullet robot.\n")


def block_paper_path_ideal(m):
    peak = max(m["path", "ideal", law].metrics["peak_w_cmd_radps"] for law in LAWS)
    return (path_table(m, "ideal", "sign_changes_s2_per_s") +
            f"\nThe commands peak at {peak:.1f} rad/s (the highest of the four laws).\n")


def block_reaching(m):
    rows = []
    names = {"ideal": "paper_path_ideal", "kinematic": "paper_path (real firmware)",
             "bullet": "paper_path_bullet"}
    for plant in ["ideal", "kinematic", "bullet"]:
        for law in LAWS:
            x = m["path", plant, law].metrics
            rows.append([names[plant], law,
                         f"{fixed(x['reaching_time_s1_s'], 1)} / {fixed(x['reaching_time_s2_s'], 1)}",
                         f"{fixed(x['settling_time_Lh_e_s'], 1)} / {fixed(x['settling_time_phi_e_s'], 1)}"])
    return table(["scenario", "controller", "reaching time of s1 / s2 [s]",
                  "settling time of Lh_e / phi_e [s]"], rows)


def block_bullet(m):
    rows = []
    for law in LAWS:
        r = m["path", "bullet", law]
        x, f = r.metrics, r.feedback_metrics
        rows.append([law, g(x["rms_Lh_e_m"]), g(x["max_Lh_e_m"], 2), g(x["rms_phi_e_rad"], 2),
                     g(f["rms_Lh_e_m"]), g(f["rms_phi_e_rad"], 2), fixed(x["tv_w_cmd_radps_per_s"], 2)])
    out = table(["controller", "true RMS Lh_e [m]", "true max Lh_e [m]", "true RMS phi_e [rad]",
                 "as seen: RMS Lh_e [m]", "as seen: RMS phi_e [rad]", "TV of w_cmd [rad/s per s]"],
                rows)
    log = m["path", "bullet", "stsmc"].log
    drift = max(math.hypot(a - b, c - d) for a, b, c, d in
                zip(log["x_odom_m"], log["x_m"], log["y_odom_m"], log["y_m"]))
    rms = {(p, law): m["path", p, law].metrics["rms_Lh_e_m"] for p in ["kinematic", "bullet"] for law in LAWS}
    diffs = ", ".join(f"{law} {mm(rms['bullet', law] - rms['kinematic', law])}" for law in LAWS)
    out += (f"\nSTSMC's odometry stays within {mm(drift)} mm of the true position over the whole "
            f"path. SMC's true RMS Lh_e is {rms['bullet', 'smc'] / rms['bullet', 'stsmc']:.1f} "
            "times STSMC's. Bullet against the unicycle behind the same firmware (RMS Lh_e, "
            f"Bullet - kinematic, mm): {diffs}.\n")
    return out


def block_rates(m):
    rows = [[law] + [mm(m["rate", law, rate].metrics["rms_Lh_e_m"], 2) for rate in RATES_HZ]
            for law in ["stsmc", "smc"]]
    return table(["RMS Lh_e [mm] at"] + [f"{r // 1000} kHz" for r in RATES_HZ], rows)


def block_disturbances(m):
    def acting(r):
        active = r.log["active_disturbances"]
        n = sum(1 for a in active if a)
        if n == 0:
            return "-"
        return "the whole run" if n == len(active) else f"{n} periods"

    def status(r):
        return f"**lost** at {lost_at(r.reason):.1f} s" if r.status == "lost" else r.status

    def row(name, r):
        x, f = r.metrics, r.feedback_metrics
        return [name, status(r), g(x["rms_Lh_e_m"]), g(x["max_Lh_e_m"]), g(x["rms_phi_e_rad"]),
                g(f["rms_Lh_e_m"]), acting(r)]

    rows = [row("`scenarios/paper_path_bullet.yaml` (none)", m["path", "bullet", "stsmc"])]
    rows += [row(f"`disturbances/{name}.yaml` ({what})", m["disturbance", name])
             for name, what in DISTURBANCES]
    out = table(["scenario", "status", "RMS Lh_e [m]", "max Lh_e [m]", "RMS phi_e [rad]",
                 "as seen: RMS Lh_e [m]", "acting"], rows)
    base = m["path", "bullet", "stsmc"].metrics
    push, fault = m["disturbance", "push"], m["disturbance", "motor_fault"]
    fault_from = min(t for t, a in zip(fault.log["t_s"], fault.log["active_disturbances"]) if a)
    same = all(m["disturbance", "friction_patch"].metrics[k] == base[k] for k in base
               if isinstance(base[k], float) and math.isfinite(base[k]))
    out += (f"\nThe push multiplies the true RMS error by "
            f"{push.metrics['rms_Lh_e_m'] / base['rms_Lh_e_m']:.1f} while the controller's view stays "
            f"at {mm(push.feedback_metrics['rms_Lh_e_m'])} mm. The motor fault is declared lost "
            f"{lost_at(fault.reason) - fault_from:.1f} s after it starts. The friction patch leaves "
            f"every metric {'the same to the last digit' if same else 'changed'}.\n")
    return out


def block_wheel_radius(m):
    study = m["study", "wheel_radius"]
    key = "parameter_errors.wheel_radius.relative"
    laws = ["stsmc", "smc", "smc_bl"]
    means = {}
    for r in study.rows:
        means.setdefault((r[key], r["controller"]), []).append(r)
    rows = []
    for value in sorted({r[key] for r in study.rows}):
        name = "0" if value == 0 else f"{100 * value:+.0f} %"
        row = [name]
        for metric, digits in [("rms_Lh_e_m", 3), ("rms_phi_e_rad", 3), ("tv_w_cmd_radps_per_s", 2)]:
            for law in laws:
                runs = means[value, law]
                row.append(fixed(sum(x[metric] for x in runs) / len(runs), digits))
        rows.append(row)
    return table(["plant's wheel radius vs believed", "RMS Lh_e [m]: stsmc", "smc", "smc_bl",
                  "RMS phi_e [rad]: stsmc", "smc", "smc_bl", "TV of w_cmd: stsmc", "smc", "smc_bl"],
                 rows)


def block_engines(m):
    study = m["study", "engines"]
    rows = []
    for c in study.comparisons:
        if c["metric"] != "rms_Lh_e_m" or c["point"] == "all":
            continue
        engine = c["point"].split("=")[-1]
        rows.append([engine, c["draws"], f"{c['a_not_ok']}, {c['b_not_ok']}",
                     interval(c["mean_diff"], 1000.0), interval(c["p_better"], 1.0, 2), c["verdict"]])
    return table(["engine", "draws", "lost: STSMC, SMC", "mean STSMC - SMC [mm], both ok",
                  "P(STSMC better)", "verdict"], rows)


def copied_table(spec):
    """`DOC "HEADING" N`: the Nth table (from 1) after HEADING in docs/DOC, up to the next heading
    of its level or above."""
    m = re.fullmatch(r'(\S+) "([^"]+)" (\d+)', spec)
    if not m:
        raise SystemExit(f"docs/results.md: bad block `table {spec}` (DOC \"HEADING\" N)")
    doc, heading, n = m.group(1), m.group(2), int(m.group(3))
    lines = (ROOT / "docs" / doc).read_text().split("\n")
    starts = [i for i, line in enumerate(lines) if line.lstrip("#").strip() == heading and line.startswith("#")]
    if not starts:
        raise SystemExit(f"docs/results.md: docs/{doc} has no heading `{heading}`")
    level = len(lines[starts[0]]) - len(lines[starts[0]].lstrip("#"))
    tables, current = [], []
    for line in lines[starts[0] + 1:]:
        if line.startswith("#") and len(line) - len(line.lstrip("#")) <= level:
            break
        if line.startswith("|"):
            current.append(line)
        elif current:
            tables.append(current)
            current = []
    if current:
        tables.append(current)
    if n > len(tables):
        raise SystemExit(f"docs/results.md: docs/{doc}, `{heading}` has {len(tables)} tables, not {n}")
    return "\n".join(tables[n - 1]) + "\n"


BLOCKS = {name[len("block_"):]: fn for name, fn in globals().items() if name.startswith("block_")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default="", help="comma-separated measured blocks: these alone")
    ap.add_argument("--skip", default="", help="comma-separated measured blocks: all but these")
    a = ap.parse_args()
    text = DOC.read_text()
    names = [mt.group(2) for mt in BLOCK.finditer(text)]
    only = [n for n in a.only.split(",") if n]
    skip = [n for n in a.skip.split(",") if n]
    unknown = [n for n in names + only + skip if not n.startswith("table ") and n not in BLOCKS]
    if unknown:
        print(f"{DOC}: unknown block(s) {', '.join(unknown)}; known: table, {', '.join(BLOCKS)}",
              file=sys.stderr)
        return 2

    def chosen(name):
        if name.startswith("table "):
            return not only
        return (not only or name in only) and name not in skip

    with tempfile.TemporaryDirectory() as work:
        measured = measure(a.jobs, pathlib.Path(work),
                           [n for n in names if chosen(n) and not n.startswith("table ")])
        stale = []

        def fill(mt):
            name = mt.group(2)
            if not chosen(name):
                return mt.group(0)
            body = copied_table(name[len("table "):]) if name.startswith("table ") else BLOCKS[name](measured)
            if body != mt.group(3):
                stale.append(name)
            return mt.group(1) + body + mt.group(4)

        new = BLOCK.sub(fill, text)
    if stale:
        print(f"{DOC}: stale block(s) {', '.join(stale)}", file=sys.stderr)
    return write_or_check({DOC: new}, a.check, "tools/results.py")


if __name__ == "__main__":
    sys.exit(main())

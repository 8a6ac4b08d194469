#!/usr/bin/env python3
"""Runs one of the README's tasks as written, the way a newcomer would after tools/demo.sh.

The README marks each task's blocks with an HTML comment before the fence:
`<!-- task: NAME -->` is a shell block, run by bash from the top of a checkout;
`<!-- task: law PATH -->` is a file the task asks the reader to save at PATH first;
`<!-- task: shows PATH -->` is a part of the checkout's file PATH, shown as it is.

    readme_tasks.py SOURCE_DIR BUILD_DIR WORK_DIR TASK

A task that uses the built tree (compare, study, python, plugin) runs in WORK_DIR, where `build`, `scenarios`,
`models` and `tools` are links to the checkout and its build, so its outputs land in WORK_DIR.
A task that changes the source (own) runs in a copy of the checkout with a fresh build (what
tools/demo.sh left behind, without the tests and unoptimised), saves its files there, then runs
its commands. Each task's expectations are checked on what its commands wrote and printed.
"""
import csv
import pathlib
import re
import shutil
import subprocess
import sys

TASK = re.compile(r"<!-- task: (\w+)(?: (\S+))? -->\n```\w*\n(.*?)```", re.S)


def blocks(readme):
    """{name: [(path or None, text)]} in the README's order."""
    found = {}
    for name, path, text in TASK.findall(readme):
        found.setdefault(name, []).append((path or None, text))
    return found


def run_block(text, cwd):
    done = subprocess.run(["bash", "-euo", "pipefail", "-c", text], cwd=cwd, capture_output=True,
                          text=True)
    sys.stdout.write(done.stdout)
    sys.stderr.write(done.stderr)
    if done.returncode != 0:
        sys.exit(f"the task's commands exited {done.returncode}")
    return done.stdout


def expect(condition, what):
    if not condition:
        sys.exit(f"task check failed: {what}")


def linked_work(source, build, work):
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    (work / "build").symlink_to(build)
    for name in ("scenarios", "models", "tools"):
        (work / name).symlink_to(source / name)
    return work


def copied_checkout(source, work):
    """The checkout's tracked files (git ls-files), or its tree without builds and runs."""
    if work.exists():
        shutil.rmtree(work)
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=source, capture_output=True)
    if listed.returncode == 0 and listed.stdout:
        for name in listed.stdout.decode().split("\0"):
            if name and (source / name).is_file():
                (work / name).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(source / name, work / name)
    else:
        shutil.copytree(source, work, ignore=shutil.ignore_patterns("build*", "runs", ".git"))
    return work


def task_compare(source, build, work, found):
    work = linked_work(source, build, work)
    out = run_block(found["compare"][0][1], work)
    expect((work / "runs/stsmc/report.html").is_file(), "runs/stsmc/report.html")
    expect((work / "runs/smc/metrics.json").is_file(), "runs/smc/metrics.json")
    expect((work / "runs/overlay/overlay_velocity_w.png").stat().st_size > 10000,
           "the overlay the README shows")
    expect("## Distribution checks" in out and "All checks pass." in out,
           "compare printed its distribution checks and passed")


def task_study(source, build, work, found):
    work = linked_work(source, build, work)
    out = run_block(found["study"][0][1], work)
    folder = work / "runs/studies/monte_carlo"
    for name in ("report.html", "summary.md", "results.csv", "summary.json"):
        expect((folder / name).is_file(), f"monte_carlo/{name}")
    with open(folder / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    expect(len(rows) == 32, f"32 runs in results.csv (got {len(rows)})")
    # what the README says of them: one draw is lost by STSMC, every other run is ok
    not_ok = [r for r in rows if r["status"] != "ok"]
    expect(len(not_ok) == 1 and not_ok[0]["status"] == "lost" and
           not_ok[0]["controller"] == "stsmc", "one draw lost by STSMC, no other run")
    expect("a run was not ok" in out, "batch exited 1 for the lost runs")
    expect("rms_Lh_e_m" in out and "tv_w_cmd_radps_per_s" in out, "the printed comparison rows")
    expect(re.search(r"\b(better|worse|inconclusive)\b", out), "a verdict in the printed rows")


def task_own(source, build, work, found):
    work = copied_checkout(source, work)
    # what tools/demo.sh leaves: a configured, built tree. Without the tests, benchmarks and
    # Python module, and unoptimised (-O0 builds in under half the time of Release): the task is
    # whether the law's file is all it takes, not how fast the law runs
    subprocess.run(["cmake", "-S", ".", "-B", "build", "-DCMAKE_BUILD_TYPE=None",
                    "-DCMAKE_CXX_FLAGS=-O0", "-DTWISTBENCH_BUILD_TESTS=OFF",
                    "-DTWISTBENCH_BUILD_BENCHMARKS=OFF", "-DTWISTBENCH_BUILD_PYTHON=OFF"],
                   cwd=work, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", "build", "-j2"], cwd=work, check=True,
                   stdout=subprocess.DEVNULL)
    laws = found.get("law", [])
    expect(laws, "the README shows the law's file")
    for path, text in laws:
        (work / path).write_text(text)
    out = run_block(found["own"][0][1], work)
    metrics = (work / "runs/my_law/metrics.json").read_text()
    expect('"status": "ok"' in metrics, "the new law's run ended ok")
    expect("my_law" in out, "the study compared the new law")
    with open(work / "runs/studies/my_study/results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    expect(len(rows) == 36 and sum(r["controller"] == "my_law" for r in rows) == 12,
           "36 runs, 12 of them the new law's")

def check_law_from_outside(work, law):
    """What the README's commands of a law from outside (`python`, `plugin`) wrote: its run
    (runs/LAW_law) ended ok, and its study (runs/studies/LAW_law) has 24 runs, all ok, 8 its."""
    metrics = (work / f"runs/{law}_law/metrics.json").read_text()
    expect('"status": "ok"' in metrics and f'"controller": "{law}"' in metrics,
           f"the {law} law's run ended ok")
    folder = work / f"runs/studies/{law}_law"
    expect((folder / "report.html").is_file(), f"{law}_law/report.html")
    with open(folder / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    expect(len(rows) == 24 and all(r["status"] == "ok" for r in rows) and
           sum(r["controller"] == law for r in rows) == 8,
           f"24 runs, all ok, 8 of them the {law} law's")


def task_python(source, build, work, found):
    # the law the README shows is the bundled one
    law = (source / "scenarios/laws/pi_s.py").read_text()
    shown = found.get("shows", [])
    expect(shown and all(path == "scenarios/laws/pi_s.py" and text in law for path, text in shown),
           "the README's PiS is scenarios/laws/pi_s.py's")
    work = linked_work(source, build, work)
    out = run_block(found["python"][0][1], work)
    check_law_from_outside(work, "python")
    expect(re.search(r"stsmc vs python \| all \| rms_Lh_e_m \|.*\| better \|", out),
           "STSMC's RMS Lh_e better than PI's, as the README says")


def task_plugin(source, build, work, found):
    work = linked_work(source, build, work)
    run_block(found["plugin"][0][1], work)
    check_law_from_outside(work, "plugin")


def main():
    source, build, work = (pathlib.Path(a).resolve() for a in sys.argv[1:4])
    task = sys.argv[4]
    found = blocks((source / "README.md").read_text())
    expect(task in found, f"README has a block marked `task: {task}`")
    tasks = {"compare": task_compare, "study": task_study, "own": task_own, "python": task_python,
             "plugin": task_plugin}
    tasks[task](source, build, work, found)
    print(f"README task {task}: ok")


if __name__ == "__main__":
    main()

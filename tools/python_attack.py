#!/usr/bin/env python3
"""Hostile and careless calls of every entry point of the `twistbench` Python module
(docs/limits.md, "Fuzzing"), each in a process of its own so that a crash is seen.

Every case is a call and what it must do: succeed, or raise one of the exceptions named for it
(ScenarioError, ValueError, TypeError, OSError and their kin, or the caller's own exception
coming back). A case fails when the interpreter dies (a signal, an abort), when the call hangs
past --timeout, when it raises something else (a RuntimeError such as pybind11's "Unable to
cast", a SystemError) or when it succeeds where it must raise (a wrong success).

    PYTHONPATH=build/python /usr/bin/python3 tools/python_attack.py -j 2 --out /tmp/pa

The cases are fixed, so two runs try the same calls; their outcomes go to --out/summary.json and
each failure's call and output to --out/failures/.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# names the child knows: the module, paths to real inputs, a scratch folder, hostile values
PRELUDE = """
import json, math, os, pathlib, sys
import twistbench as tb
ROOT = pathlib.Path({root!r})
SCRATCH = pathlib.Path({scratch!r})
LINE = str(ROOT / "tests/data/tune/line_ideal.yaml")
PAPER = str(ROOT / "scenarios/paper_path.yaml")
STUDY = str(ROOT / "tests/data/tune/line_study.yaml")
SUITE = str(ROOT / "tests/python/data/compare_small.yaml")
class Boom(Exception):
    pass
class BadPath:
    def __fspath__(self):
        raise Boom("fspath")
class BadStr:
    def __str__(self):
        raise Boom("str")
    def __float__(self):
        raise Boom("float")
def deep(n):
    v = 1
    for _ in range(n):
        v = [v]
    return v
LOOP = []
LOOP.append(LOOP)
def run_out(name):
    return str(SCRATCH / name)
# the current folder holds a file of the user's: "." is never an output folder to take
(SCRATCH / "notes.txt").write_text("mine")
"""

RAISES = ("ScenarioError", "ValueError", "TypeError", "OSError", "FileNotFoundError",
          "NotADirectoryError", "IsADirectoryError", "PermissionError", "FileExistsError",
          "UnicodeEncodeError", "UnicodeDecodeError", "OverflowError")

# (name, setup statements, the call, what it must do: "ok" or the exceptions it may raise)
PATHS = {
    "empty": '""', "nul": 'LINE + "\\0junk"', "surrogate": '"/tmp/\\udcff.yaml"',
    "bytes": 'os.fsencode(LINE)', "bytes_bad": 'b"/tmp/\\xff\\xfe.yaml"', "int": "5",
    "float_nan": 'float("nan")', "list": "[LINE]", "dict": "{}", "loop": "LOOP",
    "fspath_raises": "BadPath()", "folder": "str(ROOT)", "dev_zero": '"/dev/zero"',
    "proc_mem": '"/proc/self/mem"', "missing": '"/nonexistent/x.yaml"',
    "long": '"/tmp/" + "a" * 100000', "deep_folder": '"/tmp/" + "a/" * 5000 + "x.yaml"',
    "fifo": "FIFO", "sparse_70mb": "SPARSE", "symlink_loop": "SYMLOOP", "csv_as_yaml":
    'str(ROOT / "tests/data/reference_ok.csv")', "binary": 'str(pathlib.Path(tb.__file__))',
}
PATH_SETUP = """
FIFO = str(SCRATCH / "fifo.yaml")
if not os.path.exists(FIFO): os.mkfifo(FIFO)
SPARSE = str(SCRATCH / "sparse.yaml")
with open(SPARSE, "wb") as f: f.truncate(70 * 1024 * 1024)
SYMLOOP = str(SCRATCH / "loop.yaml")
if not os.path.islink(SYMLOOP): os.symlink(SYMLOOP, SYMLOOP)
"""
# the exception a path value may bring back: its own (BadPath) or one of RAISES
PATH_RAISES = RAISES + ("Boom",)

OVERRIDES = {
    "nan": '{"duration_s": float("nan")}', "inf": '{"duration_s": float("inf")}',
    "negative": '{"duration_s": -1}', "huge_int": '{"duration_s": 10**100}',
    "bool": '{"duration_s": True}', "text_number": '{"duration_s": "1e999"}',
    "empty_key": '{"": 1}', "long_key": '{"a" * 2000: 1}', "many_keys": '{"a." * 100000 + "b": 1}',
    "list_value": '{"duration_s": [1, 2]}', "deep_value": '{"duration_s": deep(100000)}',
    "loop_value": '{"duration_s": LOOP}', "dict_value": '{"duration_s": {"a": 1}}',
    "bytes_value": '{"name": b"\\xff"}', "int_key": "{5: 1}", "none_key": "{None: 1}",
    "set": '{"duration_s=1"}', "generator": '(x for x in ["duration_s=1"])',
    "str_raises": '{"name": BadStr()}', "nul_value": '{"name": "a\\0b"}',
    "surrogate_value": '{"name": "\\udcff"}', "surrogate_key": '{"na\\udcffme": 1}',
    "eq_only": '["="]', "no_eq": '["duration_s"]', "two_eq": '["duration_s=1=2"]',
    "list_ints": "[1, 2]", "string": '"duration_s=1"', "set_of_two": '{"duration_s=1", "seed=2"}', "unknown": '{"no.such.key": 1}',
    "index_huge": '{"reference.waypoints[99999999999]": 1}', "index_neg": '{"reference.waypoints[-1]": 1}',
    "hundred_thousand": '["duration_s=1"] * 100000', "yaml_in_value": '{"name": "a: [b"}',
    "alias_value": '{"name": "*a"}', "tag_value": '{"duration_s": "!!binary AAAA"}',
}
OVERRIDE_RAISES = RAISES + ("Boom",)

OUTS = {
    "empty": '""', "proc": '"/proc/x"', "nul": 'run_out("a\\0b")', "surrogate": 'run_out("\\udcff")',
    "a_file": "LINE", "root": '"/"', "cwd": '"."', "source_tree": "str(ROOT)", "int": "5",
    "dev_null": '"/dev/null"', "below_file": 'LINE + "/x"', "long": 'run_out("a" * 5000)',
}


def cases():
    out = []
    # baselines: the real calls succeed, so the refusals below are not of a broken module
    out += [
        ("load ok", "", "tb.load_scenario(LINE)", "ok"),
        ("load overrides ok", "", 'tb.load_scenario(LINE, {"duration_s": 2, "seed": 3})', "ok"),
        ("run ok", "", 'tb.run(LINE, ["duration_s=2"], out=run_out("ok"))', "ok"),
        ("batch ok", "", 'tb.batch(STUDY, jobs=2, out=run_out("b"))', "ok"),
        ("compare ok", "", 'tb.compare(SUITE, out=run_out("c"))', "ok"),
        ("compare_paired ok", "", "tb.compare_paired([1, 2, 3, 4], [2, 3, 4, 6])", "ok"),
        ("identify ok", "", "tb.identify(tb.run(PAPER, {'duration_s': 20}))", "ok"),
        ("report ok", "", 'tb.run(LINE, out=run_out("r")); tb.report(run_out("r"))', "ok"),
        ("log_columns ok", "", "tb.log_columns()", "ok"),
        ("metric_names ok", "", "tb.metric_names()", "ok"),
    ]
    for name, value in PATHS.items():
        for fn in ("load_scenario", "run", "batch", "compare", "identify", "report"):
            extra = ', out=run_out("p")' if fn in ("batch", "compare") else ""
            # a path as bytes is a path (os.fsdecode); the call may work or refuse what it names
            expect = "any" if name == "bytes" else PATH_RAISES
            out.append((f"{fn}(path={name})", PATH_SETUP, f"tb.{fn}({value}{extra})", expect))
    # any iterable of "key=value" is a list of them; many of one key, the last wins
    iterables = {"set", "generator", "hundred_thousand", "set_of_two"}
    for name, value in OVERRIDES.items():
        expect = "ok" if name in iterables else OVERRIDE_RAISES
        out.append((f"load_scenario(overrides={name})", "", f"tb.load_scenario(LINE, {value})",
                    expect))
        out.append((f"run(overrides={name})", "", f"tb.run(LINE, {value})", expect))
    for name, value in OUTS.items():
        out.append((f"run(out={name})", "", f"tb.run(LINE, out={value})", RAISES))
        out.append((f"batch(out={name})", "", f"tb.batch(STUDY, out={value})", RAISES))
        out.append((f"compare(out={name})", "", f"tb.compare(SUITE, out={value})", RAISES))
        out.append((f"report(out={name})", 'tb.run(LINE, out=run_out("r"))',
                    f'tb.report(run_out("r"), {value})', RAISES))
    # a folder another command made, and one holding someone's files
    out += [
        ("batch(out=a run's folder)", 'tb.run(LINE, out=run_out("r"))',
         'tb.batch(STUDY, out=run_out("r"))', RAISES),
        ("run(out=a batch's folder)", 'tb.batch(STUDY, out=run_out("b"))',
         'tb.run(LINE, out=run_out("b"))', RAISES),
        ("compare(out=someone's folder)",
         'os.makedirs(run_out("m"), exist_ok=True); open(run_out("m") + "/notes.txt", "w").write("x")',
         'tb.compare(SUITE, out=run_out("m"))', RAISES),
        ("batch(resume=True, nothing to resume)", "", 'tb.batch(STUDY, out=run_out("nr"), resume=True)',
         "ok"),
    ]
    for name, value in {"negative": "-1", "huge": "10**9", "overflow": "2**70", "nan": 'float("nan")',
                        "text": '"2"', "none": "None"}.items():
        # more workers than runs: as many as there are runs
        expect = "ok" if name == "huge" else RAISES
        out.append((f"batch(jobs={name})", "", f'tb.batch(STUDY, jobs={value}, out=run_out("j"))',
                    expect))
        out.append((f"compare(jobs={name})", "", f'tb.compare(SUITE, jobs={value}, out=run_out("j"))',
                    expect))
    out += [
        ("batch(progress=5)", "", 'tb.batch(STUDY, out=run_out("g"), progress=5)', RAISES),
        ("batch(progress raises)", "def p(d): raise Boom('mine')",
         'tb.batch(STUDY, out=run_out("g"), progress=p)', ("Boom",)),
        ("batch(progress wrong arity)", "def p(): pass",
         'tb.batch(STUDY, out=run_out("g"), progress=p)', RAISES),
        ("batch(progress exits)", "def p(d): sys.exit(3)",
         'tb.batch(STUDY, out=run_out("g"), progress=p)', ("SystemExit",)),
        ("batch(resume=text)", "", 'tb.batch(STUDY, out=run_out("g"), resume="yes")', RAISES),
    ]
    paired = {
        "empty": "[], []", "one": "[1], [2]", "unequal": "[1, 2, 3], [1, 2]",
        "nan": '[1, float("nan"), 3], [1, 2, 3]', "inf": '[1, float("inf"), 3], [1, 2, 3]',
        "text": '["a", "b"], [1, 2]', "nested": "[[1], [2]], [1, 2]", "loop": "LOOP, LOOP",
        "huge_values": "[1e308, -1e308, 1e308], [-1e308, 1e308, 0]",
        "million": "[1.0] * 1000000, [2.0] * 1000000",
        "most": "[float(i % 7) for i in range(100000)], [float(i % 5) for i in range(100000)]",
        "level_0": "[1, 2, 3], [2, 3, 4], level=0", "level_1": "[1, 2, 3], [2, 3, 4], level=1",
        "level_nan": '[1, 2, 3], [2, 3, 4], level=float("nan")',
        "resamples_0": "[1, 2, 3], [2, 3, 4], resamples=0",
        "resamples_huge": "[1, 2, 3], [2, 3, 4], resamples=10**12",
        "method": '[1, 2, 3], [2, 3, 4], method="magic"',
        "strata_short": "[1, 2, 3], [2, 3, 4], strata=[0]",
        "strata_text": '[1, 2, 3], [2, 3, 4], strata=["a", "b", LOOP]',
        "ok_short": "[1, 2, 3], [2, 3, 4], a_ok=[True]",
        "ok_text": '[1, 2, 3], [2, 3, 4], a_ok="yes"',
        "seed_negative": "[1, 2, 3], [2, 3, 4], seed=-1",
        "seed_overflow": "[1, 2, 3], [2, 3, 4], seed=2**70",
    }
    # a value that is not finite is a metric never reached, and fewer pairs than a verdict needs
    # are inconclusive: both are answers, not errors
    succeeds = {"most", "huge_values", "seed_negative", "empty", "one", "nan", "inf"}
    for name, args in paired.items():
        out.append((f"compare_paired({name})", "", f"tb.compare_paired({args})",
                    "any" if name in succeeds else RAISES))
    out += [
        ("identify(holdout=-1)", "", 'tb.identify(tb.run(PAPER, {"duration_s": 20}), holdout=-1)', RAISES),
        ("identify(holdout=1)", "", 'tb.identify(tb.run(PAPER, {"duration_s": 20}), holdout=1)', RAISES),
        ("identify(holdout=nan)", "",
         'tb.identify(tb.run(PAPER, {"duration_s": 20}), holdout=float("nan"))', RAISES),
        ("identify(a bad log.csv)",
         'os.makedirs(run_out("bad"), exist_ok=True); open(run_out("bad") + "/log.csv", "w").write("t\\nnan\\n")',
         'tb.identify(run_out("bad") + "/log.csv")', RAISES),
        ("identify(a short run)", "", 'tb.identify(tb.run(LINE, {"duration_s": 0.1}))', RAISES),
        ("report(an empty folder)", 'os.makedirs(run_out("e"), exist_ok=True)',
         'tb.report(run_out("e"))', RAISES),
        ("report(a run with a cut log)",
         'tb.run(LINE, out=run_out("cut")); p = run_out("cut") + "/log.csv"; '
         't = open(p).read(); open(p, "w").write(t[: len(t) // 2])',
         'tb.report(run_out("cut"))', "any"),
        ("report(a run with a broken metrics.json)",
         'tb.run(LINE, out=run_out("mj")); open(run_out("mj") + "/metrics.json", "w").write("{")',
         'tb.report(run_out("mj"))', RAISES),
        ("log_columns(extra)", "", "tb.log_columns(1)", RAISES),
        ("metric_names(extra)", "", "tb.metric_names(x=1)", RAISES),
        ("run(scenario=None)", "", "tb.run(None)", RAISES),
        ("run(a Scenario and overrides)", "", 'tb.run(tb.load_scenario(LINE), {"duration_s": -1})',
         RAISES),
        ("Result log after the run", "", 'r = tb.run(LINE); r.log["t_s"][0] = 5; r.metrics_json', "ok"),
    ]
    return out


CHILD = """
{prelude}
{setup}
try:
    result = eval(compile({call!r}, "<call>", "exec"))
    print(json.dumps({{"outcome": "returned"}}))
except BaseException as e:
    print(json.dumps({{"outcome": "raised", "type": type(e).__name__, "message": str(e)[:300]}}))
"""


def run_case(python, env, scratch, tree, index, case, timeout):
    name, setup, call, expect = case
    folder = Path(scratch) / f"case{index}"
    folder.mkdir(parents=True, exist_ok=True)
    code = CHILD.format(prelude=PRELUDE.format(root=str(tree), scratch=str(folder)),
                        setup=textwrap.dedent(setup), call=call)
    t0 = time.time()
    try:
        p = subprocess.run([python, "-c", code], capture_output=True, timeout=timeout, env=env,
                           cwd=folder, text=True, errors="replace")
        rc, stdout, stderr = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, stdout, stderr = None, str(e.stdout or ""), str(e.stderr or "")
    seconds = time.time() - t0
    last = stdout.strip().splitlines()[-1] if stdout.strip() else ""
    try:
        said = json.loads(last)
    except ValueError:
        said = None
    if rc is None:
        verdict = "hang"
    elif rc != 0 or said is None:
        verdict = f"crash(rc={rc})"
    elif said["outcome"] == "returned":
        verdict = "ok" if expect in ("ok", "any") else "wrong success"
    elif expect == "ok":
        verdict = f"raised {said['type']} where it must succeed"
    elif expect == "any" or said["type"] in expect:
        verdict = "ok"
    else:
        verdict = f"raised {said['type']}"
    return index, name, call, verdict, said, stdout + stderr, seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--python", default=sys.executable, help="the interpreter the module is for")
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds a call may take")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="calls run at once")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    out = Path(args.out)
    (out / "failures").mkdir(parents=True, exist_ok=True)
    scratch = tempfile.mkdtemp(prefix="twistbench-attack-")
    # the calls read and may write a copy of the inputs, never the tree itself
    tree = Path(scratch) / "tree"
    for folder in ("scenarios", "models", "tests/data", "tests/python/data"):
        shutil.copytree(ROOT / folder, tree / folder)
    # the children run in scratch folders: PYTHONPATH's entries made absolute
    paths = [str(Path(p).resolve()) for p in os.environ.get("PYTHONPATH", "").split(":") if p]
    env = {**os.environ, "TWISTBENCH_PLOT_PYTHON": "/bin/false", "PYTHONPATH": ":".join(paths)}
    all_cases = cases()
    counts, raised = {}, {}
    started = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(run_case, args.python, env, scratch, tree, i, c, args.timeout)
                   for i, c in enumerate(all_cases)]
        for future in concurrent.futures.as_completed(futures):
            index, name, call, verdict, said, output, seconds = future.result()
            counts[verdict] = counts.get(verdict, 0) + 1
            if said and said["outcome"] == "raised":
                raised[said["type"]] = raised.get(said["type"], 0) + 1
            if verdict != "ok":
                keep = out / "failures" / f"case{index}"
                keep.mkdir(parents=True, exist_ok=True)
                (keep / "call.txt").write_text(f"{name}\n{call}\n")
                (keep / "output.txt").write_text(output[-20000:])
                print(f"{name}: {verdict} after {seconds:.1f} s", flush=True)
    shutil.rmtree(scratch, ignore_errors=True)
    summary = {"calls": len(all_cases), "seconds": round(time.time() - started),
               "outcomes": dict(sorted(counts.items())), "raised": dict(sorted(raised.items()))}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))
    return 0 if counts.get("ok", 0) == len(all_cases) else 1


if __name__ == "__main__":
    sys.exit(main())

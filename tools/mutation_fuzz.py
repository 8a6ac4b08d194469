#!/usr/bin/env python3
"""A black-box mutation fuzzer of the `twistbench` CLI (docs/limits.md, "Fuzzing").

It knows nothing of twistbench's code: it takes the bundled scenarios and studies as text,
mutates them (numbers made huge, tiny, negative, zero, NaN or not numbers; lines deleted,
doubled, swapped or cut; indentation and brackets broken; keys renamed), writes each mutant into
a scratch copy of the bundled tree (so relative paths still resolve) and runs the command a user
would run on it (`run`, `batch` on one shard in 16, or `compare`), with a time limit.

A case passes when the command exits 0, 1 or 2 within the limit and prints no sanitizer report,
no "terminate called" and no "Assertion"; when a refusal (exit 2) says where, at FILE:LINE:COL
or the file it could not read; when exit 0 left its outputs (a run's metrics.json, log.csv and
scenario.yaml; a batch's journal; a comparison's compare.json); and when a mutant whose last change
renamed a key to one no schema has (`KEYx`) is refused, exit 2 (a wrong success otherwise).
Anything else (a signal, another exit code, a hang past --timeout) is kept with its mutant,
command and output under --out/failures/.

    tools/mutation_fuzz.py --cli build/tools/twistbench --cases 2000 --seed 1 -j 2 --out /tmp/mf
"""
import argparse
import concurrent.futures
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")
EXTREMES = ["0", "-0", "-1", "1e-300", "1e300", "1e308", "-1e308", "4294967296", "9e18",
            "nan", ".nan", ".inf", "-.inf", "0x10", "1e-9", "123456789", "2147483648", "-2147483649",
            "\"\"", "[]", "{}", "~", "true", "'1'", "1_000", "1e999"]


def mutate_number(text, rng):
    matches = list(NUMBER.finditer(text))
    if not matches:
        return text
    m = rng.choice(matches)
    value = m.group(0)
    choice = rng.random()
    if choice < 0.5:
        new = rng.choice(EXTREMES)
    elif choice < 0.75:
        try:
            new = repr(float(value) * 10 ** rng.randint(-12, 12))
        except ValueError:
            new = "0"
    else:
        new = "-" + value if not value.startswith("-") else value[1:]
    return text[:m.start()] + new + text[m.end():]


def mutate_lines(text, rng):
    lines = text.split("\n")
    if len(lines) < 2:
        return text
    i = rng.randrange(len(lines))
    j = rng.randrange(len(lines))
    op = rng.randrange(7)
    if op == 0:
        del lines[i]
    elif op == 1:
        lines.insert(i, lines[j])
    elif op == 2:
        lines[i], lines[j] = lines[j], lines[i]
    elif op == 3:
        lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
    elif op == 4:
        lines[i] = " " * rng.randint(0, 6) + lines[i].lstrip()
    elif op == 5:
        return "\n".join(lines[:i])  # cut short
    else:
        lines[i] = lines[i] * rng.randint(2, 4)
    return "\n".join(lines)


def mutate_chars(text, rng):
    if not text:
        return text
    i = rng.randrange(len(text))
    op = rng.randrange(4)
    junk = rng.choice(["[", "]", "{", "}", ":", ",", "&a", "*a", "<<: *a", "!!binary", "\t",
                       "\x00", "\xff", "-", "#", "'", '"', "|", ">", "%YAML 1.2\n---\n"])
    if op == 0:
        return text[:i] + junk + text[i:]
    if op == 1:
        return text[:i] + text[i + 1:]
    if op == 2:
        return rename_key(text, rng)[0]
    return text[:i] + text[i:i + rng.randint(1, 40)] * rng.randint(2, 50) + text[i:]


KEY = re.compile(r"^(\s*-?\s*)([A-Za-z_]+):", re.M)


def rename_key(text, rng):
    """A key at the start of a line renamed; with it, whether the new name is one no schema
    has (the key with an x after it), so that the command must refuse the file."""
    keys = list(KEY.finditer(text))
    if not keys:
        return text, False
    m = rng.choice(keys)
    k = m.group(2)
    new = rng.choice([k + "x", k[:-1], k.upper(), k + ": " + k])
    return text[:m.start(2)] + new + text[m.end(2):], new == k + "x"


def mutate(text, rng):
    """The mutant, and whether it must be refused: its last change gave a key a name no schema
    has (a key renamed `KEYx` is unknown wherever it is)."""
    must_refuse = False
    for _ in range(rng.randint(1, 4)):
        r = rng.random()
        if r < 0.12:
            text, must_refuse = rename_key(text, rng)
            continue
        must_refuse = False
        text = (mutate_number if r < 0.55 else mutate_lines if r < 0.8 else mutate_chars)(text, rng)
    return text, must_refuse


def command_for(cli, path, out):
    rel = str(path)
    if "/studies/" in rel:
        # one shard in 16 of the runs: the study is still loaded and enumerated whole, and a
        # case stays within minutes when a mutant asks for hundreds of Bullet runs
        return [cli, "batch", rel, "--out", str(out), "-q", "--shard", "0/16"]
    if "/ci/" in rel:
        return [cli, "compare", rel, "--out", str(out)]
    return [cli, "run", rel, "--out", str(out), "--no-plots", "-q"]


BAD_OUTPUT = ("Sanitizer", "terminate called", "Assertion", "core dumped", "Segmentation")
# a refusal names where: FILE:LINE:COL (or --set:N:COL), or the file it could not read
LOCATED = re.compile(r"(\.yaml|\.csv|--set):\d+:\d+|cannot read |cannot open ")
# what exit 0 must have written: a run's metrics, a study's summary
OUTPUTS = {"run": ["metrics.json", "log.csv", "scenario.yaml"],
           "batch": ["journal.csv", "fingerprint.txt"],
           "compare": ["compare.json", "compare.md", "report.html"]}


def judge(kind, rc, output, run_out, must_refuse):
    """The verdict on one case: "ok", or what went wrong."""
    if rc is None:
        return "timeout"
    if rc not in (0, 1, 2) or any(b in output for b in BAD_OUTPUT):
        return f"crash(rc={rc})"
    if must_refuse and rc != 2:
        return f"wrong success(rc={rc}: an unknown key was not refused)"
    if rc == 2 and not LOCATED.search(output):
        return "unlocated refusal"
    if rc == 0:
        missing = [f for f in OUTPUTS[kind] if not (run_out / f).is_file()]
        if missing:
            return f"wrong success(rc=0 without {', '.join(missing)})"
    return "ok"


def run_case(cli, scratch, case, seed, mutant, must_refuse, timeout):
    path = seed.with_name(f"_mutant_{case}.yaml")
    path.write_text(mutant, errors="surrogateescape")
    run_out = scratch / "out" / f"case{case}"
    cmd = command_for(cli, path, run_out)
    kind = cmd[1]
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, timeout=timeout, cwd=scratch,
                           env={**os.environ, "TWISTBENCH_PLOT_PYTHON": "/bin/false"})
        rc, output = p.returncode, (p.stdout + p.stderr).decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        rc, output = None, ((e.stdout or b"") + (e.stderr or b"")).decode(errors="replace")
    verdict = judge(kind, rc, output, run_out, must_refuse)
    path.unlink()
    shutil.rmtree(run_out, ignore_errors=True)
    return case, seed, cmd, rc, output, verdict, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cli", required=True)
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds a case may take")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="cases run at once")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    cli = str(Path(args.cli).resolve())
    out = Path(args.out)
    (out / "failures").mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix="twistbench-mutants-"))
    for folder in ("scenarios", "models", "tests/data"):
        shutil.copytree(ROOT / folder, scratch / folder)
    seeds = sorted(p for p in (scratch / "scenarios").rglob("*.yaml"))
    # every mutant is drawn before any runs, so the cases do not depend on --jobs
    rng = random.Random(args.seed)
    cases = []
    for case in range(args.cases):
        seed = rng.choice(seeds)
        cases.append((case, seed) + mutate(seed.read_text(), rng))
    counts = {}
    refused_as_expected = 0
    started = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(run_case, cli, scratch, case, seed, mutant, must, args.timeout)
                   for case, seed, mutant, must in cases]
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            case, seed, cmd, rc, output, verdict, seconds = future.result()
            key = verdict if verdict != "ok" else f"exit {rc}"
            counts[key] = counts.get(key, 0) + 1
            if verdict == "ok" and cases[case][3]:
                refused_as_expected += 1
            if verdict != "ok":
                keep = out / "failures" / f"case{case}"
                keep.mkdir(parents=True, exist_ok=True)
                (keep / "mutant.yaml").write_text(cases[case][2], errors="surrogateescape")
                (keep / "seed.txt").write_text(str(seed.relative_to(scratch)) + "\n")
                (keep / "command.txt").write_text(" ".join(cmd) + "\n")
                (keep / "output.txt").write_text(output[-20000:])
                print(f"case {case}: {verdict} after {seconds:.1f} s: "
                      f"{seed.relative_to(scratch)}", flush=True)
            if done % 100 == 0:
                print(f"{done} cases, {time.time() - started:.0f} s: {counts}", flush=True)
    summary = {"cases": args.cases, "seed": args.seed, "timeout_s": args.timeout,
               "jobs": args.jobs, "seconds": round(time.time() - started),
               "outcomes": dict(sorted(counts.items())),
               "unknown_keys_refused": refused_as_expected,
               "unknown_keys": sum(1 for c in cases if c[3])}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))
    shutil.rmtree(scratch, ignore_errors=True)
    bad = sum(v for k, v in counts.items() if not k.startswith("exit"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

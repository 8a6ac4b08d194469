#!/usr/bin/env python3
"""A black-box mutation fuzzer of the `twistbench` CLI (docs/limits.md, "Fuzzing").

It knows nothing of twistbench's code: it takes the bundled scenarios and studies as text,
mutates them (numbers made huge, tiny, negative, zero, NaN or not numbers; lines deleted,
doubled, swapped or cut; indentation and brackets broken; keys renamed), writes each mutant into
a scratch copy of the bundled tree (so relative paths still resolve) and runs the command a user
would run on it (`run`, `batch` on one shard in 16, or `compare`), with a time limit.

A case passes when the command exits 0, 1 or 2 within the limit and prints no sanitizer report,
no "terminate called" and no "Assertion". Anything else (a signal, another exit code, a hang
past --timeout) is kept with its mutant, command and output under --out/failures/.

    tools/mutation_fuzz.py --cli build/tools/twistbench --cases 2000 --seed 1 --out /tmp/mf
"""
import argparse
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
        keys = re.findall(r"^\s*([A-Za-z_]+):", text, re.M)
        if keys:
            k = rng.choice(keys)
            return text.replace(k + ":", rng.choice([k + "x", k[:-1], k.upper(), k + ": " + k]) + ":", 1)
        return text
    return text[:i] + text[i:i + rng.randint(1, 40)] * rng.randint(2, 50) + text[i:]


def mutate(text, rng):
    for _ in range(rng.randint(1, 4)):
        r = rng.random()
        text = (mutate_number if r < 0.55 else mutate_lines if r < 0.8 else mutate_chars)(text, rng)
    return text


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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cli", required=True)
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds a case may take")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    cli = str(Path(args.cli).resolve())
    out = Path(args.out)
    (out / "failures").mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix="twistbench-mutants-"))
    for folder in ("scenarios", "models", "tests/data"):
        shutil.copytree(ROOT / folder, scratch / folder)
    seeds = sorted(p for p in (scratch / "scenarios").rglob("*.yaml"))
    rng = random.Random(args.seed)
    counts = {}
    started = time.time()
    for case in range(args.cases):
        seed = rng.choice(seeds)
        mutant = mutate(seed.read_text(), rng)
        path = seed.with_name(f"_mutant_{case}.yaml")
        path.write_text(mutant, errors="surrogateescape")
        run_out = scratch / "out" / f"case{case}"
        cmd = command_for(cli, path, run_out)
        t0 = time.time()
        try:
            p = subprocess.run(cmd, capture_output=True, timeout=args.timeout, cwd=scratch,
                               env={**os.environ, "TWISTBENCH_PLOT_PYTHON": "/bin/false"})
            rc, output = p.returncode, (p.stdout + p.stderr).decode(errors="replace")
            verdict = ("ok" if rc in (0, 1, 2) and not any(b in output for b in BAD_OUTPUT)
                       else f"crash(rc={rc})")
        except subprocess.TimeoutExpired as e:
            rc, output = None, ((e.stdout or b"") + (e.stderr or b"")).decode(errors="replace")
            verdict = "timeout"
        seconds = time.time() - t0
        key = verdict if verdict != "ok" else f"exit {rc}"
        counts[key] = counts.get(key, 0) + 1
        if verdict != "ok":
            keep = out / "failures" / f"case{case}"
            keep.mkdir(parents=True, exist_ok=True)
            (keep / "mutant.yaml").write_text(mutant, errors="surrogateescape")
            (keep / "seed.txt").write_text(str(seed.relative_to(scratch)) + "\n")
            (keep / "command.txt").write_text(" ".join(cmd) + "\n")
            (keep / "output.txt").write_text(output[-20000:])
            print(f"case {case}: {verdict} after {seconds:.1f} s: {seed.relative_to(scratch)}",
                  flush=True)
        path.unlink()
        shutil.rmtree(run_out, ignore_errors=True)
        if (case + 1) % 100 == 0:
            print(f"{case + 1} cases, {time.time() - started:.0f} s: {counts}", flush=True)
    summary = {"cases": args.cases, "seed": args.seed, "timeout_s": args.timeout,
               "seconds": round(time.time() - started), "outcomes": counts}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))
    shutil.rmtree(scratch, ignore_errors=True)
    bad = sum(v for k, v in counts.items() if not k.startswith("exit"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

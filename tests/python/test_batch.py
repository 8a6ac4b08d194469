"""twistbench.batch: a study's results table, progress, cancelling and Ctrl-C, vs the CLI."""
import csv
import math
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import twistbench
from conftest import BUILD_DIR, DATA, SCENARIOS, run_cli

SMOKE = SCENARIOS / "studies" / "cluster_smoke.yaml"


def test_batch_returns_results_csv_and_reports_progress(tmp_path):
    seen = []
    r = twistbench.batch(SMOKE, jobs=2, out=tmp_path / "py", progress=seen.append)
    assert (r.study, r.outcome, r.runs, r.done, r.failed) == ("cluster_smoke", "ok", 6, 6, 0)
    assert r.out == tmp_path / "py"
    assert len(r) == 6
    # after each run, then once at the end
    assert [p["finished"] for p in seen] == [1, 2, 3, 4, 5, 6, 6]
    assert [p["last"] for p in seen] == [False] * 6 + [True]
    assert all(p["total"] == 6 for p in seen)
    # the table is results.csv, with numbers as numbers
    with open(tmp_path / "py" / "results.csv", newline="") as f:
        written = list(csv.DictReader(f))
    assert [row["run_id"] for row in r.rows] == [int(w["run_id"]) for w in written]
    for row, w in zip(r.rows, written):
        assert list(row) == list(w)
        assert row["controller"] == w["controller"] and row["status"] == "ok"
        assert row["seed"] == int(w["seed"])
        assert row["rms_Lh_e_m"] == float(w["rms_Lh_e_m"])
        assert row["controller.ke[0]"] == float(w["controller.ke[0]"])
    assert r.columns["controller"] == ["stsmc", "smc"] * 3
    assert set(twistbench.metric_names()) <= set(r.columns)


def test_batch_writes_what_the_cli_writes(tmp_path):
    run_cli("batch", SMOKE, "-j2", "--out", tmp_path / "cli", "-q")
    twistbench.batch(SMOKE, jobs=1, out=tmp_path / "py")
    for name in ("results.csv", "summary.json", "summary.md"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_results_to_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    df = twistbench.batch(SMOKE, jobs=2, out=tmp_path).to_pandas()
    assert len(df) == 6
    means = df.groupby("controller")["rms_Lh_e_m"].mean()
    assert set(means.index) == {"stsmc", "smc"}
    assert all(math.isfinite(v) for v in means)


def test_a_bad_study_raises_scenario_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"name: bad\nbase: {SCENARIOS / 'paper_path.yaml'}\nseed: 1\n"
                   "sweeps:\n  - key: controller.nope\n    values: [1, 2]\n")
    with pytest.raises(twistbench.ScenarioError) as caught:
        twistbench.batch(bad, out=tmp_path / "out")
    assert caught.value.errors
    assert all(line.startswith(f"{bad}:") for line in caught.value.errors)


def test_an_exception_in_progress_stops_the_batch_and_resume_finishes_it(tmp_path):
    class Stop(Exception):
        pass

    def progress(p):
        if p["finished"] >= 2:
            raise Stop()

    with pytest.raises(Stop):
        twistbench.batch(SMOKE, jobs=1, out=tmp_path, progress=progress)
    journal = (tmp_path / "journal.csv").read_text().splitlines()
    assert 1 + 2 <= len(journal) < 1 + 6  # the header, the runs that finished
    assert not (tmp_path / "results.csv").exists()
    r = twistbench.batch(SMOKE, jobs=1, out=tmp_path, resume=True)
    assert (r.outcome, r.done) == ("ok", 6)


def test_ctrl_c_stops_a_batch_cleanly(tmp_path):
    # a child Python runs a slow study; SIGINT after its first finished run must end it with
    # KeyboardInterrupt once the runs in progress finish, leaving a journal to resume from
    script = textwrap.dedent(f"""
        import sys, time, twistbench
        def progress(p):
            print("finished", p["finished"], flush=True)
        t0 = time.monotonic()
        try:
            twistbench.batch({str(DATA / 'slow_study.yaml')!r}, jobs=2, out={str(tmp_path)!r},
                             progress=progress)
        except KeyboardInterrupt as e:
            print("interrupted:", e, flush=True)
            sys.exit(42)
        print("not interrupted", flush=True)
    """)
    env = dict(os.environ)
    env.setdefault("PYTHONPATH", str(BUILD_DIR / "python"))
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env)
    first = child.stdout.readline()
    assert first.startswith("finished"), first + child.stderr.read()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    assert child.returncode == 42, out + err
    assert "interrupted:" in out and "--resume" in out
    journal = (tmp_path / "journal.csv").read_text().splitlines()
    assert 2 <= len(journal) < 1 + 12
    assert not (tmp_path / "results.csv").exists()


def test_batch_gives_the_summarys_paired_comparisons(tmp_path):
    r = twistbench.batch(SMOKE, jobs=2, out=tmp_path / "py")
    assert r.summary["study"] == "cluster_smoke"
    c = next(c for c in r.comparisons if c["metric"] == "rms_Lh_e_m")
    assert (c["a"], c["b"]) == ("stsmc", "smc")
    # the mean difference is the mean of the per-draw differences of the rows
    a = [row["rms_Lh_e_m"] for row in r.rows if row["controller"] == "stsmc"]
    b = [row["rms_Lh_e_m"] for row in r.rows if row["controller"] == "smc"]
    assert c["pairs"] == len(a) == 3
    assert c["mean_diff"]["estimate"] == pytest.approx(sum(x - y for x, y in zip(a, b)) / 3)
    assert c["verdict"] == "inconclusive"  # 3 pairs are fewer than any verdict is given from


def test_compare_paired_decides_only_outside_its_interval():
    better = twistbench.compare_paired([0.1 + 0.01 * i for i in range(10)], [0.5] * 10)
    assert better["verdict"] == "better" and better["mean_diff"]["hi"] < 0
    assert better["p_better"]["estimate"] == 1.0
    same = twistbench.compare_paired([1.0 + d for d in (-0.1, 0.1) * 5], [1.0] * 10)
    assert same["verdict"] == "inconclusive"
    assert same["mean_diff"]["lo"] < 0 < same["mean_diff"]["hi"]
    # a run not ok ranks last in P(a better) and is left out of the differences
    lost = twistbench.compare_paired([0.1, 0.2], [0.3, 0.1], a_ok=[True, False])
    assert (lost["pairs"], lost["a_not_ok"], lost["p_better"]["estimate"]) == (1, 1, 0.5)
    with pytest.raises(ValueError, match="same length"):
        twistbench.compare_paired([1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="level"):
        twistbench.compare_paired([1.0], [1.0], level=1.5)
    # a list of the wrong type is a TypeError that says so, not pybind11's "Unable to cast"
    with pytest.raises(TypeError, match="strata must be a list of integers"):
        twistbench.compare_paired([1.0, 2.0], [1.0, 2.0], strata=["a", [1]])
    with pytest.raises(TypeError, match="a_ok must be a list of bools"):
        twistbench.compare_paired([1.0, 2.0], [1.0, 2.0], a_ok="yes")
    # a study's most runs, no more: the BCa jackknife takes time in their square
    with pytest.raises(ValueError, match="at most 100000 values"):
        twistbench.compare_paired([1.0] * 100001, [2.0] * 100001)

"""twistbench.run: results, the log and metrics tables, and byte-identical files vs the CLI."""
import json
import math

import numpy as np
import pytest

import twistbench
from conftest import SCENARIOS, run_cli


@pytest.fixture(scope="module")
def paper_run():
    return twistbench.run(SCENARIOS / "paper_path.yaml")


def test_a_run_has_status_log_and_metrics(paper_run):
    r = paper_run
    assert r.status == "ok" and r.ok and r.reason == ""
    assert r.scenario.name == "paper_path"
    header = r.log_csv.splitlines()[0].split(",")
    assert list(r.log) == header == [c[0] for c in twistbench.log_columns()]
    n = len(r.log["t_s"])
    assert n > 1000 and n == json.loads(r.metrics_json)["periods"]
    for name, values in r.log.items():
        if name == "active_disturbances":
            assert values == [""] * n
        else:
            assert isinstance(values, np.ndarray) and values.dtype == np.float64
            assert values.shape == (n,)
    assert np.allclose(np.diff(r.log["t_s"]), 0.1)
    assert list(r.metrics) == twistbench.metric_names()


def test_metrics_are_metrics_jsons(paper_run):
    written = json.loads(paper_run.metrics_json)
    assert written["status"] == paper_run.status
    for name, value in paper_run.metrics.items():
        if written["metrics"][name] is None:
            assert math.isnan(value)
        else:
            assert value == written["metrics"][name]
    assert set(paper_run.feedback_metrics) == set(written["feedback_view"])


def test_the_log_is_log_csv_parsed(paper_run):
    rows = [line.split(",") for line in paper_run.log_csv.splitlines()[1:]]
    lh = np.array([float(row[list(paper_run.log).index("Lh_e_m")]) for row in rows])
    assert np.array_equal(lh, paper_run.log["Lh_e_m"])


@pytest.mark.parametrize("scenario, sets", [
    ("paper_path.yaml", []),
    ("paper_path_bullet.yaml", ["duration_s=15"]),
    ("step_turn.yaml", ["controller.type=smc"]),
])
def test_python_and_cli_write_byte_identical_files(tmp_path, scenario, sets):
    args = []
    for s in sets:
        args += ["--set", s]
    run_cli("run", SCENARIOS / scenario, *args, "--out", tmp_path / "cli", "-q", "--no-plots")
    r = twistbench.run(SCENARIOS / scenario, overrides=sets, out=tmp_path / "py")
    assert r.out == tmp_path / "py"
    for name in ("log.csv", "metrics.json", "scenario.yaml"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert r.log_csv.encode() == (tmp_path / "cli" / "log.csv").read_bytes()


def test_run_of_a_scenario_object_with_more_overrides():
    s = twistbench.load_scenario(SCENARIOS / "paper_path.yaml", {"duration_s": 20})
    r = twistbench.run(s, overrides={"controller.type": "smc"})
    assert r.scenario.overrides == ["duration_s=20", "controller.type=smc"]
    assert r.scenario.controller == "smc"
    assert r.log["t_s"][-1] == pytest.approx(20.0)


def test_a_lost_robot_is_reported(tmp_path):
    r = twistbench.run(SCENARIOS / "step_turn.yaml",
                       ["duration_s=20", "metrics.transient_s=5", "limits.lost_Lh_e_m=0.001", "limits.lost_after_s=1"])
    assert r.status == "lost" and not r.ok
    assert r.reason


def test_out_refuses_a_folder_that_is_not_a_runs(tmp_path):
    (tmp_path / "precious.txt").write_text("keep me")
    with pytest.raises(ValueError, match="out: "):
        twistbench.run(SCENARIOS / "paper_path.yaml", {"duration_s": 20}, out=tmp_path)
    assert (tmp_path / "precious.txt").read_text() == "keep me"


def test_out_that_cannot_be_written_is_refused_before_the_run(tmp_path):
    # an empty path, a place that takes no file: refused before simulating, not after
    for out, why in (("", "out: the folder name is empty"),
                     ("/proc/twistbench_out", "out: cannot create /proc/twistbench_out")):
        with pytest.raises(ValueError, match=why):
            twistbench.run(SCENARIOS / "paper_path.yaml", {"duration_s": 20}, out=out)


def test_to_pandas(paper_run):
    pd = pytest.importorskip("pandas")
    df = paper_run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(paper_run.log)
    assert len(df) == len(paper_run.log["t_s"])
    assert df["Lh_e_m"].abs().max() == pytest.approx(np.abs(paper_run.log["Lh_e_m"]).max())


def test_the_gil_is_released_while_running():
    import threading
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=tick)
    t.start()
    try:
        twistbench.run(SCENARIOS / "paper_path_bullet.yaml", {"duration_s": 20})
    finally:
        stop.set()
        t.join()
    # the Bullet run takes a good fraction of a second: the other thread ran meanwhile
    assert len(ticks) > 20

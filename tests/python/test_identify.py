"""twistbench.identify and `twistbench identify`: the same fit from a Result, a folder and the
CLI; known parameters recovered; a log that cannot be fitted refused."""
import json
import os

import pytest

import twistbench
from conftest import SCENARIOS, run_cli

STEPS = SCENARIOS / "identify" / "steps.yaml"
LASER = [0.2604, 0.2509, -0.0005, 0.9965, 0.0026, 1.0768]


def with_theta(theta):
    o = {"robot.backend": "dynamic", "robot.firmware": "ideal"}
    o.update({f"robot.dynamic.theta[{i}]": t for i, t in enumerate(theta)})
    return o


def test_identify_recovers_the_theta_it_was_run_with():
    fit = twistbench.identify(twistbench.run(STEPS, with_theta(LASER)))
    for i in (0, 1, 3, 5):
        assert fit["theta"][i] == pytest.approx(LASER[i], rel=0.01)
    assert fit["tau_v_s"] == pytest.approx(LASER[0] / LASER[3], rel=0.01)
    assert fit["nrmse"]["v_holdout"] < 0.01
    assert len(fit["v_pred_mps"]) == fit["rows"]["fit"] + fit["rows"]["holdout"]
    assert "backend: dynamic" in fit["robot_dynamic"]


def test_the_cli_writes_what_python_returns(tmp_path):
    out = tmp_path / "run"
    run_cli("run", STEPS, "--out", out, "-q", "--no-plots", "--no-report",
            "--set", "robot.backend=kinematic")
    done = run_cli("identify", out, "--no-plots")
    assert "th1 =" in done.stdout and "time constant" in done.stdout
    written = json.loads((out / "identify.json").read_text())
    fit = twistbench.identify(out)
    assert written["theta"] == fit["theta"]
    assert (out / "identify.csv").read_text().splitlines()[0].startswith("t_s,v_cmd_mps,v_mps")


def test_an_ideal_robot_has_no_lag_to_fit(tmp_path):
    r = twistbench.run(STEPS, {"robot.backend": "kinematic", "robot.firmware": "ideal"})
    with pytest.raises(ValueError, match="no lag to fit"):
        twistbench.identify(r)
    (tmp_path / "log.csv").write_text("t_s,v_cmd_mps\n0,0\n")
    done = run_cli("identify", tmp_path, check=False)
    assert done.returncode == 2
    assert "log.csv:1:1: missing columns w_cmd_radps" in done.stderr


def test_a_log_that_is_not_a_regular_file_is_refused_not_read(tmp_path):
    # a FIFO no one writes would block the read for ever; a path too long is the system's OSError
    fifo = tmp_path / "log.csv"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="log.csv: is not a regular file"):
        twistbench.identify(fifo)
    with pytest.raises(ValueError, match="is not a regular file"):
        twistbench.identify("/dev/zero")
    with pytest.raises(OSError, match="File name too long"):
        twistbench.identify("/tmp/" + "a" * 5000)
    done = run_cli("identify", tmp_path, check=False)
    assert done.returncode == 2 and "is not a regular file" in done.stderr

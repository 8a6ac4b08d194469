"""twistbench.load_scenario: valid scenarios, overrides, and the same error lines as the CLI."""
import pytest

import twistbench
from conftest import SCENARIOS, run_cli


def test_loads_the_papers_scenario():
    s = twistbench.load_scenario(SCENARIOS / "paper_path.yaml")
    assert s.name == "paper_path"
    assert s.controller == "stsmc"
    assert s.backend == "kinematic"
    assert s.duration_s > 0
    assert s.period_s == pytest.approx(0.1)
    assert s.overrides == []
    assert "name: paper_path" in s.effective_yaml


def test_takes_a_str_path_and_overrides_as_a_dict_or_a_list():
    a = twistbench.load_scenario(str(SCENARIOS / "paper_path.yaml"),
                                 overrides={"duration_s": 20, "controller.type": "smc",
                                            "controller.ke[0]": 1.0, "robot.firmware": "ideal"})
    assert a.overrides == ["duration_s=20", "controller.type=smc", "controller.ke[0]=1.0", "robot.firmware=ideal"]
    assert (a.duration_s, a.controller) == (20, "smc")
    b = twistbench.load_scenario(SCENARIOS / "paper_path.yaml",
                                 ["duration_s=20", "controller.type=smc",
                                  "controller.ke[0]=1.0", "robot.firmware=ideal"])
    assert b.effective_yaml == a.effective_yaml


def test_errors_raise_scenario_error_with_the_clis_lines(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((SCENARIOS / "paper_path.yaml").read_text()
                   .replace("duration_s:", "duration_z:", 1) + "\nbogus_key: 1\n")
    # the same file through the CLI: one line per problem on stderr, then a summary line
    done = run_cli("run", bad, "--set", "controller.type=nope", "--out", tmp_path / "out",
                   check=False)
    assert done.returncode == 2
    cli_lines = done.stderr.splitlines()[:-1]
    assert len(cli_lines) >= 3
    with pytest.raises(twistbench.ScenarioError) as caught:
        twistbench.load_scenario(bad, overrides=["controller.type=nope"])
    e = caught.value
    assert isinstance(e, ValueError)
    assert e.errors == cli_lines
    assert e.args == ("\n".join(cli_lines),)
    assert e.file == str(bad)
    assert any(line.startswith(f"{bad}:") and ": bogus_key: " in line for line in e.errors)
    assert any(line.startswith("--set:1:") and "controller.type" in line for line in e.errors)


def test_a_missing_file_is_a_scenario_error(tmp_path):
    with pytest.raises(twistbench.ScenarioError) as caught:
        twistbench.load_scenario(tmp_path / "none.yaml")
    assert str(tmp_path / "none.yaml") in caught.value.errors[0]


def test_overrides_must_not_be_a_bare_string():
    with pytest.raises(TypeError):
        twistbench.load_scenario(SCENARIOS / "paper_path.yaml", overrides="duration_s=20")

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


def test_text_that_cannot_be_carried_is_refused_not_cut():
    # a NUL byte would cut the path short (it once loaded paper_path.yaml); a lone surrogate has
    # no UTF-8 form
    for bad in (str(SCENARIOS / "paper_path.yaml") + "\0junk", str(SCENARIOS / "paper\udc80.yaml")):
        with pytest.raises(ValueError, match=r"path: (holds a NUL byte|not valid text)"):
            twistbench.load_scenario(bad)
    path = SCENARIOS / "paper_path.yaml"
    with pytest.raises(ValueError, match=r"overrides\[name\]: holds a NUL byte"):
        twistbench.load_scenario(path, overrides={"name": "a\0b"})
    with pytest.raises(ValueError, match=r"overrides: an item: not valid text"):
        twistbench.load_scenario(path, overrides=["name=\udcff"])
    with pytest.raises(ValueError, match=r"expected a key path: keys joined by '.'"):
        twistbench.load_scenario(path, overrides={"name=x": "y"})


def test_an_override_value_is_a_single_value_and_a_key_path_is_bounded():
    path = SCENARIOS / "paper_path.yaml"
    deep = []
    deep.append(deep)  # a list holding itself once recursed until the interpreter died
    for value in (deep, [[[[1]]]], {"a": 1}, None):
        with pytest.raises(TypeError, match=r"a single value \(bool, int, float or str\)"):
            twistbench.load_scenario(path, overrides={"controller.ke": value})
    with pytest.raises(ValueError, match="a key path has at most 1000 characters"):
        twistbench.load_scenario(path, overrides={".".join(["a"] * 100000): 1})
    with pytest.raises(twistbench.ScenarioError, match="a key path has at most 32 keys"):
        twistbench.load_scenario(path, overrides=[".".join(["a"] * 40) + "=1"])


def test_what_the_loader_refuses_is_a_scenario_error_not_an_abort(tmp_path):
    # inputs that once passed the loader and tripped an assertion, killing the interpreter
    with pytest.raises(twistbench.ScenarioError, match="at least 0.001 m apart"):
        twistbench.load_scenario(SCENARIOS / "paper_path.yaml",
                                 overrides={"reference.waypoints_m[1][0]": 1e-200,
                                            "reference.waypoints_m[1][1]": 0})
    with pytest.raises(twistbench.ScenarioError, match="chassis's mass"):
        twistbench.load_scenario(SCENARIOS / "paper_path_bullet.yaml",
                                 overrides={"parameter_errors.mass.relative": -0.9})

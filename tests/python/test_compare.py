"""twistbench.compare: the verdict and its checks, as `twistbench compare` finds them."""
import math

import pytest

import twistbench
from conftest import DATA, run_cli


def test_a_passing_suite(tmp_path):
    v = twistbench.compare(DATA / "compare_small.yaml", out=tmp_path)
    assert v["passed"] and v["outcome"] == "ok"
    assert v["suite"] == "python_small"
    assert v["controllers"] == ["stsmc", "smc"]
    assert [s["name"] for s in v["scenarios"]] == ["../../../scenarios/paper_path.yaml",
                                                  "../../../scenarios/step_turn.yaml"]
    assert len(v["checks"]) == 4 and all(c["passed"] for c in v["checks"])
    for s in v["scenarios"]:
        assert [r["status"] for r in s["runs"]] == ["ok", "ok"]
        assert math.isfinite(s["metrics"]["stsmc"]["rms_Lh_e_m"])
    check = v["checks"][0]
    assert check["check"] == "stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s"
    assert check["lhs"] <= check["rhs"]
    assert (tmp_path / "compare.md").read_text() == v["markdown"]


def test_a_failing_check_fails_the_verdict_as_in_the_cli(tmp_path):
    v = twistbench.compare(DATA / "compare_fail.yaml", out=tmp_path / "py")
    assert not v["passed"] and v["outcome"] == "runs_failed"
    assert [c["passed"] for c in v["checks"]] == [True, False, True, False]
    failed = v["checks"][1]
    assert failed["check"] == "stsmc.rms_Lh_e_m < 0" and failed["rhs"] == 0
    done = run_cli("compare", DATA / "compare_fail.yaml", "--out", tmp_path / "cli", check=False)
    assert done.returncode == 1
    assert (tmp_path / "cli" / "compare.md").read_text() != ""


def test_a_bad_suite_raises_scenario_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nscenarios: []\ncontrollers: [stsmc]\nchecks: [nonsense]\n")
    with pytest.raises(twistbench.ScenarioError) as caught:
        twistbench.compare(bad, out=tmp_path / "out")
    assert caught.value.errors


def test_report_writes_the_page_the_cli_writes(tmp_path):
    twistbench.compare(DATA / "compare_small.yaml", out=tmp_path / "py")
    page = twistbench.report(tmp_path / "py", out=tmp_path / "page.html")
    assert page == str(tmp_path / "page.html")
    run_cli("report", tmp_path / "py", "--out", tmp_path / "cli.html")
    html = (tmp_path / "page.html").read_text()
    assert html == (tmp_path / "cli.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "Verdict: <span class=\"ok\">pass</span>" in html
    with pytest.raises(ValueError, match="not a run, study, comparison or tune folder"):
        twistbench.report(tmp_path)


def test_a_folder_not_a_comparisons_is_refused_before_anything_runs(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(ValueError, match="holds notes.txt, which no compare writes"):
        twistbench.compare(DATA / "compare_small.yaml", out=mine)
    assert sorted(p.name for p in mine.iterdir()) == [".lock", "notes.txt"]
    study = tmp_path / "study"
    twistbench.batch(DATA.parent.parent / "data" / "tune" / "line_study.yaml", out=study)
    with pytest.raises(ValueError, match="holds a batch's outputs"):
        twistbench.compare(DATA / "compare_small.yaml", out=study)
    # a comparison's own folder is taken again, and marked as one
    twistbench.compare(DATA / "compare_small.yaml", out=tmp_path / "c")
    twistbench.compare(DATA / "compare_small.yaml", out=tmp_path / "c")
    assert (tmp_path / "c" / ".twistbench-kind").read_text() == "compare\n"
    done = run_cli("compare", DATA / "compare_small.yaml", "--out", mine, check=False)
    assert done.returncode == 2 and "no compare writes" in done.stderr
    assert not (mine / "report.html").exists()
    with pytest.raises(ValueError, match="jobs must be 0"):
        twistbench.compare(DATA / "compare_small.yaml", out=tmp_path / "j", jobs=-1)
    # as run(out=...): a folder that cannot be made is refused before anything runs
    with pytest.raises(ValueError, match="cannot create /proc/x"):
        twistbench.compare(DATA / "compare_small.yaml", out="/proc/x")


def test_a_page_goes_only_to_an_html_file(tmp_path):
    twistbench.compare(DATA / "compare_small.yaml", out=tmp_path / "c")
    scenario = tmp_path / "notes.yaml"
    scenario.write_text("name: mine\n")
    with pytest.raises(ValueError, match="a page is written to an .html file"):
        twistbench.report(tmp_path / "c", out=scenario)
    with pytest.raises(ValueError, match="must not be empty"):
        twistbench.report(tmp_path / "c", out="")
    assert scenario.read_text() == "name: mine\n"
    done = run_cli("report", tmp_path / "c", "--out", scenario, check=False)
    assert done.returncode == 2 and scenario.read_text() == "name: mine\n"

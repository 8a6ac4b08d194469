#!/usr/bin/python3
"""`twistbench compare --junit FILE --markdown FILE` as a CI system reads it.

Runs the fast suites of tests/data/compare (kinematic robot only, well under a second each) and
parses the JUnit XML with xml.etree: its counts must add up (testsuites = sum of testsuite =
the testcase, failure and error elements) and match compare's verdict (the markdown's pass and
**FAIL** rows), its exit code and the numbers the suites are known to give. The markdown file
must be what compare printed.

Usage: compare_junit_test.py TWISTBENCH_BINARY SOURCE_DIR WORK_DIR
"""
import pathlib
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

failures = []


def expect(condition, what):
    if not condition:
        failures.append(what)
        print(f"FAIL: {what}", file=sys.stderr)


def verdict_rows(markdown):
    """The verdict table's rows: (check, scenario, controller cells, left, right, passed)."""
    rows = []
    table = markdown.split("## Verdict\n", 1)[1]
    for line in table.splitlines():
        if not line.startswith("| ") or line.startswith("| check |"):
            continue
        # cells split on | not escaped as \|
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        rows.append((cells[0].strip("`"), cells[1], cells[2:-3], cells[-3], cells[-2],
                     cells[-1] == "pass"))
    return rows


def int_attr(element, name):
    return int(element.attrib[name])


def run_suite(binary, source, work, name, expected_exit, expected):
    """Runs one suite; `expected` = (tests, failures, errors) of the whole report."""
    out = work / name
    junit, markdown = out / "reports" / "junit.xml", out / "compare_table.md"
    proc = subprocess.run([binary, "compare", str(source / "tests/data/compare" / f"{name}.yaml"),
                           "-j2", "--out", str(out / "compare"), "--junit", str(junit),
                           "--markdown", str(markdown)], capture_output=True, text=True)
    expect(proc.returncode == expected_exit,
           f"{name}: exit {proc.returncode}, expected {expected_exit}\n{proc.stderr}")
    md = markdown.read_text(encoding="utf-8")
    expect(md == proc.stdout, f"{name}: the --markdown file is not what compare printed")
    expect(md == (out / "compare" / "compare.md").read_text(encoding="utf-8"),
           f"{name}: the --markdown file is not compare.md")
    root = ET.parse(junit).getroot()  # raises on XML that is not well formed

    # the counts add up, level by level
    expect(root.tag == "testsuites", f"{name}: root is {root.tag}")
    suites = root.findall("testsuite")
    cases = root.findall("testsuite/testcase")
    n_fail = len(root.findall("testsuite/testcase/failure"))
    n_err = len(root.findall("testsuite/testcase/error"))
    totals = (int_attr(root, "tests"), int_attr(root, "failures"), int_attr(root, "errors"))
    expect(totals == (len(cases), n_fail, n_err),
           f"{name}: testsuites says {totals}, elements say {(len(cases), n_fail, n_err)}")
    expect(totals == expected, f"{name}: counts {totals}, expected {expected}")
    for s in suites:
        own = (len(s.findall("testcase")), len(s.findall("testcase/failure")),
               len(s.findall("testcase/error")))
        said = (int_attr(s, "tests"), int_attr(s, "failures"), int_attr(s, "errors"))
        expect(own == said, f"{name}: testsuite {s.get('name')} says {said}, has {own}")
        expect(float(s.get("time")) >= 0.0, f"{name}: testsuite time {s.get('time')}")
    for c in cases:
        expect(c.get("name") and c.get("classname") and float(c.get("time")) >= 0.0,
               f"{name}: testcase without name, classname or time: {c.attrib}")
        expect(len(c.findall("failure")) + len(c.findall("error")) <= 1,
               f"{name}: testcase {c.get('name')} has more than one failure or error")

    # the counts are compare's verdict: a testsuite per scenario, a failing check testcase per
    # **FAIL** check row, a failing run testcase in a scenario whose "every run ok" row fails
    rows = verdict_rows(md)
    run_rows = [r for r in rows if r[0] == "every run ok"]
    check_rows = [r for r in rows if r[0] != "every run ok"]
    expect(len(suites) == len(run_rows), f"{name}: {len(suites)} testsuites, {len(run_rows)} scenarios")
    failing_checks = [c for c in cases if not c.get("name").startswith("run ")
                      and (c.find("failure") is not None or c.find("error") is not None)]
    expect(len(failing_checks) == sum(1 for r in check_rows if not r[5]),
           f"{name}: {len(failing_checks)} failing check testcases, "
           f"{sum(1 for r in check_rows if not r[5])} **FAIL** check rows")
    for s, row in zip(suites, run_rows):
        bad_runs = [c for c in s.findall("testcase") if c.get("name").startswith("run ")
                    and (c.find("failure") is not None or c.find("error") is not None)]
        expect((len(bad_runs) == 0) == row[5],
               f"{name}: {s.get('name')}: {len(bad_runs)} failing runs, verdict row {row}")
    passed = totals[1] == 0 and totals[2] == 0
    expect(passed == md.rstrip().endswith("All checks pass."),
           f"{name}: counts {totals} against the verdict line {md.rstrip().splitlines()[-1]!r}")
    expect(passed == (proc.returncode == 0), f"{name}: counts {totals}, exit {proc.returncode}")
    return root, rows


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    binary, source, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)

    # every check holds: 2 scenarios x (2 runs + 2 checks)
    run_suite(binary, source, work, "pass", 0, (8, 0, 0))

    # a threshold no run meets, on both scenarios: 2 x (2 runs + 3 checks), 2 failures
    root, rows = run_suite(binary, source, work, "fail", 1, (10, 2, 0))
    for case in root.iter("testcase"):
        failure = case.find("failure")
        if case.get("name") != "stsmc.rms_Lh_e_m < 0":
            expect(failure is None, f"fail: {case.get('name')} failed")
            continue
        expect(failure is not None, "fail: stsmc.rms_Lh_e_m < 0 did not fail")
        if failure is None:
            continue
        # both controllers' numbers and the threshold, as the markdown has them to 4 digits
        body, message = failure.text, failure.get("message")
        scenario = case.get("classname").split(".")[-1]
        row = next(r for r in rows if r[0] == "stsmc.rms_Lh_e_m < 0" and r[1].endswith(f"/{scenario}.yaml"))
        m = re.search(r"rms_Lh_e_m: stsmc (\S+), smc (\S+)\n", body)
        expect(m is not None, f"fail: no controllers' numbers in {body!r}")
        if m:
            for exact, shown in zip(m.groups(), row[2]):
                expect(abs(float(exact) - float(shown)) <= 5e-4 * abs(float(exact)),
                       f"fail: {exact} in the XML, {shown} in the markdown")
            expect(float(m.group(1)) == float(re.search(r"left side: (\S+)", body).group(1)),
                   f"fail: the left side is not stsmc's rms_Lh_e_m: {body!r}")
        expect("right side (the threshold): 0\n" in body, f"fail: no threshold in {body!r}")
        expect(re.match(r"^\S+ < 0 does not hold; rms_Lh_e_m: stsmc \S+, smc \S+$", message),
               f"fail: message {message!r}")

    # every run lost: the runs are failures, the checks that could not be evaluated errors
    root, _ = run_suite(binary, source, work, "lost", 1, (4, 2, 2))
    for case in root.iter("testcase"):
        if case.get("name").startswith("run "):
            f = case.find("failure")
            expect(f is not None and f.get("type") == "lost" and "|Lh_e|" in f.get("message"),
                   f"lost: {case.get('name')}: {ET.tostring(case, encoding='unicode')}")
        else:
            e = case.find("error")
            expect(e is not None and e.get("message").startswith("not evaluated"),
                   f"lost: {case.get('name')}: {ET.tostring(case, encoding='unicode')}")

    if failures:
        print(f"{len(failures)} failed expectation(s)", file=sys.stderr)
        return 1
    print("compare_junit_test: pass, fail and lost suites: JUnit counts match the verdict")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The module as `cmake --install` puts it: importable from the prefix's dist-packages."""
import os
import pathlib
import re
import subprocess
import sys

import pytest

from conftest import BUILD_DIR, SOURCE_DIR


def test_the_installed_module_imports_and_runs(tmp_path):
    script = BUILD_DIR / "python" / "cmake_install.cmake"
    if not script.exists():
        pytest.skip(f"no {script}")
    # the install rules of python/ alone (the whole tree is installed by
    # ConsumerProjectFindsTheInstalledPackage), into a prefix of our own
    subprocess.run(["cmake", f"-DCMAKE_INSTALL_PREFIX={tmp_path}", "-P", str(script)], check=True,
                   capture_output=True)
    site = tmp_path / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "dist-packages"
    modules = list(site.glob("twistbench*.so"))
    assert len(modules) == 1, list(tmp_path.rglob("*"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    done = subprocess.run(
        [sys.executable, "-c",
         "import twistbench, sys; "
         f"r = twistbench.run({str(SOURCE_DIR / 'scenarios' / 'paper_path.yaml')!r}, "
         "{'duration_s': 20}); print(twistbench.__file__, r.status)"],
        capture_output=True, text=True, env=env, cwd=tmp_path, check=True)
    path, status = done.stdout.split()
    assert pathlib.Path(path).parent == site and status == "ok"


def test_the_docs_example_runs(tmp_path):
    done = subprocess.run([sys.executable, str(SOURCE_DIR / "python" / "examples" / "stsmc_vs_smc.py"),
                           str(tmp_path / "plot.png")], capture_output=True, text=True, check=True)
    assert "status: stsmc ok, smc ok" in done.stdout
    assert (tmp_path / "plot.png").stat().st_size > 10000


def test_the_docs_short_example_runs_and_prints_what_the_docs_show():
    page = (SOURCE_DIR / "docs" / "python.md").read_text()
    section = page.split("\n## An example\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```(\w*)\n(.*?)```", section, re.S)
    assert [lang for lang, _ in blocks[:2]] == ["python", ""]
    code, shown = blocks[0][1], blocks[1][1]
    assert len(code.strip().splitlines()) == 5
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=SOURCE_DIR, check=True)
    assert done.stdout == shown

#!/usr/bin/env python3
"""Checks that every #include of the libraries points down the layers.

Each library folder may include only its own headers and those of the folders below it, as
ALLOWED says. A new folder must be added here, which is where its place among the layers is
decided. An include that points up or sideways is reported with its file and line, and the exit
code is 1; a folder that ALLOWED does not know is reported too. A backend's library takes its own
config: in a backend folder only `config.cpp` (which the runner's library compiles) names the
`Scenario`.

Usage: layering.py SOURCE_DIR
"""
import pathlib
import re
import sys

SCENARIO = re.compile(r"\bScenario\b")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+(?:/[a-z_]+)?)/[^"]*"', re.M)

BACKENDS = ["sim/arcos", "sim/bullet", "sim/dynamic", "sim/kinematic", "sim/mujoco"]

# The layers, bottom up: what each folder may include besides itself.
ALLOWED = {
    "controller": [],
    "sim/io": [],
    "render": ["sim/io"],
    "sim/scenario": ["controller"],
    "sim/hal": ["controller"],
    "sim/firmware": ["controller", "sim/hal", "sim/scenario"],
    "sim/config": ["controller", "sim/io", "sim/scenario"],
    "sim/disturbances": ["controller", "sim/io", "sim/scenario", "sim/config"],
    "sim/plant": ["controller", "sim/hal", "sim/scenario", "sim/config", "sim/disturbances"],
    "sim/loader": ["controller", "sim/io", "sim/scenario", "sim/config", "sim/disturbances",
                   "sim/laws"],
    "sim/identify": ["sim/io"],
    "sim/laws": ["controller", "sim/io", "sim/scenario"],
}
# a backend sees the structs, the HAL, the firmware, the plant and the disturbances; never the
# loader, the runner or another backend
for backend in BACKENDS:
    ALLOWED[backend] = ["controller", "sim/io", "sim/hal", "sim/firmware", "sim/scenario",
                        "sim/config", "sim/disturbances", "sim/plant"]
BELOW_RUN = sorted({f for folders in ALLOWED.values() for f in folders} | set(ALLOWED))
ALLOWED["sim/run"] = BELOW_RUN
ALLOWED["sim/study"] = BELOW_RUN + ["sim/run"]
ALLOWED["sim/outputs"] = BELOW_RUN + ["sim/run", "sim/study"]


def folder_of(include):
    """The layer folder an include path names ("sim/run/runner.hpp" -> "sim/run")."""
    top = include.split("/")[0]
    return include if top == "sim" else top


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = pathlib.Path(sys.argv[1])
    problems = []
    folders = sorted({"controller", "render"} |
                     {f"sim/{p.name}" for p in (root / "sim").iterdir() if p.is_dir()})
    for folder in folders:
        if folder not in ALLOWED:
            problems.append(f"{folder}: a library folder with no place among the layers "
                            "(add it to ALLOWED in tests/tools/layering.py)")
            continue
        allowed = set(ALLOWED[folder]) | {folder}
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".cpp", ".hpp", ".in") or not path.is_file():
                continue
            text = path.read_text(encoding="utf-8")
            if folder in BACKENDS and path.name != "config.cpp":
                m = SCENARIO.search(text)
                if m:
                    line = text.count("\n", 0, m.start()) + 1
                    problems.append(f"{path.relative_to(root)}:{line}: names the Scenario; a "
                                    "backend reads it only in its config.cpp")
            for m in INCLUDE.finditer(text):
                target = folder_of(m.group(1))
                if target in ("sim", "yaml-cpp", "fmt", "Eigen", "nlohmann", "gtest"):
                    continue
                if target not in allowed:
                    line = text.count("\n", 0, m.start()) + 1
                    problems.append(f"{path.relative_to(root)}:{line}: includes {target} "
                                    f"({m.group(0).strip()}), above {folder}")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        return 1
    print(f"{len(folders)} library folders: every include points down the layers")
    return 0


if __name__ == "__main__":
    sys.exit(main())

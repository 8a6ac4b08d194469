#!/usr/bin/env python3
"""Fills the generated blocks of docs/*.md from `twistbench schema --markdown ...` and from
source files.

A block is the text between `<!-- generated: twistbench schema --markdown NAME -->` and
`<!-- end generated -->`, or between `<!-- generated: file PATH -->` and `<!-- end generated -->`
(a source file of the repository shown whole in a ```cpp, or for CMake ```cmake, fence, indented as the markers are: a
worked example that cannot drift from the code it shows). With --check nothing is written and
the exit code is 1 when a block is stale (ctest runs it so), naming the file and the block.
Blocks that open with `<!-- generated: tools/results.py ... -->` are measured by
tools/results.py (ctest ResultsAreCurrent) and left alone here.

Usage: generate_docs.py TWISTBENCH_BINARY [--check]
"""
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
BLOCK = re.compile(r"(<!-- generated: twistbench schema --markdown (\w+) -->\n)(.*?)(<!-- end generated -->)",
                   re.S)
FILE_BLOCK = re.compile(r"^(( *)<!-- generated: file (\S+) -->\n)(.*?)(^\2<!-- end generated -->)",
                        re.S | re.M)
MARKER = re.compile(r"<!-- generated: ")
MEASURED_BLOCK = re.compile(r"<!-- generated: tools/results.py [^\n]*? -->\n.*?<!-- end generated -->", re.S)


def fenced(path, indent):
    """The file at `path` (relative to the repository) in a fenced block of its language, every
    line indented."""
    lines = (ROOT / path).read_text(encoding="utf-8").rstrip("\n").split("\n")
    body = "".join((indent + line if line else "") + "\n" for line in lines)
    name = pathlib.PurePath(path).name
    language = "cmake" if name == "CMakeLists.txt" or name.endswith(".cmake") else "cpp"
    return f"{indent}```{language}\n{body}{indent}```\n"


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    binary, check = sys.argv[1], "--check" in sys.argv[2:]
    stale = []
    for doc in sorted(DOCS.glob("*.md")):
        text = doc.read_text(encoding="utf-8")

        def fill(m):
            table = subprocess.run([binary, "schema", "--markdown", m.group(2)], check=True,
                                   capture_output=True, text=True).stdout
            if m.group(3) != table:
                stale.append(f"{doc.name}: {m.group(2)}")
            return m.group(1) + table + m.group(4)

        def fill_file(m):
            shown = fenced(m.group(3), m.group(2))
            if m.group(4) != shown:
                stale.append(f"{doc.name}: {m.group(3)}")
            return m.group(1) + shown + m.group(5)

        # every marker must open a block that one of the patterns fills
        markers = len(MARKER.findall(text))
        blocks = (len(BLOCK.findall(text)) + len(FILE_BLOCK.findall(text)) +
                  len(MEASURED_BLOCK.findall(text)))
        if markers != blocks:
            print(f"docs/{doc.name}: {markers - blocks} generated marker(s) without a block "
                  "(each start marker needs its end marker, at the same indent)", file=sys.stderr)
            return 1
        new = FILE_BLOCK.sub(fill_file, BLOCK.sub(fill, text))
        if new != text and not check:
            doc.write_text(new, encoding="utf-8")
    if check and stale:
        for s in stale:
            print(f"stale generated block: docs/{s} (run tools/generate_docs.py {binary})",
                  file=sys.stderr)
        return 1
    print("generated docs are up to date" if check else "generated docs written")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""How a measuring script leaves the pages it writes (tools/paper_claims.py, cross_engine.py,
identification.py, physics_convergence.py, results.py): each page written atomically, or with
--check compared with what is on disk, the differences printed and exit code 1 when one is
stale (what their ctests run)."""
import difflib
import pathlib
import sys


def write_atomically(path, text):
    """`text` into `path` through a temporary file beside it: a reader sees the old page or the
    new one, never half of one."""
    path = pathlib.Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def write_or_check(pages, check, script):
    """`pages` maps each path to its new text. Without `check`, writes the pages that changed
    and returns 0; with it, writes nothing, prints a diff of each stale page and returns 1 when
    there is one, else 0."""
    current = {p: (pathlib.Path(p).read_text() if pathlib.Path(p).exists() else "") for p in pages}
    stale = [p for p, text in pages.items() if current[p] != text]
    names = ", ".join(str(p) for p in pages)
    if check:
        for p in stale:
            sys.stdout.writelines(difflib.unified_diff(current[p].splitlines(True),
                                                       pages[p].splitlines(True), str(p),
                                                       "measured now"))
        if stale:
            print(f"{', '.join(str(p) for p in stale)}: not what {script} measures now: run it",
                  file=sys.stderr)
            return 1
        print(f"{names}: current")
        return 0
    for p in stale:
        write_atomically(p, pages[p])
    print(f"wrote {names} ({len(stale)} changed)")
    return 0

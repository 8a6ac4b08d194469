#!/usr/bin/env python3
"""Every link of README.md and docs/*.md resolves inside the repository, anchors included.

    docs_links.py SOURCE_DIR

A relative link must name a file of the checkout (a folder too) and, with #anchor, a heading of
that page as GitHub makes anchors of headings. No link leaves the repository (a clone has
nothing beside it), and no page or source comment cites an issue by number, which a clone cannot
see. Exit 1 listing each problem as FILE:LINE: what.
"""
import pathlib
import re
import subprocess
import sys

LINK = re.compile(r"(?<!\!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
ISSUE = re.compile(r"\bissues? #?\d+\b|\(#\d+\)", re.I)


def anchors(page):
    """GitHub's anchors of a page's headings: lower case, punctuation dropped, spaces as -."""
    found, seen, fence = set(), {}, False
    for line in page.read_text().splitlines():
        if line.startswith("```"):
            fence = not fence
        if fence or not line.startswith("#"):
            continue
        text = line.lstrip("#").strip()
        text = re.sub(r"`([^`]*)`", r"\1", text)
        text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
        slug = re.sub(r"[^\w\- ]", "", text.lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        found.add(slug if n == 0 else f"{slug}-{n}")
    return found


def tracked(root):
    listed = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True)
    if listed.returncode == 0 and listed.stdout:
        return [root / p for p in listed.stdout.splitlines()]
    return [p for p in root.rglob("*") if p.is_file() and "build" not in p.parts]


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    problems = []
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    for page in pages:
        fence = False
        for number, line in enumerate(page.read_text().splitlines(), 1):
            if line.startswith("```"):
                fence = not fence
            where = f"{page.relative_to(root)}:{number}"
            if ISSUE.search(line):
                problems.append(f"{where}: cites an issue number ({ISSUE.search(line).group(0)})")
            if fence:
                continue
            for match in LINK.finditer(line):
                target = match.group(1) or match.group(2)
                if re.match(r"[a-z]+:", target):
                    continue  # a URL
                path, _, anchor = target.partition("#")
                resolved = (page.parent / path).resolve() if path else page
                if root not in resolved.parents and resolved != root:
                    problems.append(f"{where}: {target} leaves the repository")
                    continue
                if not resolved.exists():
                    problems.append(f"{where}: {target}: no such file")
                    continue
                if anchor and resolved.suffix == ".md" and anchor not in anchors(resolved):
                    problems.append(f"{where}: {target}: no heading makes #{anchor}")
    # source comments: no issue numbers, no paths outside the checkout
    for path in tracked(root):
        if path.suffix not in {".cpp", ".hpp", ".py", ".sh", ".yaml", ".txt", ".in", ".cmake"}:
            continue
        if "tests/data" in str(path) or "tests/fuzz" in str(path) or path == pathlib.Path(__file__).resolve():
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if ISSUE.search(line) or "../shared" in line:
                problems.append(f"{path.relative_to(root)}:{number}: points outside the checkout "
                                f"or cites an issue: {line.strip()[:80]}")
    for p in problems:
        print(p)
    if problems:
        sys.exit(1)
    print(f"{len(pages)} pages: every link resolves inside the repository")


if __name__ == "__main__":
    main()

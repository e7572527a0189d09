#!/usr/bin/env python3
"""Checks the text of the project's own sources: C++ lines within .clang-format's ColumnLimit, no
references to issue numbers, to the paper's errata file (the repository's statement is
papers/mullineux2018/conventions.md) or to files that do not exist, and no README sections by name
(the manual is in docs/).

Scans algebra, motion, fitting, io, experiments, tests, python/src, python/g4motion, python/tests
and scripts (C++, CMake, Python, shell and Markdown files), or the files given as arguments.
Prints one line per finding, path:line: what; exit status 1 when there is any.
"""

import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import check_docs_paths as docs  # noqa: E402  (the same path rules as the documentation check)

ROOT = docs.ROOT
DIRS = ("algebra", "motion", "fitting", "io", "experiments", "tests", "python/src", "scripts",
        "python/g4motion", "python/tests")
CXX = {".hpp", ".cpp", ".h"}
SUFFIXES = CXX | {".txt", ".cmake", ".py", ".sh", ".md"}
ISSUE_RE = re.compile(r"\bissues? [0-9]|\(issue|issues/|#[0-9]+\b(?!\s*[\"'>])", re.I)
OUTPUT_NAMES = {"summary.md"}  # files the commands write, named in their comments
README_RE = re.compile(r"README[ ,:\\]*[\"(“]|README's|see README|\(README[:,)]")


def column_limit():
    text = (ROOT / ".clang-format").read_text(encoding="utf-8")
    match = re.search(r"^ColumnLimit:\s*(\d+)", text, re.M)
    return int(match.group(1)) if match else 100


def sources(argv):
    if argv:
        return [pathlib.Path(a).resolve() for a in argv]
    files = set(docs.tracked_files())
    return sorted(ROOT / f for f in files
                  if f.startswith(DIRS) and pathlib.PurePosixPath(f).suffix in SUFFIXES
                  and "/corpus/" not in f and f != "scripts/check_source_text.py")


def main(argv):
    limit = column_limit()
    files = set(docs.tracked_files())
    dirs = {str(pathlib.PurePosixPath(f).parents[i]) for f in files
            for i in range(len(pathlib.PurePosixPath(f).parents) - 1)}
    basenames = {pathlib.PurePosixPath(f).name for f in files}
    findings = []
    for path in sources(argv):
        rel = path.relative_to(ROOT)
        for lineno, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if path.suffix in CXX and len(line) > limit:
                findings.append((rel, lineno, f"{len(line)} columns (limit {limit})"))
            if ISSUE_RE.search(line):
                findings.append((rel, lineno, "names an issue: " + line.strip()[:80]))
            if "errata.md" in line:
                findings.append((rel, lineno, "cites errata.md (papers/mullineux2018/conventions.md)"))
            if README_RE.search(line):
                findings.append((rel, lineno, "names a README section: " + line.strip()[:80]))
            # Paths and file names are looked for in comments (and in all of a Markdown line).
            marker = "//" if path.suffix in CXX else None if path.suffix == ".md" else "#"
            note = line if marker is None else line.partition(marker)[2]
            for match in docs.PATH_RE.finditer(note):
                for p in docs.expand_braces(match.group(1).rstrip(".,;:")):
                    if p.endswith("/") or "." not in pathlib.PurePosixPath(p).name:
                        continue  # a directory or a name in prose ("fitting/io"), not a file
                    if not docs.exists(p, files, dirs):
                        findings.append((rel, lineno, f"{p} does not exist"))
            for match in docs.BARE_RE.finditer(note):
                name = match.group(1)
                if name not in basenames | OUTPUT_NAMES and name != "errata.md" and \
                        not re.fullmatch(r"[A-Z_]+\.\w+", name):
                    findings.append((rel, lineno, f"{name} does not exist"))
    for rel, lineno, what in findings:
        print(f"{rel}:{lineno}: {what}")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

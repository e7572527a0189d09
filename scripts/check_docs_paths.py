#!/usr/bin/env python3
"""Checks that every repository path the documentation names exists.

Reads README.md, python/README.md and docs/*.md (or the files given as arguments) and checks
  - repository paths written in the text (`fitting/problem.hpp`, papers/mullineux2018/specs/...):
    relative to the repository root; `{a,b}` alternatives are expanded and upper-case placeholders
    (TARGET, N) match any name;
  - Markdown link and image targets ([text](target)): relative to the page, anchors checked
    against the target page's headings;
  - bare file names (`laurent.hpp`): some tracked file of that name exists.
Paths of build products and install trees (build/, lib/, $HOME, /usr, /dev) are not checked.
Exit status 0 when everything exists, 1 with one line per missing path otherwise.
"""

import fnmatch
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
TOP = ("algebra", "motion", "fitting", "io", "experiments", "tests", "papers", "scripts",
       "python", "cmake", "docs", ".ci")
PATH_RE = re.compile(r"(?<![\w/.$-])((?:%s)/[\w./{},*-]*)" % "|".join(re.escape(t) for t in TOP))
LINK_RE = re.compile(r"\]\(([^)\s]+)\)")
BARE_RE = re.compile(r"(?<![\w/.-])([\w-]+\.(?:hpp|cpp|py|md|sh|cmake))(?![\w/])")
LAYERS = ("algebra", "motion", "fitting", "io", "experiments")


def tracked_files():
    """The repository's files (git's, with those not yet committed but not the ignored ones); the
    files under the root but outside build/ when this is not a git checkout."""
    try:
        out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                             cwd=ROOT, capture_output=True, text=True, check=True).stdout
        return [line for line in out.splitlines() if line]
    except (OSError, subprocess.CalledProcessError):
        return [str(p.relative_to(ROOT)) for p in ROOT.rglob("*")
                if p.is_file() and p.relative_to(ROOT).parts[0] not in ("build", ".git")]


def expand_braces(path):
    match = re.search(r"\{([^{}]*)\}", path)
    if not match:
        return [path]
    return [p for alt in match.group(1).split(",")
            for p in expand_braces(path[:match.start()] + alt + path[match.end():])]


def exists(path, files, dirs):
    """True when path (or a pattern) names a tracked file or directory. A header or source named
    by its layer, `fitting/problem.hpp` (as it is included: "g4motion/fitting/problem.hpp"), is
    looked up under the layer's include/g4motion/<layer>/ and src/ directories."""
    layer, _, rest = path.partition("/")
    if layer in LAYERS and rest and not rest.startswith(("include/", "src/", "cli/", "bench/",
                                                          "python/", "CMakeLists")):
        return any(exists(p, files, dirs) for p in
                   (f"{layer}/include/g4motion/{layer}/{rest}", f"{layer}/src/{rest}"))
    pattern = re.sub(r"\b[A-Z][A-Z0-9_]*[A-Z0-9]\b|\bN\b|\bK\b", "*", path).rstrip("/")
    if "*" not in pattern:
        return pattern in files or pattern in dirs or (ROOT / pattern).exists()
    return any(fnmatch.fnmatchcase(f, pattern) for f in files) or \
        any(fnmatch.fnmatchcase(d, pattern) for d in dirs)


def anchors(page):
    text = page.read_text(encoding="utf-8")
    out = set()
    fenced = False
    for line in text.splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif line.startswith("#") and not fenced:
            title = line.lstrip("#").strip().lower()
            title = re.sub(r"[^\w\- ]", "", title)
            out.add(title.replace(" ", "-"))
    return out


def check(page, files, dirs, basenames):
    text = page.read_text(encoding="utf-8")
    missing = []
    for lineno, line in enumerate(text.splitlines(), 1):
        for match in PATH_RE.finditer(line):
            for path in expand_braces(match.group(1).rstrip(".,;:")):
                if not exists(path, files, dirs):
                    missing.append((lineno, path))
        for match in LINK_RE.finditer(line):
            target = match.group(1)
            if re.match(r"[a-z]+:", target):
                continue
            file_part, _, anchor = target.partition("#")
            dest = (page.parent / file_part).resolve() if file_part else page
            if not dest.exists():
                missing.append((lineno, target))
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                missing.append((lineno, target + " (no such heading)"))
        for match in BARE_RE.finditer(line):
            name = match.group(1)
            if name not in basenames and not re.fullmatch(r"[A-Z_]+\.\w+", name):
                missing.append((lineno, name))
    return missing


def main(argv):
    files = set(tracked_files())  # with the files not yet committed (not the ignored ones)
    dirs = {str(pathlib.PurePosixPath(f).parents[i]) for f in files
            for i in range(len(pathlib.PurePosixPath(f).parents) - 1)}
    basenames = {pathlib.PurePosixPath(f).name for f in files}
    pages = [pathlib.Path(a).resolve() for a in argv] or \
        [ROOT / "README.md", ROOT / "python" / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
    status = 0
    for page in pages:
        for lineno, path in sorted(set(check(page, files, dirs, basenames))):
            print(f"{page.relative_to(ROOT)}:{lineno}: {path} does not exist")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

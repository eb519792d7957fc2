#!/usr/bin/python3
"""Every `grft ...` command shown in README.md and docs/*.md, tested (issue 18).

Usage: docs_commands_test.py GRFT_EXE SOURCE_DIR [--list] [-v]

The commands are the lines starting with `grft ` or `build/PRESET/tools/grft/grft `
(also after `&&`; continuation lines ending in a backslash joined on) inside ``` / ```sh / ```bash / ```shell blocks. Each
is one of:

  run            executed with `grft` replaced by GRFT_EXE, in a scratch
                 directory holding a copy of fits/ and data/ and an empty
                 docs/figures/ (so outputs such as --out fits/my-lp.toml or
                 --plot docs/figures/x.png never touch the source tree). The
                 commands of one doc file share one scratch directory and run
                 in document order, so a later command may read what an
                 earlier one wrote. A non-zero exit fails, naming file:line.
  parse-checked  slow commands: `COMMAND --help` must exit 0 and every
                 `--flag` the command uses must appear in the subcommand's
                 --help (CLI11 does not reject unknown flags when --help is
                 given, hence the second check). Slow are: a block whose
                 fence is preceded by the line `<!-- slow -->`, and the
                 commands matched by SLOW below (bed preparation, DEM runs,
                 time-resolved optimization, LAMMPS).
  (inline)       `grft ...` code spans in the prose: flags checked against
                 --help as for skipped ones.
  skipped        placeholders (FILE, NAME, SET, `...`, `<...>`, `[...]`,
                 `a|b`, `$var`): not runnable as written; their flags are
                 still checked against --help where the subcommand is known.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

# Commands that take more than a few seconds (parse-check only).
SLOW = [
    re.compile(r"^grft dem (bed|table|run|repose|validate|compare|export-lammps)\b"),
    re.compile(r"^grft optimize\b.*--model time-resolved"),
    re.compile(r"--lmp\b|\blmp\b|\bmpirun\b"),
]
# A token that is a placeholder rather than a value.
PLACEHOLDER = re.compile(
    r"\.\.\.|[<>\[\]|$]|\b(FILE|NAME|DIR|SET|LAW|PLATE|SCENE|OUTLIER|ANGLE|TEXT|X)\b")
BUILT = re.compile(r"^build/[A-Za-z0-9_-]+/tools/grft/grft ")
INLINE = re.compile(r"`(grft [^`]+)`")
FENCE = re.compile(r"^\s*```\s*([A-Za-z]*)")
SHELL_INFOS = {"", "sh", "bash", "shell", "console"}
SLOW_MARK = "<!-- slow -->"


def extract(path, rel):
    """Yields (rel, line_no, command, slow) for each grft command in path."""
    lines = open(path, encoding="utf-8").read().split("\n")
    in_block, shell, slow = False, False, False
    i = 0
    while i < len(lines):
        line = lines[i]
        m = FENCE.match(line)
        if m:
            if in_block:
                in_block = False
            else:
                in_block, shell = True, m.group(1).lower() in SHELL_INFOS
                j = i - 1
                while j >= 0 and not lines[j].strip():
                    j -= 1
                slow = j >= 0 and lines[j].strip() == SLOW_MARK
            i += 1
            continue
        if in_block and shell:
            start = i
            text = line.strip()
            while text.endswith("\\") and i + 1 < len(lines):
                i += 1
                text = text[:-1].rstrip() + " " + lines[i].strip()
            for seg in re.split(r"\s&&\s", text):
                seg = BUILT.sub("grft ", seg.strip(), count=1)
                if seg.startswith("grft "):
                    yield rel, start + 1, seg, slow
        i += 1


def inline(path, rel):
    """Yields (rel, line_no, command) for each `grft ...` code span in the prose."""
    text = open(path, encoding="utf-8").read()
    for m in INLINE.finditer(text):
        yield rel, text.count("\n", 0, m.start()) + 1, " ".join(m.group(1).split())


def words(cmd):
    try:
        return shlex.split(cmd, comments=True)
    except ValueError:
        return None


def subcommand(argv):
    """['grft', 'dem', 'info', 'bed.grftbed'] -> ['dem', 'info']."""
    sub = []
    for w in argv[1:4]:
        if re.fullmatch(r"[a-z][a-z0-9-]*", w):
            sub.append(w)
        else:
            break
    return sub


def classify(cmd, slow):
    argv = words(cmd)
    if argv is None or any(PLACEHOLDER.search(w) for w in argv):
        return "skip", argv
    if slow or any(p.search(cmd) for p in SLOW):
        return "parse", argv
    return "run", argv


_help_cache = {}


def help_text(exe, sub):
    key = tuple(sub)
    if key not in _help_cache:
        p = subprocess.run([exe, *sub, "--help"], capture_output=True, text=True, timeout=30)
        _help_cache[key] = (p.returncode, p.stdout + p.stderr)
    return _help_cache[key]


def check_flags(exe, argv):
    """Error text, or None when every --flag of argv is in its --help."""
    if not argv:
        return None
    head = [w for w in argv[1:] if not w.startswith("-")][:3]
    if "..." in head and not any(w.startswith("--") for w in argv[1:argv.index("...")]):
        return None  # `grft rft3d ... --flag`: the subcommand is left out
    sub = subcommand(argv)
    # Only go one level down when the first word really is a group (dem, rft3d).
    while sub:
        rc, text = help_text(exe, sub)
        if rc == 0:
            break
        sub = sub[:-1]
    rc, text = help_text(exe, sub)
    if rc != 0:
        return f"`grft {' '.join(sub)} --help` exits {rc}"
    known = set(re.findall(r"--[A-Za-z0-9][A-Za-z0-9_-]*", text))
    bad = []
    for w in argv[1:]:
        if w.startswith("--"):
            flag = w.split("=", 1)[0]
            if flag not in known:
                bad.append(flag)
    if bad:
        return f"flag(s) {', '.join(bad)} not in `grft {' '.join(sub)} --help`"
    return None


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    verbose = "-v" in sys.argv
    if len(args) != 2:
        print(__doc__)
        return 2
    exe, src = os.path.abspath(args[0]), os.path.abspath(args[1])
    files = ["README.md"] + sorted(
        "docs/" + f for f in os.listdir(os.path.join(src, "docs")) if f.endswith(".md"))
    commands = []
    for rel in files:
        commands.extend(extract(os.path.join(src, rel), rel))
    spans = []
    for rel in files:
        spans.extend(inline(os.path.join(src, rel), rel))
    if "--list" in sys.argv:
        for rel, line, cmd, slow in commands:
            print(f"{classify(cmd, slow)[0]:5} {rel}:{line}: {cmd}")
        return 0

    failures = []
    counts = {"run": 0, "parse": 0, "skip": 0}
    t0 = time.monotonic()
    scratch_root = tempfile.mkdtemp(prefix="grft-docs-")
    try:
        scratch = {}
        for rel, line, cmd, slow in commands:
            kind, argv = classify(cmd, slow)
            counts[kind] += 1
            where = f"{rel}:{line}"
            if kind == "skip":
                err = check_flags(exe, argv) if argv else None
                if err:
                    failures.append(f"{where}: {err}\n    {cmd}")
                continue
            if kind == "parse":
                p = subprocess.run([exe, *argv[1:], "--help"], capture_output=True,
                                   text=True, timeout=30)
                err = (f"`... --help` exits {p.returncode}: {p.stderr.strip()[:300]}"
                       if p.returncode != 0 else check_flags(exe, argv))
                if err:
                    failures.append(f"{where}: {err}\n    {cmd}")
                continue
            if rel not in scratch:
                d = os.path.join(scratch_root, re.sub(r"\W", "_", rel))
                os.makedirs(d)
                for sub in ("fits", "data"):
                    shutil.copytree(os.path.join(src, sub), os.path.join(d, sub))
                os.makedirs(os.path.join(d, "docs", "figures"))
                scratch[rel] = d
            t = time.monotonic()
            try:
                p = subprocess.run([exe, *argv[1:]], cwd=scratch[rel], capture_output=True,
                                   text=True, timeout=60)
                rc, err = p.returncode, p.stderr.strip()
            except subprocess.TimeoutExpired:
                rc, err = "timeout (60 s)", ""
            if verbose:
                print(f"  {time.monotonic() - t:6.2f} s  {where}: {cmd}")
            if rc != 0:
                failures.append(f"{where}: exits {rc}: {err[-400:]}\n    {cmd}")
            else:
                e = check_flags(exe, argv)
                if e:
                    failures.append(f"{where}: {e}\n    {cmd}")
        for rel, line, cmd in spans:
            argv = words(cmd)
            err = check_flags(exe, argv) if argv else "not a shell command line"
            if err:
                failures.append(f"{rel}:{line}: {err}\n    `{cmd}`")
    finally:
        shutil.rmtree(scratch_root, ignore_errors=True)

    print(f"docs commands: {counts['run']} run, {counts['parse']} parse-checked "
          f"(slow), {counts['skip']} skipped (placeholders; flags checked); "
          f"{len(spans)} inline `grft ...` spans flags-checked; "
          f"in {time.monotonic() - t0:.1f} s")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

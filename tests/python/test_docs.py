"""docs/python.md's example runs as written: every ```python block but those
whose first line is `# not run: REASON`, in order, in one namespace, in the
repository root (the doc's paths are relative to it). What the example
writes goes into its tempfile.mkdtemp() folder, here under pytest's tmp_path.
A failure's traceback names docs/python.md and the line in it."""
import re
import tempfile

import pytest

from conftest import ROOT, path

DOC = path("docs", "python.md")
NOT_RUN = "# not run:"


def blocks():
    """[(first line number of the code, code, runs)] of the ```python blocks."""
    text = open(DOC, encoding="utf-8").read()
    out = []
    for m in re.finditer(r"^```python\n(.*?)^```$", text, flags=re.S | re.M):
        line = text.count("\n", 0, m.start(1)) + 1
        code = m.group(1)
        out.append((line, code, not code.startswith(NOT_RUN)))
    return out


def test_every_not_run_block_says_why():
    found = blocks()
    assert sum(runs for _, _, runs in found) >= 10, "docs/python.md lost its example"
    for line, code, runs in found:
        if not runs:
            reason = code.splitlines()[0][len(NOT_RUN):].strip()
            assert reason, f"docs/python.md:{line}: '# not run:' without a reason"
        else:
            assert "not run" not in code.splitlines()[0], f"docs/python.md:{line}: write the marker as '{NOT_RUN} REASON'"


def test_the_example_runs_as_written(monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    namespace = {"__name__": "docs_python_md"}
    ran = 0
    for line, code, runs in blocks():
        if not runs:
            continue
        # Padding with newlines puts the block's lines at their place in the
        # doc, so a traceback shows docs/python.md:LINE.
        compiled = compile("\n" * (line - 1) + code, DOC, "exec")
        try:
            exec(compiled, namespace)
        except Exception as e:  # noqa: BLE001 - any failure of the doc's code
            pytest.fail(f"the block at docs/python.md:{line} raised {type(e).__name__}: {e}")
        ran += 1
    out = capsys.readouterr().out
    assert ran >= 10 and "eta = " in out
    # Outputs went to the temporary folder, none into the repository.
    assert namespace["out"].startswith(str(tmp_path))

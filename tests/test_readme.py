"""The README's library example runs and prints what it says."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_library_example_runs(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    text = README.read_text(encoding="utf-8")
    block = re.search(r"## As a library\n\n```python\n(.*?)```", text, re.S)
    assert block is not None
    code = block.group(1)
    (tmp_path / "my_rules").mkdir()
    (tmp_path / "my_rules" / "ruleset.yaml").write_text(
        "kind: rule-set\nversion: 1\nextends: default\n"
    )
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    printed = out.getvalue()
    for line in re.findall(r"# (.+)$", code, re.M):
        if line.startswith(("You touch", "I have a headache", "OTHERS")):
            assert line in printed

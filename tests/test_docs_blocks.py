"""Every shell and Python block of README.md and docs/*.md runs as written.

Each block runs on its own in a fresh temporary folder, on the bundled default knowledge:
a ``python`` block is executed, an ``sh``/``bash`` block runs in bash with this
environment's ``empathy-rules`` first on PATH (``set -e``: every command must succeed), and a
``console`` block runs its ``$ `` lines and checks that every line of output it shows (but
those holding ``...``) is printed. Untagged blocks are text (diagrams, synopses, output).

A block that cannot run here — it needs a running server, a robot, a microphone or a long
time — is the exception, marked just above it in the Markdown with a visible line::

    *Not run by the docs test: needs a running server.*

The test fails when a marker has no reason, so every skip says why.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
RUN = ("python", "sh", "bash", "console")
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```", re.M | re.S)
SKIP = re.compile(r"^\*Not run by the docs test: ?(.*?)\*\s*$")


@dataclass(frozen=True)
class Block:
    page: str
    line: int
    language: str
    code: str
    skip: str | None

    def __str__(self) -> str:
        return f"{self.page}:{self.line}"


def _marker(text: str, start: int) -> str | None:
    """The skip reason of the marker line just above the block at ``start`` (blank lines
    between allowed), else None."""
    for line in reversed(text[:start].splitlines()):
        if not line.strip():
            continue
        found = SKIP.match(line.strip())
        return None if found is None else found.group(1).rstrip(".") or ""
    return None


def blocks() -> list[Block]:
    found: list[Block] = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for match in FENCE.finditer(text):
            if match.group(1) not in RUN:
                continue
            line = text.count("\n", 0, match.start()) + 1
            name = str(page.relative_to(ROOT))
            skip = _marker(text, match.start())
            found.append(Block(name, line, match.group(1), match.group(2), skip))
    return found


BLOCKS = blocks()


def _environment(folder: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["HOME"] = str(folder)  # a block that writes under ~ writes in its own folder
    env.pop("XDG_CACHE_HOME", None)
    return env


def _shell(code: str, folder: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["bash", "-e", "-o", "pipefail", "-c", code],
        cwd=folder,
        env=_environment(folder),
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def _console(block: Block, folder: Path) -> None:
    expected: dict[str, list[str]] = {}
    command = ""
    for line in block.code.splitlines():
        if line.startswith("$ "):
            command = line[2:]
            expected[command] = []
        elif command and "..." not in line:
            expected[command].append(line.strip())
    for command, lines in expected.items():
        done = _shell(command, folder)
        assert done.returncode == 0, f"{block}: `{command}` failed:\n{done.stderr}"
        for line in lines:
            assert line in done.stdout, f"{block}: `{command}` did not print {line!r}"


def _python(block: Block, folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(folder)
    monkeypatch.syspath_prepend(str(folder))
    with contextlib.redirect_stdout(io.StringIO()):
        namespace = {"__name__": "__docs__", "__file__": str(folder / "block.py")}
        exec(compile(block.code, str(block), "exec"), namespace)


def test_the_pages_have_runnable_blocks() -> None:
    assert {b.page for b in BLOCKS} >= {"README.md", "docs/dialogue.md", "docs/language.md"}
    assert sum(b.skip is None for b in BLOCKS) > sum(b.skip is not None for b in BLOCKS)


@pytest.mark.parametrize("block", BLOCKS, ids=str)
def test_block_runs_as_written(
    block: Block, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    if block.skip is not None:
        assert block.skip, f"{block}: a skip marker needs a reason"
        pytest.skip(f"{block}: {block.skip}")
    if block.language == "python":
        _python(block, tmp_path, monkeypatch)
    elif block.language == "console":
        _console(block, tmp_path)
    else:
        done = _shell(block.code, tmp_path)
        assert done.returncode == 0, f"{block} failed:\n{shlex.quote(block.code)}\n{done.stderr}"


def test_the_readme_first_screen_says_what_shows_the_robot_and_gives_the_two_commands() -> None:
    """What a newcomer sees first: what the library is, the robot, the two commands."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    first_screen = "\n".join(text.splitlines()[:32])
    assert "A Python library" in first_screen
    image = re.search(r"!\[[^\]]+\]\((docs/img/[\w-]+\.png)\)", first_screen)
    assert image is not None, "the README's first screen shows no screenshot"
    png = ROOT / image.group(1)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size < 100_000
    commands = [b.code.strip() for b in BLOCKS if b.page == "README.md" and b.language == "sh"]
    main_job = "pip install . && empathy-rules check && empathy-rules test"
    tests = "pip install --quiet '.[dev]' && python -m pytest"
    assert commands[0].endswith(main_job) and commands[0] in first_screen
    assert commands[1].endswith(tests) and commands[1] in first_screen

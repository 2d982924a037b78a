"""Shared fixtures: temporary rule sets and a CLI runner."""

from __future__ import annotations

import io
import os
import tempfile
import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

from empathy_rules.cli import run

# keep the check-once cache of these tests out of the user's cache folder
os.environ.setdefault("EMPATHY_RULES_CACHE", tempfile.mkdtemp(prefix="empathy-rules-cache-"))

WriteRuleSet = Callable[..., Path]
RunCli = Callable[..., tuple[int, str, str]]


@pytest.fixture
def write_rule_set(tmp_path: Path) -> WriteRuleSet:
    """Write ``{relative name: YAML text}`` into a fresh folder and return the folder."""
    counter = iter(range(1_000_000))

    def write(files: dict[str, str | bytes], folder: str | None = None) -> Path:
        root = tmp_path / (folder or f"rules{next(counter)}")
        for name, content in files.items():
            path = root / name
            path.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(content, bytes):
                path.write_bytes(content)
            else:
                path.write_text(textwrap.dedent(content), encoding="utf-8")
        return root

    return write


@pytest.fixture
def cli() -> RunCli:
    """Run the command line in-process; returns (exit code, stdout, stderr)."""

    def call(*argv: str) -> tuple[int, str, str]:
        out, err = io.StringIO(), io.StringIO()
        code = run(list(argv), stdout=out, stderr=err)
        return code, out.getvalue(), err.getvalue()

    return call


EXTENDS_DEFAULT = """\
kind: rule-set
version: 1
name: mine
extends: default
"""

"""The bundled grammars' shipped LALR tables: current, equal to a fresh analysis, checked."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from empathy_rules.language import _tables
from empathy_rules.language._engine import _PassThrough, _Skeleton, build_parser, cached_parser
from empathy_rules.language._lalr import LarkParser, TableParser, parser_for
from empathy_rules.language._regenerate import main, stale
from empathy_rules.language._tables import SHIPPED, canonical, load_tables, table_file

GRAMMAR = (Path(__file__).parents[1] / "grammars" / "en.lark").read_text(encoding="utf-8")
REGENERATE = "python -m empathy_rules.language._regenerate"


def _load(grammar: str = GRAMMAR) -> Any:
    return load_tables(grammar, lexer=_PassThrough, transformer=_Skeleton())


def test_the_shipped_tables_are_current() -> None:
    problems = stale()
    assert problems == [], f"stale parse tables: {problems}; regenerate with `{REGENERATE}`"


def test_the_shipped_table_equals_a_fresh_analysis() -> None:
    shipped = _load()
    assert shipped is not None and shipped in SHIPPED
    fresh = build_parser(GRAMMAR)
    assert fresh not in SHIPPED
    assert canonical(shipped) == canonical(fresh)


def test_the_check_command_fails_on_a_stale_table(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = tmp_path / "tables"
    shutil.copytree(_tables.FOLDER, folder)
    monkeypatch.setattr(_tables, "FOLDER", folder)
    assert main(["--check"]) == 0
    (folder / "0123456789abcdef0123456789abcdef.json").write_text("{}\n")
    assert main(["--check"]) == 1
    assert main([]) == 0  # regenerates, removing the file of no grammar
    assert sorted(p.name for p in folder.iterdir()) == [table_file(GRAMMAR).name]
    assert stale() == []


def test_the_regeneration_command_is_the_documented_one() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "empathy_rules.language._regenerate", "--check"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr


def test_the_startup_check_passes_on_the_shipped_table() -> None:
    shipped = _load()
    assert isinstance(parser_for(shipped, check=True), TableParser)


def test_the_shipped_and_fresh_parsers_parse_alike() -> None:
    shipped, fresh = TableParser(_load()), LarkParser(build_parser(GRAMMAR))
    terminals = sorted(
        {str(s.name) for r in build_parser(GRAMMAR).rules for s in r.expansion if s.is_term}
    )
    for first in terminals:
        for second in terminals[:12]:
            seq = (first, second, first)
            assert shipped.recover(seq, 2) == fresh.recover(seq, 2), seq


def test_another_grammar_is_analysed_afresh_and_checked() -> None:
    other = GRAMMAR + "\n// a user's edit\n"
    assert _load(other) is None
    parser = cached_parser(other)
    assert parser not in SHIPPED


def _tampered(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, change: Any) -> None:
    folder = tmp_path / "tables"
    shutil.copytree(_tables.FOLDER, folder)
    monkeypatch.setattr(_tables, "FOLDER", folder)
    path = table_file(GRAMMAR)
    path.write_bytes(change(path.read_bytes()))


def test_a_flipped_byte_is_never_used(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def flip(raw: bytes) -> bytes:
        at = len(raw) // 2
        return raw[:at] + bytes([raw[at] ^ 1]) + raw[at + 1 :]

    _tampered(tmp_path, monkeypatch, flip)
    assert _load() is None


def test_a_table_under_another_digest_is_never_used(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def other_digest(raw: bytes) -> bytes:
        head, _, payload = raw.partition(b"\n")
        header = json.loads(head)
        header["digest"] = "0" * 64
        return json.dumps(header).encode() + b"\n" + payload

    _tampered(tmp_path, monkeypatch, other_digest)
    assert _load() is None


def test_a_truncated_table_is_never_used(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _tampered(tmp_path, monkeypatch, lambda raw: raw[: len(raw) // 3])
    assert _load() is None


_leaf = st.none() | st.booleans() | st.integers() | st.text(max_size=4)
_values = st.recursive(
    _leaf,
    lambda inner: (
        st.lists(inner, max_size=3)
        | st.lists(inner, max_size=3).map(tuple)
        | st.dictionaries(st.text(max_size=9) | st.integers(), inner, max_size=3)
    ),
    max_leaves=12,
)


@given(_values)
def test_the_json_encoding_gives_back_what_lark_serialised(value: Any) -> None:
    text = json.dumps(_tables._encode(value, _PassThrough))
    assert json.loads(text, object_hook=_tables._decoder(_PassThrough)) == value

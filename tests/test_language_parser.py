"""The table-driven parser and Lark's own agree; the start-up check falls back; hostile grammars."""

from __future__ import annotations

import random
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lark import Lark

import empathy_rules as er
from empathy_rules.language import language
from empathy_rules.language._engine import cached_parser
from empathy_rules.language._lalr import (
    LarkParser,
    TableParser,
    _recover_by_retrying,
    parser_for,
)

GRAMMAR = (Path(__file__).parents[1] / "grammars" / "en.lark").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def lark() -> Lark:
    return cached_parser(GRAMMAR)


def test_table_driver_equals_lark_on_random_sequences(lark: Lark) -> None:
    table, reference = TableParser(lark), LarkParser(lark)
    terminals = sorted({str(s.name) for r in lark.rules for s in r.expansion if s.is_term})
    rng = random.Random(7)
    for _ in range(1500):
        seq = tuple(rng.choice(terminals) for _ in range(rng.randint(1, 9)))
        for skip in (False, True):
            outcomes: list[Any] = []
            for parser in (table, reference):
                try:
                    outcomes.append(parser.parse(seq, skip=skip))
                except ValueError:
                    outcomes.append(None)
            assert outcomes[0] == outcomes[1], seq


def _terminals(lark: Lark) -> list[str]:
    return sorted({str(s.name) for r in lark.rules for s in r.expansion if s.is_term})


@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_one_pass_recovery_equals_parsing_again_from_scratch(lark: Lark, data: Any) -> None:
    """Skipping and resuming from the saved stack gives what strict, skipping and
    trailing-token retries from scratch give (and what Lark's own parser gives)."""
    terminals = _terminals(lark)
    seq = tuple(data.draw(st.lists(st.sampled_from(terminals), max_size=12)))
    table = TableParser(lark)
    found = table.recover(seq, 2)
    assert found == _recover_by_retrying(table, seq, 2)
    assert found == LarkParser(lark).recover(seq, 2)


def test_recovery_resumes_before_an_unfinished_end(lark: Lark) -> None:
    table = TableParser(lark)
    engine = language(er.load_default()).engine
    cats = engine.tokenize("I feel cold and my").categories
    assert table.recover(cats, 2) == _recover_by_retrying(table, cats, 2)
    found = table.recover(cats, 2)
    assert found is not None and found[1]  # tokens were left out


def test_the_startup_check_keeps_the_table_driver(lark: Lark) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert isinstance(parser_for(lark, check=True), TableParser)


def test_a_different_lark_layout_falls_back_with_a_warning(lark: Lark) -> None:
    def moved(_: Lark) -> TableParser:
        raise AttributeError("'LALR_Parser' object has no attribute '_parse_table'")

    with pytest.warns(RuntimeWarning, match="Lark's own parser"):
        chosen = parser_for(lark, table=moved)
    assert isinstance(chosen, LarkParser)


def test_a_table_driver_that_disagrees_falls_back(lark: Lark) -> None:
    class Wrong(TableParser):
        def parse(self, categories: tuple[str, ...], *, skip: bool = False) -> tuple[Any, int]:
            return (), 0

    with pytest.warns(RuntimeWarning):
        assert isinstance(parser_for(lark, table=Wrong, check=True), LarkParser)


def test_meaning_through_lark_itself_is_the_same() -> None:
    kb = er.load_default()
    engine = language(kb).engine
    texts = ["I don't feel cold", "no, I'm fine", "yes please", "my grandson loves chocolate"]
    fast = [engine.meaning(t) for t in texts]
    engine._table = LarkParser(engine.parser)  # as the fallback would
    engine.clear_memos()
    try:
        assert [engine.meaning(t) for t in texts] == fast
    finally:
        engine._table = parser_for(engine.parser)
        engine.clear_memos()


def _rules(tmp_path: Path, grammar: str) -> Path:
    (tmp_path / "ruleset.yaml").write_text(
        "kind: rule-set\nversion: 1\nname: mine\nextends: default\n", encoding="utf-8"
    )
    (tmp_path / "my.lark").write_text(grammar, encoding="utf-8")
    (tmp_path / "vocabulary.yaml").write_text(
        "kind: vocabulary\nversion: 1\nlanguage: en\ngrammar: my.lark\n"
        "words:\n  ADJ:\n    COLD: [perishing]\n",
        encoding="utf-8",
    )
    return tmp_path


def test_a_rule_named_key_something_is_a_shape(tmp_path: Path) -> None:
    grammar = GRAMMAR.replace("_clause: bare", "_clause: keyword | bare")
    grammar += "\nkeyword: KW\n%declare KW\n"
    root = _rules(tmp_path, grammar)
    (root / "vocabulary.yaml").write_text(
        "kind: vocabulary\nversion: 1\nlanguage: en\ngrammar: my.lark\n"
        "words:\n  KW:\n    -: [zap]\n",
        encoding="utf-8",
    )
    assert not [d for d in er.check(root) if d.is_error]
    found = er.load(root).meaning("zap yes")  # used to crash: `keyword` was read as a role
    assert found.intention == "ANSWER-YES" and len(found.clauses) == 2


@pytest.mark.parametrize(
    ("grammar", "code", "words"),
    [
        (GRAMMAR + "\n%import nosuchmodule.FOO\n", "E504", "import only from Lark's `common`"),
        ("start: A\n" + "x" * 40_000 + "\n", "E004", "the limit is"),  # the file gate
        (
            "start: r0\n" + "".join(f"r{i}: A\n" for i in range(400)) + "%declare A\n",
            "E504",
            "rules",
        ),
    ],
)
def test_hostile_grammars_are_refused_before_lark(
    tmp_path: Path, grammar: str, code: str, words: str
) -> None:
    diagnostics = er.check(_rules(tmp_path, grammar))
    found = [d for d in diagnostics if d.code == code]
    assert found and words in found[0].message


def test_a_missing_grammar_points_at_the_grammar_key(tmp_path: Path) -> None:
    root = _rules(tmp_path, GRAMMAR)
    (root / "vocabulary.yaml").write_text(
        "kind: vocabulary\nversion: 1\nlanguage: en\ngrammar: nope.lark\n"
        "words:\n  ADJ:\n    COLD: [perishing]\n",
        encoding="utf-8",
    )
    found = [d for d in er.check(root) if d.code == "E503"]
    assert found and found[0].location.line == 4


def test_many_multi_word_entries_keep_meaning_linear(tmp_path: Path) -> None:
    words = ", ".join(f'"thank you {chr(97 + i % 26)}{i}"' for i in range(20_000))
    root = _rules(tmp_path, GRAMMAR)
    (root / "vocabulary.yaml").write_text(
        "kind: vocabulary\nversion: 1\nlanguage: en\ngrammar: my.lark\n"
        f"words:\n  SOCIAL:\n    THANKS: [{words}]\n",
        encoding="utf-8",
    )
    kb = er.load(root)
    engine = language(kb).engine
    _, after = engine._word_index[("thank", "you")]  # a trie: one lookup per word
    assert len(after) >= 20_000  # the third words, each a node of its own
    assert kb.meaning("thank you " * 5_000).intention is not None

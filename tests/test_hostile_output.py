"""Output safety: user text escaped for the terminal, Markdown and CSV."""

from __future__ import annotations

import csv
import io
import json
import shutil
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules._safe_text import _UNSAFE  # the table of unsafe characters, not public
from empathy_rules.knowledge.resources import bundled
from empathy_rules.text import SafeStream, csv_cell, html_text, markdown, visible
from tests.conftest import RunCli, WriteRuleSet

ALONE = "kind: rule-set\nversion: 1\nname: alone\n"
ESCAPES = '"\\e]0;pwned\\a\\e[2J\\u009b31m\\u202e"'  # OSC title, clear screen, C1 CSI, RLO


def test_check_shows_escape_characters_instead_of_sending_them(
    write_rule_set: WriteRuleSet, cli: RunCli
) -> None:
    concepts = f"kind: concept-hierarchy\nversion: 1\nconcepts:\n  ZZ: {{{ESCAPES}: 1}}\n"
    root = write_rule_set({"ruleset.yaml": ALONE, "c.yaml": concepts})
    code, out, err = cli("check", str(root))
    assert code == 1
    assert "error[E104]" in out
    for raw in ("\x1b", "\x07", "\x9b", "\u202e"):
        assert raw not in out + err
    assert "\\u001b]0;pwned\\u0007" in out


def test_check_json_stays_valid_json_with_the_same_text(
    write_rule_set: WriteRuleSet, cli: RunCli
) -> None:
    concepts = f"kind: concept-hierarchy\nversion: 1\nconcepts:\n  ZZ: {{{ESCAPES}: 1}}\n"
    root = write_rule_set({"ruleset.yaml": ALONE, "c.yaml": concepts})
    code, out, _ = cli("check", str(root), "--format", "json")
    assert code == 1
    assert "\x9b" not in out and "\u202e" not in out
    [message] = [d["message"] for d in json.loads(out)["diagnostics"] if d["code"] == "E104"]
    assert "\x1b]0;pwned\x07" in message and "\x9b" in message


def test_features_shows_a_hostile_file_name_escaped(tmp_path: Path, cli: RunCli) -> None:
    name = tmp_path / "clip\x1b]0;pwned\x07.wav"
    code, out, err = cli("features", str(name))
    assert code == 1
    assert "\x1b" not in out + err and "\\u001b]0;pwned" in err


def _trials(tmp_path: Path, behaviours: list[str]) -> Path:
    rows = [
        [f"P{p}", "motion" if p % 2 else "face", b, str(t), str(100 + 7 * p + 13 * t + 31 * i)]
        for p in range(1, 7)
        for i, b in enumerate(behaviours)
        for t in (1, 2, 3)
    ]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["participant", "feedback", "behaviour", "trial", "score"])
    writer.writerows(rows)
    path = tmp_path / "trials.csv"
    path.write_text(out.getvalue(), encoding="utf-8")
    return path


def test_markdown_report_keeps_labels_literal(tmp_path: Path, cli: RunCli) -> None:
    evil = ["<img src=x onerror=alert(1)>", "a|b|c", "low"]
    code, out, err = cli("metrics", "anova", str(_trials(tmp_path, evil)), "--format", "markdown")
    assert code == 0, err
    assert "<img" not in out.replace("\\<img", "")  # shown as text, never an HTML tag
    for block in out.split("\n\n"):
        rows = [line for line in block.splitlines() if line.startswith("|")]
        if rows:  # a `|` in a label would add a column to its row only
            widths = {len(line.replace("\\|", "").split("|")) for line in rows}
            assert len(widths) == 1, block


def _questionnaire_rules(tmp_path: Path, label: str, description: str) -> Path:
    root = tmp_path / "rules"
    shutil.copytree(bundled("rules/default"), root)
    path = root / "experiments" / "questionnaire.yaml"
    text = path.read_text(encoding="utf-8")
    text = text.replace(
        "familiarity: {label: FFV, description: Familiarity Factor Value}",
        f"familiarity: {{label: {json.dumps(label)}, description: {json.dumps(description)}}}",
    )
    path.write_text(text, encoding="utf-8")
    return root


def test_csv_report_quotes_cells_a_spreadsheet_would_run(tmp_path: Path, cli: RunCli) -> None:
    formula = '=HYPERLINK("http://example.invalid","x")'
    rules = _questionnaire_rules(tmp_path, formula, "d")
    code, out, err = cli(
        "metrics", "questionnaire", "--example", "paper-000", "--rules", str(rules),
        "--format", "csv",
    )  # fmt: skip
    assert code == 0, err
    cells = [cell for row in csv.reader(io.StringIO(out)) for cell in row]
    assert "'" + formula in cells
    assert not [c for c in cells if c[:1] in ("=", "+", "@")]


def test_markdown_questionnaire_title_keeps_labels_literal(tmp_path: Path, cli: RunCli) -> None:
    rules = _questionnaire_rules(tmp_path, "F|F", "<img src=x onerror=alert(1)>")
    code, out, err = cli(
        "metrics", "questionnaire", "--example", "paper-000", "--rules", str(rules),
        "--format", "markdown",
    )  # fmt: skip
    assert code == 0, err
    assert "<img" not in out.replace("\\<img", "")
    assert "F\\|F" in out


# -- the escaping functions ---------------------------------------------------------------------
@settings(max_examples=200, deadline=None)
@given(st.text())
def test_visible_text_has_no_unsafe_character(text: str) -> None:
    shown = visible(text)
    assert not set(map(ord, shown)) & set(_UNSAFE)
    shown.encode("utf-8")  # lone surrogates are gone: the write cannot fail


@settings(max_examples=60, deadline=None)
@given(
    st.recursive(
        st.text(max_size=20) | st.integers(),
        lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner),
        max_leaves=8,
    )
)
def test_json_through_a_safe_stream_keeps_its_meaning(value: object) -> None:
    target = io.StringIO()
    json.dump(value, SafeStream(target), ensure_ascii=False)
    assert json.loads(target.getvalue()) == value


@settings(max_examples=200, deadline=None)
@given(st.text())
def test_markdown_and_html_text_cannot_open_markup(text: str) -> None:
    md = markdown(text)
    assert "\n" not in md
    for char in "|<>`*[]":
        assert md.count(char) == md.count("\\" + char)
    assert "<" not in html_text(text) and ">" not in html_text(text)


def test_csv_cell_rules() -> None:
    assert csv_cell("=1+1") == "'=1+1"
    assert csv_cell("@cmd") == "'@cmd"
    assert csv_cell("-1.5") == "-1.5" and csv_cell("-") == "-" and csv_cell(-3) == -3
    assert csv_cell("plain") == "plain"

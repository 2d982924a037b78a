"""Conditional questions, REPLY tables and PRIORITY tables: the paper's data and the checks."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules import compile_rule_set
from empathy_rules.knowledge import PriorityChoice, Template, TemplateSyntaxError

from .conftest import EXTENDS_DEFAULT, WriteRuleSet

KB = er.load_default()
HEAD = KB.question("REQUEST/TOUCH/HEAD")
COLD = KB.question("QUESTION/TEMPERATURE/COLD")

# Table 2 of paper 000: the reply for each (answer, touch) cell, as printed.
TABLE_2 = {
    ("AFFIRMATIVE", "TOUCHED"): "Thanks, how nice of you. I can forget a headache.",
    ("AFFIRMATIVE", "MIS-TOUCHED"): "Thank you for trying to touch me.",
    ("AFFIRMATIVE", "NON-TOUCHED"): "Thanks, how nice of you. I can forget a headache.",
    ("NOTHING", "TOUCHED"): "I think I feel better. Thank you.",
    ("NOTHING", "MIS-TOUCHED"): "That is not the place I want, but I'm happy.",
    ("NOTHING", "NON-TOUCHED"): "Oh, you might not hear.",
    ("NEGATIVE", "TOUCHED"): "I'm happy because you touch me, though.",
    ("NEGATIVE", "MIS-TOUCHED"): "I knew you are sweet. I'm happy.",
    ("NEGATIVE", "NON-TOUCHED"): "Don't you want to touch me? I'm sad.",
    ("OTHERS", "TOUCHED"): "My headache has gone because you touched me.",
    ("OTHERS", "MIS-TOUCHED"): "You touch my left hand, but you make me happy by your action.",
    ("OTHERS", "NON-TOUCHED"): "You don't feel like touching me, do you?",
}
# Table 4: (REPLY(C_a1), REPLY(C_u1)) per cell; None is NULL.
TABLE_4 = {
    ("AFFIRMATIVE", "TOUCHED"): (
        "Thanks, how nice of you. I can forget a headache.",
        "Thank you for trying to touch me.",
    ),
    ("AFFIRMATIVE", "MIS-TOUCHED"): (
        "It is my left hand, but I'm happy.",
        "Thank you for trying to touch me.",
    ),
    ("AFFIRMATIVE", "NON-TOUCHED"): (None, "Thanks, how nice of you. I can forget a headache."),
    ("NOTHING", "TOUCHED"): ("I think I feel better. Thank you.", "Oh, you might not hear."),
    ("NOTHING", "MIS-TOUCHED"): (
        "That is not the place I want, but I'm happy.",
        "Oh, you might not hear.",
    ),
    ("NOTHING", "NON-TOUCHED"): (None, "Oh, you might not hear."),
    ("NEGATIVE", "TOUCHED"): (
        "I'm happy because you touch me, though.",
        "Don't you want to touch me? I'm sad.",
    ),
    ("NEGATIVE", "MIS-TOUCHED"): (
        "I knew you are sweet. I'm happy.",
        "Don't you want to touch me? I'm sad.",
    ),
    ("NEGATIVE", "NON-TOUCHED"): (None, "Don't you want to touch me? I'm sad."),
    ("OTHERS", "TOUCHED"): (
        "My headache has gone because you touched me.",
        "You don't feel like touching me, do you?",
    ),
    ("OTHERS", "MIS-TOUCHED"): (
        "You touch my left hand, but you make me happy by your action.",
        "You don't feel like touching me, do you?",
    ),
    ("OTHERS", "NON-TOUCHED"): (None, "You don't feel like touching me, do you?"),
}
TABLE_1 = {
    "AFFIRMATIVE": "Thanks, how nice of you. I can forget a headache.",
    "NOTHING": "Oh, you might not hear.",
    "NEGATIVE": "Don't you want to touch me? I'm sad.",
    "OTHERS": "You don't feel like touching me, do you?",
}
LEFT = {"touched": "left hand", "requested": "head"}


def _text(
    reply: er.knowledge.Reply | None, concepts: tuple[str | None, ...] = (None, None)
) -> str | None:
    if reply is None:
        return None
    return reply.select(concepts, KB.concepts).template.render(LEFT)


@pytest.mark.parametrize("cell", sorted(TABLE_2))
def test_table_2_final_replies_by_default(cell: tuple[str, str]) -> None:
    assert _text(HEAD.cells[cell].chosen) == TABLE_2[cell]


@pytest.mark.parametrize("cell", sorted(TABLE_4))
def test_table_4_pairs_are_kept(cell: tuple[str, str]) -> None:
    assert (_text(HEAD.cells[cell].action), _text(HEAD.cells[cell].utterance)) == TABLE_4[cell]


def test_cases_1_to_12_are_numbered() -> None:
    table = KB.priority_tables["PAPER-TABLE-2"]
    assert sorted(c.case for c in table.cells.values() if c.case) == list(range(1, 13))
    assert HEAD.cells[("OTHERS", "MIS-TOUCHED")].case == 8


def test_table_4_rule_differs_only_in_affirmative_mis_touched() -> None:
    t2, t4 = KB.priority_tables["PAPER-TABLE-2"], KB.priority_tables["PAPER-TABLE-4"]
    differ = [k for k in t2.cells if t2.winner(*k) is not t4.winner(*k)]
    assert differ == [("AFFIRMATIVE", "MIS-TOUCHED")]
    assert t4.winner("AFFIRMATIVE", "MIS-TOUCHED") is PriorityChoice.ACTION


@pytest.mark.parametrize("answer", sorted(TABLE_1))
def test_table_1_dbc_replies(answer: str) -> None:
    assert _text(HEAD.replies[answer]) == TABLE_1[answer]


def test_table_3_and_example_3_1() -> None:
    assert COLD.speech[0] == "Is it cold now?" and len(COLD.speech) >= 2  # the paper's first
    assert not COLD.is_touch_request and COLD.focus == "COLD"
    assert _text(COLD.replies["AFFIRMATIVE"], ("AFFIRMATIVE", None)) == "Thanks, how nice of you."
    assert (
        _text(COLD.replies["AFFIRMATIVE"], ("FEEL", "COLD")) == "It is better to turn on heating."
    )
    assert _text(COLD.replies["NOTHING"]) == "Oh, you might not hear."
    assert _text(COLD.replies["NEGATIVE"], ("FEEL", "HOT")) == "I think you are exciting now."
    assert _text(COLD.replies["OTHERS"], ("TIRED", None)) == "Sleeping and eating is very important"


def test_head_request_shape() -> None:
    assert HEAD.is_touch_request and HEAD.touch_position == "HEAD"
    assert HEAD.speech[0] == "I have a headache. Please stroke my head." and len(HEAD.speech) >= 2
    assert HEAD.condition == frozenset(
        {"AFFIRMATIVE", "NEGATIVE", "NOTHING", "OTHERS", "TOUCHED", "MIS-TOUCHED", "NON-TOUCHED"}
    )
    assert HEAD.answer_window == 10.0


def test_question_lookup_spellings() -> None:
    assert KB.question("<REQUEST>/<TOUCH>/<HEAD>") is HEAD
    assert KB.question("request/touch/head") is HEAD
    with pytest.raises(er.InputError, match="did you mean `REQUEST/TOUCH/HEAD`"):
        KB.question("REQUEST/TOUCH/HAED")


# -- templates -------------------------------------------------------------------------------------


def test_template_renders_values_verbatim() -> None:
    template = Template.parse("You touch my {touched}, {{literally}}.")
    assert template.render({"touched": "{requested} {0.__class__}"}) == (
        "You touch my {requested} {0.__class__}, {literally}."
    )


@pytest.mark.parametrize("bad", ["{touched", "touched}", "{0}", "{a.b}", "{}", "{x[0]}"])
def test_template_rejects(bad: str) -> None:
    with pytest.raises(TemplateSyntaxError):
        Template.parse(bad)


@given(
    st.text(alphabet=st.characters(blacklist_characters="{}"), max_size=40), st.text(max_size=40)
)
def test_template_round_trip(literal: str, value: str) -> None:
    assert Template.parse(literal + "{touched}").render({"touched": value}) == literal + value


# -- authoring checks ---------------------------------------------------------------------------

BASE_QUESTION = """\
kind: conditional-questions
version: 1
questions:
  REQUEST/TOUCH/ABDOMEN:
    speech: ["Please pat my belly."]
    condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS, TOUCHED, MIS-TOUCHED, NON-TOUCHED]
    touch: ABDOMEN
    priority: PAPER-TABLE-2
    reply:
      AFFIRMATIVE: "Thank you."
      NEGATIVE: "Oh."
      NOTHING: "Did you hear me?"
      OTHERS: "Will you pat me?"
    cells:
      AFFIRMATIVE:
        TOUCHED: {action: "Lovely."}
        MIS-TOUCHED: {action: "That is my {touched}."}
        NON-TOUCHED: {}
      NOTHING:
        TOUCHED: {action: "Lovely."}
        MIS-TOUCHED: {action: "That is my {touched}."}
        NON-TOUCHED: {}
      NEGATIVE:
        TOUCHED: {action: "Lovely."}
        MIS-TOUCHED: {action: "That is my {touched}."}
        NON-TOUCHED: {}
      OTHERS:
        TOUCHED: {action: "Lovely."}
        MIS-TOUCHED: {action: "That is my {touched}."}
        NON-TOUCHED: {}
"""


def _diagnose(write_rule_set: WriteRuleSet, text: str) -> list[er.Diagnostic]:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": text})
    return [d for d in compile_rule_set(root)[1] if d.location.file.endswith("q.yaml")]


def test_base_question_is_valid(write_rule_set: WriteRuleSet) -> None:
    assert _diagnose(write_rule_set, BASE_QUESTION) == []


@pytest.mark.parametrize(
    ("old", "new", "code", "line"),
    [
        ('      NOTHING: "Did you hear me?"\n', "", "E401", 9),
        ('      OTHERS:\n        TOUCHED: {action: "Lovely."}\n', "      OTHERS:\n", "E401", 27),
        ("    priority: PAPER-TABLE-2\n", "    priority: PAPER-TABEL-2\n", "E403", 8),
        ("    priority: PAPER-TABLE-2\n", "", "E403", 4),
        ("condition: [AFFIRMATIVE,", "condition: [AFIRMATIVE,", "E301", 6),
        (", NON-TOUCHED]", "]", "E408", 6),
        ("    touch: ABDOMEN\n", "    touch: BELY\n", "E301", 7),
        (
            '      OTHERS: "Will you pat me?"',
            '      OTHERS: "Will you pat my {touched}?"',
            "E404",
            13,
        ),
        (
            '      OTHERS: "Will you pat me?"',
            '      OTHERS: "Will you pat my {toched}?"',
            "E405",
            13,
        ),
        ('      OTHERS: "Will you pat me?"', '      OTHERS: "Will you pat me}?"', "E406", 13),
        (
            "        NON-TOUCHED: {}\n      NOTHING:",
            "        NON-TOUCHED: {use: action}\n      NOTHING:",
            "E409",
            8,
        ),
        (
            "        NON-TOUCHED: {}\n      NOTHING:",
            '        NON-TOUCHED: {action: "{touched}"}\n      NOTHING:',
            "E404",
            18,
        ),
    ],
    ids=[
        "reply-missing",
        "cell-missing",
        "unknown-priority",
        "no-priority",
        "unknown-condition",
        "condition-incomplete",
        "unknown-position",
        "unfillable-placeholder",
        "unknown-placeholder",
        "malformed-template",
        "null-action-chosen",
        "touched-in-non-touched",
    ],
)
def test_question_mistakes(
    write_rule_set: WriteRuleSet, old: str, new: str, code: str, line: int
) -> None:
    text = BASE_QUESTION.replace(old, new, 1)
    assert text != BASE_QUESTION
    found = [(d.code, d.location.line) for d in _diagnose(write_rule_set, text) if d.is_error]
    assert (code, line) in found, found


def test_bracketed_attribute_keys_compile_like_plain_ones(write_rule_set: WriteRuleSet) -> None:
    """`<AFFIRMATIVE>` and `AFFIRMATIVE` are the same key in REPLY tables, cells and PRIORITY."""
    bracketed = BASE_QUESTION
    for name in ("AFFIRMATIVE", "NEGATIVE", "NOTHING", "OTHERS", "MIS-TOUCHED", "NON-TOUCHED"):
        bracketed = bracketed.replace(f"      {name}:", f"      <{name}>:")
        bracketed = bracketed.replace(f"        {name}:", f"        <{name}>:")
    bracketed = bracketed.replace("        TOUCHED:", "        <TOUCHED>:")
    assert bracketed.count("<") == 20  # 4 reply keys, 4 rows of cells, 12 cells
    table = """\
    kind: priority-tables
    version: 1
    tables:
      MINE:
        cells:
          <AFFIRMATIVE>: {<TOUCHED>: action, MIS-TOUCHED: action, <NON-TOUCHED>: utterance}
          NEGATIVE: {TOUCHED: action, MIS-TOUCHED: action, NON-TOUCHED: utterance}
          <NOTHING>: {TOUCHED: utterance, MIS-TOUCHED: action, NON-TOUCHED: utterance}
          OTHERS: {TOUCHED: action, MIS-TOUCHED: action, NON-TOUCHED: utterance}
    """
    plain_root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": BASE_QUESTION})
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": bracketed, "p.yaml": table})
    kb, diagnostics = compile_rule_set(root)
    assert kb is not None and [d for d in diagnostics if d.is_error] == []
    plain, _ = compile_rule_set(plain_root)
    assert plain is not None
    mine, theirs = kb.question("REQUEST/TOUCH/ABDOMEN"), plain.question("REQUEST/TOUCH/ABDOMEN")
    assert dict(mine.replies) == dict(theirs.replies) and dict(mine.cells) == dict(theirs.cells)
    assert kb.priority_tables["MINE"].winner("NOTHING", "TOUCHED") is PriorityChoice.UTTERANCE
    twice = BASE_QUESTION.replace(
        '      NEGATIVE: "Oh."\n', '      NEGATIVE: "Oh."\n      <NEGATIVE>: "Hm."\n', 1
    )
    found = [(d.code, d.location.line) for d in _diagnose(write_rule_set, twice) if d.is_error]
    assert ("E303", 12) in found, found  # at the second spelling


def test_unknown_concept_in_an_id_is_pointed_at_and_the_rest_still_checked(
    write_rule_set: WriteRuleSet,
) -> None:
    text = BASE_QUESTION.replace("REQUEST/TOUCH/ABDOMEN:", "REQUEST/TOUCH/ABDOMN:").replace(
        '      NOTHING: "Did you hear me?"\n', ""
    )
    found = [d for d in _diagnose(write_rule_set, text) if d.is_error]
    codes = {(d.code, d.location.line, d.location.column) for d in found}
    assert ("E301", 4, 17) in codes, codes  # the caret under ABDOMN, not under the body
    assert any(d.code == "E401" and "NOTHING" in d.message for d in found), codes
    quoted = BASE_QUESTION.replace("REQUEST/TOUCH/ABDOMEN:", '"REQUEST/TOUCH/ABDOMN":')
    [diag] = [d for d in _diagnose(write_rule_set, quoted) if d.code == "E301"]
    assert (diag.location.line, diag.location.column) == (4, 18)


def test_malformed_template_caret_points_into_the_string(write_rule_set: WriteRuleSet) -> None:
    text = BASE_QUESTION.replace('"Will you pat me?"', '"Will you pat me}?"')
    [diag] = [d for d in _diagnose(write_rule_set, text) if d.code == "E406"]
    assert diag.source_line is not None
    assert diag.source_line[diag.location.column - 1] == "}"


def test_priority_table_missing_cell(write_rule_set: WriteRuleSet) -> None:
    text = """\
    kind: priority-tables
    version: 1
    tables:
      HALF:
        cells:
          AFFIRMATIVE: {TOUCHED: action, MIS-TOUCHED: action}
    """
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "p.yaml": text})
    found = [(d.code, d.location.line) for d in compile_rule_set(root)[1] if d.is_error]
    assert ("E402", 6) in found and ("E402", 5) in found


def test_shadowed_variant_and_unused_cells_warn(write_rule_set: WriteRuleSet) -> None:
    text = """\
    kind: conditional-questions
    version: 1
    questions:
      QUESTION/DIZZY:
        speech: ["Are you tired?", "Are you tired?"]
        condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
        reply:
          AFFIRMATIVE:
            - "Rest a little."
            - {when: [TIRED], text: "Never chosen."}
          NEGATIVE: "Good."
          NOTHING: "Hello?"
          OTHERS: "I see."
          TOUCHED: "Unreachable."
    """
    found = [(d.code, d.location.line) for d in _diagnose(write_rule_set, text)]
    assert sorted(found) == [("W401", 10), ("W401", 14), ("W402", 5)]


def test_specific_variant_before_general_is_fine(write_rule_set: WriteRuleSet) -> None:
    text = """\
    kind: conditional-questions
    version: 1
    questions:
      QUESTION/DIZZY:
        speech: ["Are you tired?"]
        condition: [AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS]
        reply:
          AFFIRMATIVE:
            - {when: [FEEL, TIRED], text: "Rest."}
            - {when: [FEEL, "*"], text: "Feelings."}
            - "Yes?"
          NEGATIVE: "Good."
          NOTHING: "Hello?"
          OTHERS: "I see."
    """
    assert _diagnose(write_rule_set, text) == []

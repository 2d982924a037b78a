"""The public surface changes only on purpose."""

from __future__ import annotations

import pytest

import empathy_rules as er


def test_public_names_are_pinned() -> None:
    assert sorted(er.__all__) == sorted(
        [
            "AnswerAttribute",
            "Checks",
            "ConceptHierarchy",
            "ConditionalQuestion",
            "Conversation",
            "Diagnostic",
            "EmotionModel",
            "EmpathyRulesError",
            "Expression",
            "InputError",
            "InteractionLogWriter",
            "Kind",
            "KindRegistry",
            "KnowledgeBase",
            "LoadLimits",
            "MissingExtraError",
            "Response",
            "RuleSetError",
            "Severity",
            "SourceLocation",
            "TestRun",
            "Touch",
            "TouchAttribute",
            "Turn",
            "UnknownNameError",
            "__version__",
            "check",
            "compile_rule_set",
            "default_kinds",
            "is_inherited",
            "load",
            "load_default",
            "run_tests",
        ]
    )
    for name in er.__all__:
        assert hasattr(er, name), name


def test_error_tree() -> None:
    assert issubclass(er.RuleSetError, er.EmpathyRulesError)
    assert issubclass(er.InputError, er.EmpathyRulesError)
    assert not issubclass(er.RuleSetError, er.InputError)


def test_testing_helpers_are_exported() -> None:
    from empathy_rules import testing

    assert not [name for name in testing.__all__ if not hasattr(testing, name)]
    assert dir(testing) == sorted(testing.__all__)


def test_check_returns_diagnostics_without_raising(tmp_path) -> None:  # type: ignore[no-untyped-def]
    (tmp_path / "a.yaml").write_text("kind: nope\nversion: 1\n")
    found = er.check(tmp_path)
    assert [d.code for d in found] == ["E102"]


def test_the_log_writer_has_its_own_name() -> None:
    with pytest.warns(DeprecationWarning, match="InteractionLogWriter"):
        assert er.InteractionLog is er.InteractionLogWriter
    from empathy_rules import experiments

    read_back: object = experiments.InteractionLog  # the log read back: another thing
    assert read_back is not er.InteractionLogWriter
    assert experiments.LOG_SCHEMA is er.dialogue.LOG_SCHEMA


def test_the_floor_modules_a_program_may_use_are_pinned() -> None:
    from empathy_rules import extras, text

    assert extras.__all__ == ["pyplot"]
    assert sorted(text.__all__) == [
        "JsonPolicyError",
        "LineTooLong",
        "SafeStream",
        "csv_cell",
        "html_text",
        "markdown",
        "read_capped_line",
        "repaired_text",
        "strict_json",
        "visible",
    ]
    for name in text.__all__:
        assert hasattr(text, name), name


def test_safe_text_shows_escapes_and_caps_lines() -> None:
    import io

    from empathy_rules.text import LineTooLong, SafeStream, read_capped_line

    shown = io.StringIO()
    SafeStream(shown).write("a\x1b]0;title\x07b\n")
    assert shown.getvalue() == "a\\u001b]0;title\\u0007b\n"
    stream = io.StringIO("x" * 50 + "\nnext\n")
    with pytest.raises(LineTooLong):
        read_capped_line(stream, 10)
    assert read_capped_line(stream, 10) == "next\n"

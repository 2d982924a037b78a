"""The bundled example data: shipped in the package, labelled, and what the constructor builds."""

from __future__ import annotations

from importlib import resources

import pytest

import empathy_rules as er
from empathy_rules.experiments import EXAMPLE_LABEL, example_file
from empathy_rules.experiments._construct import example_files


def test_bundled_files_are_the_constructors_output() -> None:
    q = er.load_default().section("questionnaires")["paper-000-sd"]
    root = resources.files("empathy_rules") / "_data" / "examples" / "paper-000"
    for relative, text in example_files(q).items():
        shipped = root.joinpath(*relative.split("/")).read_text(encoding="utf-8")
        assert shipped == text, f"rebuild {relative} with experiments._construct.example_files"


def test_examples_are_labelled_as_constructed() -> None:
    root = resources.files("empathy_rules") / "_data" / "examples" / "paper-000"
    assert EXAMPLE_LABEL in root.joinpath("README.md").read_text(encoding="utf-8")
    for folder in ("questionnaire", "interactions", "recognition"):
        assert EXAMPLE_LABEL in root.joinpath(folder, "README.md").read_text(encoding="utf-8")


def test_unknown_example_and_file() -> None:
    with pytest.raises(er.InputError, match="unknown example `paper-999`"):
        example_file("paper-999", "questionnaire/responses.csv")
    with pytest.raises(er.InputError, match="has no file"):
        example_file("paper-000", "nothing.csv")

"""The bundled example data sets, found through the package (``empathy_rules/_data/examples``).

Every file there is *constructed to the paper's counts, not the paper's raw data*
(see ``experiments._construct`` and ``experiments._construct_study``, and each folder's
README.md).
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

from empathy_rules.errors import InputError
from empathy_rules.experiments._common import Source

__all__ = [
    "EXAMPLES",
    "EXAMPLE_LABEL",
    "EXAMPLE_MEASURES",
    "example_file",
    "example_reference",
    "example_root",
]

EXAMPLES: tuple[str, ...] = ("paper-000", "paper-001")
"""The names of the bundled example data sets."""

EXAMPLE_MEASURES: dict[str, tuple[str, ...]] = {
    "paper-000": ("questionnaire", "interactions", "recognition"),
    "paper-001": ("anova", "survey"),
}
"""Which ``empathy-rules metrics`` measures each example has data for."""

EXAMPLE_LABEL = "constructed to the paper's counts, not the paper's raw data"


def example_root(example: str) -> Traversable:
    """The folder of one bundled example data set."""
    if example not in EXAMPLES:
        raise InputError(f"unknown example `{example}` (bundled: {', '.join(EXAMPLES)})")
    return resources.files("empathy_rules") / "_data" / "examples" / example


def example_file(example: str, relative: str) -> Source:
    """One file of a bundled example, as a path (or a named text stream inside a zip)."""
    found = example_root(example)
    for part in relative.split("/"):
        found = found / part
    if not found.is_file():
        raise InputError(f"example `{example}` has no file `{relative}`")
    if isinstance(found, Path):
        return found
    stream = io.StringIO(found.read_text(encoding="utf-8"))  # pragma: no cover - zip installs
    stream.name = f"{example}/{relative}"  # pragma: no cover
    return stream  # pragma: no cover


def example_reference(example: str, measure: str) -> Mapping[str, Any] | None:
    """The paper's printed values that a measure of a bundled example is shown beside."""
    if (example, measure) == ("paper-000", "questionnaire"):
        from empathy_rules.experiments._construct import PAPER_REFERENCE  # noqa: PLC0415

        return PAPER_REFERENCE
    if (example, measure) == ("paper-001", "anova"):
        from empathy_rules.experiments._construct_study import PAPER_001_ANOVA  # noqa: PLC0415

        return PAPER_001_ANOVA
    return None

"""What the emotion tests share: the emotion area's bundled files as a rule set of their own,
and the fixtures built on it (``kb``, ``spec``): import them into a test module.

Loading only the core concepts, the device profile and the emotion files shows that the
emotion engine needs nothing from the language or dialogue areas.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from empathy_rules import KnowledgeBase, load
from empathy_rules.emotion import EmotionModelSpec
from empathy_rules.knowledge.resources import bundled

__all__ = ["emotion_rules", "kb", "spec"]


def emotion_rules(root: Path) -> Path:
    """The bundled emotion, device and core-concept files, alone in a fresh rule set."""
    default = bundled("rules/default")
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(default / "concepts.yaml", root / "concepts.yaml")
    for area in ("devices", "emotion"):
        shutil.copytree(default / area, root / area)
    return root


@pytest.fixture(scope="module")
def kb(tmp_path_factory: pytest.TempPathFactory) -> KnowledgeBase:
    """The emotion area's rule set, compiled once per test module."""
    return load(emotion_rules(tmp_path_factory.mktemp("emotion") / "rules"))


@pytest.fixture(scope="module")
def spec(kb: KnowledgeBase) -> EmotionModelSpec:
    """Its default emotion model (the paper's numbers)."""
    return kb.emotion.models["default"]

"""What the emotion tests share: the emotion area's bundled files as a rule set of their own.

Loading only the core concepts, the device profile and the emotion files shows that the
emotion engine needs nothing from the language or dialogue areas.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from empathy_rules.knowledge.resources import bundled

__all__ = ["emotion_rules"]


def emotion_rules(root: Path) -> Path:
    """The bundled emotion, device and core-concept files, alone in a fresh rule set."""
    default = bundled("rules/default")
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(default / "concepts.yaml", root / "concepts.yaml")
    for area in ("devices", "emotion"):
        shutil.copytree(default / area, root / area)
    return root

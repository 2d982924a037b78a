"""Where the bundled knowledge (rules, grammars, schemas) lives, found through the package.

An installed wheel carries them in ``empathy_rules/_bundled/``. An editable install from a
source checkout has no copy there; then the checkout's top-level folders are used, so that
editing ``rules/`` takes effect without reinstalling.
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

__all__ = ["bundled", "bundled_root"]


@functools.cache
def bundled_root() -> Path:
    """The folder holding ``rules/``, ``grammars/`` and ``schemas/``."""
    packaged = resources.files("empathy_rules") / "_bundled"
    if isinstance(packaged, Path) and packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parents[3]
    if (checkout / "pyproject.toml").is_file() and (checkout / "schemas").is_dir():
        return checkout
    raise FileNotFoundError(
        "the bundled knowledge of empathy_rules is missing: reinstall the package"
    )


def bundled(relative: str) -> Path:
    """A bundled file or folder, e.g. ``bundled("rules/default")``."""
    return bundled_root() / relative

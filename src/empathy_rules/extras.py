"""Optional dependencies, imported when a feature first needs them, with one message each.

Public so that a program built on the library (the CLI is one) plots the way the library does::

    from empathy_rules.extras import pyplot

    plt = pyplot("my feature plot")  # MissingExtraError naming the `plot` extra if absent

A missing matplotlib is always ``<feature> needs matplotlib: pip install
'empathy-rules[plot]'``, whichever part of the library asked.
"""

from __future__ import annotations

from typing import Any

from empathy_rules.errors import MissingExtraError

__all__ = ["pyplot"]


def pyplot(feature: str) -> Any:
    """``matplotlib.pyplot`` on the file-only Agg backend, or :class:`MissingExtraError`."""
    try:
        import matplotlib  # noqa: PLC0415 - the `plot` extra

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt  # noqa: PLC0415
    except ImportError:
        raise MissingExtraError(feature, "matplotlib", "plot") from None
    return plt

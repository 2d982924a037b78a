"""Optional dependencies, imported when a feature first needs them, with one message each."""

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

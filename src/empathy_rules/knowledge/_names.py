"""The ``did you mean `X`?`` hint for a misspelt name, shared by every kind's diagnostics."""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["did_you_mean"]


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A ``did you mean `X`?`` hint for a misspelt ``name``, or None."""
    pool = list(candidates)
    close = difflib.get_close_matches(name, pool, n=1, cutoff=0.6)
    if not close:
        upper = {c.upper(): c for c in pool}
        close = difflib.get_close_matches(name.upper(), list(upper), n=1, cutoff=0.6)
        close = [upper[c] for c in close]
    return f"did you mean `{close[0]}`?" if close else None

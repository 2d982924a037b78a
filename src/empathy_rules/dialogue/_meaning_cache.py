"""A bounded LRU of MEANING(u) keyed by the utterance text, in front of the language engine.

People repeat themselves ("yes", "ok"), and MEANING(u) is a pure function of the text for one
language, so a session remembers the meanings of the texts it heard most recently. The cache
belongs to one :class:`~empathy_rules.dialogue.Conversation` (one session), like its other
memos, so no mutable state is shared between sessions or threads. A :class:`Meaning` is
immutable, so handing out the remembered one is the same as computing it again. Made with
:meth:`MeaningCache.of`, it also owns the session's :class:`~empathy_rules.language.Memo`,
so a new text's parse and reading reuse what the session's earlier texts derived.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from empathy_rules.language import Memo

if TYPE_CHECKING:
    from empathy_rules.language import Meaning

__all__ = ["MeaningCache"]

DEFAULT_SIZE = 1024
"""Texts remembered per session."""
MAX_TEXT = 500
"""Longer texts are not remembered (the keys stay under ~1024 × 500 characters)."""


class MeaningCache:
    """``meaning(text)`` remembered for the ``size`` most recently heard texts."""

    __slots__ = ("_compute", "_found", "_memo", "size")

    def __init__(
        self, compute: Callable[..., Meaning], size: int = DEFAULT_SIZE, memo: Memo | None = None
    ) -> None:
        """``compute(text)``, or ``compute(text, memo)`` when a ``memo`` is given."""
        if size < 1:
            raise ValueError("a meaning cache holds at least one text")
        self._compute = compute
        self._memo = memo
        self._found: dict[str, Meaning] = {}  # least recently heard first
        self.size = size

    @classmethod
    def of(cls, engine: Any, size: int = DEFAULT_SIZE) -> MeaningCache:
        """A cache in front of ``engine.meaning`` (a language's engine, as
        ``language(kb).engine``), with the session's own :class:`Memo`."""
        return cls(engine.meaning, size, Memo())

    def __call__(self, text: str) -> Meaning:
        """MEANING(text), from the cache when this session heard ``text`` recently."""
        found = self._found
        meaning = found.get(text)
        if meaning is not None:
            del found[text]  # heard again: now the most recent
            found[text] = meaning
            return meaning
        compute, memo = self._compute, self._memo
        meaning = compute(text) if memo is None else compute(text, memo)
        if len(text) > MAX_TEXT:
            return meaning
        found[text] = meaning
        if len(found) > self.size:
            del found[next(iter(found))]
        return meaning

    def __len__(self) -> int:
        return len(self._found)

    def clear(self) -> None:
        """Forget every remembered text."""
        self._found.clear()

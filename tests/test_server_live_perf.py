"""The live channel's fast paths give exactly the answers of the careful paths they skip."""

from __future__ import annotations

import asyncio
import contextlib
import gc
import weakref
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("starlette")

from empathy_rules.server import WireError
from empathy_rules.server._live import _checked_matrix, _matrix

_CELLS = (
    st.floats(allow_nan=False, allow_infinity=False)
    | st.integers(-(2**70), 2**70)
    | st.sampled_from([True, False, None, "1", 1e308, -1e308, [], [1.0]])
)
"""What a decoded message's cells may be: _parse lets no NaN or infinity through."""
_ROWS = st.lists(
    st.lists(_CELLS, min_size=2, max_size=4) | st.sampled_from([None, 3.0, "abc", {"a": 1}]),
    max_size=5,
)


@pytest.mark.parametrize("number", ["NaN", "-Infinity", "1e400", "-1e999", "1" + "0" * 400])
def test_no_decoded_message_holds_a_number_that_is_not_finite(number: str) -> None:
    from empathy_rules.server._live import _parse

    text = f'{{"type":"touch-samples","seq":1,"rate":100,"sensors":["a"],"samples":[[{number}]]}}'
    try:
        body = _parse({"text": text})
    except WireError as exc:
        assert exc.code in ("invalid-field", "malformed-json")
        return
    assert _outcome(_matrix, body["samples"], 1) == "invalid-field"  # too large for a double


def _outcome(function: Any, rows: Any, width: int) -> Any:
    try:
        return function(rows, width).tolist()
    except WireError as exc:
        return exc.code


@settings(max_examples=600, deadline=None)
@given(rows=_ROWS, width=st.integers(2, 4))
def test_the_quick_samples_check_agrees_with_the_careful_one(rows: Any, width: int) -> None:
    assert _outcome(_matrix, rows, width) == _outcome(_checked_matrix, rows, width)


@contextlib.contextmanager
def _tuned_collector() -> Iterator[Any]:
    """``tune_gc()`` for one test, the collector as it was afterwards."""
    from empathy_rules.server import tune_gc
    from empathy_rules.server._app import _NURSERY

    before = gc.get_threshold()
    try:
        tune_gc()
        yield _NURSERY
    finally:
        with contextlib.suppress(ValueError):
            gc.callbacks.remove(_NURSERY.after_collection)
        gc.unfreeze()
        gc.set_threshold(*before)


def test_a_server_process_freezes_its_rule_set_out_of_the_collector() -> None:
    from empathy_rules.server._app import GC_THRESHOLDS

    with _tuned_collector():
        assert gc.get_threshold() == GC_THRESHOLDS
        assert gc.get_freeze_count() > 0


def test_what_survives_a_young_collection_is_frozen_and_a_sweep_frees_old_cycles(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from empathy_rules.server import _app

    class Node:
        other: Any = None

    async def run(nursery: Any) -> tuple[int, int, bool]:
        frozen = gc.get_freeze_count()
        kept = [Node() for _ in range(500)]
        a, b = Node(), Node()
        a.other, b.other = b, a  # a cycle, alive across the young collection
        dead = weakref.ref(a)
        gc.collect(0)  # the callback freezes the survivors (and plans a sweep in 0.05 s)
        grown = gc.get_freeze_count() - frozen
        del a, b
        gc.collect(0)
        assert dead() is not None  # frozen: no young collection frees it
        await asyncio.sleep(0.2)  # the sweep runs on the loop
        return grown, len(kept), dead() is None

    monkeypatch.setattr(_app, "SWEEP_EVERY", 0.05)
    with _tuned_collector() as nursery:
        sweeps = nursery.sweeps
        grown, kept, freed = asyncio.run(run(nursery))
        assert grown >= kept
        assert freed
        assert nursery.sweeps == sweeps + 1

"""Lazy imports run with the cyclic collector paused, and leave it as they found it."""

from __future__ import annotations

import gc
import importlib
import sys
import types
from typing import Any

import pytest

from empathy_rules import _lazy


@pytest.mark.parametrize("enabled", [True, False])
def test_a_lazy_export_imports_with_the_collector_paused(
    enabled: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen: list[bool] = []
    real = importlib.import_module

    def spy(name: str) -> Any:
        seen.append(gc.isenabled())
        return real(name)

    monkeypatch.setattr(importlib, "import_module", spy)
    monkeypatch.setitem(sys.modules, "lazy_probe", types.ModuleType("lazy_probe"))
    get, _ = _lazy.lazy_exports("lazy_probe", {"JSONDecoder": "json.decoder"}, ["JSONDecoder"])
    was = gc.isenabled()
    (gc.enable if enabled else gc.disable)()
    try:
        assert get("JSONDecoder").__name__ == "JSONDecoder"
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()
    assert seen == [False]

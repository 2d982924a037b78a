"""PEP 562 lazy exports: a package names what it offers and imports each on first use."""

from __future__ import annotations

import gc
import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["LazyModule", "lazy_exports"]


def lazy_exports(
    package: str, where: Mapping[str, str | tuple[str, str]], names: Sequence[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``.

    ``where`` maps an exported name to its submodule (``"_audio"``), or to a submodule and
    the name there (``("_audio", "pitch_track")``); a submodule is relative to ``package``
    unless it is a full dotted path. Each name is imported once, then cached in the package.
    """

    def get_attribute(name: str) -> Any:
        target = where.get(name)
        if target is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module, attribute = (target, name) if isinstance(target, str) else target
        path = module if "." in module.lstrip(".") else f"{package}.{module.lstrip('.')}"
        # an import allocates long-lived objects and frees few cycles: the cyclic collector
        # would scan a growing heap for nothing (reference counting still frees everything)
        enabled = gc.isenabled()
        gc.disable()
        try:
            value = getattr(importlib.import_module(path), attribute)
        finally:
            if enabled:
                gc.enable()
        setattr(sys.modules[package], name, value)
        return value

    def list_names() -> list[str]:
        return sorted(names)

    return get_attribute, list_names


class LazyModule:
    """A module imported on first attribute access, which then replaces this placeholder in
    the namespace that holds it (so later uses cost nothing): ``np = LazyModule("numpy",
    globals(), "np")`` keeps numpy out of a program that never touches it."""

    def __init__(self, name: str, namespace: dict[str, Any], alias: str) -> None:
        self._name = name
        self._namespace = namespace
        self._alias = alias

    def __getattr__(self, attribute: str) -> Any:
        module = importlib.import_module(self._name)
        if self._namespace.get(self._alias) is self:
            self._namespace[self._alias] = module
        return getattr(module, attribute)

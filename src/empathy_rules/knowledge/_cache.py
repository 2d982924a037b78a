"""Check once, load fast: remember rule sets that compiled without errors.

The expensive authoring checks (JSON Schema validation, example utterances parsed against
their own intentions) cannot change their verdict while the files, the schemas and the library
stay the same. After a fully checked compile with no errors, the digest of all of them is
recorded in a cache folder; ``load`` then compiles those files again without the checks.
``check`` (and ``compile_rule_set``) always run every check. The cache holds only digests —
never compiled objects — so a stale or damaged cache can skip checks but never change what
loads. Set ``EMPATHY_RULES_CACHE`` to choose the folder, or to ``off`` to disable it.
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from empathy_rules._version import __version__
from empathy_rules.knowledge.resources import bundled

__all__ = ["cache_folder", "is_verified", "mark_verified", "rule_set_digest"]


def cache_folder() -> Path | None:
    """Where digests are kept, or None when the cache is off."""
    chosen = os.environ.get("EMPATHY_RULES_CACHE")
    if chosen is not None:
        return None if chosen.strip().lower() in ("", "0", "off", "no") else Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "empathy_rules" / __version__


@functools.cache
def _library_digest() -> str:
    """The schemas and the package's own source: a change to either re-checks everything."""
    digest = hashlib.sha256(__version__.encode())
    roots = [bundled("schemas"), Path(__file__).resolve().parents[1]]
    for root in roots:
        for path in sorted(root.rglob("*")):
            if path.suffix in (".json", ".py", ".lark") and path.is_file():
                digest.update(path.name.encode())
                digest.update(path.read_bytes())
    return digest.hexdigest()


def rule_set_digest(texts: Iterable[tuple[str, str]], kinds: str = "") -> str:
    """The digest of a rule set's files (display path and text, in load order) and kinds."""
    digest = hashlib.sha256(_library_digest().encode() + kinds.encode())
    for name, text in texts:
        digest.update(b"\0" + name.encode("utf-8", "surrogatepass") + b"\0" + text.encode())
    return digest.hexdigest()


def is_verified(key: str) -> bool:
    """True when a rule set with this digest compiled before with every check and no error."""
    folder = cache_folder()
    return folder is not None and (folder / "verified" / key).is_file()


def mark_verified(key: str) -> None:
    """Record a fully checked, error-free compile (nothing happens if the cache is unwritable)."""
    folder = cache_folder()
    if folder is None:
        return
    target = folder / "verified"
    try:
        target.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=target, delete=False) as handle:
            temporary = Path(handle.name)
        temporary.replace(target / key)
    except OSError:
        return

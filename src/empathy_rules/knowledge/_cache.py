"""Check once, load fast: remember rule sets that compiled without errors, and their compile.

The expensive authoring checks (JSON Schema validation, example utterances parsed against
their own intentions) cannot change their verdict while the files, the schemas and the library
stay the same. After a fully checked compile with no errors, the digest of all of them is
recorded in a cache folder (``verified/``); ``load`` then compiles those files again without
the checks. ``check`` (and ``compile_rule_set``) always run every check. Set
``EMPATHY_RULES_CACHE`` to choose the folder, or to ``off`` to disable it.

**Compiled rule sets** (``compiled/``). A ``load`` of verified files also keeps what it
compiled (the parsed documents and the eagerly compiled kinds), keyed by the same digest, so
the next ``load`` of the same files reads it back instead of parsing and compiling again. It
is a pickle, which can run code when read, so it is only ever read from a place no one else
can write to, and only if this user wrote it:

- the ``compiled/`` folder must be a real folder (not a symlink) owned by this user and not
  writable by group or others; otherwise compiled rule sets are neither read nor written
  (the digest markers still work);
- each file is opened without following symlinks and must be owned by this user and not
  writable by group or others (checked on the open file);
- its contents are authenticated before unpickling: HMAC-SHA256 under a per-user secret key
  (``compiled/key``, 32 random bytes, mode 0600, owned by this user), over the format tag,
  the Python bytecode tag, the digest it is filed under and the pickle. A file someone else
  placed, copied from another digest, truncated or damaged fails the check and is ignored.

The digest covers the rule set's files, the kinds, the schemas and the library's own source,
so a compiled rule set is never read for other files or another library version. Any failure
to read or write one only costs time: the files are then parsed and compiled as usual.
"""

from __future__ import annotations

import copyreg
import functools
import hashlib
import hmac
import io
import os
import pickle
import secrets
import stat
import sys
import tempfile
import types
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from empathy_rules._version import __version__
from empathy_rules.knowledge.resources import bundled

__all__ = [
    "cache_folder",
    "is_verified",
    "mark_verified",
    "read_compiled",
    "rule_set_digest",
    "write_compiled",
]

FORMAT = b"empathy-rules compiled rule set 1\n"
"""The first bytes of a compiled rule set (authenticated with the rest)."""
_MAC_SIZE = 32
_KEY_SIZE = 32


def cache_folder() -> Path | None:
    """Where digests are kept, or None when the cache is off."""
    chosen = os.environ.get("EMPATHY_RULES_CACHE")
    if chosen is not None:
        return None if chosen.strip().lower() in ("", "0", "off", "no") else Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "empathy_rules" / __version__


@functools.cache
def _library_digest() -> str:
    """The schemas and the package's own source: a change to either re-checks everything.

    Each file counts by its path, size and modification time (reading all of them cost more
    than the rest of a cached load); an edit, a reinstall or a new version changes them.
    """
    digest = hashlib.sha256(__version__.encode())
    for root in (bundled("schemas"), Path(__file__).resolve().parents[1]):
        digest.update("\n".join(sorted(_signatures(str(root), ""))).encode("utf-8", "replace"))
    return digest.hexdigest()


def _signatures(folder: str, prefix: str) -> Iterator[str]:
    """``name size mtime`` of every schema, source and grammar file under ``folder``."""
    with os.scandir(folder) as entries:
        for entry in entries:
            if entry.is_dir(follow_symlinks=False):
                if entry.name != "__pycache__":
                    yield from _signatures(entry.path, f"{prefix}{entry.name}/")
            elif entry.name.endswith((".json", ".py", ".lark")):
                info = entry.stat()
                yield f"{prefix}{entry.name}\0{info.st_size}\0{info.st_mtime_ns}"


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


# -- compiled rule sets ------------------------------------------------------------------------
def _private_folder(create: bool) -> Path | None:
    """The ``compiled/`` folder if it is this user's alone (created 0700 when ``create``)."""
    folder = cache_folder()
    if folder is None or not hasattr(os, "getuid"):
        return None
    target = folder / "compiled"
    try:
        if create:
            folder.mkdir(parents=True, exist_ok=True)
            target.mkdir(mode=0o700, exist_ok=True)
        info = target.lstat()
    except OSError:
        return None
    private = (
        stat.S_ISDIR(info.st_mode)
        and info.st_uid == os.getuid()
        and not info.st_mode & (stat.S_IWGRP | stat.S_IWOTH)
    )
    return target if private else None


def _owned_file(descriptor: int, *, secret: bool) -> bool:
    """True for a regular file of this user that no one else may write (nor read: ``secret``)."""
    info = os.fstat(descriptor)
    others = 0o077 if secret else (stat.S_IWGRP | stat.S_IWOTH)
    return stat.S_ISREG(info.st_mode) and info.st_uid == os.getuid() and not info.st_mode & others


def _read_private(path: Path, *, secret: bool, limit: int) -> bytes | None:
    """The bytes of ``path`` if it passes :func:`_owned_file` (never following a symlink)."""
    try:
        descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except OSError:
        return None
    with os.fdopen(descriptor, "rb") as handle:
        if not _owned_file(descriptor, secret=secret):
            return None
        return handle.read(limit + 1)


def _key(folder: Path) -> bytes | None:
    """This user's secret key for compiled rule sets, made on first use."""
    path = folder / "key"
    try:
        descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        key = _read_private(path, secret=True, limit=_KEY_SIZE)
        return key if key is not None and len(key) == _KEY_SIZE else None
    except OSError:
        return None
    key = secrets.token_bytes(_KEY_SIZE)
    with os.fdopen(descriptor, "wb") as handle:
        handle.write(key)
    return key


def _mac(key: bytes, digest: str, payload: bytes) -> bytes:
    tag = sys.implementation.cache_tag or sys.version
    message = FORMAT + tag.encode() + b"\0" + digest.encode() + b"\0"
    return hmac.new(key, message + payload, hashlib.sha256).digest()


def _proxy(items: dict[Any, Any]) -> types.MappingProxyType[Any, Any]:
    """A read-only mapping again (how a pickled ``mappingproxy`` is rebuilt)."""
    return types.MappingProxyType(items)


def _dumps(value: Any) -> bytes:
    out = io.BytesIO()
    pickler = pickle.Pickler(out, protocol=pickle.HIGHEST_PROTOCOL)
    pickler.dispatch_table = {
        **copyreg.dispatch_table,
        types.MappingProxyType: lambda proxy: (_proxy, (dict(proxy),)),
    }
    pickler.dump(value)
    return out.getvalue()


def write_compiled(digest: str, value: Any, *, limit: int = 256 * 2**20) -> None:
    """Keep a compiled rule set under its digest (nothing happens if that is not possible)."""
    folder = _private_folder(create=True)
    key = _key(folder) if folder is not None else None
    if folder is None or key is None:
        return
    try:
        payload = _dumps(value)
    except (pickle.PicklingError, TypeError, AttributeError, RecursionError):
        return
    if len(payload) > limit:
        return
    try:
        with tempfile.NamedTemporaryFile(dir=folder, delete=False) as handle:  # mode 0600
            handle.write(FORMAT + _mac(key, digest, payload) + payload)
        Path(handle.name).replace(folder / digest)
    except OSError:
        return


def read_compiled(digest: str, *, limit: int = 256 * 2**20) -> Any | None:
    """The compiled rule set kept under ``digest``, or None (none, not ours, or damaged)."""
    folder = _private_folder(create=False)
    key = _key(folder) if folder is not None else None
    if folder is None or key is None:
        return None
    data = _read_private(folder / digest, secret=False, limit=limit + len(FORMAT) + _MAC_SIZE)
    if data is None or not data.startswith(FORMAT):
        return None
    mac = data[len(FORMAT) : len(FORMAT) + _MAC_SIZE]
    payload = data[len(FORMAT) + _MAC_SIZE :]
    if not hmac.compare_digest(mac, _mac(key, digest, payload)):
        return None
    try:
        return pickle.loads(payload)  # authenticated above: written by this user
    except Exception:  # a library change the digest did not see: compile instead
        return None

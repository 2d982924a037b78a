"""Finding a rule set's files: a folder, a manifest (``kind: rule-set``), and ``extends`` chains.

Every file a rule set reads must lie inside its own folder (after resolving symlinks); the
only way out is ``extends: default``, the bundled default rule set. A chain of ``extends`` is
returned innermost base first, so each later layer may ``override`` entries of earlier ones.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge._cache import is_verified, mark_verified, rule_set_digest
from empathy_rules.knowledge._context import did_you_mean
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._header import to_document
from empathy_rules.knowledge._kinds import KindRegistry
from empathy_rules.knowledge._yaml import LoadLimits, parse_yaml, read_text
from empathy_rules.knowledge.resources import bundled

__all__ = ["MANIFEST", "Layer", "discover", "display_path"]

MANIFEST = "ruleset.yaml"
DEFAULT_NAME = "default"
_SUFFIXES = (".yaml", ".yml")


@dataclass
class Layer:
    """One rule set in an ``extends`` chain: its folder, manifest and knowledge files."""

    root: Path
    name: str
    manifest: Document | None
    files: list[Path] = field(default_factory=list)


def display_path(path: Path) -> str:
    """A path as diagnostics show it: relative to the working directory when inside it."""
    try:
        relative = os.path.relpath(path)
    except ValueError:
        return str(path)
    return str(path) if relative.startswith("..") else relative


def _error(
    file: str, code: str, message: str, hint: str | None = None, line: int = 1, column: int = 1
) -> Diagnostic:
    return Diagnostic(SourceLocation(file, line, column), Severity.ERROR, code, message, hint)


def _resolve(path: Path) -> Path:
    """``path`` with every symlink resolved; raises OSError/RuntimeError on loops."""
    return path.resolve(strict=True)


def _inside(path: Path, root: Path) -> bool:
    return path == root or root in path.parents


def _walk(root: Path, diagnostics: list[Diagnostic]) -> Iterator[Path]:
    """Every YAML file below ``root`` (sorted), following symlinks that stay inside it."""
    visited: set[Path] = set()
    pending = [root]
    while pending:
        folder = pending.pop()
        if folder in visited:
            continue
        visited.add(folder)
        try:
            entries = sorted(os.scandir(folder), key=lambda e: e.name)
        except OSError as exc:
            diagnostics.append(
                _error(display_path(folder), "E001", f"cannot list folder: {exc.strerror}")
            )
            continue
        subfolders: list[Path] = []
        for entry in entries:
            path = Path(entry.path)
            if entry.name.startswith("."):
                continue
            if entry.is_symlink():
                followed = _follow(path, root, diagnostics)
                if followed is None:
                    continue
                target, is_folder = followed
                if is_folder:
                    subfolders.append(target)
                elif path.suffix in _SUFFIXES:
                    yield path
            elif entry.is_dir(follow_symlinks=False):
                subfolders.append(path)
            elif path.suffix in _SUFFIXES:
                yield path
        pending.extend(reversed(subfolders))


def _follow(path: Path, root: Path, diagnostics: list[Diagnostic]) -> tuple[Path, bool] | None:
    """A symlink's target and whether it is a folder; None (E202 or E201 noted when the link
    looks like part of the rule set) for a broken link, a loop, or one leading outside."""
    try:
        target = _resolve(path)
    except (OSError, RuntimeError):
        if path.suffix in _SUFFIXES or not path.suffix:
            diagnostics.append(
                _error(
                    display_path(path),
                    "E202",
                    "symlink loop or broken symlink",
                    hint="remove or fix the link",
                )
            )
        return None
    if not _inside(target, root):
        if target.is_dir() or path.suffix in _SUFFIXES:
            diagnostics.append(
                _error(
                    display_path(path),
                    "E201",
                    f"symlink leads outside the rule-set folder (to {target})",
                )
            )
        return None
    return target, target.is_dir()


class _Glob:
    """A ``**``-aware glob over POSIX relative paths, matched in linear time.

    ``**/`` is zero or more folders, ``**`` any text, ``*`` any text within one name, ``?`` one
    character of a name; everything else is literal. The pattern is compiled to a small
    automaton and run over the path with a set of live states, so matching costs at most
    (pattern length x path length) steps: a backtracking regex (``(?:.*/)?`` repeated) takes
    exponential time on ``**/*`` x 12 against a deep folder.
    """

    _ANY, _NAME = "any", "name"

    def __init__(self, pattern: str) -> None:
        # state i: (epsilon targets, [(accepts: char or class, target)])
        self.states: list[tuple[list[int], list[tuple[str, int]]]] = []
        i = 0
        while i < len(pattern):
            here = len(self.states)
            if pattern.startswith("**/", i):  # (?:.*/)?: skip, or any text then a slash
                self.states.append(([here + 1, here + 2], []))
                self.states.append(([], [(self._ANY, here + 1), ("/", here + 2)]))
                i += 3
            elif pattern.startswith("**", i):
                self.states.append(([here + 1], [(self._ANY, here)]))
                i += 2
            elif pattern[i] == "*":
                self.states.append(([here + 1], [(self._NAME, here)]))
                i += 1
            else:
                accepts = self._NAME if pattern[i] == "?" else pattern[i]
                self.states.append(([], [(accepts, here + 1)]))
                i += 1
        self.final = len(self.states)

    def _closure(self, states: set[int]) -> set[int]:
        pending = list(states)
        while pending:
            state = pending.pop()
            if state < self.final:
                for target in self.states[state][0]:
                    if target not in states:
                        states.add(target)
                        pending.append(target)
        return states

    def match(self, name: str) -> bool:
        """True when the whole of ``name`` matches the pattern."""
        live = self._closure({0})
        for char in name:
            step: set[int] = set()
            for state in live:
                if state == self.final:
                    continue
                for accepts, target in self.states[state][1]:
                    if accepts in (char, self._ANY) or (accepts == self._NAME and char != "/"):
                        step.add(target)
            if not step:
                return False
            live = self._closure(step)
        return self.final in live


def _exists(path: Path) -> bool:
    """``path.exists()``, False for a name the system refuses (too long, a NUL byte)."""
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def _read_manifest(
    path: Path, limits: LoadLimits, kinds: KindRegistry, diagnostics: list[Diagnostic]
) -> Document | None:
    display = display_path(path)
    text, problems = read_text(path, display, limits)
    diagnostics.extend(problems)
    if text is None:
        return None
    raw, problems = parse_yaml(text, display, limits)
    diagnostics.extend(problems)
    if raw is None:
        return None
    key = rule_set_digest([(display, text)])
    known = is_verified(key)  # a manifest is validated once, then remembered
    doc, problems = to_document(raw, kinds, expect="rule-set", validate=not known)
    diagnostics.extend(problems)
    if doc is not None and not problems and not known:
        mark_verified(key)
    return doc


def discover(
    source: Path, limits: LoadLimits, kinds: KindRegistry
) -> tuple[list[Layer], list[Diagnostic]]:
    """The layers of the rule set at ``source`` (folder, manifest, or single knowledge file)."""
    diagnostics: list[Diagnostic] = []
    layers: list[Layer] = []
    seen: set[Path] = set()
    current: Path | None = source
    while current is not None:
        try:
            resolved = _resolve(current)
        except FileNotFoundError:
            diagnostics.append(_error(display_path(current), "E001", "no such file or folder"))
            break
        except (OSError, RuntimeError, ValueError):  # a loop, a too-long name, a NUL byte
            diagnostics.append(
                _error(
                    display_path(current),
                    "E202",
                    "cannot be resolved: a symlink loop, a broken link or a name the system "
                    "refuses",
                )
            )
            break
        if resolved in seen:
            diagnostics.append(
                _error(
                    display_path(current),
                    "E203",
                    "`extends` leads back to a rule set already in the chain",
                    hint="break the cycle",
                )
            )
            break
        seen.add(resolved)
        layer, parent = _layer(resolved, limits, kinds, diagnostics)
        if layer is None:
            break
        layers.append(layer)
        current = parent
    layers.reverse()
    return layers, diagnostics


def _layer(
    path: Path, limits: LoadLimits, kinds: KindRegistry, diagnostics: list[Diagnostic]
) -> tuple[Layer | None, Path | None]:
    """Read one rule set; also return the rule set it extends (None at the end of the chain)."""
    if path.is_dir():
        root, manifest_path = path, path / MANIFEST
        present = _exists(manifest_path)  # a FIFO or device here is E001, not silently skipped
        manifest = _read_manifest(manifest_path, limits, kinds, diagnostics) if present else None
        if present and manifest is None:
            return None, None
    else:
        root = path.parent
        first = _peek_kind(path, limits)
        if first != "rule-set":  # a lone knowledge file is checked on top of the default
            layer = Layer(root, path.stem, None, [path])
            return layer, bundled(f"rules/{DEFAULT_NAME}")
        manifest_path = path
        manifest = _read_manifest(path, limits, kinds, diagnostics)
        if manifest is None:
            return None, None
    data = manifest.data if manifest is not None else {}
    name = str(data.get("name", root.name))
    layer = Layer(root, name, manifest)
    candidates = [p for p in _walk(root, diagnostics) if p != manifest_path]
    includes = data.get("include")
    if includes is None:
        layer.files = [p for p in candidates if p.name != MANIFEST or p.parent == root]
    else:
        layer.files = _select(root, candidates, includes, manifest, diagnostics)
    parent: Path | None = None
    extends = data.get("extends")
    if extends is not None and manifest is not None:
        parent = _extends(root, str(extends), manifest, diagnostics)
    return layer, parent


def _peek_kind(path: Path, limits: LoadLimits) -> str | None:
    text, _ = read_text(path, display_path(path), limits)
    if text is None:
        return None
    match = re.search(r"^kind:\s*['\"]?([\w-]+)", text, re.MULTILINE)
    return match.group(1) if match else None


def _extends(
    root: Path, value: str, manifest: Document, diagnostics: list[Diagnostic]
) -> Path | None:
    """The rule set ``extends: value`` names, or None (and a diagnostic at the key)."""
    if value == DEFAULT_NAME:
        return bundled(f"rules/{DEFAULT_NAME}")
    resolved, problem = _extended(root, value)
    if problem is not None:
        at = manifest.loc("extends")
        diagnostics.append(_error(at.file, *problem, line=at.line, column=at.column))
    return resolved


def _extended(root: Path, value: str) -> tuple[Path | None, tuple[str, str, str | None] | None]:
    """The folder ``extends: value`` names inside ``root``, or what is wrong with it."""
    try:
        resolved = _resolve(root / value)
    except FileNotFoundError:
        return None, (
            "E204",
            f"`extends: {value}` names nothing",
            "use `default` or a folder inside this rule set",
        )
    except (OSError, RuntimeError, ValueError):  # a loop, a too-long name, a NUL byte
        return None, (
            "E202",
            f"`extends: {value}` is a symlink loop or not a usable folder name",
            None,
        )
    if resolved in (root, root / MANIFEST):
        return None, (
            "E203",
            f"`extends: {value}` names this rule set itself",
            "extend `default` or another folder",
        )
    if not _inside(resolved, root):
        return None, (
            "E201",
            f"`extends: {value}` leaves the rule-set folder",
            "extend `default`, or a rule set inside this folder",
        )
    return resolved, None


def _select(
    root: Path,
    candidates: list[Path],
    includes: list[str],
    manifest: Document | None,
    diagnostics: list[Diagnostic],
) -> list[Path]:
    relative = {p.relative_to(root).as_posix(): p for p in candidates}
    chosen: dict[Path, None] = {}
    for index, pattern in enumerate(includes):
        at = manifest.loc("include", index) if manifest else SourceLocation(str(root))
        parts = Path(pattern).parts
        if Path(pattern).is_absolute() or ".." in parts:
            diagnostics.append(
                _error(
                    at.file,
                    "E201",
                    f"`{pattern}` leaves the rule-set folder",
                    hint="name files inside the folder",
                    line=at.line,
                    column=at.column,
                )
            )
            continue
        glob = _Glob(pattern)
        matched = [p for name, p in relative.items() if glob.match(name)]
        if not matched:
            literal = not any(ch in pattern for ch in "*?[")
            if literal and _exists(root / pattern):
                diagnostics.append(
                    _error(
                        at.file,
                        "E201",
                        f"`{pattern}` is a symlink leading "
                        "outside the rule-set folder, or not a YAML file",
                        line=at.line,
                        column=at.column,
                    )
                )
                continue
            diagnostics.append(
                _error(
                    at.file,
                    "E204",
                    f"`{pattern}` matches no knowledge file",
                    hint=did_you_mean(pattern, relative),
                    line=at.line,
                    column=at.column,
                )
            )
        for path in matched:
            chosen.setdefault(path, None)
    return list(chosen)

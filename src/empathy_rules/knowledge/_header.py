"""The common header of every knowledge document (``kind``, ``version``) and schema validation."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge._context import did_you_mean
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._fastcheck import compiled_check, schema_text
from empathy_rules.knowledge._prune import without_invalid_entries
from empathy_rules.knowledge._yaml import RawDocument

if TYPE_CHECKING:
    from empathy_rules.knowledge._kinds import KindRegistry

__all__ = ["to_document"]


def _diag(
    raw: RawDocument, where: tuple[int, int], code: str, message: str, hint: str | None = None
) -> Diagnostic:
    lines = raw.text.splitlines()
    source = lines[where[0] - 1] if 0 < where[0] <= len(lines) else None
    return Diagnostic(SourceLocation(raw.file, *where), Severity.ERROR, code, message, hint, source)


def to_document(
    raw: RawDocument, kinds: KindRegistry, *, expect: str | None = None, validate: bool = True
) -> tuple[Document | None, list[Diagnostic]]:
    """Check ``kind`` (one of ``kinds``) and ``version``, validate against the kind's schema."""
    data = raw.data
    start = raw.values.get((), (1, 1))
    kind = data.get("kind")
    if kind is None:
        return None, [
            _diag(
                raw,
                start,
                "E101",
                "missing `kind`",
                hint="start the file with `kind: <kind>`; kinds: " + ", ".join(sorted(kinds)),
            )
        ]
    kind_at = raw.values.get(("kind",), start)
    if kinds.partial and isinstance(kind, str) and kind not in kinds and kind != expect:
        return None, []  # another layer's document: not this registry's to read
    if not isinstance(kind, str) or kind not in kinds:
        hint = did_you_mean(str(kind), kinds) or "kinds: " + ", ".join(sorted(kinds))
        return None, [_diag(raw, kind_at, "E102", f"unknown kind `{kind}`", hint)]
    if expect is not None and kind != expect:
        return None, [
            _diag(raw, kind_at, "E206", f"expected a `{expect}` document, found `{kind}`")
        ]
    spec = kinds[kind]
    supported = ", ".join(str(v) for v in sorted(spec.versions))
    version = data.get("version")
    if version is None:
        return None, [
            _diag(
                raw,
                raw.keys.get(("kind",), start),
                "E103",
                "missing `version`",
                hint=f"add `version: {max(spec.versions)}`",
            )
        ]
    if isinstance(version, bool) or not isinstance(version, int) or version not in spec.versions:
        return None, [
            _diag(
                raw,
                raw.values.get(("version",), start),
                "E103",
                f"`{kind}` version {version!r} is not supported",
                hint=f"supported: {supported}",
            )
        ]
    document = Document(raw.file, kind, version, data, raw.text, raw.values, raw.keys)
    if not validate:
        return document, []
    return _validated(document, kinds.kind(kind).schema)


def _validated(document: Document, schema: Any) -> tuple[Document | None, list[Diagnostic]]:
    """The document without its invalid entries (None: nothing valid) and the schema errors.

    The compiled yes/no check (``_fastcheck``) runs first; jsonschema is imported and run
    only for a document it rejects (or a schema it does not implement), so every
    diagnostic is jsonschema's own. A schema that is not bundled is checked against draft
    2020-12 by jsonschema before either runs."""
    if isinstance(schema, str):
        check = compiled_check(schema_text(schema))
        if check is not None and check(document.data):
            return document, []
    from empathy_rules.knowledge._schema import load_schema, schema_problems  # noqa: PLC0415 - jsonschema loads only when needed

    if not isinstance(schema, str):
        load_schema(schema)  # the metaschema check (raises for an invalid schema)
        check = compiled_check(schema_text(schema))
        if check is not None and check(document.data):
            return document, []
    problems = schema_problems(document, schema)
    if not problems:
        return document, []
    kept = without_invalid_entries(document, problems, lambda d: schema_problems(d, schema))
    return kept, [d for _, d in problems]

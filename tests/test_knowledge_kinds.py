"""The kind mechanism: engines declare kinds, the assembly composes them, third parties add some."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules.knowledge import KINDS, Kind, KindRef, KindRegistry

LAB_MODULE = '''
"""A lab's own kind, declared outside empathy_rules."""
from empathy_rules.knowledge import Kind

SECTION = "lab-gestures"


def compile_gestures(doc, ctx):
    for name, body in doc.data["gestures"].items():
        at = doc.key_loc("gestures", name)
        if body["hold"] > 10:
            ctx.error("E999", f"gesture `{name}` holds too long", doc.loc("gestures", name, "hold"),
                      hint="hold at most 10 s")
        ctx.define(SECTION, name, float(body["hold"]), at, what="gesture")


SCHEMA = {
    "type": "object",
    "required": ["kind", "version", "gestures"],
    "properties": {
        "kind": {"const": "lab-gestures"},
        "version": {"const": 1},
        "gestures": {
            "type": "object",
            "additionalProperties": {
                "type": "object",
                "required": ["hold"],
                "additionalProperties": False,
                "properties": {"hold": {"type": "number"}},
            },
        },
    },
    "additionalProperties": False,
}

KIND = Kind("lab-gestures", frozenset({1}), SCHEMA, compile_gestures,
            description="a lab's gestures", sections=(SECTION,))
'''

GESTURES = """\
kind: lab-gestures
version: 1
gestures:
  pat: {hold: 1.5}
  hug: {hold: 12}
"""
MISSPELT = "kind: lab-gestures\nversion: 1\ngestures:\n  wave: {hlod: 1}\n"


def _lab_codes(found: list[er.Diagnostic]) -> list[tuple[str, str, int]]:
    return sorted(
        (Path(d.location.file).name, d.code, d.location.line)
        for d in found
        if d.location.file.endswith(("gestures.yaml", "misspelt.yaml"))
    )


def _lab_package(tmp_path: Path, *, installed: bool = True) -> Path:
    """A separate module declaring a kind; ``installed``: offered through the entry points."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "lab_kinds.py").write_text(LAB_MODULE, encoding="utf-8")
    if not installed:
        return site
    info = site / "lab_kinds-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: lab-kinds\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[empathy_rules.kinds]\ngestures = lab_kinds:KIND\n")
    return site


def test_a_third_party_kind_registered_through_entry_points(tmp_path: Path) -> None:
    site = _lab_package(tmp_path)
    rules = tmp_path / "rules"
    rules.mkdir()
    (rules / "ruleset.yaml").write_text("kind: rule-set\nversion: 1\nextends: default\n")
    (rules / "gestures.yaml").write_text(GESTURES)
    (rules / "misspelt.yaml").write_text(MISSPELT)
    script = textwrap.dedent(
        f"""
        import json, pathlib, sys
        sys.path.insert(0, {str(site)!r})
        import empathy_rules as er
        rules = pathlib.Path({str(rules)!r})
        codes = [(d.location.file, d.code, d.location.line) for d in er.check(rules)]
        (rules / "misspelt.yaml").unlink()
        (rules / "gestures.yaml").write_text("kind: lab-gestures\\nversion: 1\\n"
                                             "gestures:\\n  pat: {{hold: 1.5}}\\n")
        kb = er.load(rules)
        print(json.dumps({{"codes": codes, "pat": kb.section("lab-gestures")["pat"],
                          "kinds": "lab-gestures" in er.default_kinds()}}))
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True, timeout=120
    )
    result = json.loads(out.stdout)
    assert result["kinds"] is True
    codes = {(Path(f).name, c, n) for f, c, n in result["codes"] if "rules" in Path(f).parts[-2:]}
    assert codes >= {("gestures.yaml", "E999", 5), ("misspelt.yaml", "E104", 4)}
    assert result["pat"] == 1.5


def test_a_kind_passed_explicitly(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    site = _lab_package(tmp_path, installed=False)
    monkeypatch.syspath_prepend(str(site))
    import lab_kinds  # type: ignore[import-not-found]

    (tmp_path / "rules").mkdir()
    (tmp_path / "rules" / "gestures.yaml").write_text(GESTURES)
    (tmp_path / "rules" / "misspelt.yaml").write_text(MISSPELT)
    kinds = er.default_kinds().with_kinds(lab_kinds.KIND)
    found = er.check(tmp_path / "rules", kinds=kinds)
    # `hlod` for the required `hold` is one mistake: one E104 (unknown key, did you mean)
    assert _lab_codes(found) == [("gestures.yaml", "E999", 5), ("misspelt.yaml", "E104", 4)]
    rendered = next(d for d in found if d.code == "E999").format(with_source=True)
    assert "gestures.yaml:5:" in rendered and "hold at most 10 s" in rendered
    unknown = er.check(tmp_path / "rules")  # without the kind, the files are unknown kinds
    assert {d.code for d in unknown} == {"E102"}


def test_kinds_compose_without_duplicates() -> None:
    registry = KindRegistry(KINDS)
    assert list(registry) == ["rule-set", "concept-hierarchy", "priority-tables",
                              "conditional-questions"]  # fmt: skip
    with pytest.raises(er.EmpathyRulesError, match="registered twice"):
        registry.with_kinds(KINDS[0])


def test_every_reference_matches_the_kind_its_engine_declares() -> None:
    for name, declared in er.default_kinds().items():
        kind = er.default_kinds().kind(name)
        assert isinstance(kind, Kind) and kind.name == name
        if isinstance(declared, KindRef):
            assert (kind.versions, kind.sections, kind.needs) == (
                declared.versions,
                declared.sections,
                declared.needs,
            )


def test_the_knowledge_layer_declares_no_engine_kind() -> None:
    assert {kind.name for kind in KINDS} == {
        "rule-set",
        "concept-hierarchy",
        "priority-tables",
        "conditional-questions",
    }
    engines = {
        "dialogue": {"policies", "dialogue-tests"},
        "language": {"vocabulary", "intentions"},
        "devices": {"device-profile"},
        "emotion": {"decision-trees", "emotion-model", "emotion-game", "emotion-participants"},
        "experiments": {"questionnaire", "survey"},
    }
    for package, names in engines.items():
        module = __import__(f"empathy_rules.{package}", fromlist=["KINDS"])
        assert {kind.name for kind in module.KINDS} == names, package


@pytest.mark.slow
def test_no_package_declaring_kinds_spares_the_metadata_machinery(tmp_path: Path) -> None:
    site = _lab_package(tmp_path)
    script = textwrap.dedent(
        """
        import json, sys
        if len(sys.argv) > 1:
            sys.path.insert(0, sys.argv[1])
        import empathy_rules as er
        kinds = er.default_kinds()
        print(json.dumps({"metadata": "importlib.metadata" in sys.modules,
                          "lab": "lab-gestures" in kinds, "kinds": len(kinds)}))
        """
    )

    def run(*argv: str) -> dict[str, object]:
        out = subprocess.run(
            [sys.executable, "-c", script, *argv],
            capture_output=True,
            text=True,
            check=True,
            timeout=120,
        )
        result: dict[str, object] = json.loads(out.stdout)
        return result

    plain, with_lab = run(), run(str(site))
    assert plain == {"metadata": False, "lab": False, "kinds": len(er.default_kinds())}
    assert with_lab["lab"] is True and with_lab["metadata"] is True

"""The typed knowledge base: a typed, read-only attribute per section, "did you mean" on names."""

from __future__ import annotations

import concurrent.futures
import json
import os
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules.dialogue import Policy
from empathy_rules.knowledge import Entries

LIGHT = textwrap.dedent(
    """
    import json, sys
    import empathy_rules as er
    kb = er.load_default()
    conversation = er.Conversation(kb, seed=1)
    turn = conversation.ask("REQUEST/TOUCH/HEAD")
    reply = conversation.respond(turn, "OK, I will do it")
    spoken = sorted(m for m in sys.modules if m.split(".")[0] in ("numpy", "jsonschema")
                    or m.startswith(("empathy_rules.emotion", "empathy_rules.experiments",
                                     "empathy_rules.devices")))
    turn = conversation.ask("REQUEST/TOUCH/HEAD")
    touched = conversation.respond(turn, "OK", touches=[er.Touch("HEAD")])
    heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("numpy", "jsonschema"))
    print(json.dumps({"reply": reply.text, "spoken": spoken, "touched": touched.text,
                      "heavy": heavy}))
    """
)


def _run(script: str, cache: Path) -> dict[str, object]:
    env = {**os.environ, "EMPATHY_RULES_CACHE": str(cache)}
    out = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True, env=env,
        timeout=120,
    )  # fmt: skip
    result: dict[str, object] = json.loads(out.stdout)
    return result


@pytest.mark.slow
def test_a_conversation_only_program_stays_light(tmp_path: Path) -> None:
    first = _run(LIGHT, tmp_path)  # checks everything, fills the cache
    second = _run(LIGHT, tmp_path)  # the cached load: nothing heavy; keeps what it compiled
    third = _run(LIGHT, tmp_path)  # reads the kept compile back
    assert first["heavy"] == []  # even the first-ever load, every check run, is light
    for later in (second, third):
        assert first["reply"] == later["reply"] and first["touched"] == later["touched"]
        assert later["spoken"] == []  # no numpy, jsonschema, emotion, experiments or devices
        assert later["heavy"] == []  # a touch compiles the device profile, still without numpy


def test_sections_are_typed_attributes() -> None:
    kb = er.load_default()
    assert isinstance(kb.policies["combined"], Policy)
    assert set(kb.policies) == {"combined", "dbc", "tbc"}
    assert "en" in kb.language.languages and "en:STATE-COLD" in kb.language.intentions
    assert kb.emotion.models["default"].tree is not None
    assert set(kb.emotion.games) == {"one-player", "tug-of-war"}
    assert "default" in kb.devices and "paper-000-sd" in kb.questionnaires
    assert len(kb.tests) > 0 and all(t.question for t in kb.tests.values())
    assert kb.section("emotion-models") == kb.emotion.models


def test_unknown_names_say_what_is_near() -> None:
    kb = er.load_default()
    with pytest.raises(er.UnknownNameError, match=r"did you mean `default`\?"):
        kb.emotion.models["defualt"]
    with pytest.raises(er.InputError, match=r"unknown section `emotion-model`; did you mean "
                       r"`emotion-models`\?"):  # fmt: skip
        kb.section("emotion-model")
    with pytest.raises(KeyError):  # a mapping still: `in`, `.get` and KeyError work
        kb.policies["nope"]
    assert "nope" not in kb.policies and kb.policies.get("nope") is None


def test_sections_are_read_only() -> None:
    kb = er.load_default()
    with pytest.raises(TypeError):
        kb.policies["mine"] = kb.policies["combined"]  # type: ignore[index]
    with pytest.raises(AttributeError):
        kb.name = "other"  # type: ignore[misc]
    assert isinstance(kb.questions, Entries)


def test_a_cached_load_equals_a_checked_compile() -> None:
    checked, _ = er.compile_rule_set()
    loaded = er.load_default()  # sections compile on first read
    assert checked is not None and loaded == checked
    for name in sorted(checked.sections.names):
        assert dict(loaded.section(name)) == dict(checked.section(name)), name


def test_a_deferred_section_compiles_once_under_many_threads() -> None:
    er.check()  # the bundled rules are verified, so the load below defers the engines' kinds
    kb = er.load_default()
    barrier = threading.Barrier(8)

    def first_read() -> object:
        barrier.wait()
        return kb.emotion.models["default"]

    with concurrent.futures.ThreadPoolExecutor(8) as pool:
        found = list(pool.map(lambda _: first_read(), range(8)))
    assert all(spec is found[0] for spec in found)  # one compile, one object for everyone

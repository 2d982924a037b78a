"""The assembly: every engine's kinds composed into one rule-set language, and the typed KB.

The knowledge layer offers the mechanism (:class:`~empathy_rules.knowledge.Kind`,
:class:`~empathy_rules.knowledge.KindRegistry`); each engine declares its own kinds
(``empathy_rules.<engine>.KINDS``); this module, above them all, composes the registry
(:func:`default_kinds`: the built-in kinds plus any an installed package offers through the
``empathy_rules.kinds`` entry-point group) and builds a :class:`KnowledgeBase` with a typed
attribute per section. The engines are referenced by name (:class:`KindRef`), so loading a
rule set that passed its checks before imports an engine only when its sections are read.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from empathy_rules.diagnostics import Diagnostic
from empathy_rules.errors import RuleSetError
from empathy_rules.knowledge import (
    KINDS,
    Checks,
    CompiledRuleSet,
    Entries,
    KindRef,
    KindRegistry,
    LoadLimits,
    SectionTable,
    entry_point_kinds,
)
from empathy_rules.knowledge import compile_rule_set as compile_with

if TYPE_CHECKING:
    from empathy_rules.devices import DeviceProfile
    from empathy_rules.dialogue import DialogueTest, Policy
    from empathy_rules.emotion import (
        Behaviour,
        DecisionTree,
        EmotionModelSpec,
        FeatureDomain,
        LearnerProfile,
        OnePlayerRules,
        TugOfWarRules,
    )
    from empathy_rules.experiments import Questionnaire, Survey
    from empathy_rules.language import Intention, Language, Meaning, Vocabulary

__all__ = [
    "BUILTIN_KINDS",
    "EmotionSections",
    "KnowledgeBase",
    "LanguageSections",
    "check",
    "compile_rule_set",
    "default_kinds",
    "is_inherited",
    "load",
    "load_default",
]

Source = str | os.PathLike[str]

_ONE = frozenset({1})

BUILTIN_KINDS = KindRegistry(
    [
        *KINDS,
        KindRef("policies", "empathy_rules.dialogue", _ONE, ("policies",)),
        KindRef(
            "dialogue-tests",
            "empathy_rules.dialogue",
            _ONE,
            ("dialogue-tests",),
            needs=("conditional-questions", "policies", "device-profile"),
        ),
        KindRef(
            "vocabulary",
            "empathy_rules.language",
            _ONE,
            ("vocabularies", "languages"),
            needs=("intentions",),
        ),
        KindRef("intentions", "empathy_rules.language", _ONE, ("intentions",)),
        KindRef("device-profile", "empathy_rules.devices", _ONE, ("device-profiles",)),
        KindRef(
            "decision-trees",
            "empathy_rules.emotion",
            _ONE,
            ("decision-trees",),
            needs=("device-profile", "emotion-model"),
        ),
        KindRef(
            "emotion-model",
            "empathy_rules.emotion",
            _ONE,
            ("emotion-models", "emotion-features"),
            needs=("decision-trees",),
        ),
        KindRef(
            "emotion-game",
            "empathy_rules.emotion",
            _ONE,
            ("emotion-games", "emotion-behaviours"),
            needs=("emotion-model", "decision-trees"),
        ),
        KindRef("emotion-participants", "empathy_rules.emotion", _ONE, ("emotion-learners",)),
        KindRef("questionnaire", "empathy_rules.experiments", _ONE, ("questionnaires",)),
        KindRef("survey", "empathy_rules.experiments", _ONE, ("surveys",)),
        KindRef(
            "session-script",
            "empathy_rules.server",
            _ONE,
            ("session-scripts",),
            needs=("conditional-questions", "policies", "device-profile"),
        ),
    ]
)
"""The kinds of the knowledge layer and of every engine, in compile order."""


@functools.cache
def default_kinds() -> KindRegistry:
    """The built-in kinds plus those installed packages offer (entry-point group
    ``empathy_rules.kinds``); read once per process."""
    return BUILTIN_KINDS.with_kinds(*entry_point_kinds())


@dataclass(frozen=True)
class LanguageSections:
    """The language engine's sections: compiled languages, their vocabularies, intentions."""

    _sections: SectionTable

    @property
    def languages(self) -> Entries[Language]:
        """Compiled languages by code (``en``): vocabulary, grammar and intention engine."""
        return self._sections.get("languages")

    @property
    def vocabularies(self) -> Entries[Vocabulary]:
        """Vocabularies by language code."""
        return self._sections.get("vocabularies")

    @property
    def intentions(self) -> Entries[Intention]:
        """Speech intentions by ``language:ID`` (``en:STATE-COLD``)."""
        return self._sections.get("intentions")


@dataclass(frozen=True)
class EmotionSections:
    """The emotion engine's sections (paper 001)."""

    _sections: SectionTable

    @property
    def models(self) -> Entries[EmotionModelSpec]:
        """Emotion models by name, each with its decision tree resolved."""
        return self._sections.get("emotion-models")

    @property
    def trees(self) -> Entries[DecisionTree]:
        """Decision trees by name, each with the feature vocabulary attached."""
        return self._sections.get("decision-trees")

    @property
    def games(self) -> Entries[OnePlayerRules | TugOfWarRules]:
        """The one-player and Tug of War games by name."""
        return self._sections.get("emotion-games")

    @property
    def behaviours(self) -> Entries[Behaviour]:
        """Desired behaviours (a decision tree each) by name."""
        return self._sections.get("emotion-behaviours")

    @property
    def features(self) -> Entries[FeatureDomain]:
        """The feature vocabulary: each input feature's type and range."""
        return self._sections.get("emotion-features")

    @property
    def learners(self) -> Entries[LearnerProfile]:
        """Simulated participants who learn (``emotion-participants``) by name."""
        return self._sections.get("emotion-learners")


@dataclass(frozen=True, eq=True)
class KnowledgeBase(CompiledRuleSet):
    """Everything a rule set defines, compiled, indexed and typed; safe to share.

    Each section is a typed, read-only attribute (:class:`~empathy_rules.knowledge.Entries`)
    whose unknown names raise :class:`~empathy_rules.errors.UnknownNameError` with a
    "did you mean"; a third party's kind is read with :meth:`section`.
    """

    @property
    def policies(self) -> Entries[Policy]:
        """Response policies by name (``combined``, ``dbc``, ``tbc``)."""
        return self.sections.get("policies")

    @property
    def tests(self) -> Entries[DialogueTest]:
        """Rule tests (a turn and the reply it must give) by ``file:line``."""
        return self.sections.get("dialogue-tests")

    @property
    def language(self) -> LanguageSections:
        """The language engine's sections."""
        return LanguageSections(self.sections)

    @property
    def devices(self) -> Entries[DeviceProfile]:
        """Device profiles by name (touch array, microphone, camera)."""
        return self.sections.get("device-profiles")

    @property
    def emotion(self) -> EmotionSections:
        """The emotion engine's sections."""
        return EmotionSections(self.sections)

    @property
    def questionnaires(self) -> Entries[Questionnaire]:
        """Semantic-differential questionnaires by name."""
        return self.sections.get("questionnaires")

    @property
    def surveys(self) -> Entries[Survey]:
        """Multiple-choice surveys after a study (paper 001 §4.3) by name."""
        return self.sections.get("surveys")

    def meaning(self, utterance: str, *, language_code: str | None = None) -> Meaning:
        """MEANING(u): the concept pair and intention of an utterance (see ``language``)."""
        from empathy_rules.language import meaning  # noqa: PLC0415 - only a speech user needs it

        return meaning(self, utterance, language_code=language_code)


def _typed(compiled: CompiledRuleSet) -> KnowledgeBase:
    return KnowledgeBase(compiled.name, compiled.concepts, compiled.sections, compiled.files)


def compile_rule_set(
    source: Source | None = None,
    *,
    limits: LoadLimits | None = None,
    kinds: KindRegistry | None = None,
    checks: Checks = Checks.ALL,
) -> tuple[KnowledgeBase | None, list[Diagnostic]]:
    """Compile a rule set (default: the bundled one) with every check; never raises for bad
    input. Returns the knowledge base (None when there are errors) and every diagnostic."""
    with _collector_paused():
        compiled, diagnostics = compile_with(
            source, kinds or default_kinds(), limits=limits, checks=checks
        )
    return (None if compiled is None else _typed(compiled)), diagnostics


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """The cyclic garbage collector off while compiling.

    A compile allocates many long-lived objects and frees few cycles, so collections scan
    an ever larger heap for nothing: per-question cost grew with the rule set. Reference
    counting still frees everything; the collector runs again afterwards.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def load(
    source: Source | None = None,
    *,
    limits: LoadLimits | None = None,
    kinds: KindRegistry | None = None,
) -> KnowledgeBase:
    """Compile a rule set; raises :class:`RuleSetError` listing every problem.

    Files that passed every check before, unchanged, skip the expensive checks, and the
    engines' sections compile when first read (see ``docs/architecture.md``).
    """
    kb, diagnostics = compile_rule_set(
        source, limits=limits, kinds=kinds, checks=Checks.UNLESS_VERIFIED
    )
    if kb is None:
        raise RuleSetError(diagnostics)
    return kb


def load_default() -> KnowledgeBase:
    """The bundled default rule set."""
    return load(None)


def check(
    *sources: Source,
    limits: LoadLimits | None = None,
    kinds: KindRegistry | None = None,
    inherited: bool = False,
) -> list[Diagnostic]:
    """Every diagnostic of the given rule sets (the bundled default when none is given).

    Warnings located in the bundled default that a given rule set extends are not the
    user's and are left out unless ``inherited`` (as ``check --inherited`` shows them).
    """
    found: list[Diagnostic] = []
    targets: Iterable[Source | None] = sources or (None,)
    for source in targets:
        for diagnostic in compile_rule_set(source, limits=limits, kinds=kinds)[1]:
            if source is None or inherited or not is_inherited(diagnostic):
                found.append(diagnostic)
    return found


def is_inherited(diagnostic: Diagnostic) -> bool:
    """True for a warning located in the bundled default (not a user's own problem).

    ``check(..., inherited=False)`` leaves these out; a program that catches a
    :class:`RuleSetError` from :func:`load` filters its ``diagnostics`` the same way.
    """
    if diagnostic.is_error:
        return False
    from empathy_rules.knowledge.resources import bundled  # noqa: PLC0415 - cheap, rare

    try:
        root = bundled("rules/default").resolve()
        return Path(diagnostic.location.file).resolve().is_relative_to(root)
    except OSError:
        return False

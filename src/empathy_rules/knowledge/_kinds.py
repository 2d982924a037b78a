"""The table of document kinds: each is one JSON Schema plus one compile function.

Adding a kind means writing its schema in ``schemas/``, its compile (and optional link)
function, and one entry here. The engine layers' compile functions are imported when the
table is first read, so that the engines may import the knowledge layer freely.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping
from types import MappingProxyType

from empathy_rules.knowledge._concepts import compile_concepts, link_concepts
from empathy_rules.knowledge._context import CompileContext, Kind
from empathy_rules.knowledge._document import Document
from empathy_rules.knowledge._priority import compile_priority_tables
from empathy_rules.knowledge._questions import compile_questions, link_questions

__all__ = ["KINDS"]


def _manifest(doc: Document, ctx: CompileContext) -> None:
    """A manifest is read by the rule-set layout, not compiled; one elsewhere is a mistake."""
    ctx.error(
        "E206",
        "a `rule-set` manifest must be the `ruleset.yaml` at the top of its folder",
        doc.loc("kind"),
        hint="rename it to `ruleset.yaml` in the rule set's folder",
    )


@functools.cache
def _table() -> Mapping[str, Kind]:
    """Every registered kind by name (built once)."""
    # the engines build on this layer, so their compile functions are imported late
    from empathy_rules.devices._profile import compile_device_profiles  # noqa: PLC0415
    from empathy_rules.dialogue._policies import compile_policies  # noqa: PLC0415
    from empathy_rules.dialogue._rule_tests import compile_dialogue_tests, link_dialogue_tests  # noqa: PLC0415
    from empathy_rules.emotion._compile import (  # noqa: PLC0415
        compile_decision_trees,
        compile_emotion_games,
        compile_emotion_models,
        link_decision_trees,
        link_emotion_games,
        link_emotion_models,
    )
    from empathy_rules.experiments._questionnaire import compile_questionnaires  # noqa: PLC0415
    from empathy_rules.language._compile import (  # noqa: PLC0415
        compile_intentions,
        compile_vocabulary,
        link_languages,
    )
    from empathy_rules.server._script import (  # noqa: PLC0415
        compile_session_scripts,
        link_session_scripts,
    )

    table: tuple[Kind, ...] = (
        Kind(
            "rule-set",
            frozenset({1}),
            "rule-set.schema.json",
            _manifest,
            description="a rule set's manifest: name, extends, include",
        ),
        Kind(
            "concept-hierarchy",
            frozenset({1}),
            "concept-hierarchy.schema.json",
            compile_concepts,
            link=link_concepts,
            phase=0,
            description="concepts with is-a, contrast and synonyms",
        ),
        Kind(
            "priority-tables",
            frozenset({1}),
            "priority-tables.schema.json",
            compile_priority_tables,
            description="PRIORITY(C_u1, C_a1) tables",
        ),
        Kind(
            "conditional-questions",
            frozenset({1}),
            "conditional-questions.schema.json",
            compile_questions,
            link=link_questions,
            description="conditional questions with CONDITION, SPEECH and REPLY tables",
        ),
        Kind(
            "policies",
            frozenset({1}),
            "policies.schema.json",
            compile_policies,
            description="response policies: combined (robot A), tbc (robot B), dbc",
        ),
        Kind(
            "dialogue-tests",
            frozenset({1}),
            "dialogue-tests.schema.json",
            compile_dialogue_tests,
            link=link_dialogue_tests,
            description="rule tests: a turn and the reply it must give",
        ),
        Kind(
            "vocabulary",
            frozenset({1}),
            "vocabulary.schema.json",
            compile_vocabulary,
            link=link_languages,
            description="words of one language: categories, concepts, contractions, fillers",
        ),
        Kind(
            "intentions",
            frozenset({1}),
            "intentions.schema.json",
            compile_intentions,
            description="speech intentions: concept pair, match rules, examples, GIR reply",
        ),
        Kind(
            "device-profile",
            frozenset({1}),
            "device-profile.schema.json",
            compile_device_profiles,
            description="touch array, microphone and camera settings",
        ),
        Kind(
            "decision-trees",
            frozenset({1}),
            "decision-trees.schema.json",
            compile_decision_trees,
            link=link_decision_trees,
            phase=2,
            description="decision trees over input features emitting f_friend and f_foe",
        ),
        Kind(
            "emotion-model",
            frozenset({1}),
            "emotion-model.schema.json",
            compile_emotion_models,
            link=link_emotion_models,
            phase=2,
            description="emotion models: w, rate, Figure 1 levels, dwell, absorbed cycle",
        ),
        Kind(
            "emotion-game",
            frozenset({1}),
            "emotion-game.schema.json",
            compile_emotion_games,
            link=link_emotion_games,
            phase=2,
            description="one-player and Tug of War games and desired behaviours",
        ),
        Kind(
            "questionnaire",
            frozenset({1}),
            "questionnaire.schema.json",
            compile_questionnaires,
            description="semantic-differential questionnaires: adjective pairs, factors, TC_n",
        ),
        Kind(
            "session-script",
            frozenset({1}),
            "session-script.schema.json",
            compile_session_scripts,
            link=link_session_scripts,
            phase=2,
            description="sessions as data: questions in order, pauses, policy, robot profile",
        ),
    )
    return MappingProxyType({kind.name: kind for kind in table})


class _Kinds(Mapping[str, Kind]):
    """A read-only view of the kind table that builds it on first use."""

    def __getitem__(self, name: str) -> Kind:
        return _table()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(_table())

    def __len__(self) -> int:
        return len(_table())


KINDS: Mapping[str, Kind] = _Kinds()

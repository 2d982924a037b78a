"""The public surface of ``empathy_rules.language`` changes only on purpose."""

from __future__ import annotations

import threading

import empathy_rules as er
import empathy_rules.language as lang


def test_public_names() -> None:
    assert sorted(lang.__all__) == sorted([
        "MAX_UTTERANCE", "KINDS", "SLOT", "Answer", "AnswerMatcher", "Choice", "ClauseMeaning",
        "Evaluation", "Intention", "LabelledAnswer", "Language", "MatchRule", "Meaning", "Memo",
        "Miss",
        "QuestionRelevance", "Relevance", "Sense", "Tokens", "Vocabulary", "answer",
        "build_parser", "evaluate", "language", "meaning", "read_answers",
    ])  # fmt: skip
    for name in lang.__all__:
        assert hasattr(lang, name), name


def test_one_engine_serves_many_threads() -> None:
    kb = er.load_default()
    texts = ["I feel cold", "no", "I don't want to touch", "hello, I'm hungry", "zorp"] * 40
    serial = [kb.meaning(t) for t in texts]
    results: dict[int, list[lang.Meaning]] = {}

    def work(index: int) -> None:
        results[index] = [kb.meaning(t) for t in texts]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(6)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert all(found == serial for found in results.values())


def test_memo_state_belongs_to_the_caller_not_the_engine() -> None:
    """The engine keeps no memo of utterances: a caller's Memo holds what it derived, and
    the results are the same with a memo, with another, or with none."""
    engine = lang.language(er.load_default()).engine
    texts = ["I feel cold", "no, I'm fine", "I feel cold", "my grandson loves chocolate"]
    plain = [engine.meaning(t) for t in texts]
    mine, theirs = lang.Memo(), lang.Memo()
    assert [engine.meaning(t, mine) for t in texts] == plain
    assert len(mine) > 0 and len(theirs) == 0
    seen: list[int] = []

    def work() -> None:
        seen.append(len(mine))
        assert [engine.meaning(t, theirs) for t in texts] == plain

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    assert len(theirs) == len(mine) == seen[0]
    assert not hasattr(engine, "_local")


def test_a_memo_is_bounded_and_starts_again_for_another_engine() -> None:
    engine = lang.language(er.load_default()).engine
    memo = lang.Memo(size=2)
    texts = [f"I feel {w}" for w in ("cold", "hot", "tired", "hungry", "sad", "happy")]
    assert [engine.meaning(t, memo) for t in texts] == [engine.meaning(t) for t in texts]
    assert len(memo.readings) <= 2 and len(memo.skeletons) <= 2 and len(memo.resolved) <= 2
    other = lang.language(er.load_default()).engine
    assert other is not engine
    assert other.meaning("I feel cold", memo) == engine.meaning("I feel cold")
    assert len(memo.readings) == 1  # emptied, then this one text

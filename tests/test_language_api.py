"""The public surface of ``empathy_rules.language`` changes only on purpose."""

from __future__ import annotations

import threading

import empathy_rules as er
import empathy_rules.language as lang


def test_public_names() -> None:
    assert sorted(lang.__all__) == sorted([
        "MAX_UTTERANCE", "KINDS", "SLOT", "Choice", "Intention", "Language", "MatchRule", "Meaning",
        "Sense", "Tokens", "Vocabulary", "build_parser", "language", "meaning",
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


def test_memo_tables_are_per_thread() -> None:
    """Threads that share a knowledge base share no mutable state: each has its memos."""
    engine = lang.language(er.load_default()).engine
    engine.clear_memos()
    seen: list[int] = []

    def work() -> None:
        engine.meaning("I feel cold")
        memos = engine._memos()
        seen.append(len(memos.readings) + len(memos.skeletons) + len(memos.resolved))

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    mine = engine._memos()
    assert seen[0] > 0
    assert len(mine.readings) == len(mine.skeletons) == len(mine.resolved) == 0
    engine.meaning("I feel cold")
    assert len(mine.readings) == 1

"""Constructed example data sets for paper 000 §4: built to the paper's counts, not its raw data.

The paper publishes only aggregates (Tables 7-9, 11-13). These functions build data that a
real study could have produced and that give those aggregates: questionnaire ratings whose
FFV/EFV per TC_n are the closest reachable to Tables 7-8 (11 subjects, 16 items), and
interaction logs with annotations whose sums and counts are exactly Tables 11-13. The bundled
copies under ``empathy_rules/_data/examples/paper-000/`` are these functions' output (a test
keeps them in step); they are labelled as constructed wherever they appear.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from typing import Any

from empathy_rules.experiments._logs import LOG_SCHEMA
from empathy_rules.experiments._questionnaire import Questionnaire

__all__ = [
    "NOT_SIGNIFICANT",
    "PAPER_REFERENCE",
    "PAPER_TABLE_7",
    "PAPER_TABLE_8",
    "PAPER_TABLE_9",
    "construct_interactions",
    "construct_questionnaire",
    "construct_recognition",
    "to_csv",
    "to_jsonl",
]

LABEL = "constructed to the paper's counts, not the paper's raw data"

PAPER_TABLE_7: dict[str, tuple[float, float]] = {
    "TC1": (84.4, 78.5), "TC2": (81.3, 60.2), "TC3": (71.4, 66.6), "TC13": (70.4, 41.7),
    "TC4": (87.6, 85.5), "TC5": (80.4, 55.7), "TC6": (74.0, 61.5),
    "TC7": (82.4, 74.5), "TC8": (79.1, 54.9), "TC9": (68.7, 60.7),
    "TC10": (72.6, 70.7), "TC11": (71.1, 53.0), "TC12": (64.6, 62.3),
}  # fmt: skip
"""FFV in percent (robot A, robot B) per TC_n, as printed in Table 7."""

PAPER_TABLE_8: dict[str, tuple[float, float]] = {
    "TC1": (80.9, 73.5), "TC2": (78.1, 59.0), "TC3": (69.6, 66.0), "TC13": (67.0, 39.9),
    "TC4": (79.4, 79.2), "TC5": (73.3, 58.0), "TC6": (69.0, 59.2),
    "TC7": (81.3, 66.4), "TC8": (74.6, 57.5), "TC9": (67.2, 57.7),
    "TC10": (69.4, 67.9), "TC11": (67.5, 57.0), "TC12": (64.2, 63.8),
}  # fmt: skip
"""EFV in percent (robot A, robot B) per TC_n, as printed in Table 8 (rows realigned)."""

PAPER_TABLE_9 = {"FFV": (84.7, 64.0), "EFV": (78.3, 66.2)}
"""FFV and EFV per robot (A, B), as printed in Table 9 (not the mean of Tables 7-8)."""

PAPER_REFERENCE: dict[str, dict[str, tuple[float, float]]] = {
    "FFV": {**PAPER_TABLE_7, "all": PAPER_TABLE_9["FFV"]},
    "EFV": {**PAPER_TABLE_8, "all": PAPER_TABLE_9["EFV"]},
}
"""Tables 7-9 as printed, for :func:`~empathy_rules.experiments.render`'s ``reference``."""

NOT_SIGNIFICANT = frozenset({"TC3", "TC4", "TC10", "TC12"})
"""Conditions the text says show no difference between robots A and B."""

SUBJECTS = 11
_SPREAD = (-1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
_ORDER_A = (3, 9, 0, 6, 10, 1, 7, 4, 2, 8, 5)
_JITTER = (0.1, -0.1, 0.0, 0.1, -0.1, 0.0, 0.1, -0.1, 0.0, 0.1, -0.1)


def _spread_total(total: int, k: int, offsets: Sequence[float]) -> list[int]:
    """Per-subject sums over ``k`` items (each 1-7) adding to ``total``, shaped by ``offsets``."""
    n = len(offsets)
    lo, hi = k, 7 * k
    wanted = [min(max(total / n + k * o, lo), hi) for o in offsets]
    sums = [int(w) for w in wanted]
    rest = total - sum(sums)
    order = sorted(range(n), key=lambda j: wanted[j] - sums[j], reverse=True)
    while rest != 0:
        moved = False
        for j in order if rest > 0 else reversed(order):
            if rest > 0 and sums[j] < hi:
                sums[j] += 1
                rest -= 1
                moved = True
            elif rest < 0 and sums[j] > lo:
                sums[j] -= 1
                rest += 1
                moved = True
            if rest == 0:
                break
        if not moved:
            raise ValueError(f"cannot spread {total} over {n} subjects x {k} items")
    return sums


def _items_of(total: int, k: int, shift: int) -> list[int]:
    """``k`` ratings adding to ``total``, the larger ones rotated by ``shift``."""
    base, extra = divmod(total, k)
    return [base + (1 if (i - shift) % k < extra else 0) for i in range(k)]


def construct_questionnaire(q: Questionnaire, amplitude: float = 0.45) -> list[dict[str, Any]]:
    """Rows (subject, robot, tc, item, rating) giving FFV/EFV close to Tables 7-8.

    ``q`` must be the bundled ``paper-000-sd`` reading (factors familiarity and enjoyment,
    robots A and B, TC1-TC13). Per condition the subjects' values spread by ``amplitude``
    rating points per item; in the conditions of :data:`NOT_SIGNIFICANT` robot B's spread is
    the mirror of robot A's, so the paired differences vary in sign.
    """
    fam_only = [i.id for i in q.items if i.factors == ("familiarity",)]
    enj_only = [i.id for i in q.items if i.factors == ("enjoyment",)]
    both = [i.id for i in q.items if set(i.factors) == {"familiarity", "enjoyment"}]
    if not (fam_only and enj_only and both):
        raise ValueError("construct_questionnaire needs familiarity, enjoyment and both items")
    n_f = len(fam_only) + len(both)
    n_e = len(enj_only) + len(both)
    rows: list[dict[str, Any]] = []
    subjects = [f"S{j + 1:02d}" for j in range(SUBJECTS)]
    offsets_a = [amplitude * _SPREAD[_ORDER_A[j]] for j in range(SUBJECTS)]
    for cond in (c.id for c in q.conditions):
        for r, robot in enumerate(("A", "B")):
            if robot == "A":
                offsets = offsets_a
            elif cond in NOT_SIGNIFICANT:
                offsets = [-o for o in offsets_a]
            else:
                offsets = [o + _JITTER[j] * amplitude for j, o in enumerate(offsets_a)]
            t_f = round(PAPER_TABLE_7[cond][r] / 100 * 7 * SUBJECTS * n_f)
            t_e = round(PAPER_TABLE_8[cond][r] / 100 * 7 * SUBJECTS * n_e)
            nb, nf, ne = len(both) * SUBJECTS, len(fam_only) * SUBJECTS, len(enj_only) * SUBJECTS
            low = max(nb, t_f - 7 * nf, t_e - 7 * ne)
            high = min(7 * nb, t_f - nf, t_e - ne)
            mean = nb * 7 * (t_f / (7 * SUBJECTS * n_f) + t_e / (7 * SUBJECTS * n_e)) / 2
            s_b = min(max(round(mean), low), high)
            groups = ((fam_only, t_f - s_b), (enj_only, t_e - s_b), (both, s_b))
            for g, (items, total) in enumerate(groups):
                per_subject = _spread_total(total, len(items), offsets)
                for j, subject in enumerate(subjects):
                    ratings = _items_of(per_subject[j], len(items), j + 3 * g)
                    for item, rating in zip(items, ratings, strict=True):
                        rows.append(
                            {"subject": subject, "robot": robot, "tc": cond, "item": item,
                             "rating": rating}
                        )  # fmt: skip
    order = {i.id: n for n, i in enumerate(q.items)}
    rows.sort(key=lambda x: (x["subject"], x["robot"], int(x["tc"][2:]), order[x["item"]]))
    return rows


# -- interaction logs --------------------------------------------------------------------------
_TOUCH_QUESTION = (
    "REQUEST/TOUCH/HEAD",
    "I have a headache. Please stroke my head.",
    "OK",
    "Thanks, how nice of you. I can forget a headache.",
)
_DIALOGUE_QUESTION = (
    "QUESTION/TEMPERATURE/COLD",
    "Is it cold now?",
    "yes",
    "Thanks, how nice of you.",
)


def _records(
    session: str,
    number: int,
    t: float,
    policy: str,
    touch: bool,
    heard: str | None,
    touched: str | None = "HEAD",
    touch_attr: str | None = "TOUCHED",
) -> list[dict[str, Any]]:
    """The three records of one component, shaped like the conversation engine's log.

    ``heard`` is the recognised utterance (None: silence or nothing recognised).
    """
    question, speech, _, reply = _TOUCH_QUESTION if touch else _DIALOGUE_QUESTION
    answer = "AFFIRMATIVE" if heard else "NOTHING"
    base = {
        "schema": LOG_SCHEMA,
        "session": session,
        "component": number,
        "question": question,
        "policy": policy,
        "touch_request": touch,
        "wizard": False,
    }
    touches = (
        [{"position": touched, "onset": round(t + 2.3, 3), "duration": 1.2, "pressure": None}]
        if touch and touched
        else []
    )
    response = {
        "answer": answer,
        "touch": touch_attr if touch else None,
        "touched": touched if touch else None,
        "meaning": {
            "utterance": [answer, None],
            "action": [touch_attr, touched] if touch else None,
        },
        "intention": "ANSWER-YES" if heard else None,
        "cell": None,
        "reply": reply,
        "replies": {"action": reply if touch else None, "utterance": reply},
    }
    return [
        {**base, "element": "ROBOT APPROACH", "t": round(t, 3), "speech": speech},
        {
            **base,
            "element": "HUMAN REACTION",
            "t": round(t + 2.1, 3),
            "utterance": heard,
            "touches": touches,
        },
        {**base, "element": "ROBOT RESPONSE", "t": round(t + 3.5, 3), **response},
    ]


def _er_levels(count: int, twos: int, ones: int, holds: int) -> list[int]:
    """ER levels for ``count`` components: ``twos`` 0-2-0 bumps, ``ones`` 0-1-0, ``holds`` 0-1-1-0.

    The first component is 0, so IE = twos + ones + holds, LTE = twos, CE = holds (>= 1).
    """
    # interleave the kinds so they spread over the sessions
    mixed: list[list[int]] = []
    pools = [[[2]] * twos, [[1]] * ones, [[1, 1]] * holds]
    while any(pools):
        for pool in pools:
            if pool:
                mixed.append(pool.pop())
    used = sum(len(b) + 1 for b in mixed)
    gap, spare = divmod(count - 1 - used, len(mixed))
    levels = [0]
    for n, bump in enumerate(mixed):
        levels.extend([0] * (gap + (1 if n < spare else 0)))
        levels.extend(bump)
        levels.append(0)
    levels.extend([0] * (count - len(levels)))
    return levels


def construct_interactions() -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Log records and annotation rows whose sums and counts are Tables 11 and 12.

    TI: 8 sessions of the combined robot, 115 components; DI: 8 sessions of the dialogue-only
    robot, 129 components. CR is 0 on each set's first component and 1 afterwards; ER has
    12 + 13 (TI) and 6 + 12 (DI) rises, two of them held for one more component.
    """
    plan = {
        "TI": ("combined", [15, 15, 15, 14, 14, 14, 14, 14], _er_levels(115, 12, 11, 2)),
        "DI": ("dbc", [17, 16, 16, 16, 16, 16, 16, 16], _er_levels(129, 6, 10, 2)),
    }
    records: list[dict[str, Any]] = []
    notes: list[dict[str, Any]] = []
    for set_name, (policy, sizes, er) in plan.items():
        index = 0
        for s, size in enumerate(sizes):
            session = f"{set_name.lower()}-{s + 1:02d}"
            for number in range(1, size + 1):
                touch = set_name == "TI" and number % 2 == 1
                said = (_TOUCH_QUESTION if touch else _DIALOGUE_QUESTION)[2]
                records.extend(_records(session, number, 8.0 * (number - 1), policy, touch, said))
                notes.append(
                    {"session": session, "component": number, "set": set_name,
                     "cr": 0 if index == 0 else 1, "er": er[index]}
                )  # fmt: skip
                index += 1
    return records, notes


_HEARD_WRONG = ("yes it's gold", None, "guess", "his it cold", "no")
_OTHER_TOUCH = {"TOUCHED": "MIS-TOUCHED", "MIS-TOUCHED": "TOUCHED"}


def construct_recognition() -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Log records and truth annotations giving Table 13: NCT 28 of TIN 35, NCV 161 of DIN 290.

    290 components in 16 sessions, each with a voice; 35 of them touch requests the human
    answered with a touch. 28 touches and 161 voices were recognised as the truth says.
    """
    records: list[dict[str, Any]] = []
    notes: list[dict[str, Any]] = []
    sizes = [19] * 2 + [18] * 14  # 290
    index = touch_index = 0
    for s, size in enumerate(sizes):
        session = f"rr-{s + 1:02d}"
        policy = "combined" if s < 8 else "dbc"
        for number in range(1, size + 1):
            touch = policy == "combined" and touch_index < 35 and number % 4 == 1
            said = _TOUCH_QUESTION[2] if touch else _DIALOGUE_QUESTION[2]
            heard = said if _voice_ok(index) else _HEARD_WRONG[index % len(_HEARD_WRONG)]
            t = 7.0 * (number - 1)
            if touch:
                true_touch = "TOUCHED" if touch_index % 3 else "MIS-TOUCHED"
                logged = true_touch
                if touch_index % 5 == 4:  # 7 of the 35 touches are misread
                    logged = "NON-TOUCHED" if touch_index % 2 else _OTHER_TOUCH[true_touch]
                position = {"TOUCHED": "HEAD", "MIS-TOUCHED": "LEFT-HAND"}.get(logged)
                records.extend(_records(session, number, t, policy, True, heard, position, logged))
                touch_index += 1
            else:
                true_touch = ""
                records.extend(_records(session, number, t, policy, False, heard))
            notes.append(
                {"session": session, "component": number, "true_touch": true_touch,
                 "true_utterance": said}
            )  # fmt: skip
            index += 1
    return records, notes


def _voice_ok(index: int) -> bool:
    """161 of the 290 voices (indices spread evenly) are recognised."""
    return (index * 161) // 290 != ((index + 1) * 161) // 290


def to_jsonl(records: Sequence[dict[str, Any]]) -> str:
    """JSON Lines text, one record a line."""
    return "".join(json.dumps(r, ensure_ascii=False) + "\n" for r in records)


def to_csv(rows: Sequence[dict[str, Any]], columns: Sequence[str]) -> str:
    """CSV text with a header line."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({c: row.get(c, "") for c in columns})
    return out.getvalue()


QUESTIONNAIRE_COLUMNS = ("subject", "robot", "tc", "item", "rating")
ANNOTATION_COLUMNS = ("session", "component", "set", "cr", "er")
TRUTH_COLUMNS = ("session", "component", "true_touch", "true_utterance")


def example_files(q: Questionnaire) -> dict[str, str]:
    """The bundled ``paper-000`` example files (relative path -> text), built afresh."""
    interactions, notes = construct_interactions()
    recognition, truth = construct_recognition()
    return {
        "questionnaire/responses.csv": to_csv(construct_questionnaire(q), QUESTIONNAIRE_COLUMNS),
        "interactions/sessions.jsonl": to_jsonl(interactions),
        "interactions/annotations.csv": to_csv(notes, ANNOTATION_COLUMNS),
        "recognition/sessions.jsonl": to_jsonl(recognition),
        "recognition/annotations.csv": to_csv(truth, TRUTH_COLUMNS),
    }

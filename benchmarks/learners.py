"""What the learning participants predict for paper 001's two claims, and how sensitive that is.

Run: ``.venv/bin/python benchmarks/learners.py`` (prints JSON; about a minute). For the bundled
``emotion-participants`` entry and one-parameter variants, each over several seeds of the
paper's design (16 participants, 4 feedback groups, 4 behaviours, 3 one-minute trials): the mean
score per behaviour (which is hardest), the face effect (mean score with the face shown minus
without) and the ANOVA's F and p for both factors. Simulated data: a rehearsal, not a finding.
"""

from __future__ import annotations

import dataclasses
import json
import statistics
import sys
from typing import Any

from empathy_rules import load_default
from empathy_rules.emotion import Channel, ChannelNoise, Prior
from empathy_rules.experiments import study_report
from empathy_rules.experiments._learning import design, learning_study

SEEDS = (0, 1, 2)


def variants(base: Any) -> dict[str, Any]:
    """The bundled learner and one change at a time."""
    ch = dict(base.channels)
    return {
        "bundled": base,
        "prior nearer medium (P 3000, M 2.0)": dataclasses.replace(
            base, pitch_variance=Prior(3000.0, 1.0), motion_variance=Prior(2.0, 0.6)
        ),
        "step 0.3": dataclasses.replace(base, step=0.3),
        "step 1.0": dataclasses.replace(base, step=1.0),
        "episode 1.5 s": dataclasses.replace(base, episode=1.5),
        "episode 6 s": dataclasses.replace(base, episode=6.0),
        "jitter 0.2": dataclasses.replace(base, jitter=0.2),
        "face as noisy as motion": dataclasses.replace(
            base, channels={**ch, Channel.FACE: ChannelNoise(1.0, ch[Channel.MOTION].noise)}
        ),
    }


def run(kb: Any, learner: Any) -> dict[str, Any]:
    """Means, face effect and ANOVA figures pooled over :data:`SEEDS`."""
    trials = []
    for seed in SEEDS:
        plan = design(kb, learner="default", participants=16, trials_per_behaviour=3,
                      seconds=None, conditions=None, behaviours=None, game="one-player",
                      seed=seed)  # fmt: skip
        got = learning_study(kb, dataclasses.replace(plan, learner=learner))
        trials += [dataclasses.replace(t, participant=f"s{seed}-{t.participant}") for t in got]
    report = study_report(trials, simulated=True)
    means = {b: round(v["all"], 1) for b, v in report.means.items()}
    face = [t.score for t in trials if "face" in t.feedback.split("+")]
    bare = [t.score for t in trials if "face" not in t.feedback.split("+")]
    b, f = report.effect("behaviour"), report.effect("feedback")
    return {
        "means": means,
        "hardest": min(means, key=means.__getitem__),
        "face_minus_no_face": round(statistics.mean(face) - statistics.mean(bare), 1),
        "behaviour_F": round(b.f or 0.0, 2), "behaviour_p": b.p,
        "feedback_F": round(f.f or 0.0, 2), "feedback_p": f.p,
        "participants": report.participants,
    }  # fmt: skip


def main() -> dict[str, Any]:
    """Every variant's figures."""
    kb = load_default()
    base = kb.emotion.learners["default"]
    return {"simulated": True, "seeds": list(SEEDS),
            "variants": {name: run(kb, v) for name, v in variants(base).items()}}  # fmt: skip


if __name__ == "__main__":
    json.dump(main(), sys.stdout, indent=2)
    sys.stdout.write("\n")

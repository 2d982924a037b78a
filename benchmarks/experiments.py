"""Experiments-layer speed: reading and measuring interaction logs, analysing questionnaires.

Run: ``.venv/bin/python benchmarks/experiments.py`` (prints one JSON object). Baselines are
measured in the same run on the same text: ``json.loads`` of every log line in a bare loop,
and ``csv.reader`` over the responses file. The ratios say what validation, grouping and the
statistics cost on top of merely parsing.
"""

from __future__ import annotations

import csv
import io
import json
import platform
import sys
import time
from collections.abc import Callable
from typing import Any

from empathy_rules import load_default
from empathy_rules.experiments import (
    Annotations,
    Responses,
    analyse_questionnaire,
    measure_interactions,
    read_interaction_logs,
    read_responses,
)
from empathy_rules.experiments._construct import (
    QUESTIONNAIRE_COLUMNS,
    construct_interactions,
    construct_questionnaire,
    to_csv,
    to_jsonl,
)

COPIES = 40


def _best(run: Callable[[], Any], repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    """Measure and print the JSON report."""
    records, notes = construct_interactions()
    all_records: list[dict[str, Any]] = []
    all_notes: list[dict[str, Any]] = []
    for k in range(COPIES):
        all_records += [dict(r, session=f"{r['session']}-{k}") for r in records]
        all_notes += [dict(n, session=f"{n['session']}-{k}") for n in notes]
    text = to_jsonl(all_records)
    annotations = Annotations.from_records(all_notes)
    lines = text.splitlines()

    def baseline_log() -> None:
        for line in lines:
            json.loads(line)

    def read_log() -> None:
        read_interaction_logs(io.StringIO(text))

    log = read_interaction_logs(io.StringIO(text))
    components = len(log.components)
    t_json = _best(baseline_log)
    t_read = _best(read_log)
    t_measure = _best(lambda: measure_interactions(log, annotations))

    q = load_default().questionnaires["paper-000-sd"]
    responses_csv = to_csv(construct_questionnaire(q), QUESTIONNAIRE_COLUMNS)
    t_csv = _best(lambda: list(csv.reader(io.StringIO(responses_csv))))
    t_responses = _best(lambda: read_responses(io.StringIO(responses_csv), q))
    responses: Responses = read_responses(io.StringIO(responses_csv), q)
    t_analyse = _best(lambda: analyse_questionnaire(responses))
    print(
        json.dumps(
            {
                "python": sys.version.split()[0],
                "machine": platform.machine(),
                "log_lines": len(lines),
                "components": components,
                "json_loads_s": round(t_json, 4),
                "read_interaction_logs_s": round(t_read, 4),
                "read_vs_json_loads_ratio": round(t_read / t_json, 2),
                "components_per_s_read": round(components / t_read),
                "measure_interactions_s": round(t_measure, 4),
                "components_per_s_measure": round(components / t_measure),
                "questionnaire_rows": len(responses.ratings),
                "csv_reader_s": round(t_csv, 4),
                "read_responses_s": round(t_responses, 4),
                "read_responses_vs_csv_ratio": round(t_responses / t_csv, 2),
                "analyse_questionnaire_s": round(t_analyse, 4),
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()

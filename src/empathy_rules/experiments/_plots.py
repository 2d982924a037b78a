"""PNG bar charts of the questionnaire, interaction and recognition reports (matplotlib)."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from empathy_rules.errors import InputError
from empathy_rules.experiments._interactions import InteractionReport, RecognitionReport
from empathy_rules.experiments._sd import QuestionnaireReport
from empathy_rules.extras import pyplot

__all__ = ["plot_report"]


def _pyplot() -> Any:
    return pyplot("plots")


def _folder(folder: str | os.PathLike[str]) -> Path:
    target = Path(folder)
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{target}: cannot create the plot folder ({exc.strerror})") from None
    return target


def plot_report(report: Any, folder: str | os.PathLike[str]) -> list[Path]:
    """Bar charts of a report as PNG files in ``folder``; returns the paths written."""
    plt = _pyplot()
    target = _folder(folder)
    paths: list[Path] = []
    if isinstance(report, QuestionnaireReport):
        for factor in report.factors:
            tests = [t for t in report.tests if t.factor == factor.id]
            labels = [t.condition or "all" for t in tests]
            fig, ax = plt.subplots(figsize=(max(6, len(labels) * 0.7), 4))
            width = 0.4
            xs = range(len(tests))
            for k, offset in ((0, -width / 2), (1, width / 2)):
                ax.bar([x + offset for x in xs], [t.percents[k] for t in tests], width,
                       label=f"robot {tests[0].robots[k]}" if tests else "")  # fmt: skip
            for x, t in zip(xs, tests, strict=True):
                if t.significant:
                    ax.text(x, max(t.percents) + 1, "*", ha="center")
            ax.set_xticks(list(xs), labels)
            ax.set_ylabel(f"{factor.label} [%]")
            ax.set_ylim(0, 105)
            ax.set_title(f"{factor.label} per test condition (* p < {report.alpha:g})")
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)  # beside
            fig.tight_layout()
            slug = re.sub(r"[^a-z0-9]+", "-", factor.label.lower()).strip("-") or factor.id
            paths.append(target / f"{slug}-per-condition.png")  # never a path out of ``target``
            fig.savefig(paths[-1], dpi=100)
            plt.close(fig)
        return paths
    if isinstance(report, InteractionReport):
        fig, ax = plt.subplots(figsize=(7, 4))
        measures = list(dict.fromkeys(r.measure.value for r in report.results))
        sets = list(dict.fromkeys(r.set.value for r in report.results))
        width = 0.8 / max(len(sets), 1)
        for k, s in enumerate(sets):
            rates = [next((r.rate for r in report.results if r.set.value == s
                           and r.measure.value == m), 0.0) for m in measures]  # fmt: skip
            ax.bar([x + (k - (len(sets) - 1) / 2) * width for x in range(len(measures))],
                   rates, width, label=s)  # fmt: skip
        ax.set_xticks(range(len(measures)), measures)
        ax.set_ylabel("F(X, Y) [%]")
        ax.set_title("Interaction measures per set (Tables 11-12)")
        ax.legend()
        fig.tight_layout()
        paths.append(target / "interaction-measures.png")
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
        return paths
    if isinstance(report, RecognitionReport):
        fig, ax = plt.subplots(figsize=(4, 4))
        ax.bar(["RRT", "RRV"], [report.rrt or 0.0, report.rrv or 0.0])
        ax.set_ylim(0, 100)
        ax.set_ylabel("recognition rate [%]")
        ax.set_title("Recognition rates (Table 13)")
        fig.tight_layout()
        paths.append(target / "recognition-rates.png")
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
        return paths
    raise InputError(f"cannot plot a {type(report).__name__}")

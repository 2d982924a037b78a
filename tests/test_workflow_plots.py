"""Report plots: the questionnaire legend never covers a significance star."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.conftest import RunCli

pytest.importorskip("matplotlib")

ITEMS = [
    "accessible-inaccessible",
    "altruistic-selfish",
    "distinct-vague",
    "exciting-dull",
    "favorable-unfavorable",
    "frank-right",
    "friendly-unfriendly",
    "good-bad",
    "interesting-boring",
    "kind-cruel",
    "light-dark",
    "likable-dislikeable",
    "pleasant-unpleasant",
    "pretty-ugly",
    "safe-dangerous",
    "warm-cold",
]


def _spy_figures(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    from matplotlib.figure import Figure

    saved: list[Any] = []
    original = Figure.savefig

    def savefig(self: Any, *args: Any, **kwargs: Any) -> Any:
        saved.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    return saved


def test_the_questionnaire_legend_covers_no_star(
    cli: RunCli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The complaint: the plot's legend covered a star."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    figures = _spy_figures(monkeypatch)
    # every bar tall and every difference significant: no corner of the axes is free
    lines = ["subject,robot,tc,item,rating"]
    for subject in range(1, 9):
        for tc in range(1, 4):
            for item in ITEMS:
                lines.append(f"S{subject},A,TC{tc},{item},7")
                lines.append(f"S{subject},B,TC{tc},{item},{6 + subject % 2}")
    responses = tmp_path / "responses.csv"
    responses.write_text("\n".join(lines) + "\n", encoding="utf-8")
    plots = tmp_path / "plots"
    code, _, err = cli("metrics", "questionnaire", str(responses), "--plot", str(plots))
    assert code == 0, err
    stars = 0
    for fig in figures:
        canvas: Any = FigureCanvasAgg(fig)  # the figure was closed after saving
        canvas.draw()
        renderer = canvas.get_renderer()
        for ax in fig.axes:
            legend = ax.get_legend().get_window_extent(renderer)
            for text in ax.texts:
                if text.get_text() == "*":
                    stars += 1
                    assert not legend.overlaps(text.get_window_extent(renderer))
            for bar in ax.patches:  # and no bar either
                assert not legend.overlaps(bar.get_window_extent(renderer))
    assert stars > 0 and len(figures) == len(list(plots.glob("*.png")))

"""Plots worth reading: what the figure of a trial says, read back from matplotlib."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import empathy_rules as er
from empathy_rules.emotion import (
    StochasticParticipant,
    play_one_player,
    play_tug_of_war,
    plot_trial,
)
from tests.conftest import RunCli

matplotlib = pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def kb() -> er.KnowledgeBase:
    return er.load_default()


def _figure(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """Keep the figures plot_trial draws (it closes them after saving)."""
    import matplotlib.pyplot as plt

    kept: list[Any] = []
    monkeypatch.setattr(plt, "close", kept.append)
    return kept


def _texts(fig: Any) -> list[str]:
    return [t.get_text() for t in fig.findobj(matplotlib.text.Text)]


def test_a_one_player_figure_says_what_was_played(
    kb: er.KnowledgeBase, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = kb.section("emotion-models")["default"].with_tree(
        kb.section("decision-trees")["low-variance"]
    )
    rules = kb.section("emotion-games")["one-player"]
    profile = kb.section("emotion-behaviours")["low"].participant
    trial = play_one_player(spec, rules, StochasticParticipant(profile, seed=3))
    kept = _figure(monkeypatch)
    path = tmp_path / "one.png"
    plot_trial(trial, spec, path, about="behaviour low, seed 3")
    assert path.stat().st_size > 10_000
    [fig] = kept
    title = fig._suptitle.get_text()
    assert title.startswith("simulated participants: behaviour low, seed 3")
    assert f"score {trial.score}" in title
    texts = _texts(fig)
    assert {"0.55", "0.65", "0.80"} <= set(texts)  # Figure 1's thresholds
    assert "beaming (+3)" in texts and "scowling (-3)" in texts  # faces on the level axis
    assert "self-absorbed" in texts  # shaded steps in the legend
    score = fig.axes[2]
    assert score.get_ylabel() == "score" and score.lines[0].get_ydata()[-1] == trial.score


def test_a_tug_of_war_figure_shows_both_players(
    kb: er.KnowledgeBase, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = kb.section("emotion-models")["default"].with_tree(
        kb.section("decision-trees")["low-variance"]
    )
    rules = kb.section("emotion-games")["tug-of-war"]
    low = kb.section("emotion-behaviours")["low"].participant
    high = kb.section("emotion-behaviours")["high"].participant
    trial = play_tug_of_war(
        spec, rules, (StochasticParticipant(low, seed=1), StochasticParticipant(high, seed=2))
    )
    kept = _figure(monkeypatch)
    plot_trial(trial, spec, tmp_path / "two.png", about="A low vs B high, seed 1")
    [fig] = kept
    assert f"winner {trial.winner.value}" in fig._suptitle.get_text()
    _, levels, _, position = fig.axes
    a, b = levels.lines[:2]
    assert (a.get_color(), a.get_linestyle()) != (b.get_color(), b.get_linestyle())
    reach = {round(line.get_ydata()[0], 6) for line in position.lines[1:3]}
    assert reach == {3.0, -3.0}  # the reach lines, ±3 m


def test_simulate_plot_and_constructed_figures_say_so(cli: RunCli, tmp_path: Path) -> None:
    code, _, err = cli("simulate", "--plot", str(tmp_path / "t.png"))
    assert code == 0, err and (tmp_path / "t.png").exists()
    code, out, err = cli("metrics", "anova", "--example", "paper-001", "--format", "csv")
    assert code == 0 and out.startswith("# example data paper-001: constructed")

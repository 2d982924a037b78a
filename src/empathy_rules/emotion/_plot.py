"""A figure of one game trial: state with Figure 1's thresholds, faces, score and position.

Self-absorbed steps are shaded; Tug of War draws player A solid and blue, B dashed and orange,
with the reach lines of both players. The title says what was played (behaviours, seed,
participants, winner, scores); ``source`` says where the data came from ("simulated
participants", a recording), and the title starts with it.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from empathy_rules.emotion._games import OnePlayerTrial, TugOfWarTrial
from empathy_rules.emotion._model import EmotionModelSpec, Expression
from empathy_rules.errors import InputError
from empathy_rules.extras import pyplot

__all__ = ["plot_trial"]

_STYLE = {"A": {"color": "tab:blue", "linestyle": "-"}, "B": {"color": "tab:orange",
          "linestyle": "--"}}  # fmt: skip


def _pyplot() -> Any:
    return pyplot("plots")


def _shade_absorbed(ax: Any, exprs: Sequence[Expression], dt: float) -> None:
    """Shade each run of self-absorbed steps (one legend entry)."""
    start = None
    labelled = False
    for e in [*exprs, None]:
        if e is not None and e.self_absorbed:
            start = e.t if start is None else start
            continue
        if start is not None:
            end = e.t if e is not None else exprs[-1].t + dt
            ax.axvspan(start, end, color="0.85", zorder=0,
                       label=None if labelled else "self-absorbed")  # fmt: skip
            labelled, start = True, None


def _state_panel(ax: Any, spec: EmotionModelSpec, series: Sequence[tuple[str, Any]]) -> None:
    for who, exprs in series:
        t = [e.t for e in exprs]
        style = _STYLE.get(who, {"color": None, "linestyle": "-"})
        suffix = f" ({who})" if who else ""
        ax.plot(t, [e.friend for e in exprs], color="tab:green", linestyle=style["linestyle"],
                label="friend" + suffix)  # fmt: skip
        ax.plot(t, [e.foe for e in exprs], color="tab:red", linestyle=style["linestyle"],
                label="foe" + suffix)  # fmt: skip
        ax.plot(t, [e.absorbed for e in exprs], color="tab:purple",
                linestyle=style["linestyle"], label="absorbed" + suffix)  # fmt: skip
    for threshold in sorted(set(spec.friend_thresholds) | set(spec.foe_thresholds)):
        ax.axhline(threshold, color="0.4", linewidth=0.7, linestyle=":")
        ax.annotate(f"{threshold:.2f}", (1.0, threshold), xycoords=("axes fraction", "data"),
                    fontsize="x-small", va="center", ha="left")  # fmt: skip
    above = spec.absorbed.active_above
    ax.axhline(above, color="tab:purple", linewidth=0.7, linestyle=":")
    ax.annotate(f"{above:.2f} absorbed", (1.0, above), xycoords=("axes fraction", "data"),
                fontsize="x-small", va="center", ha="left", color="tab:purple")  # fmt: skip
    ax.set_ylim(0, 1)
    ax.set_ylabel("state (thresholds dotted)")
    ax.legend(loc="upper left", fontsize="x-small", ncol=3)


def _level_panel(ax: Any, spec: EmotionModelSpec, series: Sequence[tuple[str, Any]]) -> None:
    offset = {"A": 0.08, "B": -0.08}
    for who, exprs in series:
        style = _STYLE.get(who, {"color": "tab:blue", "linestyle": "-"})
        ax.step([e.t for e in exprs], [e.level + offset.get(who, 0.0) for e in exprs],
                where="post", label=f"level ({who})" if who else "level", **style)  # fmt: skip
    levels = [row.level for row in spec.levels]
    ax.set_yticks(levels, [f"{row.face} ({row.level:+d})" for row in spec.levels])
    ax.set_ylim(min(levels) - 0.5, max(levels) + 0.5)
    ax.set_ylabel("expressed face")
    if len(series) > 1:
        ax.legend(loc="upper left", fontsize="x-small")


def _title(trial: OnePlayerTrial | TugOfWarTrial, about: str, source: str) -> str:
    if isinstance(trial, OnePlayerTrial):
        end = f"score {trial.score}"
    else:
        last = trial.steps[-1] if trial.steps else None
        scores = f"{last.score_a} : {last.score_b}" if last else "0 : 0"
        end = f"winner {trial.winner.value} ({trial.ending.value}), scores A : B {scores}"
    return f"{source}: {about}\n{end}"


def plot_trial(
    trial: OnePlayerTrial | TugOfWarTrial,
    spec: EmotionModelSpec,
    path: str | os.PathLike[str],
    *,
    about: str,
    source: str = "simulated participants",
) -> None:
    """Draw ``trial`` (played with ``spec``) into the PNG ``path``; ``about`` names behaviour,
    seed and participants, ``source`` where the data came from (it starts the title)."""
    plt = _pyplot()
    fig, axes = plt.subplots(4, 1, figsize=(10, 11), sharex=True)
    dt = 1.0 / spec.rate
    if isinstance(trial, OnePlayerTrial):
        series: list[tuple[str, Any]] = [("", [s.expression for s in trial.steps])]
        scores = [("", [s.score for s in trial.steps])]
        position = [s.distance * trial.rules.unit for s in trial.steps]
    else:
        series = [("A", [s.a for s in trial.steps]), ("B", [s.b for s in trial.steps])]
        scores = [("A", [s.score_a for s in trial.steps]), ("B", [s.score_b for s in trial.steps])]
        position = [s.offset * trial.rules.unit for s in trial.steps]
    for ax in axes:
        _shade_absorbed(ax, series[0][1], dt)
    _state_panel(axes[0], spec, series)
    _level_panel(axes[1], spec, series)
    for who, values in scores:
        axes[2].plot([e.t for e in series[0][1]], values, label=f"score {who}".strip(),
                     **_STYLE.get(who, {"color": "tab:blue", "linestyle": "-"}))  # fmt: skip
    axes[2].set_ylabel("score")
    axes[2].legend(loc="upper left", fontsize="x-small")
    _position_panel(axes[3], trial, [e.t for e in series[0][1]], position)
    fig.suptitle(_title(trial, about, source), fontsize="medium")
    fig.tight_layout()
    try:
        fig.savefig(os.fspath(path))
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot write the plot to {os.fspath(path)}: {exc}") from None
    finally:
        plt.close(fig)


def _position_panel(
    ax: Any, trial: OnePlayerTrial | TugOfWarTrial, t: Sequence[float], position: Sequence[float]
) -> None:
    ax.plot(t, position, color="black")
    ax.set_xlabel("time (s)")
    if isinstance(trial, OnePlayerTrial):
        ax.set_ylabel("distance to the player (m)")
        ax.axhline(0.0, color="tab:green", linewidth=0.8, linestyle="--", label="at the player")
        ax.legend(loc="upper right", fontsize="x-small")
        return
    reach = trial.rules.reach * trial.rules.unit
    ax.axhline(reach, label=f"player A (+{reach:g} m)", **_STYLE["A"])
    ax.axhline(-reach, label=f"player B (-{reach:g} m)", **_STYLE["B"])
    ax.axhline(0.0, color="0.5", linewidth=0.6)
    ax.set_ylim(-reach * 1.1, reach * 1.1)
    ax.set_ylabel("offset towards A (m)")
    ax.legend(loc="center right", fontsize="x-small")

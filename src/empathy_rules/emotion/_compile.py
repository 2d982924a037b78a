"""Compile functions for the emotion kinds: ``decision-trees``, ``emotion-model``, ``emotion-game``.

The schema has already checked shapes; these functions check meaning (band order, sibling
overlaps and gaps, Figure 1 thresholds, the absorbed cycle, names that must resolve, the
feature vocabulary) and report each problem at its file:line:col.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from empathy_rules.devices import PROFILES as DEVICES
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.emotion._games import (
    AtTimeout,
    Behaviour,
    OnePlayerRules,
    ParticipantProfile,
    Pull,
    SharedAbsorbed,
    TugOfWarRules,
)
from empathy_rules.emotion._learners import Channel, ChannelNoise, LearnerProfile, Prior
from empathy_rules.emotion._model import AbsorbedCycle, EmotionModelSpec, FallShape, LevelRow
from empathy_rules.emotion._trees import (
    Band,
    Branch,
    Categories,
    DecisionTree,
    FeatureDomain,
    FeatureValue,
    Leaf,
    Node,
    Split,
)
from empathy_rules.errors import InputError
from empathy_rules.knowledge import CompileContext, Defined, Document, did_you_mean

__all__ = [
    "BEHAVIOURS",
    "FEATURES",
    "GAMES",
    "LEARNERS",
    "MODELS",
    "TREES",
    "compile_decision_trees",
    "compile_emotion_games",
    "compile_emotion_models",
    "compile_emotion_participants",
    "link_decision_trees",
    "link_emotion_games",
    "link_emotion_models",
]

TREES = "decision-trees"
MODELS = "emotion-models"
GAMES = "emotion-games"
BEHAVIOURS = "emotion-behaviours"
FEATURES = "emotion-features"
LEARNERS = "emotion-learners"

Path = tuple[str | int, ...]


def _finite(doc: Document, ctx: CompileContext, data: Any, path: Path) -> bool:
    """Report every NaN or infinite number under ``data`` (E712); True when there is none."""
    if isinstance(data, float) and not math.isfinite(data):
        ctx.error("E712", f"{data} is not a usable number here", doc.loc(*path),
                  hint="write a finite number")  # fmt: skip
        return False
    if isinstance(data, Mapping):
        return all([_finite(doc, ctx, v, (*path, k)) for k, v in data.items()])
    if isinstance(data, list):
        return all([_finite(doc, ctx, v, (*path, i)) for i, v in enumerate(data)])
    return True


# -- decision trees ------------------------------------------------------------------------------
def _band(doc: Document, ctx: CompileContext, when: Mapping[str, Any], at: Path) -> Band | None:
    lower, lower_closed = (when["ge"], True) if "ge" in when else (when.get("gt"), False)
    upper, upper_closed = (when["le"], True) if "le" in when else (when.get("lt"), False)
    lo = float("-inf") if lower is None else float(lower)
    hi = float("inf") if upper is None else float(upper)
    try:
        return Band(lo, hi, lower_closed and lower is not None, upper_closed and upper is not None)
    except InputError:
        ctx.error("E701", f"band thresholds out of order: the lower bound {lo:g} is not below "
                  f"the upper bound {hi:g}", doc.loc(*at),
                  hint="swap the bounds, or check `gt`/`lt` are the right way round")  # fmt: skip
        return None


def _sibling_checks(
    doc: Document, ctx: CompileContext, tree: str, split: Split, *, overlap_meant: bool = False
) -> None:
    """Warn about sibling bands that overlap (W701, unless ``overlap: first-wins`` says the
    overlap is meant) or leave a gap between them (W702)."""
    bands = [(i, b, b.test) for i, b in enumerate(split.branches) if isinstance(b.test, Band)]
    for k, (i, first, band_i) in enumerate([] if overlap_meant else bands):
        for j, second, band_j in bands[k + 1 :]:
            common = band_i.intersection(band_j)
            if common is not None:
                ctx.warning("W701", f"tree `{tree}`: `{split.feature}` band {band_j} "
                            f"(branch {j + 1}) overlaps band {band_i} (branch {i + 1}, at "
                            f"{first.location}) on {common}; values there take branch {i + 1}",
                            second.location or doc.loc(),
                            hint="make the sibling bands disjoint, or accept that the first "
                                 "listed wins")  # fmt: skip
    ordered = sorted(bands, key=lambda item: (item[2].lower, not item[2].lower_closed))
    reach: tuple[float, bool] | None = None
    reach_branch: tuple[Branch, Band] | None = None
    for _, branch, band in ordered:
        if reach is not None and reach_branch is not None:
            hi, hi_closed = reach
            if band.lower > hi or (band.lower == hi and not hi_closed and not band.lower_closed):
                gap = Band(hi, band.lower, not hi_closed, not band.lower_closed)
                ctx.warning("W702", f"tree `{tree}`: `{split.feature}` bands leave a gap "
                            f"{gap} between {reach_branch[1]} (at {reach_branch[0].location}) "
                            f"and {band}; values there fall to `else`",
                            branch.location or doc.loc(),
                            hint="close the gap (e.g. `le:` on one side and `gt:` on the "
                                 "other), or add a branch for it")  # fmt: skip
        if reach is None or (band.upper, band.upper_closed) > reach:
            reach, reach_branch = (band.upper, band.upper_closed), (branch, band)


def _node(
    doc: Document, ctx: CompileContext, tree: str, data: Mapping[str, Any], at: Path
) -> Node | None:
    if "feature" not in data:
        return Leaf(float(data["friend"]), float(data["foe"]), doc.loc(*at))
    branches: list[Branch] = []
    ok = True
    kinds: set[bool] = set()
    for index, raw in enumerate(data["branches"]):
        where = (*at, "branches", index)
        when = raw["when"]
        test: Band | Categories | None
        if "in" in when:
            test = Categories(tuple(when["in"]))
            kinds.add(False)
        else:
            test = _band(doc, ctx, when, (*where, "when"))
            kinds.add(True)
        child = _node(doc, ctx, tree, raw["then"], (*where, "then"))
        if test is None or child is None:
            ok = False
            continue
        branches.append(Branch(test, child, doc.loc(*where, "when")))
    otherwise = _node(doc, ctx, tree, data["else"], (*at, "else"))
    if len(kinds) > 1:
        ctx.error("E702", f"tree `{tree}`: the branches on `{data['feature']}` mix numeric bands "
                  "and categories", doc.loc(*at, "feature"),
                  hint="split on one kind of test per node")  # fmt: skip
        return None
    if not ok or otherwise is None:
        return None
    split = Split(data["feature"], tuple(branches), otherwise, doc.loc(*at, "feature"))
    _sibling_checks(doc, ctx, tree, split, overlap_meant=data.get("overlap") == "first-wins")
    return split


def compile_decision_trees(doc: Document, ctx: CompileContext) -> None:
    """Define each tree of a ``decision-trees`` document."""
    for name, body in doc.data["trees"].items():
        if not _finite(doc, ctx, body, ("trees", name)):
            continue
        root = _node(doc, ctx, name, body["root"], ("trees", name, "root"))
        if root is None:
            continue
        defaults: dict[str, FeatureValue] = dict(body.get("defaults", {}))
        try:
            tree = DecisionTree(
                name, root, defaults, str(body.get("description", "")), doc.key_loc("trees", name)
            )
        except InputError as exc:
            ctx.error("E703", f"tree `{name}`: {exc}", doc.key_loc("trees", name, "defaults")
                      if defaults else doc.key_loc("trees", name),
                      hint="a feature is either a number or a category name, and so is its "
                           "default")  # fmt: skip
            continue
        for key in defaults:
            if key not in tree.features:
                ctx.warning("W703", f"tree `{name}` has a default for `{key}` but never reads it",
                            doc.key_loc("trees", name, "defaults", key),
                            hint=did_you_mean(key, tree.features))  # fmt: skip
        ctx.define(
            TREES,
            name,
            tree,
            doc.key_loc("trees", name),
            override=bool(body.get("override")),
            what="decision tree",
        )


def _provided(ctx: CompileContext) -> set[str]:
    """Every feature some device profile of the rule set provides."""
    provided: set[str] = set()
    for defined in ctx.section(DEVICES).values():
        provided |= set(getattr(defined.value, "features", ()))
    return provided


def link_decision_trees(ctx: CompileContext) -> None:
    """Every feature a tree reads, or the vocabulary declares, must be provided by some device
    profile (E704, E713); then every tree gets the feature vocabulary (:func:`_attach_domains`)."""
    provided = _provided(ctx)
    for name, defined in ctx.section(TREES).items():
        tree: DecisionTree = defined.value
        for split in tree.splits():
            if split.feature in provided:
                continue
            if provided:
                message = f"tree `{name}` reads feature `{split.feature}`, which no device provides"
                hint = did_you_mean(split.feature, provided) or (
                    "device features: " + ", ".join(sorted(provided))
                )
            else:
                message = (
                    f"tree `{name}` reads feature `{split.feature}`, but the rule set "
                    "defines no device profile providing any feature"
                )
                hint = "extend the bundled default (it has the device profile) or add one"
            ctx.error("E704", message, split.location or defined.location, hint=hint)
    _attach_domains(ctx, provided)


# -- emotion models ------------------------------------------------------------------------------
def _level_row(
    doc: Document, ctx: CompileContext, name: str, index: int, item: Mapping[str, Any]
) -> tuple[LevelRow, bool]:
    """One row of Figure 1 and whether its threshold is where the level needs one."""
    at = ("models", name, "levels", index)
    level, above = int(item["level"]), item.get("above")
    ok = True
    if level == 0 and above is not None:
        ctx.error("E706", f"model `{name}`: the neutral level 0 takes no threshold",
                  doc.key_loc(*at, "above"), hint="remove `above` from level 0")  # fmt: skip
        ok = False
    if level != 0 and above is None:
        ctx.error("E706", f"model `{name}`: level {level} needs a threshold `above`",
                  doc.loc(*at), hint="e.g. `above: 0.55`")  # fmt: skip
        ok = False
    if above is not None and level != 0 and not 0.5 <= float(above) < 1.0:
        ctx.error("E705", f"model `{name}`: threshold {float(above):g} of level {level} must "
                  "lie in [0.5, 1)", doc.loc(*at, "above"),
                  hint="at or below 1/2 friend and foe could both pass it; at 1 it can "
                       "never be passed")  # fmt: skip
        ok = False
    threshold = None if above is None else float(above)
    outputs = (str(item["face"]), str(item["motion"]), int(item["steps"]), int(item["score"]))
    row = LevelRow(level, *outputs, threshold, doc.loc(*at))
    return row, ok


def _thresholds_rise(
    doc: Document, ctx: CompileContext, name: str, rows: list[LevelRow], seen: dict[int, int]
) -> bool:
    """E705 for each threshold not above the one of the level before it (each side)."""
    ok = True
    for sign in (1, -1):
        previous: tuple[float, int] | None = None
        for k in range(1, max(sign * level for level in seen) + 1):
            row = rows[seen[sign * k]]
            if row.above is None:
                continue
            if previous is not None and row.above <= previous[0]:
                side = "friend" if sign > 0 else "foe"
                ctx.error("E705", f"model `{name}`: {side} thresholds out of order: level "
                          f"{sign * k} has {row.above:g}, not above level {previous[1]}'s "
                          f"{previous[0]:g}", doc.loc("models", name, "levels", seen[sign * k],
                                                      "above"),
                          hint="a stronger level needs a higher threshold")  # fmt: skip
                ok = False
            previous = (row.above, sign * k)
    return ok


def _levels(
    doc: Document, ctx: CompileContext, name: str, raw: list[Mapping[str, Any]]
) -> tuple[LevelRow, ...] | None:
    """Figure 1's rows (E705, E706): each level once, without a gap through 0, thresholds
    rising with the level."""
    rows: list[LevelRow] = []
    seen: dict[int, int] = {}
    ok = True
    for index, item in enumerate(raw):
        row, fine = _level_row(doc, ctx, name, index, item)
        if row.level in seen:
            ctx.error("E706", f"model `{name}`: level {row.level} appears twice",
                      doc.loc("models", name, "levels", index, "level"),
                      hint=f"the first is item {seen[row.level] + 1} of `levels`")  # fmt: skip
            fine = False
        seen[row.level] = index
        rows.append(row)
        ok = ok and fine
    if not ok:
        return None
    top, bottom = max(seen), min(seen)
    missing = sorted(set(range(bottom, top + 1)) - set(seen)) or ([] if 0 in seen else [0])
    if missing:
        ctx.error("E706", f"model `{name}`: levels must run from {min(bottom, 0)} to "
                  f"{max(top, 0)} without a gap; missing {', '.join(map(str, missing))}",
                  doc.key_loc("models", name, "levels"),
                  hint="add the missing rows (level 0 is neutral)")  # fmt: skip
        return None
    return tuple(rows) if _thresholds_rise(doc, ctx, name, rows, seen) else None


def _feature_domains(doc: Document, ctx: CompileContext) -> None:
    """Define the document's feature vocabulary: each feature's type and range (E713)."""
    for name, body in doc.data.get("features", {}).items():
        at = doc.key_loc("features", name)
        if not _finite(doc, ctx, body, ("features", name)):
            continue
        try:
            domain = FeatureDomain(
                body["type"],
                float(body.get("min", -math.inf)),
                float(body.get("max", math.inf)),
                str(body.get("description", "")),
                at,
            )
        except InputError as exc:
            ctx.error("E713", f"feature `{name}`: {exc}", at,
                      hint="a number's `min` must not exceed its `max`")  # fmt: skip
            continue
        ctx.define(FEATURES, name, domain, at, override=bool(body.get("override")), what="feature")


def compile_emotion_models(doc: Document, ctx: CompileContext) -> None:
    """Define each model of an ``emotion-model`` document (its tree is resolved at link time)."""
    _feature_domains(doc, ctx)
    for name, body in doc.data.get("models", {}).items():
        at = doc.key_loc("models", name)
        if not _finite(doc, ctx, body, ("models", name)):
            continue
        levels = _levels(doc, ctx, name, body["levels"])
        initial = body["initial"]
        state = (float(initial["friend"]), float(initial["foe"]), float(initial["absorbed"]))
        ok = levels is not None
        if sum(state) <= 0:
            ctx.error("E707", f"model `{name}`: the initial state is all zero and cannot be "
                      "normalised", doc.key_loc("models", name, "initial"),
                      hint="give at least one component a positive value")  # fmt: skip
            ok = False
        cyc = body["absorbed"]
        try:
            cycle = AbsorbedCycle(
                float(cyc["period"]),
                float(cyc["rise_time"]),
                float(cyc["rise"]),
                float(cyc["fall"]),
                float(cyc.get("phase", 0.0)),
                float(cyc.get("active_above", 0.5)),
                FallShape(cyc.get("fall_shape", "linear")),
            )
        except InputError as exc:
            ctx.error("E708", f"model `{name}`: {exc}", doc.key_loc("models", name, "absorbed"),
                      hint="the paper's shape: rise_time = period / 3, fall fast enough to "
                           "return to 0")  # fmt: skip
            ok = False
        if not ok or levels is None:
            continue
        try:
            spec = EmotionModelSpec(
                name=name,
                w=float(body["w"]),
                rate=float(body["rate"]),
                dwell=int(body["dwell"]),
                rate_limit=int(body["rate_limit"]),
                initial=state,
                absorbed=cycle,
                levels=levels,
                tree_name=str(body["tree"]),
                description=str(body.get("description", "")),
                location=at,
                tree_location=doc.loc("models", name, "tree"),
                while_absorbed=body.get("while_absorbed", "neutral"),  # the spec converts it
            )
        except InputError as exc:  # anything the checks above did not name
            ctx.error("E706", f"model `{name}`: {exc}", at)
            continue
        ctx.define(
            MODELS, name, spec, at, override=bool(body.get("override")), what="emotion model"
        )


def _attach_domains(ctx: CompileContext, provided: set[str]) -> None:
    """Give every tree the feature vocabulary (E713: a name no device provides, a default
    outside its range, a number or flag compared as a category)."""
    vocabulary = ctx.section(FEATURES)
    if provided:  # (without any device, E704 has said so for every feature a tree reads)
        for key, defined in vocabulary.items():
            if key not in provided:
                ctx.error("E713", f"the feature vocabulary declares `{key}`, which no device "
                          "provides: its checks would never apply", defined.location,
                          hint=did_you_mean(key, provided) or
                          "device features: " + ", ".join(sorted(provided)))  # fmt: skip
    domains: dict[str, FeatureDomain] = {key: d.value for key, d in vocabulary.items()}
    if not domains:
        return
    table = ctx.sections.get(TREES, {})
    for name, defined in list(table.items()):
        tree: DecisionTree = defined.value
        ok = True
        for split in tree.splits():
            domain = domains.get(split.feature)
            if domain is None:
                continue
            try:
                domain.check_split(split, tree=name)
            except InputError as exc:
                ctx.error("E713", f"{exc} (at {domain.location})",
                          split.location or defined.location,
                          hint="compare it with bands (`gt`, `ge`, `lt`, `le`)")  # fmt: skip
                ok = False
                break
        for key, value in tree.defaults.items():
            domain = domains.get(key)
            if domain is None or key not in tree.numeric_features:
                continue
            try:
                domain.check(value, feature=key, tree=name)
            except InputError as exc:
                ctx.error("E713", f"tree `{name}`: the default for `{key}` does not fit the "
                          f"feature vocabulary (at {domain.location}): {exc}",
                          _location(ctx, defined.location, "trees", name, "defaults", key),
                          hint=f"give `{key}` a default in {domain}")  # fmt: skip
                ok = False
        if ok:
            table[name] = Defined(tree.with_domains(domains), defined.location, defined.layer)


def link_emotion_models(ctx: CompileContext) -> None:
    """Resolve each model's decision tree, vocabulary attached (E709 if there is none)."""
    trees = ctx.section(TREES)
    table = ctx.sections.get(MODELS, {})
    for name, defined in list(table.items()):
        spec: EmotionModelSpec = defined.value
        tree = trees.get(spec.tree_name)
        if tree is None:
            ctx.error("E709", f"model `{name}` uses decision tree `{spec.tree_name}`, which is not "
                      "defined", spec.tree_location or defined.location,
                      hint=did_you_mean(spec.tree_name, trees) or
                      ("trees: " + ", ".join(sorted(trees)) if trees else None))  # fmt: skip
            continue
        table[name] = Defined(spec.with_tree(tree.value), defined.location, defined.layer)


# -- games and behaviours ------------------------------------------------------------------------
def _game(name: str, body: Mapping[str, Any], at: SourceLocation) -> OnePlayerRules | TugOfWarRules:
    """One game's rules (an InputError for inconsistent values)."""
    common = (name, str(body["model"]), float(body["seconds"]))
    unit, text = float(body.get("unit", 0.05)), str(body.get("description", ""))
    if body["players"] == 1:
        return OnePlayerRules(*common, int(body["start"]), int(body["far"]), unit, text, at)
    return TugOfWarRules(
        *common, int(body["reach"]), Pull(body.get("pull", "net")),
        AtTimeout(body.get("at_timeout", "closer")), unit, text, at,
        SharedAbsorbed(body.get("absorbed", "shared")),
    )  # fmt: skip


def _behaviour(doc: Document, ctx: CompileContext, name: str, body: Mapping[str, Any]) -> None:
    """Define one desired behaviour and the participant who aims at it (E711)."""
    at = doc.key_loc("behaviours", name)
    p = body["participant"]
    try:
        profile = ParticipantProfile(
            float(p["pitch_variance"]),
            float(p["motion_variance"]),
            float(p.get("facing", 1.0)),
            float(p.get("spread", 0.5)),
            float(p.get("persistence", 0.8)),
        )
    except InputError as exc:
        ctx.error(
            "E711", f"behaviour `{name}`: {exc}", doc.key_loc("behaviours", name, "participant")
        )
        return
    behaviour = Behaviour(name, str(body["tree"]), profile, str(body.get("description", "")), at)
    ctx.define(BEHAVIOURS, name, behaviour, at, override=bool(body.get("override")),
               what="behaviour")  # fmt: skip


def compile_emotion_games(doc: Document, ctx: CompileContext) -> None:
    """Define the games and desired behaviours of an ``emotion-game`` document."""
    for name, body in doc.data.get("games", {}).items():
        at = doc.key_loc("games", name)
        if not _finite(doc, ctx, body, ("games", name)):
            continue
        try:
            rules = _game(name, body, at)
        except InputError as exc:
            ctx.error("E711", f"game `{name}`: {exc}", at)
            continue
        ctx.define(GAMES, name, rules, at, override=bool(body.get("override")), what="game")
    for name, body in doc.data.get("behaviours", {}).items():
        if _finite(doc, ctx, body, ("behaviours", name)):
            _behaviour(doc, ctx, name, body)


def _location(ctx: CompileContext, at: SourceLocation, *path: str | int) -> SourceLocation:
    doc = ctx.document(at.file)
    return doc.loc(*path) if doc is not None else at


def link_emotion_games(ctx: CompileContext) -> None:
    """Games must name a defined model (E710) and behaviours a defined tree (E709)."""
    models, trees = ctx.section(MODELS), ctx.section(TREES)
    for name, defined in ctx.section(GAMES).items():
        if defined.value.model not in models:
            ctx.error("E710", f"game `{name}` uses emotion model `{defined.value.model}`, which is "
                      "not defined", _location(ctx, defined.location, "games", name, "model"),
                      hint=did_you_mean(defined.value.model, models))  # fmt: skip
    for name, defined in ctx.section(BEHAVIOURS).items():
        if defined.value.tree not in trees:
            ctx.error("E709", f"behaviour `{name}` uses decision tree `{defined.value.tree}`, "
                      "which is not defined",
                      _location(ctx, defined.location, "behaviours", name, "tree"),
                      hint=did_you_mean(defined.value.tree, trees))  # fmt: skip


# -- learning participants -----------------------------------------------------------------------
def _learner(name: str, body: Mapping[str, Any], at: SourceLocation) -> LearnerProfile:
    prior = body["prior"]
    channels = {
        Channel(key): ChannelNoise(float(v.get("weight", 1.0)), float(v.get("noise", 0.0)))
        for key, v in body["channels"].items()
    }
    return LearnerProfile(
        name=name,
        pitch_variance=Prior(**{k: float(v) for k, v in prior["pitch_variance"].items()}),
        motion_variance=Prior(**{k: float(v) for k, v in prior["motion_variance"].items()}),
        facing=float(prior.get("facing", 1.0)),
        jitter=float(body.get("jitter", 0.35)),
        persistence=float(body.get("persistence", 0.8)),
        episode=float(body["episode"]),
        step=float(body["step"]),
        forget=float(body.get("forget", 0.3)),
        channels=channels,
        conditions={k: tuple(Channel(c) for c in v) for k, v in body["conditions"].items()},
        description=str(body.get("description", "")),
        location=at,
    )


def compile_emotion_participants(doc: Document, ctx: CompileContext) -> None:
    """Define each learning-participant profile of an ``emotion-participants`` document."""
    for name, body in doc.data.get("learners", {}).items():
        at = doc.key_loc("learners", name)
        if not _finite(doc, ctx, body, ("learners", name)):
            continue
        try:
            profile = _learner(name, body, at)
        except InputError as exc:
            hint = "every channel a condition shows needs an entry under `channels`"
            ctx.error("E720", f"learner `{name}`: {exc}", at, hint=hint)
            continue
        ctx.define(LEARNERS, name, profile, at, override=bool(body.get("override")), what="learner")

"""The ``device-profile`` kind: YAML → :class:`DeviceProfile`, with checks that need meaning.

The schema has already checked shapes and ranges; this module checks what a schema cannot:
a number that is not finite (NaN passes every schema bound), a sensor named twice, inverted
hysteresis, unknown neighbours, overlapping pitch bands, a pitch range the sample rate
cannot carry, and it resolves positions and gestures through the concept hierarchy.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from empathy_rules.devices._config import (
    AudioConfig,
    DeviceProfile,
    GestureRule,
    PitchBand,
    TouchConfig,
    TouchSensor,
    VideoConfig,
)
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge import CompileContext, Document, resolve_ref

__all__ = ["SECTION", "compile_device_profiles"]

SECTION = "device-profiles"

_TRACKING = (
    "search",
    "detect_every",
    "gate",
    "size_ratio",
    "max_jump",
    "lost_after",
    "anchor",
    "min_peak",
    "min_texture",
    "min_cutoff",
    "beta",
)
"""The camera's ``tracking`` keys, each a ``track_<key>`` field of :class:`VideoConfig`."""


def _finite(doc: Document, ctx: CompileContext, value: Any, at: tuple[str | int, ...]) -> bool:
    """True when every number under ``value`` is finite; E820 at each one that is not.

    The schema bounds every number, but NaN compares false with any bound and passes it.
    """
    if isinstance(value, float) and not math.isfinite(value):
        ctx.error(
            "E820",
            f"`{at[-1]}` must be a finite number, not {value}",
            doc.loc(*at),
            hint="write a number in the range the schema documents",
        )
        return False
    if isinstance(value, Mapping):
        return all([_finite(doc, ctx, v, (*at, k)) for k, v in value.items()])
    if isinstance(value, list):
        return all([_finite(doc, ctx, v, (*at, i)) for i, v in enumerate(value)])
    return True


def _hysteresis(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> bool:
    if body["release_threshold"] < body["touch_threshold"]:
        return True
    ctx.error(
        "E802",
        "release_threshold must be below touch_threshold (hysteresis)",
        doc.loc(*at, "release_threshold"),
        hint=f"use a value below {body['touch_threshold']}",
    )
    return False


def _sensors(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> tuple[bool, dict[str, int], list[tuple[str, str]]]:
    """(ok, sensor id → row, (id, position) of each sensor resolved)."""
    ok = True
    seen: dict[str, int] = {}
    sensors: list[tuple[str, str]] = []
    for i, raw in enumerate(body["sensors"]):
        sid = raw["id"]
        if sid in seen:
            first = doc.loc(*at, "sensors", seen[sid], "id")
            ctx.error(
                "E801",
                f"sensor `{sid}` is named twice (first at {first})",
                doc.loc(*at, "sensors", i, "id"),
                hint="give each sensor its own id",
            )
            ok = False
            continue
        seen[sid] = i
        position = resolve_ref(
            ctx, doc, raw["position"], *at, "sensors", i, "position", what="position concept"
        )
        if position is None:
            ok = False
            continue
        if (
            ctx.concepts is not None
            and "POSITION" in ctx.concepts.concepts
            and not ctx.concepts.is_a(position, "POSITION")
        ):
            ctx.warning(
                "W801",
                f"sensor `{sid}` sits on `{position}`, which is not a POSITION",
                doc.loc(*at, "sensors", i, "position"),
                hint="name a body position such as HEAD or LEFT-HAND",
            )
        sensors.append((sid, position))
    return ok, seen, sensors


def _links(
    doc: Document,
    ctx: CompileContext,
    body: Mapping[str, Any],
    at: tuple[str, ...],
    seen: Mapping[str, int],
) -> tuple[bool, dict[str, set[str]]]:
    """(ok, sensor id → its neighbours, both ways)."""
    ok = True
    links: dict[str, set[str]] = {sid: set() for sid in seen}
    for i, raw in enumerate(body["sensors"]):
        for j, other in enumerate(raw.get("neighbours", [])):
            if other not in seen or other == raw["id"]:
                why = "itself" if other == raw["id"] else "no sensor of this profile"
                ctx.error(
                    "E803",
                    f"neighbour `{other}` of sensor `{raw['id']}` names {why}",
                    doc.loc(*at, "sensors", i, "neighbours", j),
                    hint=f"use one of: {', '.join(seen)}",
                )
                ok = False
            else:
                links[raw["id"]].add(other)
                links[other].add(raw["id"])
    return ok, links


_BOUNDS = (
    ("min_sensors", "max_sensors"),
    ("min_count", "max_count"),
    ("min_duration", "max_duration"),
)


def _gestures(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> tuple[bool, list[GestureRule]]:
    ok = True
    rules: list[GestureRule] = []
    for i, raw in enumerate(body.get("gestures", [])):
        name = resolve_ref(
            ctx, doc, raw["gesture"], *at, "gestures", i, "gesture", what="gesture concept"
        )
        if name is None:
            ok = False
            continue
        for low, high in _BOUNDS:
            if low in raw and high in raw and raw[low] > raw[high]:
                ctx.error(
                    "E807",
                    f"gesture `{name}` has {low} above {high}",
                    doc.loc(*at, "gestures", i, low),
                    hint="swap the two bounds",
                )
                ok = False
        fields = {k: raw[k] for pair in _BOUNDS for k in pair if k in raw}
        rules.append(GestureRule(name, **fields))
    return ok, rules


def _touch(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> TouchConfig | None:
    ok = _hysteresis(doc, ctx, body, at)
    named, seen, sensors = _sensors(doc, ctx, body, at)
    linked, links = _links(doc, ctx, body, at, seen)
    ruled, rules = _gestures(doc, ctx, body, at)
    if not (ok and named and linked and ruled):
        return None
    baseline = body.get("baseline", {})
    d = TouchConfig()
    return TouchConfig(
        sample_rate=float(body["sample_rate"]),
        touch_threshold=float(body["touch_threshold"]),
        release_threshold=float(body["release_threshold"]),
        debounce=int(body["debounce"]),
        sensors=tuple(TouchSensor(sid, pos, tuple(sorted(links[sid]))) for sid, pos in sensors),
        baseline_time_constant=float(baseline.get("time_constant", d.baseline_time_constant)),
        baseline_block=int(baseline.get("update_every", d.baseline_block)),
        baseline_init=int(baseline.get("init_samples", d.baseline_init)),
        baseline_trend_time_constant=float(
            baseline.get("trend_time_constant", d.baseline_trend_time_constant)
        ),
        max_hold=float(baseline.get("max_hold", d.max_hold)),
        rest_settle=float(baseline.get("rest_settle", d.rest_settle)),
        gesture_gap=float(body.get("gesture_gap", d.gesture_gap)),
        gestures=tuple(rules),
    )


def _below(
    ctx: CompileContext,
    code: str,
    low: tuple[str, float, str],
    high: tuple[str, float, str],
    where: SourceLocation,
) -> bool:
    """True if ``low``'s value is below ``high``'s (each: name, value, unit); else an error."""
    (low_name, low_value, unit), (high_name, high_value, _) = low, high
    if low_value < high_value:
        return True
    ctx.error(
        code,
        f"{low_name} ({low_value:g}{unit}) must be below {high_name} ({high_value:g}{unit})",
        where,
    )
    return False


def _pitch_range(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> bool:
    base = AudioConfig()
    pitch = body.get("pitch", {})
    fmin, fmax = float(pitch.get("fmin", base.fmin)), float(pitch.get("fmax", base.fmax))
    rate = float(body["sample_rate"])
    min_rate = float(body.get("min_sample_rate", base.min_sample_rate))
    if not _below(ctx, "E805", ("pitch fmin", fmin, " Hz"), ("fmax", fmax, " Hz"),
                  doc.loc(*at, "pitch", "fmin")):  # fmt: skip
        return False
    if min(rate, min_rate) < 2.5 * fmax:
        ctx.error(
            "E805",
            f"a sample rate of {min(rate, min_rate):g} Hz cannot carry pitch up to {fmax:g} Hz",
            doc.loc(*at, "pitch", "fmax"),
            hint=f"sample at {2.5 * fmax:g} Hz or more, or lower fmax",
        )
        return False
    return True


def _bands(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> tuple[bool, tuple[PitchBand, ...]]:
    ok = True
    bands: list[PitchBand] = []
    names: set[str] = set()
    for i, raw in enumerate(body.get("pitch_bands") or []):
        high = float(raw.get("high", math.inf))
        low = float(raw["low"])
        where = doc.loc(*at, "pitch_bands", i)
        if raw["name"] in names:
            ctx.error("E804", f"pitch band `{raw['name']}` is named twice", where)
            ok = False
        names.add(raw["name"])
        if low >= high:
            ctx.error("E804", f"pitch band `{raw['name']}` has low {low:g} ≥ high {high:g}", where)
            ok = False
        elif bands and not math.isclose(low, bands[-1].high):
            gap = "overlaps" if low < bands[-1].high else "leaves a gap after"
            ctx.error(
                "E804",
                f"pitch band `{raw['name']}` {gap} band `{bands[-1].name}`",
                where,
                hint=f"start it at {bands[-1].high:g} Hz",
            )
            ok = False
        bands.append(PitchBand(str(raw["name"]), low, high))
    return ok, tuple(bands) if bands else AudioConfig().bands


def _tempo_range(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> bool:
    base = AudioConfig()
    rhythm = body.get("rhythm", {})
    bpm_min = float(rhythm.get("bpm_min", base.bpm_min))
    bpm_max = float(rhythm.get("bpm_max", base.bpm_max))
    if not _below(ctx, "E806", ("rhythm bpm_min", bpm_min, ""), ("bpm_max", bpm_max, ""),
                  doc.loc(*at, "rhythm", "bpm_min")):  # fmt: skip
        return False
    accent = float(rhythm.get("accent_hz", base.rhythm_accent_hz))
    body_hz = float(rhythm.get("body_hz", base.rhythm_body_hz))
    where = "body_hz" if "body_hz" in rhythm else "accent_hz"
    if not _below(ctx, "E806", ("rhythm accent_hz", accent, " Hz"), ("body_hz", body_hz, " Hz"),
                  doc.loc(*at, "rhythm", where)):  # fmt: skip
        return False  # the body band holds the accent band (its rows are sums over both)
    beat_min = float(rhythm.get("beat_min", base.rhythm_beat_min))
    beat_max = float(rhythm.get("beat_max", base.rhythm_beat_max))
    if 2 * beat_min <= beat_max:
        return True
    ctx.error(
        "E850",
        f"rhythm beat_max ({beat_max:g}) must be at least twice beat_min ({beat_min:g}):"
        " a tempo is taken by octaves into that range",
        doc.loc(*at, "rhythm", "beat_min" if "beat_min" in rhythm else "beat_max"),
    )
    return False


_PITCH_KEYS = {  # YAML key under `pitch` → AudioConfig field
    "tracker": "tracker",
    "fmin": "fmin",
    "fmax": "fmax",
    "window": "window",
    "hop": "hop",
    "analysis_rate": "analysis_rate",
    "candidates": "candidates",
    "octave_cost": "octave_cost",
    "octave_jump_cost": "octave_jump_cost",
    "voiced_unvoiced_cost": "voiced_unvoiced_cost",
    "voicing_threshold": "voicing_threshold",
    "energy_gate_db": "energy_gate_db",
    "lookahead": "lookahead",
    "pitch_memory": "pitch_memory",
}
_FEATURE_KEYS = {
    "window": "feature_window",
    "min_voiced_frames": "min_voiced_frames",
    "mode_bin_cents": "mode_bin_cents",
}
_RHYTHM_KEYS = {
    "window": "rhythm_window",
    "frame": "rhythm_frame",
    "bpm_min": "bpm_min",
    "bpm_max": "bpm_max",
    "prior_bpm": "bpm_prior",
    "prior_octaves": "bpm_prior_octaves",
    "min_confidence": "rhythm_min_confidence",
    "peak_ratio": "rhythm_peak_ratio",
    "double_ratio": "rhythm_double_ratio",
    "spread_ratio": "rhythm_spread_ratio",
    "min_rise": "rhythm_min_rise",
    "accent_hz": "rhythm_accent_hz",
    "accent_floor": "rhythm_accent_floor",
    "accent_share": "rhythm_accent_share",
    "accent_ratio": "rhythm_accent_ratio",
    "tatum_ratio": "rhythm_tatum_ratio",
    "kick_ratio": "rhythm_kick_ratio",
    "kick_share": "rhythm_kick_share",
    "band_peak_ratio": "rhythm_band_peak_ratio",
    "accent_noise": "rhythm_accent_noise",
    "smooth": "rhythm_smooth",
    "band_min_confidence": "rhythm_band_min_confidence",
    "body_hz": "rhythm_body_hz",
    "body_leak": "rhythm_body_leak",
    "body_ratio": "rhythm_body_ratio",
    "body_min": "rhythm_body_min",
    "beat_min": "rhythm_beat_min",
    "beat_max": "rhythm_beat_max",
    "own_periodicity": "rhythm_own_periodicity",
    "whole_peak_ratio": "rhythm_whole_peak_ratio",
    "off_min": "rhythm_off_min",
    "off_contrast": "rhythm_off_contrast",
}
_MIC_KEYS = {
    "sample_rate": "sample_rate",
    "channels": "channels",
    "min_sample_rate": "min_sample_rate",
    "clip_level": "clip_level",
}


def _fields(section: Mapping[str, Any], keys: Mapping[str, str]) -> dict[str, Any]:
    """AudioConfig fields from one YAML section, each cast to the field's default's type."""
    base = AudioConfig()
    out: dict[str, Any] = {}
    for key, name in keys.items():
        if key in section:
            out[name] = type(getattr(base, name))(section[key])
    return out


def _microphone(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> AudioConfig | None:
    ranges = _pitch_range(doc, ctx, body, at)
    banded, bands = _bands(doc, ctx, body, at)
    tempo = _tempo_range(doc, ctx, body, at)
    if not (ranges and banded and tempo):
        return None
    return AudioConfig(
        bands=bands,
        **_fields(body, _MIC_KEYS),
        **_fields(body.get("pitch", {}), _PITCH_KEYS),
        **_fields(body.get("features", {}), _FEATURE_KEYS),
        **_fields(body.get("rhythm", {}), _RHYTHM_KEYS),
    )


_CAMERA_KEYS = {
    (): {
        "width": "width",
        "height": "height",
        "fps": "fps",
        "analysis_stride": "analysis_stride",
        "pixel_threshold": "pixel_threshold",
    },
    ("face",): {
        "scale": "face_scale",
        "min_size": "face_min_size",
        "scale_factor": "face_scale_factor",
        "min_neighbors": "face_min_neighbors",
    },
    ("motion",): {
        "window": "motion_window",
        "still_px": "still_px",
        "continuous_consistency": "continuous_consistency",
    },
    ("tracking",): {key: f"track_{key}" for key in _TRACKING},
}


def _camera(body: Mapping[str, Any]) -> VideoConfig:
    base = VideoConfig()
    fields: dict[str, Any] = {}
    for path, keys in _CAMERA_KEYS.items():
        section = body.get(path[0], {}) if path else body
        for key, name in keys.items():
            if key in section:
                fields[name] = type(getattr(base, name))(section[key])
    return VideoConfig(**fields)


def compile_device_profiles(doc: Document, ctx: CompileContext) -> None:
    """Compile every profile of a ``device-profile`` document into ``device-profiles``."""
    for name, body in doc.data["profiles"].items():
        at = ("profiles", name)
        if not _finite(doc, ctx, body, at):
            continue
        touch = _touch(doc, ctx, body["touch"], (*at, "touch")) if "touch" in body else None
        mic = (
            _microphone(doc, ctx, body["microphone"], (*at, "microphone"))
            if "microphone" in body
            else None
        )
        camera = _camera(body["camera"]) if "camera" in body else None
        if ("touch" in body and touch is None) or ("microphone" in body and mic is None):
            continue
        profile = DeviceProfile(
            name=name,
            step_rate=float(body.get("step_rate", 10.0)),
            touch=touch,
            microphone=mic,
            camera=camera,
            description=str(body.get("description", "")),
            location=doc.key_loc(*at),
        )
        ctx.define(
            SECTION,
            name,
            profile,
            doc.key_loc(*at),
            override=bool(body.get("override")),
            what="device profile",
        )

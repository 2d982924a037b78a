"""The ``device-profile`` kind: YAML → :class:`DeviceProfile`, with checks that need meaning.

The schema has already checked shapes and signs; this module checks what a schema cannot:
a sensor named twice, inverted hysteresis, unknown neighbours, overlapping pitch bands,
a pitch range the sample rate cannot carry, and it resolves positions and gestures through
the concept hierarchy.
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
from empathy_rules.knowledge import CompileContext, Document, resolve_ref

__all__ = ["SECTION", "compile_device_profiles"]

SECTION = "device-profiles"


def _touch(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> TouchConfig | None:
    ok = True
    if body["release_threshold"] >= body["touch_threshold"]:
        ctx.error(
            "E802",
            "release_threshold must be below touch_threshold (hysteresis)",
            doc.loc(*at, "release_threshold"),
            hint=f"use a value below {body['touch_threshold']}",
        )
        ok = False
    seen: dict[str, int] = {}
    sensors: list[tuple[str, str, list[str]]] = []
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
        sensors.append((sid, position, list(raw.get("neighbours", []))))
    links: dict[str, set[str]] = {sid: set() for sid, _, _ in sensors}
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
            elif raw["id"] in links:
                links[raw["id"]].add(other)
                links.setdefault(other, set()).add(raw["id"])
    rules: list[GestureRule] = []
    for i, raw in enumerate(body.get("gestures", [])):
        name = resolve_ref(
            ctx, doc, raw["gesture"], *at, "gestures", i, "gesture", what="gesture concept"
        )
        if name is None:
            ok = False
            continue
        for low, high in (
            ("min_sensors", "max_sensors"),
            ("min_count", "max_count"),
            ("min_duration", "max_duration"),
        ):
            if low in raw and high in raw and raw[low] > raw[high]:
                ctx.error(
                    "E807",
                    f"gesture `{name}` has {low} above {high}",
                    doc.loc(*at, "gestures", i, low),
                    hint="swap the two bounds",
                )
                ok = False
        fields = {
            k: raw[k]
            for k in (
                "min_sensors",
                "max_sensors",
                "min_count",
                "max_count",
                "min_duration",
                "max_duration",
            )
            if k in raw
        }
        rules.append(GestureRule(name, **fields))
    if not ok:
        return None
    baseline = body.get("baseline", {})
    defaults = TouchConfig(1.0, 1.0, 0.5, 1, ())
    return TouchConfig(
        sample_rate=float(body["sample_rate"]),
        touch_threshold=float(body["touch_threshold"]),
        release_threshold=float(body["release_threshold"]),
        debounce=int(body["debounce"]),
        sensors=tuple(
            TouchSensor(sid, pos, tuple(sorted(links.get(sid, ())))) for sid, pos, _ in sensors
        ),
        baseline_time_constant=float(
            baseline.get("time_constant", defaults.baseline_time_constant)
        ),
        baseline_block=int(baseline.get("update_every", defaults.baseline_block)),
        baseline_init=int(baseline.get("init_samples", defaults.baseline_init)),
        gesture_gap=float(body.get("gesture_gap", defaults.gesture_gap)),
        gestures=tuple(rules),
    )


def _microphone(
    doc: Document, ctx: CompileContext, body: Mapping[str, Any], at: tuple[str, ...]
) -> AudioConfig | None:
    base = AudioConfig()
    pitch = body.get("pitch", {})
    feats = body.get("features", {})
    rhythm = body.get("rhythm", {})
    ok = True
    fmin, fmax = float(pitch.get("fmin", base.fmin)), float(pitch.get("fmax", base.fmax))
    rate = float(body["sample_rate"])
    min_rate = float(body.get("min_sample_rate", base.min_sample_rate))
    if fmin >= fmax:
        ctx.error(
            "E805",
            f"pitch fmin ({fmin:g} Hz) must be below fmax ({fmax:g} Hz)",
            doc.loc(*at, "pitch", "fmin"),
        )
        ok = False
    elif min(rate, min_rate) < 2.5 * fmax:
        ctx.error(
            "E805",
            f"a sample rate of {min(rate, min_rate):g} Hz cannot carry pitch up to {fmax:g} Hz",
            doc.loc(*at, "pitch", "fmax"),
            hint=f"sample at {2.5 * fmax:g} Hz or more, or lower fmax",
        )
        ok = False
    bands: list[PitchBand] = []
    raw_bands = body.get("pitch_bands")
    if raw_bands is not None:
        names: set[str] = set()
        for i, raw in enumerate(raw_bands):
            high = float(raw.get("high", math.inf))
            low = float(raw["low"])
            where = doc.loc(*at, "pitch_bands", i)
            if raw["name"] in names:
                ctx.error("E804", f"pitch band `{raw['name']}` is named twice", where)
                ok = False
            names.add(raw["name"])
            if low >= high:
                ctx.error(
                    "E804", f"pitch band `{raw['name']}` has low {low:g} ≥ high {high:g}", where
                )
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
    bpm_min = float(rhythm.get("bpm_min", base.bpm_min))
    bpm_max = float(rhythm.get("bpm_max", base.bpm_max))
    if bpm_min >= bpm_max:
        ctx.error(
            "E806",
            f"rhythm bpm_min ({bpm_min:g}) must be below bpm_max ({bpm_max:g})",
            doc.loc(*at, "rhythm", "bpm_min"),
        )
        ok = False
    if not ok:
        return None
    return AudioConfig(
        sample_rate=rate,
        channels=int(body.get("channels", base.channels)),
        min_sample_rate=min_rate,
        fmin=fmin,
        fmax=fmax,
        window=float(pitch.get("window", base.window)),
        hop=float(pitch.get("hop", base.hop)),
        yin_threshold=float(pitch.get("threshold", base.yin_threshold)),
        fallback_margin=float(pitch.get("fallback_margin", base.fallback_margin)),
        voicing_threshold=float(pitch.get("voicing_threshold", base.voicing_threshold)),
        energy_gate_db=float(pitch.get("energy_gate_db", base.energy_gate_db)),
        feature_window=float(feats.get("window", base.feature_window)),
        min_voiced_frames=int(feats.get("min_voiced_frames", base.min_voiced_frames)),
        mode_bin_cents=float(feats.get("mode_bin_cents", base.mode_bin_cents)),
        bands=tuple(bands) if bands else base.bands,
        rhythm_window=float(rhythm.get("window", base.rhythm_window)),
        rhythm_frame=float(rhythm.get("frame", base.rhythm_frame)),
        bpm_min=bpm_min,
        bpm_max=bpm_max,
        bpm_prior=float(rhythm.get("prior_bpm", base.bpm_prior)),
        bpm_prior_octaves=float(rhythm.get("prior_octaves", base.bpm_prior_octaves)),
        rhythm_min_confidence=float(rhythm.get("min_confidence", base.rhythm_min_confidence)),
        clip_level=float(body.get("clip_level", base.clip_level)),
    )


def _camera(body: Mapping[str, Any]) -> VideoConfig:
    base = VideoConfig()
    face = body.get("face", {})
    motion = body.get("motion", {})
    return VideoConfig(
        width=int(body["width"]),
        height=int(body["height"]),
        fps=float(body["fps"]),
        analysis_stride=int(body.get("analysis_stride", base.analysis_stride)),
        pixel_threshold=int(body.get("pixel_threshold", base.pixel_threshold)),
        face_scale=float(face.get("scale", base.face_scale)),
        face_min_size=float(face.get("min_size", base.face_min_size)),
        face_scale_factor=float(face.get("scale_factor", base.face_scale_factor)),
        face_min_neighbors=int(face.get("min_neighbors", base.face_min_neighbors)),
        motion_window=int(motion.get("window", base.motion_window)),
        still_px=float(motion.get("still_px", base.still_px)),
        continuous_consistency=float(
            motion.get("continuous_consistency", base.continuous_consistency)
        ),
    )


def compile_device_profiles(doc: Document, ctx: CompileContext) -> None:
    """Compile every profile of a ``device-profile`` document into ``device-profiles``."""
    for name, body in doc.data["profiles"].items():
        at = ("profiles", name)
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

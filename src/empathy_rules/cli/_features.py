"""``empathy-rules features``: per-step features of audio, video, touch and feature-log files."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any, TextIO

from empathy_rules import load, load_default
from empathy_rules.cli._common import finite_float
from empathy_rules.cli._touch_events import RecordedTouch, read_touch_recording, write_events
from empathy_rules.devices import (
    DeviceProfile,
    FaceDetector,
    FeatureLogSource,
    FrameSource,
    HaarFaceDetector,
    StreamStats,
    TouchRecording,
    TouchReplaySource,
    WavFileSource,
    feature_steps,
)
from empathy_rules.emotion import Band, Split
from empathy_rules.errors import InputError
from empathy_rules.extras import pyplot

NAME = "features"
HELP = "print per-step features of audio (.wav), video (.npy, folder, video file) and touch (.npz)"

_VIDEO = (".npy", ".avi", ".mp4", ".mov", ".mkv", ".webm")


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="recordings: .wav audio, .npy/.avi/.mp4 or an image folder for video, "
        ".npz touch, .jsonl feature logs",
    )
    parser.add_argument("--json", action="store_true", help="print JSON Lines, one object per step")
    parser.add_argument(
        "--plot",
        metavar="FILE.png",
        default=None,
        help="draw pitch, tempo and motion over time (needs matplotlib)",
    )
    parser.add_argument(
        "--rules",
        metavar="PATH",
        default=None,
        help="rule set holding the device profile (default: the bundled one)",
    )
    parser.add_argument(
        "--profile", default="default", help="device profile name (default: default)"
    )
    parser.add_argument(
        "--rate",
        type=finite_float(0.1, 1000.0),
        default=None,
        help="steps per second, 0.1 to 1000 (default: the profile's)",
    )
    parser.add_argument("--no-faces", action="store_true", help="skip face detection")
    parser.add_argument(
        "--touch-events",
        metavar="FILE.npz",
        default=None,
        help="also save the touch recording's contacts (sensor, position, onset, duration, "
        "peak, gesture) as an .npz of parallel arrays",
    )


def _rule_set(args: argparse.Namespace) -> Any:
    return load(args.rules) if args.rules else load_default()


def _profile(args: argparse.Namespace) -> DeviceProfile:
    kb = _rule_set(args)
    profiles = kb.devices
    found = profiles.get(args.profile)
    if not isinstance(found, DeviceProfile):
        raise InputError(
            f"no device profile `{args.profile}`; the rule set has: {', '.join(profiles) or 'none'}"
        )
    return found


def _classify(files: list[str]) -> dict[str, Path]:
    chosen: dict[str, Path] = {}
    for name in files:
        path = Path(name)
        if not path.exists():
            raise InputError(f"{name}: no such file or folder")
        suffix = path.suffix.lower()
        kind = (
            "audio"
            if suffix == ".wav"
            else "touch"
            if suffix == ".npz"
            else "log"
            if suffix in (".jsonl", ".ndjson")
            else "video"
            if path.is_dir() or suffix in _VIDEO
            else None
        )
        if kind is None:
            raise InputError(
                f"{name}: unknown recording type `{suffix}` (.wav, .npy, .npz, .jsonl, video)"
            )
        if kind in chosen:
            raise InputError(
                f"{name}: give one {kind} recording at a time (already {chosen[kind]})"
            )
        chosen[kind] = path
    return chosen


def _clean(value: Any) -> Any:
    if isinstance(value, float):
        return round(value, 6) if math.isfinite(value) else None
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def _text(record: dict[str, Any]) -> str:
    parts = [f"t={record['t']:.2f}"]
    for key, value in record.items():
        if key == "t" or value is None or value == [] or (value is False and key != "facing"):
            continue  # other flags are shown when set; `facing` either way (trees read it)
        if key == "touch_events":
            parts.append("touch_events=[" + "; ".join(_event_text(e) for e in value) + "]")
            continue
        shown = f"{value:.4g}" if isinstance(value, float) else str(value)
        parts.append(f"{key}={shown}")
    return "  ".join(parts)


def _event_text(event: dict[str, Any]) -> str:
    return (
        f"{event['position']} {event['onset']:.2f}+{event['duration']:.2f}s "
        f"peak {event['peak']:.3g} {event['gesture']}"
    )


UNITS = {
    "pitch": "Hz",
    "pitch_mean": "Hz",
    "pitch_variance": "Hz²",
    "bpm": "beats/min",
    "screen_motion": "fraction of pixels",
    "face_motion_variance": "px²",
}
"""The unit of each plotted feature (the device layer's)."""


def _bands(kb: Any) -> dict[str, list[float]]:
    """Every finite band limit the rule set's decision trees test, per feature."""
    found: dict[str, set[float]] = {}
    pending = [tree.root for tree in kb.emotion.trees.values()]
    while pending:
        node = pending.pop()
        if isinstance(node, Split):
            for branch in node.branches:
                if isinstance(branch.test, Band):
                    limits = (branch.test.lower, branch.test.upper)
                    found.setdefault(node.feature, set()).update(
                        v for v in limits if math.isfinite(v)
                    )
                pending.append(branch.then)
            pending.append(node.otherwise)
    return {k: sorted(v) for k, v in found.items()}


def _touch_panel(axis: Any, events: list[dict[str, Any]]) -> None:
    """Each contact as a bar from onset to release on its position's row, named by gesture."""
    rows = sorted({e["position"] for e in events})
    for event in events:
        y = rows.index(event["position"])
        axis.broken_barh([(event["onset"], event["duration"])], (y - 0.35, 0.7))
        axis.text(event["onset"], y + 0.4, event["gesture"].lower(), fontsize=7)
    axis.set_yticks(range(len(rows)), [r.lower() for r in rows], fontsize=8)
    axis.set_ylim(-0.6, len(rows) - 0.1)
    axis.set_ylabel("touch [position]", fontsize=8)
    axis.set_title("touches (onset to release, gesture)", fontsize=9, loc="left")


def _plot(
    records: list[dict[str, Any]], target: str, bands: dict[str, list[float]], title: str
) -> None:
    plt = pyplot("--plot")
    keys = [
        k
        for k in (
            "pitch",
            "pitch_mean",
            "pitch_variance",
            "bpm",
            "screen_motion",
            "face_motion_variance",
        )
        if any(r.get(k) is not None for r in records)
    ]
    events = [e for r in records for e in r.get("touch_events", [])]
    if not keys and not events:
        raise InputError("nothing to plot: no numeric features or touches in the recordings")
    rows = len(keys) + (1 if events else 0)
    figure, axes = plt.subplots(rows, 1, figsize=(8, 1.8 * rows), sharex=True, squeeze=False)
    if events:
        _touch_panel(axes[-1, 0], events)
    t = [r["t"] for r in records]
    for axis, key in zip(axes[: len(keys), 0], keys, strict=True):
        axis.plot(
            t, [r.get(key) if r.get(key) is not None else float("nan") for r in records], ".-"
        )
        axis.set_ylabel(f"{key} [{UNITS[key]}]", fontsize=8)
        axis.set_title(key.replace("_", " "), fontsize=9, loc="left")
        if key.endswith("variance"):  # bands span decades (1 to 40,000 Hz²)
            axis.set_yscale("symlog", linthresh=1.0)
        for limit in bands.get(key, []):  # the decision trees' band limits on this feature
            axis.axhline(limit, color="grey", linestyle="--", linewidth=0.8)
        if bands.get(key):
            axis.text(1.0, 1.0, "-- tree band limits", transform=axis.transAxes, fontsize=7,
                      ha="right", va="bottom", color="grey")  # fmt: skip
    axes[-1, 0].set_xlabel("t [s]")
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    try:
        figure.savefig(target)
    except (OSError, ValueError) as exc:  # a missing folder, an unknown file type (.txt)
        raise InputError(f"cannot write the plot to {target}: {exc}") from None
    finally:
        plt.close(figure)


def _video(
    args: argparse.Namespace, profile: DeviceProfile, path: Path, err: TextIO
) -> tuple[FrameSource, FaceDetector | None]:
    """The frame source and, unless --no-faces or OpenCV is missing, a face detector."""
    fps = profile.camera.fps if profile.camera is not None else 10.0
    video = FrameSource(path, fps=fps)
    detector: FaceDetector | None = None
    if not args.no_faces and profile.camera is not None:
        try:
            detector = HaarFaceDetector(profile.camera)
        except InputError as exc:
            err.write(f"empathy-rules features: note: {exc}; faces are not detected\n")
    return video, detector


def _touch(profile: DeviceProfile, path: Path) -> TouchReplaySource:
    recording = TouchRecording.load(path)
    if profile.touch is not None and recording.sensors != profile.touch.sensor_ids:
        raise InputError(
            f"{path}: sensors {', '.join(recording.sensors)} do not match "
            f"profile `{profile.name}` ({', '.join(profile.touch.sensor_ids)})"
        )
    return TouchReplaySource(recording)


def _shown(record: dict[str, Any], chosen: dict[str, Path]) -> dict[str, Any]:
    """A step's record with the keys of the modalities not given removed."""
    shown = {k: _clean(v) for k, v in record.items()}
    if "touch" not in chosen:
        shown.pop("touch_positions", None)
    if "audio" not in chosen:
        for key in [k for k in shown if k.startswith(("pitch", "bpm"))]:
            shown.pop(key)
    if "video" not in chosen:
        for key in [
            k for k in shown if k.startswith(("face", "screen")) or k in ("brightness", "facing")
        ]:
            shown.pop(key)
    return shown


def _recorded(args: argparse.Namespace, chosen: dict[str, Path], err: TextIO) -> list[Any]:
    """Feature records of the audio, video and touch recordings, warnings on ``err``."""
    profile = _profile(args)
    audio = WavFileSource(chosen["audio"]) if "audio" in chosen else None  # streamed
    video, detector = (
        _video(args, profile, chosen["video"], err)
        if "video" in chosen
        else (
            None,
            None,
        )
    )
    touch = _touch(profile, chosen["touch"]) if "touch" in chosen else None
    stats = StreamStats()
    steps = feature_steps(
        profile,
        audio=audio,
        video=video,
        touch=touch,
        rate=args.rate,
        detector=detector,
        stats=stats,
        until="longest",
    )
    records = [_shown(dict(step.features), chosen) for step in steps]
    if "video" in chosen and detector is None:  # no face detection ran: facing is unknown
        for record in records:
            record.pop("facing", None)
    if "touch" in chosen:
        events = read_touch_recording(chosen["touch"], profile)
        _attach_events(records, events)
        if args.touch_events:
            write_events(events, args.touch_events)
    for line in stats.warnings(chosen):
        err.write(f"empathy-rules features: warning: {line}\n")
    if not records:
        err.write(
            "empathy-rules features: note: the recordings are shorter than one step; "
            "no features to print\n"
        )
    return records


def _attach_events(records: list[dict[str, Any]], events: list[RecordedTouch]) -> None:
    """Each contact goes into the step its onset falls in (``touch_events``); a contact
    after the last step into the last step."""
    pending = sorted(events, key=lambda e: e.onset)
    for index, record in enumerate(records):
        last = index == len(records) - 1
        now = [e for e in pending if e.onset < record["t"] or last]
        record["touch_events"] = [e.to_json() for e in now]
        pending = pending[len(now) :]


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Print the features of the recordings; 1 with a one-line message on a bad input."""
    chosen = _classify(list(args.files))
    if "log" in chosen:
        if len(chosen) > 1:
            raise InputError(
                "a feature log is printed on its own; give it without other recordings"
            )
        records = list(FeatureLogSource(chosen["log"]).records())
    else:
        records = _recorded(args, chosen, err)
    for record in records:
        out.write((json.dumps(record, allow_nan=False) if args.json else _text(record)) + "\n")
    if args.touch_events and "touch" not in chosen:
        raise InputError("--touch-events needs a touch recording (.npz) among the FILEs")
    if args.plot:
        names = ", ".join(Path(f).name for f in args.files)
        _plot(records, args.plot, _bands(_rule_set(args)), f"features of {names}")
    return 0

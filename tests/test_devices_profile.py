"""The device-profile kind: compiling, and diagnostics with file:line:col for bad profiles."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules._codes import CODES
from empathy_rules.devices import DeviceProfile
from empathy_rules.knowledge.resources import bundled

WriteRuleSet = Callable[..., Path]

TOUCH = """\
kind: device-profile
version: 1
profiles:
  robot:
    touch:
      sample_rate: 100
      touch_threshold: {touch}
      release_threshold: {release}
      debounce: 3
      sensors:
        - {{id: head, position: HEAD}}
        - {{id: belly, position: {position}, neighbours: [{neighbour}]}}
        - {{id: {third}, position: LEFT-HAND}}
      gestures:
        - {{gesture: {gesture}, min_duration: {low}, max_duration: 2.0}}
    microphone:
      sample_rate: 44100
      pitch: {{fmin: {fmin}, fmax: 500}}
      pitch_bands:
        - {{name: low, low: 0, high: 150}}
        - {{name: medium, low: {medium}, high: 300}}
        - {{name: high, low: 300}}
      rhythm: {{bpm_min: {bpm_min}, bpm_max: 200, beat_max: {beat_max}, body_hz: {body_hz}}}
"""

GOOD = {
    "touch": 0.3,
    "release": 0.1,
    "position": "ABDOMEN",
    "neighbour": "head",
    "third": "hand",
    "gesture": "STROKE",
    "low": 0.5,
    "fmin": 60,
    "medium": 150,
    "bpm_min": 40,
    "beat_max": 156,
    "body_hz": 2000,
}


def _rules(write: WriteRuleSet, **changes: object) -> Path:
    concepts = bundled("rules/default/concepts.yaml").read_text(encoding="utf-8")
    return write({"concepts.yaml": concepts, "devices.yaml": TOUCH.format(**{**GOOD, **changes})})


def test_a_good_profile_compiles_equal_twice(write_rule_set: WriteRuleSet) -> None:
    root = _rules(write_rule_set)
    first, second = er.load(root), er.load(root)
    profile = first.section("device-profiles")["robot"]
    assert isinstance(profile, DeviceProfile)
    assert profile == second.section("device-profiles")["robot"]
    assert dict(profile.sensors) == {"head": "HEAD", "belly": "ABDOMEN", "hand": "LEFT-HAND"}
    assert profile.touch is not None and profile.touch.sensors[0].neighbours == (
        "belly",
    )  # symmetric
    assert (
        profile.camera is None and "facing" not in profile.features and "pitch" in profile.features
    )


@pytest.mark.parametrize(
    ("change", "code", "line", "text"),
    [
        ({"third": "head"}, "E801", 13, "sensor `head` is named twice (first at"),
        ({"release": 0.5}, "E802", 8, "release_threshold must be below"),
        ({"neighbour": "hed"}, "E803", 12, "neighbour `hed`"),
        ({"neighbour": "belly"}, "E803", 12, "names itself"),
        ({"medium": 140}, "E804", 21, "overlaps"),
        ({"medium": 160}, "E804", 21, "leaves a gap"),
        ({"fmin": 600}, "E805", 18, "fmin"),
        ({"bpm_min": 300}, "E806", 23, "bpm_min"),
        ({"beat_max": 100}, "E850", 23, "twice beat_min"),
        ({"body_hz": 200}, "E806", 23, "accent_hz (250 Hz) must be below body_hz (200 Hz)"),
        ({"low": 3.0}, "E807", 15, "min_duration above max_duration"),
        ({"position": "ABDOMAN"}, "E301", 12, "unknown position concept `ABDOMAN`"),
        ({"gesture": "STROKED"}, "E301", 15, "unknown gesture concept"),
        ({"touch": -1}, "E104", 7, ""),
    ],
)
def test_diagnostics_point_at_the_mistake(
    write_rule_set: WriteRuleSet, change: dict[str, object], code: str, line: int, text: str
) -> None:
    root = _rules(write_rule_set, **change)
    found = [d for d in er.check(root) if d.code == code]
    assert found, er.check(root)
    diagnostic = found[0]
    assert diagnostic.location.file.endswith("devices.yaml")
    assert diagnostic.location.line == line and diagnostic.location.column > 1
    assert text in diagnostic.message
    with pytest.raises(er.RuleSetError):
        er.load(root)


def test_sensor_on_a_non_position_is_a_warning(write_rule_set: WriteRuleSet) -> None:
    root = _rules(write_rule_set, position="COLD")
    (warning,) = [d for d in er.check(root) if d.code == "W801"]
    assert not warning.is_error and "COLD" in warning.message
    assert er.load(root).section("device-profiles")["robot"].sensors["belly"] == "COLD"


def test_every_device_code_is_documented() -> None:
    for code in ("E801", "E802", "E803", "E804", "E805", "E806", "E807", "E820", "E850", "W801"):
        assert CODES[code].title and CODES[code].fix


def test_the_bundled_default_rule_set_has_the_profile() -> None:
    profile = er.load_default().section("device-profiles")["default"]
    assert isinstance(profile, DeviceProfile) and len(profile.sensors) == 6


NUMBERS = """\
kind: device-profile
version: 1
profiles:
  robot:
    step_rate: {step_rate}
    touch:
      sample_rate: {touch_rate}
      touch_threshold: 0.3
      release_threshold: 0.1
      debounce: 3
      baseline: {{time_constant: {time_constant}}}
      sensors:
        - {{id: head, position: HEAD}}
    microphone:
      sample_rate: {sample_rate}
      pitch: {{fmin: {fmin}, fmax: 500, window: {window}, hop: {hop}}}
"""
NUMBERS_OK = {
    "step_rate": 10,
    "touch_rate": 100,
    "time_constant": 1.0,
    "sample_rate": 44100,
    "fmin": 60,
    "window": 0.025,
    "hop": 0.01,
}


@pytest.mark.parametrize(
    ("key", "value", "line"),
    [
        ("step_rate", "5e-324", 5),
        ("step_rate", "1e300", 5),
        ("step_rate", ".nan", 5),
        ("window", ".nan", 16),
        ("hop", ".inf", 16),
        ("hop", "1e300", 16),
        ("sample_rate", ".nan", 15),
        ("sample_rate", "4294967295", 15),
        ("fmin", "5e-324", 16),
        ("time_constant", "5e-324", 11),
        ("touch_rate", "1e7", 7),
    ],
)
def test_device_numbers_are_finite_and_in_range_at_check_time(
    write_rule_set: WriteRuleSet, key: str, value: str, line: int
) -> None:
    """Numbers that used to pass `check` and then crash or hang at run time."""
    concepts = bundled("rules/default/concepts.yaml").read_text(encoding="utf-8")
    text = NUMBERS.format(**{**NUMBERS_OK, key: value})
    root = write_rule_set({"concepts.yaml": concepts, "devices.yaml": text})
    errors = [d for d in er.check(root) if d.is_error]
    assert errors, text
    assert errors[0].code in ("E104", "E820", "E014", "E015", "E020", "E021", "E022", "E023"), (
        errors
    )
    assert errors[0].location.file.endswith("devices.yaml")
    assert errors[0].location.line == line, errors
    with pytest.raises(er.RuleSetError):
        er.load(root)


def test_a_good_numbers_profile_compiles(write_rule_set: WriteRuleSet) -> None:
    concepts = bundled("rules/default/concepts.yaml").read_text(encoding="utf-8")
    root = write_rule_set({"concepts.yaml": concepts, "devices.yaml": NUMBERS.format(**NUMBERS_OK)})
    assert isinstance(er.load(root).section("device-profiles")["robot"], DeviceProfile)

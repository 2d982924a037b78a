"""The device layer's kind: device profiles (touch array, microphone, camera)."""

from __future__ import annotations

from empathy_rules.devices._profile import SECTION as PROFILES
from empathy_rules.devices._profile import compile_device_profiles
from empathy_rules.knowledge import Kind

__all__ = ["KINDS", "PROFILES"]

KINDS: tuple[Kind, ...] = (
    Kind(
        "device-profile",
        frozenset({1}),
        "device-profile.schema.json",
        compile_device_profiles,
        description="touch array, microphone and camera settings",
        sections=(PROFILES,),
    ),
)

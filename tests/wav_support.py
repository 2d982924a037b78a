"""WAV bytes made by hand, for headers that lie, odd encodings and files cut short."""

from __future__ import annotations

import struct

__all__ = ["riff"]


def riff(
    fmt_tag: int,
    channels: int,
    bits: int,
    payload: bytes,
    rate: int = 16_000,
    *,
    align: int | None = None,
    data_size: int | None = None,
) -> bytes:
    """A RIFF/WAVE file: a 16-byte ``fmt `` chunk saying what the arguments say, then a
    ``data`` chunk of ``payload`` whose header states ``data_size`` (default: its length).

    ``align`` (block_align) defaults to channels × bytes per sample.
    """
    align = channels * bits // 8 if align is None else align
    byte_rate = (rate * align) & 0xFFFFFFFF  # a lying rate may overflow the 32-bit field
    fmt = struct.pack("<HHIIHH", fmt_tag, channels, rate, byte_rate, align, bits)
    size = len(payload) if data_size is None else data_size
    body = (
        b"WAVE"
        + b"fmt "
        + struct.pack("<I", len(fmt))
        + fmt
        + b"data"
        + struct.pack("<I", size)
        + payload
    )
    return b"RIFF" + struct.pack("<I", len(body)) + body

"""What every fuzz test shares: example counts, the time and memory bound, hostile values.

``EMPATHY_FUZZ=large`` multiplies the examples (the local sweep); by default each test runs a
small share so CI stays fast. ``EMPATHY_FUZZ_SHARE=0.3`` runs that part of the large count (to
split a sweep over processes), and ``EMPATHY_FUZZ_LOG=FILE`` appends one line per example
(``ok`` or ``FAIL``) so a sweep can be counted while it runs. Each example runs under
:func:`bounded`: an alarm (time) and a soft ``RLIMIT_AS`` (address space) around the call, so
a hang or a runaway allocation fails the example as TimeoutError / MemoryError instead of
stalling or swapping the machine. The time limit counts CPU seconds, so a loaded machine
does not fail an example that is slow only because it waits for a core.
"""

from __future__ import annotations

import os
import resource
import signal
from collections.abc import Iterator
from contextlib import contextmanager

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

LARGE = os.environ.get("EMPATHY_FUZZ", "").lower() == "large"
SECONDS = 20
"""Most CPU seconds one example may use (wall clock: ten times that)."""
HEADROOM = 2 * 1024**3
"""Address space one example may add to the process (the issue's 2 GB sweep bound)."""


SHARE = float(os.environ.get("EMPATHY_FUZZ_SHARE", "1") or 1)
LOG = os.environ.get("EMPATHY_FUZZ_LOG")


def examples(small: int, large: int) -> settings:
    """Hypothesis settings: ``small`` examples by default, ``large`` with EMPATHY_FUZZ=large."""
    return settings(
        max_examples=max(1, round(large * SHARE)) if LARGE else small,
        deadline=None,
        derandomize=not LARGE,  # CI replays the same small share; the local sweep explores
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        database=None,
    )


def _address_space() -> int:
    with open("/proc/self/statm", encoding="ascii") as handle:  # noqa: PTH123 - procfs
        pages = int(handle.read().split()[0])
    return pages * resource.getpagesize()


@contextmanager
def bounded(seconds: int = SECONDS) -> Iterator[None]:
    """Run the block under a CPU-time limit (``seconds`` of this process's CPU, so a loaded
    machine does not fail a slow-but-finite example), a wall-clock limit ten times longer (a
    block that waits without computing: a FIFO, a lock) and an address-space limit; restore
    all three afterwards."""

    def stop(signum: int, frame: object) -> None:
        what = "CPU" if signum == signal.SIGPROF else "wall-clock"
        raise TimeoutError(f"an example ran past its {what} limit")

    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = _address_space() + HEADROOM
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    previous = {s: signal.signal(s, stop) for s in (signal.SIGALRM, signal.SIGPROF)}
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    signal.setitimer(signal.ITIMER_PROF, seconds)
    signal.alarm(seconds * 10)
    outcome = "FAIL"
    try:
        yield
        outcome = "ok"
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.alarm(0)
        for number, handler in previous.items():
            signal.signal(number, handler)
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        if LOG:
            with open(LOG, "a", encoding="utf-8") as handle:  # noqa: PTH123 - a tally
                handle.write(f"{outcome} {os.environ.get('PYTEST_CURRENT_TEST', '?')}\n")


HOSTILE_SCALARS = (
    "1" * 5000,
    "-" + "9" * 400,
    "0x" + "f" * 300,
    "!!float " + "1" * 400,
    "!!int 0x" + "f" * 40,
    "1.0e+999",
    "-1.0e+999",
    ".nan",
    ".inf",
    "-.inf",
    "5.0e-324",
    "1.0e+300",
    "1.0e+15",
    "9007199254740993",
    "-1",
    "0",
    "-0.0",
    "1e9",
    '""',
    "~",
    "[]",
    "{}",
    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]",
    '"\\e]0;pwned\\a\\e[2J"',
    '"a\\0b"',
    '"\\udce9"',
    "*nope",
    "&anchor value",
    "!!python/object/apply:os.system [ls]",
    "!!binary aGVsbG8=",
    "'" + "x" * 20_000 + "'",
    '"' + "<img src=x onerror=alert(1)>|=cmd" + '"',
    "yes",
    "true",
    "null",
    "'../../../../etc/passwd'",
    "/etc/passwd",
    "%import .evil",
)
"""Values the mutators splice into YAML: numbers past every bound, odd types, tags, escapes."""

HOSTILE_JSON = (
    "NaN",
    "Infinity",
    "-Infinity",
    "1e999",
    "9" * 5000,
    "-" + "1" * 400,
    "1" + "0" * 400 + ".0",
    "1e-400",
    "[" * 5000 + "]" * 5000,
    '"\\ud800"',
    '"\\u001b]0;x\\u0007"',
    "{}",
    "[]",
    "null",
    "true",
    '"' + "x" * 100_000 + '"',
    "-0",
    "0.0",
    "1e308",
)
"""JSON tokens the log mutators splice in."""


def mutated_text(data: st.DataObject, text: str, values: tuple[str, ...]) -> str:
    """One random mutation of a line-oriented text: a value replaced by a hostile one, a line
    deleted, duplicated, moved, re-indented or cut, bytes inserted, or the text truncated."""
    lines = text.split("\n")
    index = data.draw(st.integers(0, max(0, len(lines) - 1)), label="line")
    line = lines[index] if lines else ""
    kinds = ["value"] * 3 + ["key", "delete", "duplicate", "swap", "indent", "insert"]
    kind = data.draw(st.sampled_from([*kinds, "truncate", "cut-line"]), label="mutation")
    if kind == "value":
        value = data.draw(st.sampled_from(values), label="value")
        colon = line.find(": ")
        if colon >= 0:
            at = data.draw(st.sampled_from([colon + 2, *_inner_values(line)]), label="at")
            end = _value_end(line, at)
            lines[index] = line[:at] + value + line[end:]
        else:
            lines[index] = line + value
    elif kind == "key":
        colon = line.find(":")
        if colon > 0:
            key = data.draw(st.sampled_from(["<<", "? [a]", "kind", "\x1b", "x" * 3000, "1"]))
            lines[index] = line[: len(line) - len(line.lstrip())] + key + line[colon:]
    elif kind == "delete" and lines:
        del lines[index]
    elif kind == "duplicate":
        lines.insert(index, line)
    elif kind == "swap" and lines:
        other = data.draw(st.integers(0, len(lines) - 1), label="other")
        lines[index], lines[other] = lines[other], lines[index]
    elif kind == "indent":
        lines[index] = data.draw(st.sampled_from(["", " ", "\t", "    "])) + line.lstrip()
    elif kind == "insert":
        noise = data.draw(st.text(max_size=30), label="noise")
        at = data.draw(st.integers(0, len(line)), label="at")
        lines[index] = line[:at] + noise + line[at:]
    elif kind == "cut-line":
        lines[index] = line[: data.draw(st.integers(0, len(line)), label="cut")]
    else:
        joined = "\n".join(lines)
        return joined[: data.draw(st.integers(0, len(joined)), label="truncate")]
    return "\n".join(lines)


def _inner_values(line: str) -> list[int]:
    """Where values start inside a flow mapping on one line (``{a: 1, b: 2}``)."""
    return [i + 2 for i in range(len(line) - 1) if line[i : i + 2] == ": "]


def _value_end(line: str, start: int) -> int:
    for i in range(start, len(line)):
        if line[i] in ",}]":
            return i
    return len(line)

"""The browser platform: the pages, their static files, study plans and the one-click export.

``platform_routes()`` is included in the app's route list. Pages and scripts are plain files
inside the package (``server/static``: HTML, CSS, ES modules; no CDN, no build step) and are
served with a Content-Security-Policy that lets them talk to this server only.

Two endpoints serve the experimenter console (operator token):

* ``POST /v1/studies/plan`` takes a study written in YAML and returns its trials in order,
  counterbalanced as paper 000 §4.1 (robots A/B, half the subjects in reversed order) or as
  paper 001's 4 × 4 design (feedback between participants, dealt round-robin; the order of the
  desired behaviours shuffled per participant, seeded; trials of a behaviour grouped).
* ``GET /v1/export`` returns a zip of every session's log, an annotation template and the
  emotion trials' scores, in the formats ``empathy-rules metrics`` reads.

A session's participant and trial travel in its ``label`` as ``participant=P01;trial=2``.
"""

from __future__ import annotations

import csv
import io
import json
import random
import zipfile
from collections.abc import Mapping
from importlib import resources
from typing import Any

import yaml
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import BaseRoute, Mount, Route
from starlette.staticfiles import StaticFiles

from empathy_rules.server._errors import WireError
from empathy_rules.server._http import who

__all__ = ["PAGES", "export_bundle", "parse_label", "plan_study", "platform_routes"]

PAGES = {
    "/": "index.html",
    "/robot-face": "robot-face.html",
    "/touch-robot": "touch-robot.html",
    "/console": "console.html",
}
"""Page routes and the files they serve."""

CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; media-src 'self' data: blob: mediastream:; "
    "connect-src 'self' ws: wss:; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"
)
HEADERS = {
    "Content-Security-Policy": CSP,
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
    "Cache-Control": "no-cache",
}
FEEDBACK = ("motion", "motion+face", "motion+score", "motion+face+score")
BEHAVIOURS = ("low", "medium", "high", "either")
MAX_STUDY = 200_000  # bytes of YAML
MAX_TRIALS = 5_000


def _static_dir() -> str:
    return str(resources.files("empathy_rules.server").joinpath("static"))


def _page(name: str) -> Any:
    async def page(request: Request) -> Response:
        return FileResponse(f"{_static_dir()}/{name}", media_type="text/html", headers=HEADERS)

    page.__name__ = "page_" + name.split(".", maxsplit=1)[0].replace("-", "_")
    return page


class _Static(StaticFiles):
    """Static files with the pages' security headers (ES modules need the right MIME type)."""

    def file_response(self, *args: Any, **kwargs: Any) -> Response:
        response = super().file_response(*args, **kwargs)
        response.headers.update(HEADERS)
        path = str(args[0]) if args else ""
        if path.endswith(".js"):
            response.headers["content-type"] = "text/javascript; charset=utf-8"
        return response


def platform_routes() -> list[BaseRoute]:
    """The pages, ``/static``, the study planner and the export."""
    return [
        *(Route(path, _page(name), methods=["GET"]) for path, name in PAGES.items()),
        Mount("/static", app=_Static(directory=_static_dir()), name="static"),
        Route("/v1/studies/plan", study_plan, methods=["POST"]),
        Route("/v1/export", export, methods=["GET"]),
    ]


# -- studies ------------------------------------------------------------------------------------
def _bad(message: str) -> WireError:
    return WireError("invalid-field", message)


def _participants(spec: Any) -> list[str]:
    if isinstance(spec, bool) or spec is None:
        raise _bad("field `participants` must be a count or a list of names")
    if isinstance(spec, int):
        if not 1 <= spec <= 1000:
            raise _bad(f"field `participants` must be 1..1000, not {spec}")
        return [f"P{i:02d}" for i in range(1, spec + 1)]
    if isinstance(spec, list) and spec and all(isinstance(p, str | int) for p in spec):
        names = [str(p) for p in spec]
        if len(set(names)) != len(names):
            raise _bad("field `participants` names someone twice")
        return names
    raise _bad("field `participants` must be a count or a list of names")


def _names(study: Mapping[str, Any], key: str, default: tuple[str, ...]) -> list[str]:
    value = study.get(key, list(default))
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise _bad(f"field `{key}` must be a list of names")
    return value


def _label(participant: str, trial: int, study: str) -> str:
    return f"participant={participant};trial={trial};study={study}"


def _plan_000(study: Mapping[str, Any], people: list[str], name: str) -> list[dict[str, Any]]:
    robots = study.get("robots", {"A": "combined", "B": "tbc"})
    if not isinstance(robots, Mapping) or len(robots) != 2:
        raise _bad(
            "field `robots` must name two robots and their policies, e.g. {A: combined, B: tbc}"
        )
    order = list(robots.items())
    questions = study.get("questions", ["REQUEST/TOUCH/HEAD"])
    if not isinstance(questions, list) or not all(isinstance(q, str) for q in questions):
        raise _bad("field `questions` must be a list of question ids")
    trials = []
    for i, person in enumerate(people):
        # Paper 000 §4.1: 6 subjects met A then B, 5 the reversed order (alternate, first A).
        sequence = order if i % 2 == 0 else order[::-1]
        for position, (robot, policy) in enumerate(sequence, start=1):
            trials.append(
                {
                    "participant": person,
                    "order": position,
                    "page": "touch-robot",
                    "condition": f"robot {robot}",
                    "params": {
                        "policy": str(policy),
                        "participant": person,
                        "questions": ",".join(questions),
                        "question": questions[0],
                        "label": _label(person, position, name),
                    },
                }
            )
    return trials


def _plan_001(study: Mapping[str, Any], people: list[str], name: str) -> list[dict[str, Any]]:
    feedback = _names(study, "feedback", FEEDBACK)
    unknown = [f for f in feedback if f not in FEEDBACK]
    if unknown:
        raise _bad(f"unknown feedback condition `{unknown[0]}` (conditions: {', '.join(FEEDBACK)})")
    behaviours = _names(study, "behaviours", BEHAVIOURS)
    repeat = study.get("trials_per_behaviour", 3)
    if isinstance(repeat, bool) or not isinstance(repeat, int) or not 1 <= repeat <= 50:
        raise _bad("field `trials_per_behaviour` must be a whole number 1..50")
    seed = study.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise _bad("field `seed` must be a whole number")
    rng = random.Random(seed)
    trials = []
    for i, person in enumerate(people):
        group = feedback[i % len(feedback)]  # between participants, dealt round-robin
        order = list(behaviours)
        rng.shuffle(order)  # within: randomised per participant, trials of a behaviour grouped
        number = 0
        for behaviour in order:
            for _ in range(repeat):
                number += 1
                trials.append(
                    {
                        "participant": person,
                        "order": number,
                        "page": "robot-face",
                        "condition": f"{group} / {behaviour}",
                        "params": {
                            "feedback": group,
                            "behaviour": behaviour,
                            "participant": person,
                            "trial": number,
                            "label": _label(person, number, name),
                        },
                    }
                )
    return trials


def plan_study(text: str) -> dict[str, Any]:
    """The trials of a study written in YAML (see ``docs/platform.md``), in running order."""
    try:
        study = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        raise _bad(f"the study is not valid YAML ({where}{exc.problem})") from None
    except yaml.YAMLError as exc:
        raise _bad(f"the study is not valid YAML ({exc})") from None
    if not isinstance(study, Mapping):
        raise _bad("the study must be a YAML mapping with `design:` and `participants:`")
    known = {"study", "design", "participants", "robots", "questions", "feedback",
             "behaviours", "trials_per_behaviour", "seed", "description"}  # fmt: skip
    extra = sorted(str(k) for k in study if k not in known)
    if extra:
        raise WireError("unknown-field", f"the study has an unknown field `{extra[0]}`")
    name = str(study.get("study", "study"))
    design = study.get("design")
    people = _participants(study.get("participants"))
    if design == "paper-000":
        trials = _plan_000(study, people, name)
    elif design == "paper-001":
        trials = _plan_001(study, people, name)
    else:
        raise _bad("field `design` must be `paper-000` (robots A/B) or `paper-001` (4 × 4)")
    if len(trials) > MAX_TRIALS:
        raise _bad(f"the study has {len(trials)} trials, more than {MAX_TRIALS}")
    return {"study": name, "design": design, "participants": people, "trials": trials}


async def _operator(request: Request) -> Any:
    principal = await who(request)
    if not principal.is_operator:
        raise WireError("forbidden", "only an operator token may plan studies or export logs")
    return principal


async def study_plan(request: Request) -> Response:
    """``POST /v1/studies/plan`` (operator): YAML in, the ordered trials out."""
    await _operator(request)
    body = await request.body()
    if len(body) > MAX_STUDY:
        raise WireError("body-too-large", f"the study is over {MAX_STUDY} bytes")
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError:
        raise _bad("the study must be UTF-8 text") from None
    return JSONResponse(plan_study(text))


# -- export -------------------------------------------------------------------------------------
def parse_label(label: Any) -> dict[str, str]:
    """``participant=P01;trial=2`` -> ``{"participant": "P01", "trial": "2"}``."""
    out: dict[str, str] = {}
    if not isinstance(label, str):
        return out
    for part in label.split(";"):
        key, sep, value = part.partition("=")
        if sep and key.strip():
            out[key.strip()] = value.strip()
    return out


def _annotation_rows(records: list[dict[str, Any]], policy: str | None) -> list[dict[str, Any]]:
    rows = []
    for record in records:
        if record.get("element") != "ROBOT RESPONSE":
            continue
        wizard = bool(record.get("wizard"))
        rows.append(
            {
                "session": record.get("session"),
                "component": record.get("component"),
                "set": {"combined": "TI", "dbc": "DI"}.get(policy or "", ""),
                "cr": "",
                "er": "",
                "true_touch": (record.get("touch") or "") if wizard else "",
                "true_answer": (record.get("answer") or "") if wizard else "",
                "note": "wizard" if wizard else "",
            }
        )
    return rows


def _csv(rows: list[dict[str, Any]], fields: list[str]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fields, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


README = """Exported by the empathy_rules experimenter console.

interactions.jsonl  every conversation session's interaction log (paper 000 §4.2)
annotations.csv     one row per component: fill cr (0/1) and er (0/1/2) from your video;
                    true_touch / true_answer are filled for Wizard-of-Oz components
trials.csv          one row per emotion trial: participant, feedback, behaviour, trial, score
emotion-steps.jsonl every emotion step (features, state, level, score)

  empathy-rules metrics interactions interactions.jsonl --annotations annotations.csv
  empathy-rules metrics recognition interactions.jsonl --annotations annotations.csv
  empathy-rules metrics anova trials.csv
"""


async def export_bundle(request: Request) -> bytes:
    """The zip the console's export button downloads."""
    principal = await _operator(request)
    service = request.app.state.sessions
    lines: list[str] = []
    steps: list[str] = []
    annotations: list[dict[str, Any]] = []
    trials: list[dict[str, Any]] = []
    for summary in await service.list(principal):
        session = summary["session"]
        stored = await service.log_lines(principal, session)
        if summary["kind"] == "conversation":
            lines.extend(stored)
            annotations.extend(
                _annotation_rows([json.loads(s) for s in stored], summary.get("policy"))
            )
            continue
        steps.extend(stored)
        emotion = summary.get("emotion") or {}
        label = parse_label(summary.get("label"))
        if emotion.get("step", 0) > 0 and emotion.get("behaviour"):
            trials.append(
                {
                    "participant": label.get("participant", session),
                    "feedback": emotion.get("feedback"),
                    "behaviour": emotion.get("behaviour"),
                    "trial": label.get("trial", "1"),
                    "score": emotion.get("score", 0),
                }
            )
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as bundle:
        bundle.writestr("README.txt", README)
        bundle.writestr("interactions.jsonl", "".join(line + "\n" for line in lines))
        bundle.writestr(
            "annotations.csv",
            _csv(
                annotations,
                ["session", "component", "set", "cr", "er", "true_touch", "true_answer", "note"],
            ),
        )
        bundle.writestr(
            "trials.csv", _csv(trials, ["participant", "feedback", "behaviour", "trial", "score"])
        )
        bundle.writestr("emotion-steps.jsonl", "".join(line + "\n" for line in steps))
    return buffer.getvalue()


async def export(request: Request) -> Response:
    """``GET /v1/export`` (operator): the zip of logs and scores."""
    data = await export_bundle(request)
    return Response(
        data,
        media_type="application/zip",
        headers={"Content-Disposition": 'attachment; filename="empathy-rules-export.zip"'},
    )

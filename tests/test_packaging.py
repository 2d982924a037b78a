"""The built wheel carries the bundled knowledge and works outside the source tree."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

from empathy_rules.language._tables import table_file

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "build",
            "--wheel",
            "--no-isolation",
            "--outdir",
            str(out),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    [built] = out.glob("empathy_rules-*.whl")
    return built


def test_wheel_contains_rules_grammars_and_schemas(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    for folder in ("rules/default/", "schemas/"):
        assert any(n.startswith(f"empathy_rules/_bundled/{folder}") for n in names), folder
    assert "empathy_rules/_bundled/rules/default/ruleset.yaml" in names
    assert "empathy_rules/_bundled/schemas/conditional-questions.schema.json" in names
    assert not any(n.startswith(("rules/", "schemas/", "tests/")) for n in names)
    grammar = (ROOT / "grammars" / "en.lark").read_text(encoding="utf-8")
    assert f"empathy_rules/language/_tables/{table_file(grammar).name}" in names  # shipped


@pytest.mark.slow
def test_installed_wheel_checks_the_default_from_elsewhere(wheel: Path, tmp_path: Path) -> None:
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=True, clear=True).create(env_dir)
    python = env_dir / "bin" / "python"
    subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", str(wheel)],
        check=True,
        capture_output=True,
        timeout=600,
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    done = subprocess.run(
        [str(env_dir / "bin" / "empathy-rules"), "check", "--format", "json"],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert json.loads(done.stdout)["valid"] is True
    where = subprocess.run(
        [
            str(python),
            "-c",
            "import empathy_rules.knowledge.resources as r; print(r.bundled_root())",
        ],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    assert "site-packages" in where.stdout and str(ROOT) not in where.stdout

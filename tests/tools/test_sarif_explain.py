"""`--diagnostics sarif` checked against the SARIF 2.1.0 standard's required structure, and
`aerolangc --explain CODE`."""

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from aerolang.diagnostic_codes import CODES

ROOT = Path(__file__).resolve().parents[2]
DIAG = ROOT / "tests" / "core" / "diagnostics"

# The properties SARIF 2.1.0 (OASIS standard, sections 3.13-3.30) requires of a log, a run, its
# tool, each rule (reportingDescriptor), each result and its locations: no PyPI package ships the
# schema itself, so what code scanning relies on is written out here.
_MESSAGE = {"type": "object", "required": ["text"], "properties": {"text": {"type": "string"}}}
_REGION = {
    "type": "object",
    "required": ["startLine", "startColumn", "endLine", "endColumn"],
    "properties": {
        k: {"type": "integer", "minimum": 1}
        for k in ("startLine", "startColumn", "endLine", "endColumn")
    },
}
_PHYSICAL = {
    "type": "object",
    "required": ["artifactLocation", "region"],
    "properties": {
        "artifactLocation": {
            "type": "object",
            "required": ["uri"],
            "properties": {"uri": {"type": "string", "format": "uri-reference"}},
        },
        "region": _REGION,
    },
}
SARIF_2_1_0 = {
    "type": "object",
    "required": ["version", "runs"],
    "properties": {
        "$schema": {"type": "string"},
        "version": {"const": "2.1.0"},
        "runs": {
            "type": "array",
            "minItems": 1,
            "items": {
                "type": "object",
                "required": ["tool", "results"],
                "properties": {
                    "tool": {
                        "type": "object",
                        "required": ["driver"],
                        "properties": {
                            "driver": {
                                "type": "object",
                                "required": ["name", "rules"],
                                "properties": {
                                    "name": {"type": "string"},
                                    "rules": {
                                        "type": "array",
                                        "items": {
                                            "type": "object",
                                            "required": [
                                                "id",
                                                "shortDescription",
                                                "help",
                                                "defaultConfiguration",
                                            ],
                                            "properties": {
                                                "id": {"type": "string"},
                                                "shortDescription": _MESSAGE,
                                                "fullDescription": _MESSAGE,
                                                "help": _MESSAGE,
                                                "defaultConfiguration": {
                                                    "type": "object",
                                                    "properties": {
                                                        "level": {
                                                            "enum": [
                                                                "none",
                                                                "note",
                                                                "warning",
                                                                "error",
                                                            ]
                                                        }
                                                    },
                                                },
                                            },
                                        },
                                    },
                                },
                            }
                        },
                    },
                    "columnKind": {"enum": ["utf16CodeUnits", "unicodeCodePoints"]},
                    "results": {
                        "type": "array",
                        "items": {
                            "type": "object",
                            "required": ["ruleId", "level", "message", "locations"],
                            "properties": {
                                "ruleId": {"type": "string"},
                                "ruleIndex": {"type": "integer", "minimum": 0},
                                "level": {"enum": ["none", "note", "warning", "error"]},
                                "message": _MESSAGE,
                                "locations": {
                                    "type": "array",
                                    "minItems": 1,
                                    "items": {
                                        "type": "object",
                                        "required": ["physicalLocation"],
                                        "properties": {"physicalLocation": _PHYSICAL},
                                    },
                                },
                                "relatedLocations": {
                                    "type": "array",
                                    "items": {
                                        "type": "object",
                                        "required": ["physicalLocation"],
                                        "properties": {
                                            "physicalLocation": _PHYSICAL,
                                            "message": _MESSAGE,
                                        },
                                    },
                                },
                            },
                        },
                    },
                },
            },
        },
    },
}


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "aerolang.cli", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )


@pytest.mark.parametrize(
    "program",
    sorted(DIAG.glob("E01*.aero"))[:4] + [ROOT / "examples" / "pitch.aero"],
    ids=lambda p: p.name,
)
def test_sarif_is_valid_2_1_0(program: Path):
    r = run("check", str(program.relative_to(ROOT)), "--diagnostics", "sarif")
    log = json.loads(r.stdout)
    jsonschema.validate(log, SARIF_2_1_0, format_checker=jsonschema.FormatChecker())
    (sarif_run,) = log["runs"]
    rules = sarif_run["tool"]["driver"]["rules"]
    assert sarif_run["tool"]["driver"]["name"] == "aerolangc"
    assert {r["id"] for r in rules} == set(CODES)
    for result in sarif_run["results"]:
        assert rules[result["ruleIndex"]]["id"] == result["ruleId"]
    assert (r.returncode == 0) == (not sarif_run["results"])


def test_sarif_result_points_at_the_mistake():
    r = run("check", "tests/core/diagnostics/E0102.aero", "--diagnostics", "sarif")
    assert r.returncode == 1
    (result,) = json.loads(r.stdout)["runs"][0]["results"]
    assert result["ruleId"] == "E0102" and result["level"] == "error"
    location = result["locations"][0]["physicalLocation"]
    assert location["artifactLocation"]["uri"] == "tests/core/diagnostics/E0102.aero"
    assert location["region"] == {"startLine": 7, "startColumn": 11, "endLine": 7, "endColumn": 18}
    assert "help: convert: impulse TO N*s" in result["message"]["text"]
    assert {
        loc["physicalLocation"]["region"]["startLine"] for loc in result["relatedLocations"]
    } == {4, 5}


def test_explain_shows_the_documented_example_and_fix():
    r = run("--explain", "E0102")
    assert r.returncode == 0
    assert r.stdout.startswith("E0102 (error, since v1): same dimension, different scale")
    assert "amd = impulse" in r.stdout and "Fix." in r.stdout


def test_explain_unknown_code_exits_2():
    r = run("--explain", "E9999")
    assert r.returncode == 2 and "no diagnostic code 'E9999'" in r.stderr

"""`--diagnostics sarif`: the diagnostics as a SARIF 2.1.0 log (OASIS Static Analysis Results
Interchange Format), so that GitHub code scanning and other CI tools annotate the lines.

One run of the tool driver `aerolangc`, whose rules are every registered diagnostic code
(aerolang.diagnostic_codes) with its meaning and the help of docs/language.md; one result per
diagnostic with its rule, level, message (notes and help lines appended), region, and the notes
that point somewhere as related locations. Columns count Unicode code points, as the compiler's
do (`columnKind`).
"""

import json
from pathlib import PurePath
from urllib.parse import quote

from aerolang import __version__
from aerolang.diagnostic_codes import CODES
from aerolang.diagnostics import Diagnostic
from aerolang.source import SourceFile, Span

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"


def artifact_uri(path: str) -> str:
    """A relative path stays relative (code scanning resolves it against the checkout); an
    absolute one becomes a file: URI. Either is percent-encoded."""
    pure = PurePath(path)
    if pure.is_absolute():
        return "file://" + quote(pure.as_posix())
    return quote(pure.as_posix())


def _region(span: Span) -> dict:
    return {
        "startLine": span.line,
        "startColumn": span.col,
        "endLine": span.end_line,
        "endColumn": max(span.end_col, span.col + 1)
        if span.end_line == span.line
        else span.end_col,
    }


def _level(severity: str) -> str:
    return "error" if severity == "error" else "warning"


def rules() -> list[dict]:
    out = []
    for code in sorted(CODES):
        c = CODES[code]
        text = c.meaning
        if c.status == "planned":
            text += f" (not reported yet: {c.feature})"
        out.append(
            {
                "id": code,
                "name": code,
                "shortDescription": {"text": c.meaning},
                "fullDescription": {"text": text},
                "help": {
                    "text": f"{code}: {c.meaning}. `aerolangc --explain {code}` shows an example "
                    "and the fix.",
                    "markdown": f"**{code}**: {c.meaning}.\n\n`aerolangc --explain {code}` shows "
                    "an example and the fix.",
                },
                "defaultConfiguration": {"level": _level(c.severity)},
                "properties": {"since": c.since},
            }
        )
    return out


def log(diagnostics: list[Diagnostic], source: SourceFile) -> dict:
    table = rules()
    index = {r["id"]: i for i, r in enumerate(table)}
    uri = artifact_uri(source.path)
    results = []
    for d in diagnostics:
        lines = [d.message] + [f"{n.kind}: {n.message}" for n in d.notes]
        result: dict = {
            "ruleId": d.code,
            "level": _level(d.severity),
            "message": {"text": "\n".join(lines)},
            "locations": [
                {
                    "physicalLocation": {
                        "artifactLocation": {"uri": uri, "index": 0},
                        "region": _region(d.span),
                    }
                }
            ],
        }
        if d.code in index:
            result["ruleIndex"] = index[d.code]
        related = [
            {
                "id": k,
                "message": {"text": n.message},
                "physicalLocation": {
                    "artifactLocation": {"uri": uri, "index": 0},
                    "region": _region(n.span),
                },
            }
            for k, n in enumerate(d.notes)
            if n.span is not None
        ]
        if related:
            result["relatedLocations"] = related
        results.append(result)
    return {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "aerolangc",
                        "version": __version__,
                        "rules": table,
                    }
                },
                "artifacts": [{"location": {"uri": uri}}],
                "columnKind": "unicodeCodePoints",
                "results": results,
            }
        ],
    }


def render_sarif(diagnostics: list[Diagnostic], source: SourceFile) -> str:
    return json.dumps(log(diagnostics, source), indent=2, ensure_ascii=False)

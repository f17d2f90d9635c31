"""The editor grammars on the examples: the TextMate grammar through VS Code's own tokeniser
(vscode-textmate with oniguruma, in Node), and the Pygments lexer found by its entry point."""

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from aerolang.frontend.syntax_errors import KEYWORDS
from pygments.lexers import get_lexer_by_name
from pygments.token import Comment, Keyword, Name, Number, Operator, Token

ROOT = Path(__file__).resolve().parents[2]
TEXTMATE = ROOT / "editors" / "textmate"
EXAMPLES = sorted((ROOT / "examples").glob("*.aero"))
UNIT_IN_BRACKETS = re.compile(r"[0-9]\[([^\]]+)\]")


def _expected_words(text: str) -> set[str]:
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines())
    return set(re.findall(r"\b[A-Z][A-Z0-9]*\b", code)) & KEYWORDS


@pytest.fixture(scope="module")
def textmate_tokens() -> dict[str, list[list[dict]]]:
    if shutil.which("node") is None:
        pytest.skip("Node.js is not installed")
    assert (TEXTMATE / "node_modules" / "vscode-textmate").is_dir(), (
        "vscode-textmate is missing: `make install` runs npm ci in editors/textmate"
    )
    out = subprocess.run(
        ["node", str(TEXTMATE / "tokenize.js"), *map(str, EXAMPLES)],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return {Path(f["file"]).name: f["lines"] for f in json.loads(out.stdout)}


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_textmate_scopes(textmate_tokens, example: Path):
    text = example.read_text(encoding="utf-8")
    tokens = [t for line in textmate_tokens[example.name] for t in line]

    def scopes_of(predicate) -> list[str]:
        return [t["scopes"][-1] for t in tokens if predicate(t["text"])]

    for word in _expected_words(text):
        assert all(
            s.startswith(("keyword.", "storage.type", "constant.language"))
            for s in scopes_of(lambda t, w=word: t == w)
        ), word
    for unit in UNIT_IN_BRACKETS.findall(text):
        assert "entity.name.type.unit.aerolang" in scopes_of(lambda t, u=unit: t == u), unit
    assert all(s == "constant.numeric.aerolang" for s in scopes_of(lambda t: t.isdigit()))
    if "#" in text:
        assert scopes_of(lambda t: t.startswith("#")) and all(
            s.startswith("comment.") for s in scopes_of(lambda t: t.startswith("#"))
        )


def test_textmate_types_carry_their_units(textmate_tokens):
    line = next(
        line
        for line in textmate_tokens["pitch.aero"]
        if any(t["text"] == "rate_cmd" for t in line) and any(t["text"] == "OUTPUT" for t in line)
    )
    scopes = {t["text"]: t["scopes"][-1] for t in line}
    assert scopes["F32"] == "storage.type.aerolang"
    assert scopes["rad/s"] == "entity.name.type.unit.aerolang"


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_pygments_lexer(example: Path):
    text = example.read_text(encoding="utf-8")
    lexer = get_lexer_by_name("aerolang")  # through the package's entry point
    tokens = list(lexer.get_tokens(text))
    assert not [v for t, v in tokens if t in Token.Error]
    assert "".join(v for _, v in tokens) == text + ("" if text.endswith("\n") else "\n")
    for word in _expected_words(text):
        kinds = {t for t, v in tokens if v == word}
        assert kinds and all(t in Keyword or t in Operator.Word for t in kinds), word
    for unit in UNIT_IN_BRACKETS.findall(text):
        assert (Name.Class, unit) in tokens, unit
    assert all(t in Number for t, v in tokens if v.isdigit())
    assert any(t in Comment for t, _ in tokens) == ("#" in text)

"""A Pygments lexer for AeroLang (entry point `aerolang`), so docs and terminals highlight .aero
code: keywords, types with their units, units in brackets and after TO, numbers, comments. The
token classes follow the TextMate grammar in editors/textmate/."""

from typing import ClassVar

from pygments.lexer import RegexLexer, bygroups, words
from pygments.token import (
    Comment,
    Keyword,
    Name,
    Number,
    Operator,
    Punctuation,
    Text,
    Whitespace,
)

_UNIT_ATOM = r"[A-Za-z_\u00b5\u03bc\u2126\u03a9\u00b0][A-Za-z0-9_.]*|[0-9]+|[*/^]"
_UNIT = rf"(?:{_UNIT_ATOM}|\((?:{_UNIT_ATOM})+\))+"

_DECLARATIONS = (
    "MODULE UNIT CONST COMPONENT INSTANCE PARAM INPUT OUTPUT STATE PROC LOOP PERIOD LET "
    "IMPORT ENUM TABLE FRAME"
).split()
_CONTROL = "IF ELIF ELSE FOR IN WHILE RETURN BREAK END".split()
_CONTRACTS = "REQUIRE ENSURE INVARIANT ASSERT OLD RESULT".split()
_TYPES = "F32 F64 I32 BOOL POOL LIST V3 ROT".split()
_FUNCTIONS = (
    "sin cos tan asin acos atan atan2 exp log sqrt abs floor min max clamp hypot is_nan "
    "is_finite len dot cross norm normalize rotate compose inverse to_euler from_euler "
    "from_quat vec"
).split()


class AeroLangLexer(RegexLexer):
    name = "AeroLang"
    aliases: ClassVar[list[str]] = ["aerolang", "aero"]
    filenames: ClassVar[list[str]] = ["*.aero"]
    mimetypes: ClassVar[list[str]] = ["text/x-aerolang"]

    tokens: ClassVar[dict] = {
        "root": [
            (r"[ \t\r\f]+", Whitespace),
            (r"\n", Whitespace),
            (r"#.*?$", Comment.Single),
            (r"@[A-Za-z_][A-Za-z0-9_]*", Name.Decorator),
            (rf"\b(F32|F64)(@)({_UNIT})", bygroups(Keyword.Type, Punctuation, Name.Class)),
            (rf"\b(TO)(\s+)({_UNIT})", bygroups(Operator.Word, Whitespace, Name.Class)),
            (
                r"\b([0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)(\[)([^\]\n]*)(\])",
                bygroups(Number.Float, Punctuation, Name.Class, Punctuation),
            ),
            (r"\b[0-9]+\.[0-9]+(?:[eE][+-]?[0-9]+)?\b|\b[0-9]+[eE][+-]?[0-9]+\b", Number.Float),
            (r"\b[0-9]+\b", Number.Integer),
            (words(_DECLARATIONS, suffix=r"\b"), Keyword.Declaration),
            (words(_CONTROL, suffix=r"\b"), Keyword),
            (words(_CONTRACTS, suffix=r"\b"), Keyword.Pseudo),
            (words(("TO", "AND", "OR", "NOT"), suffix=r"\b"), Operator.Word),
            (words(("TRUE", "FALSE"), suffix=r"\b"), Keyword.Constant),
            (words(_TYPES, suffix=r"\b"), Keyword.Type),
            (words(_FUNCTIONS, suffix=r"\b(?=\s*\()"), Name.Builtin),
            (r"->|\.\.|<=|>=|==|!=|[-+*/%^<>=]", Operator),
            (r"[()\[\],:.]", Punctuation),
            (r"[A-Za-z_][A-Za-z0-9_]*", Name),
            (r".", Text),
        ]
    }

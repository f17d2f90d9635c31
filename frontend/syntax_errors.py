"""Turn parse errors into E0001 messages in an engineer's words, not grammar-rule names."""

import unicodedata

from aerolang.frontend.lalr import UnexpectedToken
from aerolang.frontend.lexing import BadCharacter, Token
from aerolang.frontend.tables import Tables

from aerolang.source import Span

KEYWORDS = frozenset(
    [
        "MODULE",
        "UNIT",
        "CONST",
        "COMPONENT",
        "INSTANCE",
        "PARAM",
        "INPUT",
        "OUTPUT",
        "STATE",
        "PROC",
        "LOOP",
        "PERIOD",
        "LET",
        "IF",
        "ELIF",
        "ELSE",
        "FOR",
        "IN",
        "WHILE",
        "RETURN",
        "END",
        "TO",
        "AND",
        "OR",
        "NOT",
        "TRUE",
        "FALSE",
        "F32",
        "F64",
        "I32",
        "BOOL",
        "POOL",
        "LIST",
        "REQUIRE",
        "ENSURE",
        "INVARIANT",
        "ASSERT",
        "OLD",
        "RESULT",
    ]
)
# Identifiers in v1, reserved since v2 (docs/language.md, "Language v2"): a v1 program that used one as
# a name is told why it no longer compiles.
V2_KEYWORDS = frozenset(["OLD", "RESULT", "IMPORT", "ENUM", "TABLE", "BREAK", "FRAME", "V3", "ROT"])
KEYWORDS = KEYWORDS | V2_KEYWORDS


def keyword_as_name_message(word: str) -> str:
    if word in V2_KEYWORDS:
        return f"'{word}' is a keyword since v2 and cannot be used as a name"
    return f"'{word}' is a reserved keyword and cannot be used as a name"


_NAMED = {
    "NAME": "a name",
    "NUMBER": "a number",
    "SIGNED_INT": "an integer",
    "_NL": "the end of the line",
    "$END": "the end of the file",
    "CMP_OP": "a comparison",
    "LT": "'<'",
    "GT": "'>'",
    "ADD_OP": "'+' or '-'",
    "MUL_OP": "'*', '/' or '%'",
    "SCALAR_KIND": "a type (F32, F64, I32 or BOOL)",
    "ANNOTATION": "an annotation such as @EMBEDDED",
}
_EXPRESSION_STARTS = {"NAME", "NUMBER", "LPAR"}
_UNIT_STARTS = {"NAME", "NUMBER", "LPAR"}
_STATEMENT_STARTS = {"NAME", "LET", "IF", "FOR", "WHILE", "RETURN", "BREAK"}
_MEMBER_STARTS = {"PARAM", "INPUT", "OUTPUT", "STATE", "INSTANCE", "PROC", "LOOP"}
# Contract clauses may start a member or a statement; a statement or member says it all.
_CLAUSE_STARTS = {"REQUIRE", "ENSURE", "INVARIANT", "ASSERT"}
_OPERATORS = {
    "MUL_OP",
    "ADD_OP",
    "CMP_OP",
    "LT",
    "GT",
    "AND",
    "OR",
    "TO",
    "CIRCUMFLEX",
    "STAR",
    "SLASH",
}


def describe_terminal(tables: Tables, name: str) -> str:
    if name in _NAMED:
        return _NAMED[name]
    terminal = tables.terminals.get(name)
    if terminal is None:
        return name.lower()
    return f"'{terminal.pattern.value}'" if terminal.pattern.type == "str" else name.lower()


def _describe_found(tok: Token) -> str:
    if tok.type == "_NL":
        return "end of line"
    if tok.type == "$END":
        return "end of file"
    if tok.type == "NUMBER":
        return f"number '{tok.value}'"
    if tok.type == "NAME":
        return f"name '{tok.value}'"
    return f"'{tok.value}'"


def _expected_phrase(tables: Tables, expected: set[str], previous: Token | None) -> str:
    prev = previous.value if previous is not None else None
    if prev in ("@", "TO") and _UNIT_STARTS <= expected:
        return f"a unit after '{prev}' (such as m/s or N*m)"
    if prev == "^" and ("SIGNED_INT" in expected or "NUMBER" in expected):
        return "an exponent after '^' (an integer or a parenthesised rational such as (1/2))"
    if prev == ":" and "SCALAR_KIND" in expected:
        return "a type after ':' (such as F32@m/s, I32, BOOL or POOL<F32, 8>)"
    words = []
    if _MEMBER_STARTS <= expected or _STATEMENT_STARTS <= expected:
        expected = expected - _CLAUSE_STARTS
    if _MEMBER_STARTS <= expected:
        words.append("a member (PARAM, INPUT, OUTPUT, STATE, INSTANCE, PROC or LOOP)")
        expected = expected - _MEMBER_STARTS
    if _STATEMENT_STARTS <= expected:
        words.append("a statement")
        expected = expected - _STATEMENT_STARTS
    if _EXPRESSION_STARTS <= expected and ("NOT" in expected or "MINUS" in expected):
        words.append("an expression")
        expected = (
            expected
            - _EXPRESSION_STARTS
            - {"NOT", "MINUS", "TRUE", "FALSE", "PERIOD", "SCALAR_KIND"}
        )
    if len(expected & _OPERATORS) >= 3:  # an expression could go on
        words.append("an operator")
        expected = expected - _OPERATORS
    ends = [describe_terminal(tables, e) for e in ("_NL", "$END") if e in expected]
    words.extend(sorted(describe_terminal(tables, e) for e in expected - {"_NL", "$END"}))
    if len(words) + len(ends) > 6:
        words = words[: 6 - len(ends)] + ["..."]
    words += ends  # where the line or the file may end, say so: it is often the fix
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


_V2_RENAME = "rename it: it was a name in v1, and is a keyword in v2"
# Tokens that follow a name but never a statement keyword such as BREAK
_AFTER_A_NAME = {"EQUAL", "DOT", "LSQB", "LPAR", "COLON", "ADD_OP", "MUL_OP", "CMP_OP", "LT", "GT"}

_MISPLACED_KEYWORD_HELP = {
    "ELIF": "ELIF continues an IF block: IF a ... ELIF b ... ELSE ... END",
    "ELSE": "ELSE continues an IF block: IF a ... ELSE ... END",
    "IN": "IN belongs to FOR: FOR i IN 0..8",
}


def bad_character_message(err: BadCharacter) -> tuple[str, Span, str | None]:
    """(message, span, optional help) for a character no token starts with. Beyond ASCII the
    code point and its Unicode name are shown: a look-alike (Cyrillic а for Latin a, the ohm
    sign for omega) is otherwise invisible in the message."""
    char = err.char
    shown = repr(char)
    if not char.isascii() or not char.isprintable():
        shown += f" (U+{ord(char):04X} {unicodedata.name(char, 'unnamed character')})"
    return f"unexpected character {shown}", err.span, _character_help(char)


def unexpected_token_message(tables: Tables, err: UnexpectedToken) -> tuple[str, Span, str | None]:
    """(message, span, optional help) for a token the grammar does not allow where it stands."""
    tok, expected, previous = err.token, err.expected, err.previous
    if previous is not None and previous.type == "NAME" and previous.value in KEYWORDS:
        # A keyword where the grammar has no use for it is read as a name, and the parser stumbles
        # only on the token after it: the keyword is the mistake.
        if previous.value in V2_KEYWORDS:
            return keyword_as_name_message(previous.value), previous.span, _V2_RENAME
        return (
            f"'{previous.value}' cannot stand here",
            previous.span,
            _MISPLACED_KEYWORD_HELP.get(
                previous.value, f"'{previous.value}' is a reserved keyword"
            ),
        )
    if previous is not None and previous.type in V2_KEYWORDS and tok.type in _AFTER_A_NAME:
        # `BREAK = 1`, `ENUM.x`: a v1 name that is a v2 keyword, read as the keyword
        return keyword_as_name_message(previous.value), previous.span, _V2_RENAME
    if (
        previous is not None
        and previous.type == "NAME"
        and previous.value.upper() in KEYWORDS
        and previous.value != previous.value.upper()
        and tok.type in ("NAME", "NUMBER", "LPAR")
    ):
        # `let x = 1`, `if y > 0`: a lower-case keyword is read as a name, and the parser stumbles
        # on the token after it
        return (
            f"unexpected {_describe_found(tok)} after the name '{previous.value}'",
            previous.span,
            f"keywords are upper case: did you mean '{previous.value.upper()}'?",
        )
    message = f"unexpected {_describe_found(tok)}; expected {_expected_phrase(tables, expected, previous)}"
    help_text = None
    if tok.type != "NAME" and tok.value in KEYWORDS and "NAME" in expected:
        help_text = f"'{tok.value}' is a reserved keyword and cannot be used as a name"
    elif tok.type == "NAME" and tok.value.upper() in KEYWORDS and tok.value != tok.value.upper():
        help_text = f"keywords are upper case: did you mean '{tok.value.upper()}'?"
    elif tok.value in ("|", "&"):  # `|` separates enumerators only (ENUM Mode = A | B)
        help_text = "use AND / OR"
    elif tok.type == "$END" and "END" in expected:
        help_text = "a block is missing its END"
    elif tok.type in _STATEMENT_STARTS - {"NAME"} and _MEMBER_STARTS <= expected:
        help_text = "statements belong in a LOOP or a PROC"
    return message, tok.span, help_text


def _character_help(char: str) -> str | None:
    if char == "°":
        return "write degrees as the unit deg, e.g. 90[deg]"
    if char in "\"'":
        return "AeroLang has no strings"
    if char == ";":
        return "statements end at the end of the line; no ';' is needed"
    if char in "{}":
        return "blocks end with END, not braces"
    if char == "&" or char == "|":
        return "use AND / OR"
    letter = _look_alike(char)
    if letter is not None:
        return f"this looks like the ASCII letter '{letter}' but is not one; names are ASCII"
    return None


def _look_alike(char: str) -> str | None:
    """The ASCII letter a non-ASCII letter is drawn like, judged by its Unicode name (CYRILLIC
    SMALL LETTER A, FULLWIDTH LATIN CAPITAL LETTER X)."""
    if char.isascii():
        return None
    words = unicodedata.name(char, "").split()
    if len(words) < 3 or words[-2] != "LETTER" or len(words[-1]) != 1:
        return None
    return words[-1].lower() if "SMALL" in words else words[-1]

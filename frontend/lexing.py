"""Text -> tokens, one at a time, in the lexical context of the parser's current state.

The scanners come from the grammar (frontend/tables.py). On top of them, newlines inside brackets
are not statement ends: brackets are `( )`, `[ ]` and the `< >` of types (`POOL<...>`,
`LIST<...>`, a PROC's `<u, v>`); a `<` elsewhere is a comparison. Runs of newlines are merged,
leading ones dropped and a final one supplied, so the grammar sees exactly one _NL after each
statement.
"""

from aerolang.frontend.tables import Tables

from aerolang.source import Span

# Deeper nesting is refused with E0002 before anything recursive runs.
MAX_NESTING = 256

_CLOSER = {"(": ")", "[": "]", "<": ">"}
_BRACKETS = frozenset("()[]<>")


class Token:
    """A token and where it stands; its Span is made only when asked for (most tokens are
    keywords and punctuation that no AST node keeps)."""

    __slots__ = ("col", "end_col", "end_line", "line", "type", "value")

    def __init__(self, type_: str, value: str, line: int, col: int, end_line: int, end_col: int):
        self.type, self.value = type_, value
        self.line, self.col, self.end_line, self.end_col = line, col, end_line, end_col

    @property
    def span(self) -> Span:
        return Span(self.line, self.col, self.end_line, self.end_col)

    def borrow(self, type_: str, value: str) -> "Token":
        """A token the lexer supplies (the final newline, the end of the file) at this one's place."""
        return Token(type_, value, self.line, self.col, self.end_line, self.end_col)

    def __repr__(self) -> str:
        return f"Token({self.type!r}, {self.value!r})"


class NestingTooDeep(Exception):
    def __init__(self, span: Span):
        super().__init__("nesting too deep")
        self.span = span


class BadCharacter(Exception):
    """No terminal of the grammar starts here."""

    def __init__(self, char: str, span: Span):
        super().__init__(char)
        self.char, self.span = char, span


class MisplacedToken(Exception):
    """A token of the grammar that the parser's state does not accept (the parser reports it with
    what that state expects)."""

    def __init__(self, token: Token):
        super().__init__(token.value)
        self.token = token


class Lexer:
    """Tokens of one text, each read with the scanner of the state the parser is in."""

    def __init__(self, text: str, tables: Tables):
        self.text, self.tables = text, tables
        self.pos, self.line, self.line_start = 0, 1, 0
        self.closers: list[str] = []
        self.previous: Token | None = None  # the last significant token
        self.before_previous: Token | None = None  # and the one before it
        self.last_was_newline = True  # also drops newlines before the first token
        self.last: Token | None = None  # the last token handed out, for the end-of-file token

    def next_token(self, state: int) -> Token:
        """The next token the parser should see in `state`, and `$END` at the end."""
        text, tables = self.text, self.tables
        scanner = tables.state_scanners[state] or tables.scanner(state)
        while True:
            pos = self.pos
            found = scanner.match(text, pos)
            if found is None:
                self.pos = pos = tables.after_blanks(text, pos)
                if pos < len(text):
                    self._unacceptable()
                tok = self.last = self._end()
                return tok
            kind = found.lastgroup
            assert kind is not None  # every alternative of a scanner is a named group
            start, end = found.span(kind)
            line, col = self.line, start - self.line_start + 1
            if kind in tables.multiline and (newlines := text.count("\n", start, end)):
                self.line += newlines
                self.line_start = text.rindex("\n", start, end) + 1
            self.pos = end
            if kind in tables.ignore:
                continue
            value = found.group(kind)
            words = scanner.keywords.get(kind)
            if words is not None:
                kind = words.get(value, kind)
            tok = Token(kind, value, line, col, self.line, end - self.line_start + 1)
            if kind == "_NL":
                if self.closers or self.last_was_newline:
                    continue
                self.last_was_newline = True
            else:
                if value in _BRACKETS and kind not in ("NAME", "NUMBER"):
                    self._track_bracket(tok)
                self.last_was_newline = False
                self.before_previous, self.previous = self.previous, tok
            self.last = tok
            return tok

    def _unacceptable(self):
        """Nothing this state accepts starts here: a token of the grammar in the wrong place, or a
        character no terminal begins with."""
        found = self.tables.root_scanner.match(self.text, self.pos)
        col = self.pos - self.line_start + 1
        if found is None:
            raise BadCharacter(self.text[self.pos], Span(self.line, col, self.line, col + 1))
        kind = found.lastgroup
        value = found.group(kind)
        words = self.tables.root_scanner.keywords.get(kind, {})
        raise MisplacedToken(
            Token(words.get(value, kind), value, self.line, col, self.line, col + len(value))
        )

    def _end(self) -> Token:
        if (
            self.previous is not None and not self.last_was_newline
        ):  # once: it sets last_was_newline
            self.last_was_newline = True
            return self.previous.borrow("_NL", "\n")
        return (
            self.last.borrow("$END", "") if self.last is not None else Token("$END", "", 1, 1, 1, 1)
        )

    def _track_bracket(self, tok: Token) -> None:
        closers, value = self.closers, tok.value
        if value in ("(", "[") or (value == "<" and self._opens_type_bracket()):
            closers.append(_CLOSER[value])
            if len(closers) > MAX_NESTING:
                raise NestingTooDeep(tok.span)
        elif closers and value == closers[-1]:
            closers.pop()

    def _opens_type_bracket(self) -> bool:
        last, before = self.previous, self.before_previous
        if last is None:
            return False
        if last.type != "NAME" and last.value in ("POOL", "LIST"):
            return True
        return before is not None and last.type == "NAME" and before.value == "PROC"

"""Source text and spans: every AST node, IR value and diagnostic points back into the file."""

from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class Span:
    """A half-open region of one source file, with 1-based line/column of both ends."""

    line: int
    col: int
    end_line: int
    end_col: int


@dataclass(frozen=True, slots=True)
class SourceFile:
    path: str
    text: str
    lines: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        # Lines end at "\n" only, as the lexer counts them (splitlines would also split at a form
        # feed, which is blank space); a "\r" before it stays on the line.
        object.__setattr__(self, "lines", tuple(self.text.split("\n")))

    def line_text(self, line: int) -> str:
        return self.lines[line - 1].removesuffix("\r") if 0 < line <= len(self.lines) else ""

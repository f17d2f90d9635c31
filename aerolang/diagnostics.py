"""Diagnostics: a coded message at a span, with notes and help lines, rendered for people or JSON."""

import json
from dataclasses import dataclass, field

from aerolang.source import SourceFile, Span


@dataclass(frozen=True, slots=True)
class Note:
    """A secondary line: `= note: ...` (optionally pointing at a declaration) or `= help: ...`."""

    kind: str  # "note" or "help"
    message: str
    span: Span | None = None


@dataclass(frozen=True, slots=True)
class Diagnostic:
    code: str
    message: str
    span: Span
    notes: tuple[Note, ...] = ()
    severity: str = "error"


def note(message: str, span: Span | None = None) -> Note:
    return Note("note", message, span)


def help_(message: str) -> Note:
    return Note("help", message)


@dataclass(slots=True)
class Diagnostics:
    """Collects every diagnostic of a compilation; passes report here and carry on."""

    items: list[Diagnostic] = field(default_factory=list)

    def error(self, code: str, message: str, span: Span, *notes: Note) -> None:
        self.items.append(Diagnostic(code, message, span, tuple(notes)))

    def warning(self, code: str, message: str, span: Span, *notes: Note) -> None:
        self.items.append(Diagnostic(code, message, span, tuple(notes), "warning"))

    @property
    def has_errors(self) -> bool:
        return any(d.severity == "error" for d in self.items)

    def sorted(self) -> list[Diagnostic]:
        return sorted(self.items, key=lambda d: (d.span.line, d.span.col, d.code))


def render_text(diag: Diagnostic, source: SourceFile) -> str:
    """rustc-style: header, the source line with a caret underline, then note/help lines."""
    s = diag.span
    path = visible(source.path)
    out = [f"{path}:{s.line}:{s.col}: {diag.severity}[{diag.code}]: {_shortened(diag.message)}"]
    out.extend(_excerpt(source, s))
    for n in diag.notes:
        where = f" (at {path}:{n.span.line}:{n.span.col})" if n.span else ""
        out.append(f"  = {n.kind}: {_shortened(n.message)}{where}")
    return "\n".join(out)


def visible(text: str) -> str:
    """Text for a terminal: every character that is not printable (ESC, BEL and the other
    controls, line breaks of every kind, bidirectional overrides, a file name's undecodable
    bytes) spelled as a Python escape, so a message or a file name from the source can neither
    drive the terminal nor hide what it says."""
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else ascii(ch)[1:-1] for ch in text)


MAX_MESSAGE_WIDTH = 300


def _shortened(message: str) -> str:
    """A message quoting a huge name or expression keeps its start and end (JSON keeps it whole);
    either way it is made `visible`."""
    message = visible(message)
    if len(message) <= MAX_MESSAGE_WIDTH:
        return message
    return f"{message[: MAX_MESSAGE_WIDTH - 80]} ... {message[-60:]}"


# A longer source line is shown as a window around the span, so a diagnostic in a machine-written
# file stays readable.
MAX_EXCERPT_WIDTH = 160
_CONTEXT = 40
# A control character in the excerpt is shown as its Unicode picture (a CR as U+240D), one column
# wide like the character it stands for, so the terminal is not moved and the carets stay aligned.
_VISIBLE_CONTROLS = {c: 0x2400 + c for c in range(0x20)} | {0x7F: 0x2421}


def _excerpt(source: SourceFile, s: Span) -> list[str]:
    if s.line > len(source.lines):
        return []
    text = source.line_text(s.line).expandtabs(1).translate(_VISIBLE_CONTROLS)
    if not text.isprintable():  # a format character (a bidirectional override) or a separator
        text = "".join(ch if ch.isprintable() else "\ufffd" for ch in text)
    gutter = str(s.line)
    pad = " " * len(gutter)
    start, end = s.col - 1, (s.end_col - 1 if s.end_line == s.line else len(text))
    first = 0
    if len(text) > MAX_EXCERPT_WIDTH:
        first = max(0, start - _CONTEXT)
        last = min(len(text), max(end, start + 1) + _CONTEXT, first + MAX_EXCERPT_WIDTH)
        text = ("..." if first else "") + text[first:last] + ("..." if last < len(text) else "")
        first -= 3 if first else 0
        end = min(end, last)
    width = max(1, end - start)
    return [f"{pad} |", f"{gutter} | {text}", f"{pad} | {' ' * (start - first)}{'^' * width}"]


def render_json(diags: list[Diagnostic], source: SourceFile) -> str:
    return json.dumps(
        [
            {
                "file": source.path,
                "line": d.span.line,
                "col": d.span.col,
                "end": {"line": d.span.end_line, "col": d.span.end_col},
                "severity": d.severity,
                "code": d.code,
                "message": d.message,
                "notes": [
                    {"kind": n.kind, "message": n.message}
                    | ({"line": n.span.line, "col": n.span.col} if n.span else {})
                    for n in d.notes
                ],
            }
            for d in diags
        ],
        indent=2,
        ensure_ascii=False,
    )

"""Bytes -> AST, or a coded diagnostic (E0001 syntax, E0002 encoding or nesting)."""

from aerolang.frontend import ast
from aerolang.frontend.build_ast import AstBuilder, SyntaxProblem
from aerolang.frontend.lalr import TooDeep, UnexpectedToken
from aerolang.frontend.lalr import parse as run_parser
from aerolang.frontend.lexing import MAX_NESTING, BadCharacter, NestingTooDeep
from aerolang.frontend.syntax_errors import bad_character_message, unexpected_token_message
from aerolang.frontend.tables import tables

from aerolang.diagnostics import Diagnostics, help_
from aerolang.source import SourceFile, Span

# Rules nested deeper than this are refused before the recursive passes see them; bracket nesting
# is capped earlier, in the lexer, at MAX_NESTING.
MAX_TREE_DEPTH = 8 * MAX_NESTING


def decode(data: bytes, path: str, diags: Diagnostics) -> SourceFile:
    """The text of the file; bytes that are not UTF-8 give E0002 (and the text up to them)."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        col = err.start - (data.rfind(b"\n", 0, err.start) + 1) + 1
        diags.error(
            "E0002",
            f"the file is not valid UTF-8 text (byte 0x{data[err.start]:02x} at offset {err.start})",
            Span(line, col, line, col + 1),
            help_("save the file as UTF-8"),
        )
        return SourceFile(path, data.decode("utf-8", "replace"))
    # A line ends at LF, CR LF or a lone CR (as editors show it): one spelling, LF, from here on,
    # so a CR can never end a line for one reader of the text (Python, a terminal) but not for
    # the lexer (issue 12).
    text = text.removeprefix("\ufeff").replace("\r\n", "\n").replace("\r", "\n")
    return SourceFile(path, text)


def parse(source: SourceFile, diags: Diagnostics) -> ast.Module | None:
    try:
        return run_parser(source.text, tables(), AstBuilder(), MAX_TREE_DEPTH)
    except NestingTooDeep as err:
        diags.error(
            "E0002",
            f"brackets nest more than {MAX_NESTING} levels deep",
            err.span,
            help_("split the expression with LET"),
        )
    except TooDeep as err:
        diags.error(
            "E0002",
            "the program nests too deeply",
            err.span,
            help_(f"expressions and blocks may nest {MAX_NESTING} levels"),
        )
    except (UnexpectedToken, BadCharacter) as err:
        if isinstance(err, BadCharacter):
            message, span, help_text = bad_character_message(err)
        else:
            message, span, help_text = unexpected_token_message(tables(), err)
        diags.error("E0001", message, span, *([help_(help_text)] if help_text else []))
    except SyntaxProblem as err:
        diags.error(
            err.code, err.message, err.span, *([help_(err.help_text)] if err.help_text else [])
        )
    return None

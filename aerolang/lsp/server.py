"""`aerolangc lsp`: a Language Server Protocol server over stdio (pygls).

The compiler does the work (analysis.py); this file translates positions and results to LSP
messages. Diagnostics are published when a document opens and after each change, once the edits
have paused for DEBOUNCE_S, so a fast typist does not queue a check per keystroke. Every handler
answers, whatever the document holds: a failure inside the compiler becomes an empty answer and a
log message, never a dead server.
"""

import asyncio
import logging
from collections.abc import Callable, Sequence
from typing import TypeVar

from lsprotocol import types
from pygls.lsp.server import LanguageServer

from aerolang import __version__
from aerolang.compiler import run_with_deep_stack
from aerolang.lsp.analysis import DocumentAnalysis
from aerolang.source import Span

DEBOUNCE_S = 0.15
SOURCE = "aerolangc"
log = logging.getLogger("aerolang.lsp")
T = TypeVar("T")

_SYMBOL_KINDS = {
    "component": types.SymbolKind.Class,
    "proc": types.SymbolKind.Method,
    "loop": types.SymbolKind.Event,
    "const": types.SymbolKind.Constant,
    "unit": types.SymbolKind.TypeParameter,
    "instance": types.SymbolKind.Object,
    "field:PARAM": types.SymbolKind.Constant,
    "field:INPUT": types.SymbolKind.Field,
    "field:OUTPUT": types.SymbolKind.Field,
    "field:STATE": types.SymbolKind.Variable,
}
_COMPLETION_KINDS = {
    "keyword": types.CompletionItemKind.Keyword,
    "function": types.CompletionItemKind.Function,
    "unit": types.CompletionItemKind.Unit,
    "name": types.CompletionItemKind.Variable,
}


class AeroLangServer(LanguageServer):
    def __init__(self) -> None:
        super().__init__("aerolangc", __version__)
        self.analyses: dict[str, DocumentAnalysis] = {}  # the latest, by URI
        self.parsed: dict[str, DocumentAnalysis] = {}  # the latest that parsed, for broken files
        self.generation: dict[str, int] = {}

    # --- documents ----------------------------------------------------------------------------

    def path_of(self, uri: str) -> str:
        document = self.workspace.get_text_document(uri)
        return document.path or uri

    def analysis(self, uri: str) -> DocumentAnalysis | None:
        """The analysis of the document as it is now (made here if the debounce has not run)."""
        text = self.workspace.get_text_document(uri).source
        current = self.analyses.get(uri)
        if current is None or current.text != text:
            current = self._analyse(uri, text)
        return current

    def for_positions(self, uri: str) -> DocumentAnalysis | None:
        """For hover, definition and symbols: a document that no longer parses is answered from
        its last version that did, so an unfinished line does not blank the editor's outline."""
        current = self.analysis(uri)
        if current is not None and not current.parsed:
            return self.parsed.get(uri, current)
        return current

    def _analyse(self, uri: str, text: str) -> DocumentAnalysis | None:
        try:
            result = DocumentAnalysis(text, self.path_of(uri))
        except Exception:  # a compiler bug must not take the editor's server down with it
            log.exception("analysis of %s failed", uri)
            return None
        self.analyses[uri] = result
        if result.parsed:
            self.parsed[uri] = result
        return result

    def publish(self, uri: str) -> None:
        result = self.analysis(uri)
        lines = result.result.source.lines if result else ()
        diagnostics = [
            self.to_lsp_diagnostic(uri, lines, d) for d in (result.diagnostics if result else [])
        ]
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=uri, diagnostics=diagnostics)
        )

    async def publish_later(self, uri: str) -> None:
        generation = self.generation[uri] = self.generation.get(uri, 0) + 1
        await asyncio.sleep(DEBOUNCE_S)
        if self.generation.get(uri) == generation:
            self.publish(uri)

    def forget(self, uri: str) -> None:
        for table in (self.analyses, self.parsed, self.generation):
            table.pop(uri, None)
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=uri, diagnostics=[])
        )

    # --- positions: the compiler counts code points from 1, the client its own units from 0 -------

    def units(self, text: str) -> int:
        encoding = self.workspace.position_encoding if self.workspace else None
        if encoding == types.PositionEncodingKind.Utf8:
            return len(text.encode("utf-8", "surrogatepass"))
        if encoding == types.PositionEncodingKind.Utf32:
            return len(text)
        return len(text.encode("utf-16-le", "surrogatepass")) // 2

    def to_position(self, lines: Sequence[str], line: int, col: int) -> types.Position:
        text = lines[line - 1] if 0 < line <= len(lines) else ""
        return types.Position(line=max(line - 1, 0), character=self.units(text[: max(col - 1, 0)]))

    def to_range(self, lines: Sequence[str], span: Span) -> types.Range:
        return types.Range(
            start=self.to_position(lines, span.line, span.col),
            end=self.to_position(lines, span.end_line, span.end_col),
        )

    def from_position(self, lines: Sequence[str], position: types.Position) -> tuple[int, int]:
        text = lines[position.line] if position.line < len(lines) else ""
        used = col = 0
        for char in text:
            if used >= position.character:
                break
            used += self.units(char)
            col += 1
        return position.line + 1, col + 1

    def to_lsp_diagnostic(self, uri: str, lines: Sequence[str], d) -> types.Diagnostic:
        related = [
            types.DiagnosticRelatedInformation(
                location=types.Location(uri=uri, range=self.to_range(lines, n.span)),
                message=n.message,
            )
            for n in d.notes
            if n.span is not None
        ]
        extra = [f"{n.kind}: {n.message}" for n in d.notes if n.span is None]
        return types.Diagnostic(
            range=self.to_range(lines, d.span),
            message="\n".join([d.message, *extra]),
            severity=types.DiagnosticSeverity.Error
            if d.severity == "error"
            else types.DiagnosticSeverity.Warning,
            code=d.code,
            source=SOURCE,
            related_information=related or None,
        )


server = AeroLangServer()


def _answer(default: T, fn: Callable[[], T]) -> T:
    try:
        return fn()
    except Exception:
        log.exception("request failed")
        return default


@server.feature(types.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: AeroLangServer, params: types.DidOpenTextDocumentParams) -> None:
    ls.publish(params.text_document.uri)


@server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
async def did_change(ls: AeroLangServer, params: types.DidChangeTextDocumentParams) -> None:
    await ls.publish_later(params.text_document.uri)


@server.feature(types.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: AeroLangServer, params: types.DidSaveTextDocumentParams) -> None:
    ls.publish(params.text_document.uri)


@server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: AeroLangServer, params: types.DidCloseTextDocumentParams) -> None:
    ls.forget(params.text_document.uri)


@server.feature(types.TEXT_DOCUMENT_HOVER)
def hover(ls: AeroLangServer, params: types.HoverParams) -> types.Hover | None:
    def answer() -> types.Hover | None:
        a = ls.for_positions(params.text_document.uri)
        if a is None:
            return None
        lines = a.result.source.lines
        info = a.hover(*ls.from_position(lines, params.position))
        if info is None:
            return None
        return types.Hover(
            contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=info.text),
            range=ls.to_range(lines, info.span),
        )

    return _answer(None, answer)


@server.feature(types.TEXT_DOCUMENT_DEFINITION)
def definition(ls: AeroLangServer, params: types.DefinitionParams) -> types.Location | None:
    def answer() -> types.Location | None:
        a = ls.for_positions(params.text_document.uri)
        if a is None:
            return None
        lines = a.result.source.lines
        span = a.definition(*ls.from_position(lines, params.position))
        if span is None:
            return None
        return types.Location(uri=params.text_document.uri, range=ls.to_range(lines, span))

    return _answer(None, answer)


@server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
def document_symbols(
    ls: AeroLangServer, params: types.DocumentSymbolParams
) -> list[types.DocumentSymbol]:
    def convert(lines, item) -> types.DocumentSymbol:
        return types.DocumentSymbol(
            name=item.name,
            kind=_SYMBOL_KINDS.get(item.kind, types.SymbolKind.Variable),
            detail=item.kind.removeprefix("field:"),
            range=ls.to_range(lines, item.span),
            selection_range=ls.to_range(lines, item.name_span),
            children=[convert(lines, c) for c in item.children] or None,
        )

    def answer() -> list[types.DocumentSymbol]:
        a = ls.for_positions(params.text_document.uri)
        if a is None:
            return []
        lines = a.result.source.lines
        return [convert(lines, item) for item in a.outline()]

    return _answer([], answer)


@server.feature(
    types.TEXT_DOCUMENT_COMPLETION,
    types.CompletionOptions(trigger_characters=["@", "[", "."]),
)
def completion(ls: AeroLangServer, params: types.CompletionParams) -> types.CompletionList:
    def answer() -> types.CompletionList:
        a = ls.analysis(params.text_document.uri)
        if a is None:
            return types.CompletionList(is_incomplete=False, items=[])
        lines = a.result.source.lines
        items = [
            types.CompletionItem(
                label=c.label,
                kind=_COMPLETION_KINDS[c.kind],
                detail=c.detail or None,
            )
            for c in a.completions(*ls.from_position(lines, params.position))
        ]
        return types.CompletionList(is_incomplete=False, items=items)

    return _answer(types.CompletionList(is_incomplete=False, items=[]), answer)


@server.feature(
    types.TEXT_DOCUMENT_CODE_ACTION,
    types.CodeActionOptions(code_action_kinds=[types.CodeActionKind.QuickFix]),
)
def code_actions(ls: AeroLangServer, params: types.CodeActionParams) -> list[types.CodeAction]:
    def answer() -> list[types.CodeAction]:
        uri = params.text_document.uri
        a = ls.analysis(uri)
        if a is None:
            return []
        lines = a.result.source.lines
        start = ls.from_position(lines, params.range.start)
        end = ls.from_position(lines, params.range.end)
        return [
            types.CodeAction(
                title=fix.title,
                kind=types.CodeActionKind.QuickFix,
                edit=types.WorkspaceEdit(
                    changes={
                        uri: [types.TextEdit(range=ls.to_range(lines, fix.span), new_text=fix.text)]
                    }
                ),
            )
            for fix in a.fixes(*start, *end)
        ]

    return _answer([], answer)


def main() -> int:
    logging.basicConfig(level=logging.WARNING, format="aerolangc lsp: %(message)s")
    # The whole server runs on one thread with the compiler's deep stack: starting such a thread
    # for every analysis would cost more than checking a small file.
    run_with_deep_stack(server.start_io)
    return 0

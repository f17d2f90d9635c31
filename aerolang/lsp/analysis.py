"""What the language server knows of one document, in the compiler's own terms (1-based lines and
code-point columns): its diagnostics, and for a position the name or expression there with its type
(the unit as written and canonically), where it was declared, what may be typed there, and the
document's outline. The server (server.py) only translates these to LSP messages."""

import dataclasses
import re
from dataclasses import dataclass
from typing import Any

from aerolang.compiler import Analysis, analyse
from aerolang.diagnostics import Diagnostic
from aerolang.frontend import ast
from aerolang.frontend.syntax_errors import KEYWORDS
from aerolang.ir import nodes
from aerolang.ir.builtins import ARITY
from aerolang.ir.unit_table import COHERENT, SCALED
from aerolang.source import Span

_CONVERT_HELP = re.compile(r"^convert: (?P<text>.+ TO .+)$")


@dataclass(frozen=True, slots=True)
class HoverInfo:
    text: str  # Markdown
    span: Span


@dataclass(frozen=True, slots=True)
class OutlineItem:
    name: str
    kind: str  # module component field:<KIND> proc loop const unit instance
    span: Span
    name_span: Span
    children: tuple["OutlineItem", ...] = ()


@dataclass(frozen=True, slots=True)
class Completion:
    label: str
    kind: str  # keyword function unit name
    detail: str = ""


@dataclass(frozen=True, slots=True)
class Fix:
    """A code action: replace `span` with `text` (the TO of an E0102 help line)."""

    title: str
    span: Span
    text: str


def contains(span: Span, line: int, col: int) -> bool:
    """Whether a position lies in a span; its end counts, so a name is found with the cursor just
    after it, where editors put it after a double-click or while typing."""
    start, end = (span.line, span.col), (span.end_line, span.end_col)
    return start <= (line, col) <= end


def _size(span: Span) -> tuple[int, int]:
    return (span.end_line - span.line, span.end_col - span.col)


class DocumentAnalysis:
    def __init__(self, text: str, path: str):
        # An editor may send lone surrogates; they are kept so that decoding reports them (E0002).
        self.text = text
        self.result: Analysis = analyse(text.encode("utf-8", "surrogatepass"), path)
        self.tree = self.result.tree
        self._declarations = list(_declarations(self.tree)) if self.tree else []

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return self.result.diagnostics.sorted()

    @property
    def parsed(self) -> bool:
        return self.tree is not None

    def snippet(self, span: Span) -> str:
        lines = self.result.source.lines
        if span.line != span.end_line or not 0 < span.line <= len(lines):
            return ""
        return lines[span.line - 1][span.col - 1 : span.end_col - 1]

    # --- hover and definition -------------------------------------------------------------------

    def hover(self, line: int, col: int) -> HoverInfo | None:
        named = self._name_at(line, col)
        if named is not None:
            span, name, kind, written, canonical = named
            return HoverInfo(_describe(kind, name, written, canonical), span)
        declared = self._declaration_at(line, col)
        if declared is not None:
            node, owner = declared
            return HoverInfo(self._describe_declaration(node, owner), node.name_span)
        record = self.result.record
        if record is None:
            return None
        best = min(
            (e for e in record.expressions if contains(e[0], line, col)),
            key=lambda e: _size(e[0]),
            default=None,
        )
        if best is None:
            return None
        span, typ = best
        text = self.snippet(span)
        shown = f"`{text}`: " if text and len(text) <= 80 else ""
        return HoverInfo(f"{shown}`{typ}`", span)

    def definition(self, line: int, col: int) -> Span | None:
        record = self.result.record
        if record is not None:
            best = min(
                (n for n in record.names if contains(n[0], line, col)),
                key=lambda n: _size(n[0]),
                default=None,
            )
            if best is not None:
                return best[2].span
        for node in _walk(self.tree):
            if isinstance(node, ast.InstanceDecl) and contains(node.component_span, line, col):
                return self._component_span(node.component)
            if isinstance(node, ast.Call) and contains(node.func_span, line, col):
                return self._proc_span(node, line, col)
        declared = self._declaration_at(line, col)
        return declared[0].name_span if declared else None

    def _name_at(self, line: int, col: int) -> tuple[Span, str, str, str, str] | None:
        record = self.result.record
        if record is None:
            return None
        best = min(
            (n for n in record.names if contains(n[0], line, col)),
            key=lambda n: _size(n[0]),
            default=None,
        )
        if best is None:
            return None
        span, name, sym = best
        return span, name, sym.kind, sym.written, str(sym.type)

    def _declaration_at(self, line: int, col: int) -> tuple[Any, Any] | None:
        for node, owner in self._declarations:
            if contains(node.name_span, line, col):
                return node, owner
        return None

    def _describe_declaration(self, node: Any, owner: Any) -> str:
        module = self.result.module
        if isinstance(node, ast.FieldDecl):
            field = _ir_field(module, owner, node.name)
            written = self.snippet(node.type.span) or (field.written if field else "")
            canonical = str(field.type) if field else written
            return _describe(node.kind.lower(), node.name, written, canonical)
        if isinstance(node, ast.ConstDecl):
            const = (
                next((c for c in module.consts if c.name == node.name), None) if module else None
            )
            written = self.snippet(node.type.span)
            return _describe("const", node.name, written, str(const.type) if const else written)
        if isinstance(node, ast.LoopDecl):
            return f"**loop** `{node.name}` every `{self.snippet(node.period.span)}`"
        if isinstance(node, ast.ProcDecl):
            first = self.result.source.line_text(node.span.line).strip()
            return f"**proc** `{first.removeprefix('PROC ').strip()}`"
        if isinstance(node, ast.UnitDecl):
            return f"**unit** `{node.name} = {self.snippet(node.definition.span)}`"
        if isinstance(node, ast.InstanceDecl):
            return f"**instance** `{node.name}`: `{node.component}`"
        if isinstance(node, ast.ComponentDecl):
            return f"**component** `{node.name}`"
        return f"`{node.name}`"

    def _component_span(self, name: str) -> Span | None:
        for node, _owner in self._declarations:
            if isinstance(node, ast.ComponentDecl) and node.name == name:
                return node.name_span
        return None

    def _proc_span(self, call: ast.Call, line: int, col: int) -> Span | None:
        component = self._enclosing_component(line, col)
        if call.receiver is not None and component is not None:
            instance = next(
                (
                    m
                    for m in component.members
                    if isinstance(m, ast.InstanceDecl) and m.name == call.receiver.name
                ),
                None,
            )
            component = self._component_node(instance.component) if instance else None
        if component is None:
            return None
        for member in component.members:
            if isinstance(member, ast.ProcDecl) and member.name == call.func:
                return member.name_span
        return None

    def _enclosing_component(self, line: int, col: int) -> ast.ComponentDecl | None:
        for node, _owner in self._declarations:
            if isinstance(node, ast.ComponentDecl) and contains(node.span, line, col):
                return node
        return None

    def _component_node(self, name: str) -> ast.ComponentDecl | None:
        for node, _owner in self._declarations:
            if isinstance(node, ast.ComponentDecl) and node.name == name:
                return node
        return None

    # --- outline, completion, fixes -----------------------------------------------------------

    def outline(self) -> list[OutlineItem]:
        if self.tree is None:
            return []
        items = []
        for item in self.tree.items:
            if not hasattr(item, "name_span"):
                continue
            children: tuple[OutlineItem, ...] = ()
            if isinstance(item, ast.ComponentDecl):
                children = tuple(
                    OutlineItem(m.name, _kind(m), m.span, m.name_span)
                    for m in item.members
                    if hasattr(m, "name_span")
                )
            items.append(OutlineItem(item.name, _kind(item), item.span, item.name_span, children))
        return items

    def completions(self, line: int, col: int) -> list[Completion]:
        before = self.result.source.line_text(line)[: col - 1]
        prefix_match = re.search(r"[A-Za-z_µΩ][A-Za-z0-9_]*$", before)
        prefix = prefix_match.group(0) if prefix_match else ""
        head = before[: len(before) - len(prefix)]
        in_unit = _in_unit_position(head)
        units = [Completion(u, "unit", _unit_detail(u)) for u in (*COHERENT, *SCALED)]
        if in_unit:
            found = units + [
                Completion(d.name, "unit", "declared unit")
                for d, _ in self._declarations
                if isinstance(d, ast.UnitDecl)
            ]
        else:
            names = {}
            for node, _owner in self._declarations:
                names.setdefault(node.name, _kind(node))
            if self.result.record is not None:
                for _span, name, sym in self.result.record.names:
                    names.setdefault(name, sym.kind)
            found = (
                [Completion(k, "keyword") for k in sorted(KEYWORDS)]
                + [
                    Completion(f, "function", f"{n} argument{'s' * (n != 1)}")
                    for f, n in ARITY.items()
                ]
                + [Completion(n, "name", kind) for n, kind in sorted(names.items())]
            )
        return [c for c in found if c.label.startswith(prefix)]

    def fixes(self, line: int, col: int, end_line: int, end_col: int) -> list[Fix]:
        """The TO conversion an E0102 help suggests, for diagnostics touching the given range."""
        out = []
        for d in self.diagnostics:
            if d.code != "E0102" or d.span.line != d.span.end_line:
                continue
            if (d.span.end_line, d.span.end_col) < (line, col) or (end_line, end_col) < (
                d.span.line,
                d.span.col,
            ):
                continue
            for n in d.notes:
                m = _CONVERT_HELP.match(n.message) if n.kind == "help" else None
                if m is not None:
                    out.append(Fix(f"Convert with {m['text']}", d.span, m["text"]))
        return out


def _describe(kind: str, name: str, written: str, canonical: str) -> str:
    text = f"**{kind}** `{name}`: `{written}`"
    if canonical and canonical != written:
        text += f"\n\ncanonical: `{canonical}`"
    return text


def _kind(node: Any) -> str:
    if isinstance(node, ast.FieldDecl):
        return f"field:{node.kind}"
    return {
        ast.ComponentDecl: "component",
        ast.ProcDecl: "proc",
        ast.LoopDecl: "loop",
        ast.ConstDecl: "const",
        ast.UnitDecl: "unit",
        ast.InstanceDecl: "instance",
    }.get(type(node), type(node).__name__.removesuffix("Decl").lower())


def _in_unit_position(head: str) -> bool:
    """After `@` of a type, inside `[...]` of a literal, after TO, or inside a unit's `*`/`/`."""
    stripped = head.rstrip()
    if stripped.endswith(("@", "TO")) or re.search(r"@[\w*/^()µΩ.]*[*/(]$", stripped):
        return True
    return head.count("[") > head.count("]")


def _unit_detail(name: str) -> str:
    unit = COHERENT.get(name) or SCALED.get(name)
    return str(unit) if unit is not None else ""


def _ir_field(module: nodes.Module | None, component: Any, name: str) -> nodes.Field | None:
    if module is None or component is None:
        return None
    for comp in module.components:
        if comp.name == component.name:
            return next((f for f in comp.fields if f.name == name), None)
    return None


def _walk(node: Any):
    """Every AST node below `node`, whatever kinds later versions of the language add."""
    stack = [node]
    while stack:
        current = stack.pop()
        if isinstance(current, tuple | list):
            stack.extend(current)
        elif dataclasses.is_dataclass(current) and not isinstance(current, Span | type):
            yield current
            stack.extend(getattr(current, f.name) for f in dataclasses.fields(current))


def _declarations(tree: ast.Module):
    """(declaration, enclosing component or None) for every node that declares a name."""
    for item in tree.items:
        if hasattr(item, "name_span"):
            yield item, None
        if isinstance(item, ast.ComponentDecl):
            for member in item.members:
                if hasattr(member, "name_span"):
                    yield member, item

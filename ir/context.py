"""What the lowering knows about the module: units, constants, components' fields and PROC
signatures (collected before any body is lowered, so declaration order never matters inside a
component)."""

import difflib
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING

from aerolang.frontend import ast
from aerolang.ir import nodes, semantics
from aerolang.ir.numbers import literal_value
from aerolang.ir.ops import FROM_SOURCE
from aerolang.ir.types import BOOL, ERROR, F64, I32, Enum, Error, Float, List, Pool, Type
from aerolang.ir.unit_resolve import UnitScope
from aerolang.ir.units import ONE

from aerolang.diagnostics import Diagnostics, help_, note
from aerolang.source import SourceFile, Span

if TYPE_CHECKING:
    from aerolang.ir.lowering.record import LoweringRecord
    from aerolang.ir.lowering.symbols import Symbol

MAX_POOL_SIZE = 2**31 - 1  # indices are I32


@dataclass(frozen=True, slots=True)
class ParamSig:
    name: str
    type: Type
    written: str


@dataclass(frozen=True, slots=True)
class ProcSig:
    name: str
    component: str
    params: tuple[ParamSig, ...]
    result: Type | None
    result_written: str
    unit_vars: tuple[str, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class FieldInfo:
    kind: str
    type: Type
    symbol: "Symbol"
    decl: ast.FieldDecl


@dataclass(slots=True)
class ComponentInfo:
    name: str
    decl: ast.ComponentDecl
    embedded: bool
    fields: dict[str, FieldInfo] = field(default_factory=dict)
    instances: dict[str, tuple[str, ast.InstanceDecl]] = field(default_factory=dict)
    procs: dict[str, ProcSig] = field(default_factory=dict)
    loops: dict[str, ast.LoopDecl] = field(default_factory=dict)
    tables: dict[str, "nodes.TableDef | None"] = field(default_factory=dict)  # None: had errors

    def symbol(self, name: str):
        from aerolang.ir.lowering import Symbol

        if name in self.fields:
            return self.fields[name].symbol
        if name in self.instances:
            comp, decl = self.instances[name]
            return Symbol("instance", None, ERROR, decl.name_span, comp, comp)
        return None


@dataclass(slots=True)
class ModuleContext:
    source: SourceFile
    diags: Diagnostics
    embedded: bool = False
    units: UnitScope = field(default_factory=UnitScope)
    consts: dict[str, tuple[nodes.ConstDef, str]] = field(default_factory=dict)
    components: dict[str, ComponentInfo] = field(default_factory=dict)
    enums: dict[str, tuple[Enum, Span]] = field(default_factory=dict)  # name -> (type, where)
    # The operand types of each `*` and `/` lowered, by AST node, for the note on how a unit came about.
    operand_types: dict[int, tuple[Type, Type]] = field(default_factory=dict)
    position: Span | None = None  # the statement being lowered, for an internal error report
    record: "LoweringRecord | None" = None  # for tools: what each expression and name was
    clause_count: int = 0  # contract clauses numbered so far (ids; docs/language.md, Contracts)
    module_name: str = ""  # the MODULE's name (an ENUM type records where it was declared)

    def snippet(self, span: Span) -> str:
        lines = self.source.lines
        if not 0 < span.line <= len(lines):
            return ""
        if span.end_line == span.line:
            return lines[span.line - 1][span.col - 1 : span.end_col - 1]
        parts = [lines[span.line - 1][span.col - 1 :]]
        parts += lines[span.line : span.end_line - 1]
        if span.end_line <= len(lines):
            parts.append(lines[span.end_line - 1][: span.end_col - 1])
        return " ".join(p.strip() for p in parts)

    def const_symbol(self, name: str):
        from aerolang.ir.lowering import Symbol

        if name not in self.consts:
            return None
        definition, written = self.consts[name]
        return Symbol(
            "const",
            nodes.ConstRef(name, definition.type),
            definition.type,
            definition.span,
            written,
        )

    def visible_names(self, component: ComponentInfo | None, scopes) -> list[str]:
        names = list(self.consts)
        if component is not None:
            names += list(component.fields) + list(component.instances) + list(component.procs)
        for scope in scopes:
            names += list(scope)
        return names

    def resolve_type(self, t: ast.TypeExpr, unit_vars: frozenset[str] = frozenset()) -> Type:
        match t:
            case ast.ScalarType(kind=kind, unit=unit):
                if kind == "I32":
                    return I32
                if kind == "BOOL":
                    return BOOL
                u = ONE if unit is None else self.units.resolve(unit, self.diags, unit_vars)
                if u is None:
                    return ERROR
                return Float(32 if kind == "F32" else 64, u)
            case ast.PoolType(element=element, size=size):
                elem = self.resolve_type(element, unit_vars)
                n = self.pool_size(size)
                if n is None or isinstance(elem, Error):
                    return ERROR
                assert not isinstance(elem, (Pool, List))  # the grammar's element is a scalar
                return Pool(elem, n)
            case ast.ListType(element=element):
                elem = self.resolve_type(element, unit_vars)
                if isinstance(elem, Error):
                    return ERROR
                assert not isinstance(elem, (Pool, List))  # the grammar's element is a scalar
                return List(elem)
            case ast.NamedType(name=name, span=span):
                if name in self.enums:
                    return self.enums[name][0]
                close = difflib.get_close_matches(name, list(self.enums), n=1)
                self.diags.error(
                    "E0200",
                    f"undefined type '{name}'",
                    span,
                    help_(
                        f"did you mean '{close[0]}'?"
                        if close
                        else "a type is F32, F64, I32, BOOL, POOL<...>, LIST<...> or an ENUM"
                    ),
                )
                return ERROR
        raise AssertionError(t)

    def pool_size(self, e: ast.Expr) -> int | None:
        value = self.evaluate(e, I32, quiet=True)
        if (
            value is None
            or not isinstance(value.value, int)
            or isinstance(value.value, bool)
            or not 0 < value.value <= MAX_POOL_SIZE
        ):
            self.diags.error(
                "E0304",
                f"a POOL size must be a positive I32 constant (at most {MAX_POOL_SIZE})",
                e.span,
                note("write a literal such as 8, or a CONST of type I32"),
            )
            return None
        return value.value

    def evaluate(
        self,
        e: ast.Expr,
        hint: Type | None,
        quiet: bool = False,
        component: "ComponentInfo | None" = None,
        needed: str = "E0206",
        what: str = "a constant expression",
        why: str = "",
    ) -> nodes.Const | None:
        """Evaluate a constant expression, or None (after a diagnostic unless `quiet`). Inside a
        component its fields are seen, to be refused with `needed` (E0206, a constant is
        needed; E0302 in a LOOP period) rather than reported as undefined names."""
        from aerolang.ir.consteval import NotConstant, evaluate_block
        from aerolang.ir.lowering import BodyLowerer

        diags = Diagnostics() if quiet else self.diags
        errors_before = len(diags.items)
        lowerer = BodyLowerer(self if not quiet else _with_diags(self, diags), component, "const")
        lowerer.constant_code, lowerer.constant_what, lowerer.constant_why = needed, what, why
        value = lowerer.expr(e, hint)
        if len(diags.items) > errors_before or value.type is ERROR:
            return None
        try:
            return evaluate_block(lowerer.blocks[0], value, self.const_values())
        except NotConstant as err:
            if not quiet:
                self.diags.error(needed, f"{what} must be a constant: {err}", e.span)
            return None

    def const_values(self) -> dict[str, nodes.Const]:
        return {name: d.value for name, (d, _) in self.consts.items()}

    def constant_rational(self, e: ast.Expr) -> Fraction | None:
        """An exponent: exact rational arithmetic on integer literals and I32/dimensionless CONSTs."""
        match e:
            case ast.Number(text=text, unit=None):
                value = literal_value(text)
                return value if isinstance(value, Fraction) else None
            case ast.Unary(op="-", operand=x):
                v = self.constant_rational(x)
                return None if v is None else -v
            case ast.Binary(op=op, left=a, right=b) if op in "+-*/":
                p, q = self.constant_rational(a), self.constant_rational(b)
                if p is None or q is None or (op == "/" and q == 0):
                    return None
                # rational arithmetic, as constants of a float type compute it
                result = semantics.binary(FROM_SOURCE[op], p, q, F64, exact=True)
                return Fraction(result) if isinstance(result, Fraction | int) else None
            case ast.Name(name=name) if name in self.consts:
                definition, _ = self.consts[name]
                value = definition.value.value
                if isinstance(definition.type, Float) and not definition.type.unit.is_one:
                    return None
                return None if isinstance(value, float) else Fraction(value)  # inf, NaN
        return None


def _with_diags(m: ModuleContext, diags: Diagnostics) -> ModuleContext:
    return ModuleContext(
        m.source,
        diags,
        m.embedded,
        m.units,
        m.consts,
        m.components,
        m.enums,
        m.operand_types,
        module_name=m.module_name,
    )

"""The abstract syntax tree: frozen, slotted dataclasses, each with the span it was written at."""

from dataclasses import dataclass
from fractions import Fraction

from aerolang.source import Span

# --- unit expressions (resolved to ir.units.Unit by the checker) -------------------------------


@dataclass(frozen=True, slots=True)
class UnitName:
    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class UnitNumber:
    text: str
    span: Span


@dataclass(frozen=True, slots=True)
class UnitMul:
    left: "UnitExpr"
    right: "UnitExpr"
    span: Span


@dataclass(frozen=True, slots=True)
class UnitDiv:
    left: "UnitExpr"
    right: "UnitExpr"
    span: Span


@dataclass(frozen=True, slots=True)
class UnitPow:
    base: "UnitExpr"
    exponent: Fraction
    span: Span


UnitExpr = UnitName | UnitNumber | UnitMul | UnitDiv | UnitPow

# --- types ----------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class ScalarType:
    kind: str  # F32 F64 I32 BOOL
    unit: UnitExpr | None
    span: Span


@dataclass(frozen=True, slots=True)
class NamedType:
    """A type written as a name: an ENUM."""

    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class PoolType:
    element: ScalarType
    size: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class ListType:
    element: ScalarType
    span: Span


TypeExpr = ScalarType | PoolType | ListType | NamedType

# --- expressions ----------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Number:
    text: str
    unit: UnitExpr | None  # 9.81[m/s^2]
    span: Span


@dataclass(frozen=True, slots=True)
class Bool:
    value: bool
    span: Span


@dataclass(frozen=True, slots=True)
class Period:
    span: Span


@dataclass(frozen=True, slots=True)
class Name:
    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class Member:
    base: Name
    member: str
    member_span: Span
    span: Span


@dataclass(frozen=True, slots=True)
class Index:
    base: "Name | Member"
    index: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class Argument:
    name: str | None  # keyword argument name, or None for a positional one
    value: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class Call:
    """`f(args)`, or `sub.f(args)` when `receiver` is given."""

    receiver: Name | None
    func: str
    func_span: Span
    args: tuple[Argument, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Cast:
    kind: str  # F32 F64 I32 BOOL
    operand: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class Unary:
    op: str  # "-" or "NOT"
    operand: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class Binary:
    op: str  # + - * / % < <= > >= == != AND OR
    left: "Expr"
    right: "Expr"
    op_span: Span
    span: Span


@dataclass(frozen=True, slots=True)
class Power:
    base: "Expr"
    exponent: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class ConvertTo:
    operand: "Expr"
    unit: UnitExpr
    span: Span


@dataclass(frozen=True, slots=True)
class Old:
    """`OLD(x)` in a component's ENSURE: the value x had before the step."""

    name: Name
    span: Span


@dataclass(frozen=True, slots=True)
class Result:
    """`RESULT` in a PROC's ENSURE: the value being returned."""

    span: Span


Expr = (
    Number
    | Bool
    | Period
    | Name
    | Member
    | Index
    | Call
    | Cast
    | Unary
    | Binary
    | Power
    | ConvertTo
    | Old
    | Result
)

# --- statements -----------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Let:
    name: str
    name_span: Span
    type: TypeExpr | None
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Assign:
    target: "Name | Member | Index"
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class IfBranch:
    condition: Expr
    body: tuple["Stmt", ...]
    span: Span


@dataclass(frozen=True, slots=True)
class If:
    branches: tuple[IfBranch, ...]  # IF then each ELIF
    orelse: tuple["Stmt", ...] | None
    span: Span


@dataclass(frozen=True, slots=True)
class For:
    var: str
    var_span: Span
    start: Expr
    stop: Expr
    body: tuple["Stmt", ...]
    span: Span


@dataclass(frozen=True, slots=True)
class While:
    condition: Expr
    body: tuple["Stmt", ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Return:
    value: Expr | None
    span: Span


@dataclass(frozen=True, slots=True)
class Break:
    """`BREAK`: leaves the innermost FOR or WHILE."""

    span: Span


@dataclass(frozen=True, slots=True)
class ExprStmt:
    call: Call
    span: Span


@dataclass(frozen=True, slots=True)
class ClauseRange:
    """`FOR i IN a..b:` before a clause's condition."""

    var: str
    var_span: Span
    start: Expr
    stop: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Clause:
    """A contract clause (docs/language.md, "Contracts"): a component member, or a statement."""

    kind: str  # REQUIRE ENSURE INVARIANT ASSERT
    range: ClauseRange | None
    condition: Expr
    span: Span


Stmt = Let | Assign | If | For | While | Return | Break | ExprStmt | Clause

# --- declarations ---------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class UnitDecl:
    name: str
    name_span: Span
    definition: UnitExpr
    span: Span


@dataclass(frozen=True, slots=True)
class ConstDecl:
    name: str
    name_span: Span
    type: TypeExpr
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class EnumDecl:
    """`ENUM Name = A | B | C` (module level)."""

    name: str
    name_span: Span
    members: tuple[tuple[str, Span], ...]
    span: Span


@dataclass(frozen=True, slots=True)
class InstanceDecl:
    name: str
    name_span: Span
    component: str
    component_span: Span
    args: tuple[Argument, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class FieldDecl:
    """PARAM, INPUT, OUTPUT or STATE."""

    kind: str
    name: str
    name_span: Span
    type: TypeExpr
    init: Expr | None
    span: Span


@dataclass(frozen=True, slots=True)
class ProcParam:
    name: str
    type: TypeExpr
    span: Span


@dataclass(frozen=True, slots=True)
class ProcDecl:
    name: str
    name_span: Span
    unit_vars: tuple[tuple[str, Span], ...]
    params: tuple[ProcParam, ...]
    result: TypeExpr | None
    body: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class TablePoints:
    """`[e1, e2, ...][unit]`: the entries of one side of a TABLE (no unit: dimensionless)."""

    entries: tuple["Expr", ...]
    unit: UnitExpr | None
    span: Span


@dataclass(frozen=True, slots=True)
class TableDecl:
    """`TABLE name(x: T) -> R = [x1, ...][u] -> [y1, ...][v]` (a component member)."""

    name: str
    name_span: Span
    arg: str
    arg_type: TypeExpr
    result_type: TypeExpr
    breakpoints: TablePoints
    values: TablePoints
    span: Span


@dataclass(frozen=True, slots=True)
class LoopDecl:
    name: str
    name_span: Span
    period: Expr
    body: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Annotation:
    name: str
    span: Span


@dataclass(frozen=True, slots=True)
class ComponentDecl:
    name: str
    name_span: Span
    annotations: tuple[Annotation, ...]
    members: tuple[FieldDecl | InstanceDecl | ProcDecl | LoopDecl | TableDecl | Clause, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Module:
    name: str
    name_span: Span
    annotations: tuple[Annotation, ...]
    items: tuple[UnitDecl | ConstDecl | ComponentDecl | InstanceDecl | EnumDecl, ...]
    span: Span

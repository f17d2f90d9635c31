"""The typed three-address IR.

Every instruction names its result (a Temp, or a variable for Copy/Store), every operand is a
Temp, a variable or a typed constant, and every node carries the span it came from. Control flow
stays structured (If/For/While/Logical hold nested blocks), so backends emit MISRA-style C with
no gotos. Units are still in the types here; backends erase them.
"""

from dataclasses import dataclass
from fractions import Fraction

from aerolang.ir.magnitude import Magnitude
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.types import Enum, Error, Float, Scalar, Type

from aerolang.source import Span

# --- operands -----------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Const:
    """A constant: exact (Fraction or int or bool); backends round it once to its precision."""

    value: Fraction | int | bool | float  # a float only when not finite (inf, nan)
    type: Scalar | Error  # Error stands in for a value that already has a diagnostic


@dataclass(frozen=True, slots=True)
class Temp:
    id: int
    type: Type


@dataclass(frozen=True, slots=True)
class Local:
    """A LET variable, a PROC parameter or a FOR variable (unique name within its body)."""

    name: str
    type: Type


@dataclass(frozen=True, slots=True)
class FieldRef:
    """A PARAM/INPUT/OUTPUT/STATE of this component (path ()) or of a sub-instance (path (sub,))."""

    path: tuple[str, ...]
    name: str
    kind: str
    type: Type


@dataclass(frozen=True, slots=True)
class ConstRef:
    name: str
    type: Scalar | Error  # as its ConstDef's


@dataclass(frozen=True, slots=True)
class Old:
    """`OLD(x)` in a component's ENSURE: the value the STATE or OUTPUT `field` had before the step."""

    field: FieldRef

    @property
    def type(self) -> Type:
        return self.field.type


@dataclass(frozen=True, slots=True)
class Result:
    """`RESULT` in a PROC's ENSURE: the value the PROC returns."""

    type: Type


Operand = Const | Temp | Local | FieldRef | ConstRef | Old | Result
Variable = Local | FieldRef

# --- instructions ---------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class BinOp:
    """Arithmetic (+ - * / %) and comparison (< <= > >= == !=); ir/semantics.py defines them."""

    dest: Temp
    op: Op
    left: Operand
    right: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class UnOp:
    dest: Temp
    op: Op  # NEG or NOT
    operand: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Convert:
    """`x TO unit`: one multiplication by the exact factor (none when it is 1)."""

    dest: Temp
    operand: Operand
    factor: Magnitude
    span: Span


@dataclass(frozen=True, slots=True)
class Cast:
    """F32()/F64()/I32(): precision or kind changes; I32() truncates, saturates, NaN -> 0."""

    dest: Temp
    operand: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Call:
    """A built-in function (sin, sqrt, clamp, is_nan, ...)."""

    dest: Temp
    func: Builtin
    args: tuple[Operand, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class ProcCall:
    dest: Temp | None
    path: tuple[str, ...]  # () for this component's PROC, (sub,) for a sub-instance's
    component: str
    proc: str
    args: tuple[Operand, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Copy:
    dest: Variable
    value: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Load:
    dest: Temp
    pool: Variable
    index: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Store:
    pool: Variable
    index: Operand
    value: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Lookup:
    """`name(x)` of a TABLE of this component (ir/semantics.py table_lookup says what it gives)."""

    dest: Temp
    table: str
    operand: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Declare:
    """A LET: the local comes into scope here with its first value."""

    local: Local
    value: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Block:
    body: tuple["Instr", ...]


@dataclass(frozen=True, slots=True)
class Logical:
    """Short-circuit AND/OR: `right_block` runs only when `left` does not decide the result."""

    dest: Temp
    op: Op  # AND or OR
    left: Operand
    right_block: Block
    right: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Branch:
    condition_block: Block  # computes `condition`; runs only when earlier branches were false
    condition: Operand
    body: Block
    span: Span


@dataclass(frozen=True, slots=True)
class If:
    branches: tuple[Branch, ...]
    orelse: Block | None
    span: Span


@dataclass(frozen=True, slots=True)
class For:
    var: Local
    start: Operand
    stop: Operand
    bounds_block: Block  # computes start and stop, once, before the loop
    body: Block
    span: Span


@dataclass(frozen=True, slots=True)
class While:
    condition_block: Block
    condition: Operand
    body: Block
    span: Span


@dataclass(frozen=True, slots=True)
class Return:
    value: Operand | None
    span: Span


@dataclass(frozen=True, slots=True)
class ClauseRange:
    """`FOR var IN start..stop:`: the condition must hold for every var in [start, stop)."""

    var: Local
    start: int
    stop: int


@dataclass(frozen=True, slots=True)
class Clause:
    """A contract clause (docs/language.md, "Contracts"). `block` computes `condition` (no writes, no PROC calls);
    `id` numbers the clauses of a module from 1 in the order they are lowered (the C id)."""

    id: int
    kind: str  # REQUIRE ENSURE INVARIANT ASSERT
    text: str  # the condition as written, for messages
    range: ClauseRange | None
    block: Block
    condition: Operand
    span: Span


@dataclass(frozen=True, slots=True)
class Assert:
    """An ASSERT statement: changes nothing; checked only under --contracts check and by verify."""

    clause: Clause
    span: Span


@dataclass(frozen=True, slots=True)
class Break:
    """Leaves the innermost For or While (the lowering accepts BREAK only inside one)."""

    span: Span


@dataclass(frozen=True, slots=True)
class ContractFailed:
    """Under --contracts check (ir/contracts.py): `clause` does not hold here. Python raises
    ContractError naming it; C calls aero_contract_failed(clause.id)."""

    clause: Clause
    span: Span


Instr = (
    BinOp
    | UnOp
    | Convert
    | Cast
    | Call
    | Lookup
    | ProcCall
    | Copy
    | Load
    | Store
    | Declare
    | Logical
    | If
    | For
    | While
    | Return
    | Assert
    | Break
    | ContractFailed
)

# --- declarations -------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class ConstDef:
    name: str
    type: Scalar | Error  # Error after a diagnostic: the name stays defined
    value: Const
    span: Span


@dataclass(frozen=True, slots=True)
class Field:
    kind: str  # PARAM INPUT OUTPUT STATE
    name: str
    type: Type
    written: str  # the type as the source spells it (`F32@deg`; `type` is canonical: `F32@pi/180`)
    init: Const | None  # a POOL starts with every element equal to init (zero when None)
    span: Span


@dataclass(frozen=True, slots=True)
class Instance:
    name: str
    component: str
    args: tuple[tuple[str, Const], ...]  # PARAM overrides, in the component's PARAM order
    span: Span


@dataclass(frozen=True, slots=True)
class Proc:
    name: str
    params: tuple[Local, ...]
    result: Type | None
    unit_vars: tuple[str, ...]
    body: Block
    span: Span
    clauses: tuple[Clause, ...] = ()  # REQUIREs then ENSUREs, before the first statement


@dataclass(frozen=True, slots=True)
class Loop:
    name: str
    period: Const  # in the unit it was written in (`PERIOD` inside the loop)
    period_seconds: Fraction
    every: int  # runs when elapsed base ticks % every == 0
    body: Block
    span: Span
    period_span: Span  # where the period is written


@dataclass(frozen=True, slots=True)
class TableDef:
    """A TABLE: breakpoints and values rounded to the table's precision, strictly increasing
    breakpoints, and the differences of neighbours (`dxs`, `dys`), each one IEEE subtraction of
    the rounded entries, which the interpolation divides and multiplies by."""

    name: str
    arg: str
    arg_type: Float
    result_type: Float
    written: str  # `TABLE name(x: F32@kt) -> F32@deg` as declared
    xs: tuple[float, ...]
    dxs: tuple[float, ...]
    ys: tuple[float, ...]
    dys: tuple[float, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Component:
    name: str
    embedded: bool
    fields: tuple[Field, ...]
    instances: tuple[Instance, ...]
    procs: tuple[Proc, ...]
    loops: tuple[Loop, ...]  # in schedule order: increasing period, ties in source order
    base_tick_seconds: Fraction | None  # None when the component has no LOOP
    span: Span
    clauses: tuple[Clause, ...] = ()  # REQUIRE, ENSURE and INVARIANT members, in source order
    tables: tuple[TableDef, ...] = ()  # in source order


@dataclass(frozen=True, slots=True)
class Module:
    name: str
    source_path: str
    embedded: bool
    consts: tuple[ConstDef, ...]
    components: tuple[Component, ...]
    instances: tuple[Instance, ...]
    span: Span
    enums: tuple[Enum, ...] = ()  # in declaration order

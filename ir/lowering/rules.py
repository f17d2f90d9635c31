"""The typing rules checked as instructions are built: equal units for + - and comparisons
(T-ADD, E0100/E0102), assignability of a value to a target (E0101/E0102/E0106/E0203), and the
notes that say where each operand's unit was declared."""

from collections.abc import Callable

from aerolang.frontend import ast
from aerolang.ir import nodes
from aerolang.ir.lowering.host import LoweringHost
from aerolang.ir.lowering.symbols import Symbol
from aerolang.ir.types import Enum, Error, Float, Int, List, Pool, Type
from aerolang.ir.units import Unit, format_unit

from aerolang.diagnostics import Note, help_, note
from aerolang.source import Span


class TypingRules(LoweringHost):
    """Mixed into BodyLowerer: the checks of a value against what its context requires."""

    def mixed_precision(self, e: ast.Binary, lt: Type, rt: Type) -> None:
        if isinstance(lt, Float) and isinstance(rt, Float):
            lo, hi = (e.left, e.right) if lt.bits == 32 else (e.right, e.left)
            fix = help_(
                f"convert explicitly: F64({self.text(lo.span)}), or F32({self.text(hi.span)})"
            )
        else:
            i_side = e.left if isinstance(lt, Int) else e.right
            float_side = rt if isinstance(rt, Float) else lt
            assert isinstance(float_side, Float)  # one operand is I32, the other a float
            bits = float_side.bits
            fix = help_(f"convert the I32 explicitly: F{bits}({self.text(i_side.span)})")
        self.error("E0203", f"'{e.op}' mixes {_kind(lt)} and {_kind(rt)}", e.op_span, fix)

    def require_same_unit(self, code: str, a, b, span: Span, what: str) -> bool:
        (left, left_ast), (right, right_ast) = a, b
        lu, ru = left.type.unit, right.type.unit
        if lu == ru:
            return True
        notes = self.operand_notes(left_ast, left) + self.operand_notes(right_ast, right)
        shown_left, shown_right = (
            self.shown_unit(lu, self.written_unit(left_ast)),
            self.shown_unit(ru, self.written_unit(right_ast)),
        )
        if lu.same_dimension(ru):
            self.error(
                "E0102",
                f"{shown_left} and {shown_right} have the same dimension but different "
                f"scales in {what}",
                span,
                *notes,
                help_(
                    f"convert one side: {_grouped(self.text(right_ast.span))} TO {self.unit_text(left_ast, lu)}"
                ),
            )
        else:
            self.error(
                code,
                f"unit mismatch: {shown_left} is not compatible with {shown_right}",
                span,
                *notes,
            )
        return False

    @staticmethod
    def shown_unit(unit: Unit, written: str | None) -> str:
        """Canonical SI form, with the user's spelling beside it when that differs: `kg*m/s^2 (N)`."""
        canonical = format_unit(unit)
        return (
            canonical
            if written is None or written.replace(" ", "") == canonical
            else f"{canonical} ({written})"
        )

    def unit_text(self, e: ast.Expr, unit: Unit) -> str:
        """How to write `unit` in a fix: the user's own spelling where one is at hand."""
        written = self.written_unit(e)
        return written if written is not None else format_unit(unit)

    def written_unit(self, e: ast.Expr) -> str | None:
        sym = self.lookup(e.name) if isinstance(e, ast.Name) else None
        if sym is not None and "@" in sym.written:
            return _written_unit(sym.written)
        if isinstance(e, ast.Number) and e.unit is not None:
            return self.text(e.unit.span)
        return None

    def operand_notes(self, e: ast.Expr, value: nodes.Operand) -> list[Note]:
        t = value.type
        if isinstance(e, (ast.Name, ast.Member)):
            _, sym = (None, self.lookup(e.name)) if isinstance(e, ast.Name) else self.variable(e)
            if sym is not None:
                return [
                    note(
                        f"'{self.text(e.span)}' is declared {sym.written}"
                        + _canonical_suffix(sym.written, t),
                        sym.span,
                    )
                ]
        unit = format_unit(t.unit) if isinstance(t, Float) else str(t)
        return [note(f"'{self.text(e.span)}' has unit {unit}")]

    def decl_notes(self, target, sym: Symbol | None) -> list[Note]:
        if sym is None:
            return []
        return [note(f"'{self.text(target.span)}' is declared {sym.written}", sym.span)]

    def check_assignable(
        self,
        value: nodes.Operand,
        value_ast: ast.Expr,
        target: Type,
        span: Span,
        unit_code: str,
        target_desc: str,
        notes: Callable[[], list[Note]],
        written: str | None = None,
    ) -> bool:
        """Is `value` assignable to `target`? `notes` gives the notes of a failure, built only for one
        (most values pass). `written` is the target's type as the user wrote it, so a fix can use
        their unit spelling (`TO ft`, not `TO 0.3048*m`)."""
        vt = value.type
        if isinstance(vt, Error) or isinstance(target, Error):
            return True
        if isinstance(vt, Float) and isinstance(target, Float):
            if vt.bits != target.bits:
                self.error(
                    "E0203",
                    f"{target_desc} is F{target.bits} but the value is F{vt.bits}",
                    span,
                    *notes(),
                    help_(f"convert explicitly: F{target.bits}({self.text(value_ast.span)})"),
                )
                return False
            if vt.unit == target.unit:
                return True
            value_notes = (
                self.operand_notes(value_ast, value)
                if not isinstance(value_ast, ast.Number)
                else []
            )
            shown_value = self.shown_unit(vt.unit, self.written_unit(value_ast))
            shown_target = self.shown_unit(target.unit, _written_unit(written))
            if vt.unit.same_dimension(target.unit):
                self.error(
                    "E0102",
                    f"{shown_value} and {shown_target} have the same dimension "
                    f"but different scales",
                    span,
                    *notes(),
                    *value_notes,
                    help_(
                        f"convert: {_grouped(self.text(value_ast.span))} TO {_written_unit(written) or format_unit(target.unit)}"
                    ),
                )
            else:
                expected = "dimensionless" if target.unit.is_one else shown_target
                self.error(
                    unit_code,
                    f"unit mismatch: {shown_value} is not {expected}",
                    span,
                    *notes(),
                    *value_notes,
                    *self.expression_note(value_ast),
                )
            return False
        if isinstance(vt, Enum) and vt == target:
            return True
        if isinstance(vt, Enum) or isinstance(target, Enum):
            self.error(
                "E0207",
                f"{target_desc} is {_enum_kind(target)} but the value is {_enum_kind(vt)}",
                span,
                *notes(),
                *(
                    [help_(f"assign one of its values: {target.name}.{target.members[0]}, ...")]
                    if isinstance(target, Enum)
                    else []
                ),
            )
            return False
        if type(vt) is type(target) and not isinstance(vt, (Pool, List)):
            return True
        self.error(
            "E0203",
            f"{target_desc} is {target} but the value is {vt}",
            span,
            *notes(),
            *self.conversion_help(vt, target, value_ast),
        )
        return False

    def expression_note(self, e: ast.Expr) -> list[Note]:
        """For `LIFT / VELOCITY`, show how the unit came about: kg*m/s^2 / (m/s)."""
        if isinstance(e, ast.Binary) and e.op in "*/" and id(e) in self.m.operand_types:
            parts = []
            for t in self.m.operand_types[id(e)]:
                if not isinstance(t, Float):
                    return []
                parts.append(format_unit(t.unit))
            right = parts[1] if "*" not in parts[1] and "/" not in parts[1] else f"({parts[1]})"
            return [note(f"{self.text(e.span)} has unit {parts[0]} {e.op} {right}")]
        return []

    def conversion_help(self, vt: Type, target: Type, e: ast.Expr) -> list[Note]:
        text = self.text(e.span)
        if isinstance(target, Float) and isinstance(vt, Int):
            return [help_(f"convert explicitly: F{target.bits}({text})")]
        if isinstance(target, Int) and isinstance(vt, Float):
            return [help_(f"truncate explicitly: I32({text})")]
        return []


def _enum_kind(t: Type) -> str:
    return f"the ENUM {t.name}" if isinstance(t, Enum) else str(t)


def _kind(t: Type) -> str:
    return f"F{t.bits}" if isinstance(t, Float) else str(t)


def _canonical_suffix(written: str, t: Type) -> str:
    canonical = str(t)
    return "" if canonical == written else f" = {canonical}"


def _written_unit(written: str | None) -> str | None:
    return written.split("@", 1)[1] if written is not None and "@" in written else None


def _grouped(text: str) -> str:
    """`x` stays `x`; `a + b` becomes `(a + b)`, so that `... TO unit` converts all of it."""
    return text if text.replace("_", "").replace(".", "").isalnum() else f"({text})"

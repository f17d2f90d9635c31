"""TABLE declarations -> nodes.TableDef: constant breakpoints and values in the declared units,
rounded once to the table's precision, the breakpoints strictly increasing (E0208)."""

from fractions import Fraction
from itertools import pairwise

from aerolang.frontend import ast
from aerolang.ir import nodes
from aerolang.ir.context import ModuleContext
from aerolang.ir.floats import round_binary32, round_binary64
from aerolang.ir.types import Error, Float
from aerolang.ir.units import ONE, Unit, format_unit

from aerolang.diagnostics import help_, note
from aerolang.source import Span

MIN_POINTS = 2


def lower_table(m: ModuleContext, decl: ast.TableDecl) -> nodes.TableDef | None:
    arg_type = m.resolve_type(decl.arg_type)
    result_type = m.resolve_type(decl.result_type)
    ok = True
    for t, written in ((arg_type, decl.arg_type), (result_type, decl.result_type)):
        if not isinstance(t, Float):
            if not isinstance(t, Error):
                m.diags.error(
                    "E0208",
                    f"a TABLE maps a float quantity to a float quantity, but this is {t}",
                    written.span,
                    help_("declare it F32@unit or F64@unit"),
                )
            ok = False
    if not ok:
        return None
    assert isinstance(arg_type, Float) and isinstance(result_type, Float)  # checked just above
    if arg_type.bits != result_type.bits:
        m.diags.error(
            "E0208",
            f"a TABLE's argument and result have one precision, but these are F{arg_type.bits} "
            f"and F{result_type.bits}",
            decl.result_type.span,
            help_(f"declare the result F{arg_type.bits}@..."),
        )
        return None
    bits = arg_type.bits
    xs = _points(m, decl.breakpoints, arg_type, "breakpoint", decl)
    ys = _points(m, decl.values, result_type, "value", decl)
    if xs is None or ys is None:
        return None
    if len(xs) != len(ys):
        m.diags.error(
            "E0208",
            f"TABLE '{decl.name}' has {len(xs)} breakpoints but {len(ys)} values",
            decl.values.span,
            note("the breakpoints", decl.breakpoints.span),
            help_("give one value per breakpoint"),
        )
        return None
    if len(xs) < MIN_POINTS:
        m.diags.error(
            "E0208",
            f"TABLE '{decl.name}' has {len(xs)} point; a lookup needs at least {MIN_POINTS}",
            decl.breakpoints.span,
        )
        return None
    round_ = round_binary32 if bits == 32 else round_binary64
    rounded_x = [round_(v) for v in xs]
    for k in range(1, len(xs)):
        if not rounded_x[k - 1] < rounded_x[k]:
            entry = decl.breakpoints.entries[k]
            same = xs[k - 1] < xs[k]  # increasing, but equal once rounded to F32/F64
            m.diags.error(
                "E0208",
                f"the breakpoints of TABLE '{decl.name}' must be strictly increasing, but "
                + (
                    f"{m.snippet(decl.breakpoints.entries[k - 1].span)} and "
                    f"{m.snippet(entry.span)} are equal in F{bits}"
                    if same
                    else f"{m.snippet(entry.span)} follows {m.snippet(decl.breakpoints.entries[k - 1].span)}"
                ),
                entry.span,
            )
            return None
    rounded_y = [round_(v) for v in ys]
    # IEEE subtraction of the rounded entries: the exact difference rounded once
    dxs = tuple(round_(Fraction(b) - Fraction(a)) for a, b in pairwise(rounded_x))
    dys = tuple(round_(Fraction(b) - Fraction(a)) for a, b in pairwise(rounded_y))
    signature = m.snippet(
        Span(
            decl.span.line,
            decl.span.col,
            decl.result_type.span.end_line,
            decl.result_type.span.end_col,
        )
    )
    return nodes.TableDef(
        decl.name,
        decl.arg,
        arg_type,
        result_type,
        signature,
        tuple(rounded_x),
        dxs,
        tuple(rounded_y),
        dys,
        decl.span,
    )


def _points(
    m: ModuleContext, points: ast.TablePoints, declared: Float, what: str, decl: ast.TableDecl
) -> list[Fraction] | None:
    """The entries as exact numbers in the declared unit (None after a diagnostic)."""
    unit: Unit = ONE
    if points.unit is not None:
        resolved = m.units.resolve(points.unit, m.diags)
        if resolved is None:
            return None
        unit = resolved
    if unit != declared.unit:
        shown = format_unit(unit) if points.unit is not None else "dimensionless"
        if not unit.same_dimension(declared.unit):
            m.diags.error(
                "E0101",
                f"the {what}s of TABLE '{decl.name}' are {shown}, but it is declared "
                f"F{declared.bits}@{format_unit(declared.unit)}",
                points.unit.span if points.unit is not None else points.span,
                help_("a list without a unit suffix is dimensionless: write it as [...][unit]"),
            )
            return None
    factor = (unit.scale / declared.unit.scale).rational
    if factor is None:
        m.diags.error(
            "E0102",
            f"the {what}s of TABLE '{decl.name}' are in {format_unit(unit)}, which converts to "
            f"{format_unit(declared.unit)} by an irrational factor",
            points.unit.span if points.unit is not None else points.span,
            help_(f"write the {what}s in {format_unit(declared.unit)}"),
        )
        return None
    values = []
    for entry in points.entries:
        value = m.evaluate(entry, Float(declared.bits), quiet=True)
        if value is None or not isinstance(value.type, Float) or not value.type.unit.is_one:
            m.diags.error(
                "E0208",
                f"a {what} of TABLE '{decl.name}' must be a constant number, but this is "
                f"'{m.snippet(entry.span)}'",
                entry.span,
                help_(
                    "write literals or dimensionless CONSTs; the list's unit follows it: "
                    "[0, 10, 20][kt]"
                ),
            )
            return None
        values.append(Fraction(value.value) * factor)
    return values

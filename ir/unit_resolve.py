"""Unit expressions of the AST -> exact Units, with the module's UNIT aliases (E0107, E0201)."""

from dataclasses import dataclass, field
from fractions import Fraction

from aerolang.frontend import ast
from aerolang.ir.numbers import MAX_EXACT_DIGITS, literal_value
from aerolang.ir.unit_table import LookupError_, builtin_unit
from aerolang.ir.units import ONE, Unit

from aerolang.diagnostics import Diagnostics, help_, note
from aerolang.source import Span

MAX_SCALE_DECADES = 1000


@dataclass(slots=True)
class UnitScope:
    aliases: dict[str, tuple[Unit, Span]] = field(default_factory=dict)

    def declare(self, decl: ast.UnitDecl, diags: Diagnostics) -> None:
        if decl.name in self.aliases:
            diags.error(
                "E0201",
                f"unit '{decl.name}' is already defined",
                decl.name_span,
                note("first defined here", self.aliases[decl.name][1]),
            )
            return
        if isinstance(builtin_unit(decl.name), Unit):
            diags.error(
                "E0201",
                f"'{decl.name}' is a built-in unit and cannot be redefined",
                decl.name_span,
                help_("choose another name for your unit"),
            )
            return
        unit = self.resolve(decl.definition, diags, allow_scale=True)
        if unit is not None:
            self.aliases[decl.name] = (unit, decl.name_span)

    def resolve(
        self,
        expr: ast.UnitExpr,
        diags: Diagnostics,
        unit_vars: frozenset[str] = frozenset(),
        allow_scale: bool = False,
    ) -> Unit | None:
        """The unit, or None after reporting why not. Numbers other than 1 are scale factors, allowed
        only in a UNIT declaration (`UNIT mil = 0.0000254 * m`, and as an extension `1852/3600 * m/s`).
        A scale beyond 10^±MAX_SCALE_DECADES is refused: no quantity needs it, its exact value
        (`(1e300 * m)^1000`) has too many digits to convert with, and binary64 holds neither it nor
        a conversion by it."""
        unit = self._resolve(expr, diags, unit_vars, allow_scale)
        if unit is not None and abs(decades := unit.scale.decades()) > MAX_SCALE_DECADES:
            diags.error(
                "E0107",
                f"the scale of this unit is about 10^{decades:.0f}, beyond 10^±{MAX_SCALE_DECADES}",
                expr.span,
                help_("use a unit of a reasonable size: a real quantity's scale is far smaller"),
            )
            return None
        return unit

    def _resolve(self, expr, diags, unit_vars, allow_scale) -> Unit | None:
        match expr:
            case ast.UnitName(name=name, span=span):
                if name in unit_vars:
                    return Unit.variable(name)
                if name in self.aliases:
                    return self.aliases[name][0]
                found = builtin_unit(name)
                if isinstance(found, LookupError_):
                    diags.error(
                        "E0107", found.message, span, *([help_(found.help)] if found.help else [])
                    )
                    return None
                return found
            case ast.UnitNumber(text=text, span=span):
                value = literal_value(text)
                if value == 1:
                    return ONE
                if allow_scale and isinstance(value, Fraction) and value > 0:
                    return Unit.scaled(value)
                if allow_scale:
                    diags.error(
                        "E0107",
                        f"the scale factor {text} is not a positive number of at most "
                        f"{MAX_EXACT_DIGITS} digits",
                        span,
                    )
                    return None
                diags.error(
                    "E0107",
                    f"a unit cannot contain the number {text}",
                    span,
                    help_(
                        "only 1 may stand for 'dimensionless'; a scale factor belongs in "
                        "`UNIT name = factor * unit`"
                    ),
                )
                return None
            case ast.UnitMul(left=left, right=right) | ast.UnitDiv(left=left, right=right):
                a = self._resolve(left, diags, unit_vars, allow_scale)
                b = self._resolve(right, diags, unit_vars, allow_scale)
                if a is None or b is None:
                    return None
                return a * b if isinstance(expr, ast.UnitMul) else a / b
            case ast.UnitPow(base=base, exponent=exponent):
                a = self._resolve(base, diags, unit_vars, allow_scale)
                return None if a is None else a**exponent
        raise AssertionError(expr)

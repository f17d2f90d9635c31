"""Lowering of expressions: literals, names, operators, powers, TO and conversions, each typed as
it is built (T-MUL/T-DIV give units of products and quotients)."""

import difflib
from fractions import Fraction

from aerolang.frontend import ast
from aerolang.ir import nodes
from aerolang.ir.lowering.host import LoweringHost
from aerolang.ir.lowering.literals import (
    ARITH,
    COMPARE,
    has_float_literal,
    partner_hint,
    precision_only,
)
from aerolang.ir.lowering.symbols import Symbol
from aerolang.ir.numbers import literal_value
from aerolang.ir.ops import Builtin, Op
from aerolang.ir.semantics import I32_MAX, I32_MIN
from aerolang.ir.types import BOOL, ERROR, I32, Bool, Enum, Error, Float, Int, List, Pool, Type
from aerolang.ir.units import ONE, format_unit

from aerolang.diagnostics import help_, note
from aerolang.source import Span

I32_MIN_MAGNITUDE = -I32_MIN
MAX_EXPONENT = I32_MAX


class ExpressionLowering(LoweringHost):
    """Mixed into BodyLowerer."""

    def expr(self, e: ast.Expr, hint: Type | None) -> nodes.Operand:
        value = self._expr(e, hint)
        if self.m.record is not None:
            self.m.record.expressions.append((e.span, value.type))
        return value

    def _expr(self, e: ast.Expr, hint: Type | None) -> nodes.Operand:
        if hint is None and self.is_open(e):
            hint = Float(32) if has_float_literal(e) else I32
        match e:
            case ast.Number():
                return self.number(e, hint)
            case ast.Bool(value=v):
                return nodes.Const(v, BOOL)
            case ast.Period():
                return self.period_value(e, hint)
            case ast.Name() | ast.Member():
                var, _ = self.variable(e)
                return var if var is not None else nodes.Const(0, ERROR)
            case ast.Index():
                access = self.pool_access(e)
                if access is None:
                    return nodes.Const(0, ERROR)
                pool, index = access
                elem = pool.type.element if isinstance(pool.type, (Pool, List)) else ERROR
                dest = self.temp(elem)
                self.emit(nodes.Load(dest, pool, index, e.span))
                return dest
            case ast.Call():
                result = self.call(e, hint, want_value=True)
                return result if result is not None else nodes.Const(0, ERROR)
            case ast.Cast():
                return self.cast(e, hint)
            case ast.Unary():
                return self.unary(e, hint)
            case ast.Binary(op="AND" | "OR"):
                return self.logical(e)
            case ast.Binary():
                return self.binary(e, hint)
            case ast.Power():
                return self.power(e, hint)
            case ast.ConvertTo():
                return self.convert(e, hint)
            case ast.Old():
                return self.old(e)
            case ast.Result():
                return self.result_value(e)
        raise AssertionError(e)

    def number(self, e: ast.Number, hint: Type | None, negated: bool = False) -> nodes.Const:
        value = literal_value(e.text)
        unit = None
        if e.unit is not None:
            unit = self.m.units.resolve(e.unit, self.diags, self.unit_vars)
            if unit is None:
                return nodes.Const(0, ERROR)
        if isinstance(hint, Float):
            if unit is None:
                unit = hint.unit if value == 0 else ONE
            return nodes.Const(value, Float(hint.bits, unit))
        if unit is None and e.text.isdigit() and not isinstance(hint, Float):
            if not -I32_MIN_MAGNITUDE <= (-value if negated else value) <= I32_MAX:
                self.error(
                    "E0203",
                    f"the integer {'-' if negated else ''}{e.text} does not fit in I32 "
                    f"({-I32_MIN_MAGNITUDE}..{I32_MAX})",
                    e.span,
                    help_(f"write it as a float, {e.text}.0, if a float is meant"),
                )
                return nodes.Const(0, ERROR)
            return nodes.Const(int(value), I32)
        return nodes.Const(value, Float(32, unit or ONE))

    def period_value(self, e: ast.Period, hint: Type | None) -> nodes.Operand:
        if self.period is None:
            self.error("E0200", "PERIOD is defined only inside a LOOP", e.span)
            return nodes.Const(0, ERROR)
        if isinstance(self.period.type, Error):  # the period itself is refused (E0302)
            return self.period
        bits = hint.bits if isinstance(hint, Float) else 32
        assert isinstance(self.period.type, Float)  # a LOOP's period is a checked time
        return nodes.Const(self.period.value, Float(bits, self.period.type.unit))

    def variable(
        self, e
    ) -> tuple[nodes.Variable | nodes.ConstRef | nodes.Const | None, Symbol | None]:
        """A name or `sub.member` as an operand (None after reporting why not)."""
        if isinstance(e, ast.Member):
            sym = self.lookup(e.base.name)
            if sym is not None and self.m.record is not None:
                self.m.record.names.append((e.base.span, e.base.name, sym))
            if sym is None and e.base.name in self.m.enums:
                return self.enumerator(e), None
            if sym is None or sym.kind != "instance":
                self._not_an_instance(e.base, sym)
                return None, None
            sub = self.m.components.get(sym.component) if sym.component is not None else None
            field = sub.fields.get(e.member) if sub else None
            if field is None:
                if sub is not None:
                    self._undefined(
                        f"{e.base.name}.{e.member}",
                        e.member_span,
                        f" ({sym.component} has no field '{e.member}')",
                    )
                return None, None
            if self.m.record is not None:
                self.m.record.names.append((e.member_span, e.member, field.symbol))
            if self.mode == "const":  # a sub-instance's field is no constant either
                self.error(
                    self.constant_code,
                    f"'{e.base.name}.{e.member}' is a {field.kind}, but {self.constant_what} "
                    "must be a constant",
                    e.span,
                    *([note(self.constant_why)] if self.constant_why else []),
                    help_(
                        "constant expressions may use literals, CONSTs and built-in functions only"
                    ),
                )
                return None, None
            return nodes.FieldRef((e.base.name,), e.member, field.kind, field.type), field.symbol
        sym = self.lookup(e.name)
        if sym is not None and self.m.record is not None:
            self.m.record.names.append((e.span, e.name, sym))
        if sym is None and e.name in self.m.enums:
            enum = self.m.enums[e.name][0]
            self.error(
                "E0203",
                f"'{e.name}' is an ENUM type, not a value",
                e.span,
                help_(f"its values are {', '.join(f'{e.name}.{m}' for m in enum.members)}"),
            )
            return None, None
        if sym is None:
            self._undefined(e.name, e.span)
            return None, None
        if sym.kind == "instance":
            self.error(
                "E0203",
                f"'{e.name}' is a sub-instance, not a value",
                e.span,
                help_(f"read one of its OUTPUTs: {e.name}.<output>"),
            )
            return None, None
        if self.mode == "const" and sym.kind != "const":
            kind = sym.operand.kind if isinstance(sym.operand, nodes.FieldRef) else sym.kind
            self.error(
                self.constant_code,
                f"'{e.name}' is a {kind}, but {self.constant_what} must be a constant",
                e.span,
                note(f"'{e.name}' is declared here", sym.span),
                *([note(self.constant_why)] if self.constant_why else []),
                help_("constant expressions may use literals, CONSTs and built-in functions only"),
            )
            return None, None
        operand = sym.operand
        assert operand is None or isinstance(operand, (nodes.Local, nodes.FieldRef, nodes.ConstRef))
        return operand, sym

    def enumerator(self, e: ast.Member) -> nodes.Const | None:
        """`Mode.A`: the constant of that enumerator (None after E0207 for an unknown one)."""
        enum, where = self.m.enums[e.base.name]
        if e.member in enum.members:
            return nodes.Const(enum.members.index(e.member), enum)
        close = difflib.get_close_matches(e.member, list(enum.members), n=1)
        self.error(
            "E0207",
            f"ENUM {enum.name} has no enumerator '{e.member}'",
            e.member_span,
            note(f"{enum.name} is {' | '.join(enum.members)}", where),
            *([help_(f"did you mean '{enum.name}.{close[0]}'?")] if close else []),
        )
        return None

    def _not_an_instance(self, base: ast.Name, sym: Symbol | None) -> None:
        if sym is None:
            self._undefined(base.name, base.span)
        else:
            self.error(
                "E0203",
                f"'{base.name}' is {sym.written}, not a sub-instance: it has no members",
                base.span,
                note(f"'{base.name}' is declared here", sym.span),
            )

    def _undefined(self, name: str, span: Span, detail: str = "") -> None:
        candidates = list(self.m.visible_names(self.component, self.scopes))
        close = difflib.get_close_matches(name, candidates, n=1)
        self.error(
            "E0200",
            f"undefined name '{name}'{detail}",
            span,
            *([help_(f"did you mean '{close[0]}'?")] if close else []),
        )

    def pool_access(self, e: ast.Index) -> tuple[nodes.Variable, nodes.Operand] | None:
        pool, _ = self.variable(e.base)
        index = self.expr(e.index, I32)
        if pool is None:
            return None
        if isinstance(pool, nodes.ConstRef) or not isinstance(pool.type, (Pool, List)):
            self.error(
                "E0203",
                f"'{self.text(e.base.span)}' is {pool.type}, not a POOL; it cannot be indexed",
                e.base.span,
            )
            return None
        if not isinstance(index.type, (Int, Error)):
            self.error(
                "E0203",
                f"a POOL index must be I32, but this is {index.type}",
                e.index.span,
                *(
                    [help_(f"convert with I32({self.text(e.index.span)})")]
                    if isinstance(index.type, Float)
                    else []
                ),
            )
        return pool, index

    def unary(self, e: ast.Unary, hint: Type | None) -> nodes.Operand:
        if e.op == "NOT":
            x = self.expr(e.operand, BOOL)
            if not isinstance(x.type, (Bool, Error)):
                self.error("E0203", f"NOT takes a BOOL, but this is {x.type}", e.operand.span)
                return nodes.Const(False, BOOL)
            dest = self.temp(BOOL)
            self.emit(nodes.UnOp(dest, Op.NOT, x, e.span))
            return dest
        if isinstance(e.operand, ast.Number):  # a negative literal stays a literal
            c = self.number(e.operand, hint, negated=True)
            if isinstance(c.type, Error):
                return c
            return nodes.Const(-c.value, c.type)
        x = self.expr(e.operand, hint)
        if isinstance(x.type, Error):
            return x
        if isinstance(x.type, Enum):
            return self.enum_misuse("'-' on", x.type, e.span)
        if not isinstance(x.type, (Float, Int)):
            self.error("E0203", f"'-' takes a number, but this is {x.type}", e.operand.span)
            return nodes.Const(0, ERROR)
        dest = self.temp(x.type)
        self.emit(nodes.UnOp(dest, Op.NEG, x, e.span))
        return dest

    def logical(self, e: ast.Binary) -> nodes.Operand:
        left = self.condition_operand(e.left, e.op)
        right_block, right = self.sub_block(lambda: self.condition_operand(e.right, e.op))
        dest = self.temp(BOOL)
        self.emit(nodes.Logical(dest, Op(e.op.lower()), left, right_block, right, e.span))
        return dest

    def condition_operand(self, e: ast.Expr, op: str) -> nodes.Operand:
        x = self.expr(e, BOOL)
        if not isinstance(x.type, (Bool, Error)):
            self.error("E0203", f"{op} takes BOOL operands, but this is {x.type}", e.span)
            return nodes.Const(False, BOOL)
        return x

    def binary(self, e: ast.Binary, hint: Type | None) -> nodes.Operand:
        op = e.op
        is_compare = op in COMPARE
        own_hint = None if is_compare else (hint if op in "+-" else precision_only(hint))
        if self.is_open(e.left) and not self.is_open(e.right):
            right = self.expr(e.right, own_hint)
            left = self.expr(e.left, partner_hint(op, right.type))
        else:
            left = self.expr(e.left, own_hint)
            right = self.expr(e.right, partner_hint(op, left.type))
        if op in "*/":
            self.m.operand_types[id(e)] = (left.type, right.type)
        if isinstance(left.type, Error) or isinstance(right.type, Error):
            return nodes.Const(0, ERROR) if not is_compare else nodes.Const(False, BOOL)
        result = self.binary_type(e, op, left, right)
        if isinstance(result, Error):
            return nodes.Const(0, ERROR) if not is_compare else nodes.Const(False, BOOL)
        dest = self.temp(result)
        self.emit(nodes.BinOp(dest, ARITH.get(op) or COMPARE[op], left, right, e.op_span))
        return dest

    def binary_type(
        self, e: ast.Binary, op: str, left: nodes.Operand, right: nodes.Operand
    ) -> Type:
        lt, rt = left.type, right.type
        if op in ("==", "!=") and isinstance(lt, Bool) and isinstance(rt, Bool):
            return BOOL
        if isinstance(lt, Enum) or isinstance(rt, Enum):
            return self.enum_comparison(e, op, lt, rt)
        for t, side in ((lt, e.left), (rt, e.right)):
            if not isinstance(t, (Float, Int)):
                self.error(
                    "E0203", f"'{op}' takes numbers, but {self.text(side.span)} is {t}", side.span
                )
                return ERROR
        if op == "%":
            if not (isinstance(lt, Int) and isinstance(rt, Int)):
                self.error(
                    "E0203",
                    "'%' is defined on I32 only",
                    e.op_span,
                    note(f"the operands are {lt} and {rt}"),
                )
                return ERROR
            return I32
        if type(lt) is not type(rt) or (
            isinstance(lt, Float) and isinstance(rt, Float) and lt.bits != rt.bits
        ):
            self.mixed_precision(e, lt, rt)
            return ERROR
        if isinstance(lt, Int):
            return BOOL if op in COMPARE else I32
        assert isinstance(lt, Float) and isinstance(rt, Float)  # the types are equal, numbers
        if op in ("*", "/"):
            return Float(lt.bits, lt.unit * rt.unit if op == "*" else lt.unit / rt.unit)
        if not self.require_same_unit(
            "E0100", (left, e.left), (right, e.right), e.op_span, f"'{op}'"
        ):
            return ERROR
        return BOOL if op in COMPARE else lt

    def enum_comparison(self, e: ast.Binary, op: str, lt: Type, rt: Type) -> Type:
        """Values of one ENUM compare with == and !=; nothing else applies to them (E0207)."""
        if op in ("==", "!=") and lt == rt:
            return BOOL
        if op in ("==", "!=") and isinstance(lt, Enum) and isinstance(rt, Enum):
            self.error(
                "E0207",
                f"values of two ENUMs compared: {lt.name} and {rt.name}",
                e.op_span,
                note(f"'{self.text(e.left.span)}' is {lt}", e.left.span),
                note(f"'{self.text(e.right.span)}' is {rt}", e.right.span),
            )
        elif op in ("==", "!="):
            enum, other = (lt, rt) if isinstance(lt, Enum) else (rt, lt)
            assert isinstance(enum, Enum)  # one operand is an ENUM (the caller's condition)
            self.error(
                "E0207",
                f"an ENUM {enum.name} compared with {other}",
                e.op_span,
                help_(f"compare it with one of its values: {enum.name}.{enum.members[0]}, ..."),
            )
        else:
            enum = lt if isinstance(lt, Enum) else rt
            assert isinstance(enum, Enum)  # one operand is an ENUM (the caller's condition)
            self.error(
                "E0207",
                f"'{op}' on an ENUM ({enum.name}): only == and != apply to enumerations",
                e.op_span,
                help_("an ENUM has no order and no arithmetic; compare it with == or !="),
            )
        return ERROR

    def enum_misuse(self, what: str, t: Enum, span: Span) -> nodes.Const:
        self.error(
            "E0207",
            f"{what} an ENUM ({t.name}): only ==, != and assignment apply to enumerations",
            span,
        )
        return nodes.Const(0, ERROR)

    def power(self, e: ast.Power, hint: Type | None) -> nodes.Operand:
        base = self.expr(e.base, precision_only(hint))
        exponent = self.m.constant_rational(e.exponent)
        if exponent is not None and not (
            abs(exponent.numerator) <= MAX_EXPONENT and exponent.denominator <= MAX_EXPONENT
        ):
            self.error(
                "E0105",
                f"the exponent {exponent} is too large (at most {MAX_EXPONENT} in numerator and "
                "denominator)",
                e.exponent.span,
            )
            return nodes.Const(0, ERROR)
        if exponent is None:
            self.error(
                "E0105",
                "the exponent must be a constant integer or rational",
                e.exponent.span,
                help_("write e.g. x^2, x^-1 or x^(1/2); for a variable power use exp(y * log(x))"),
            )
            return nodes.Const(0, ERROR)
        if isinstance(base.type, Error):
            return base
        if isinstance(base.type, Enum):
            return self.enum_misuse("'^' on", base.type, e.span)
        if isinstance(base.type, Int):
            if exponent.denominator != 1 or exponent < 0:
                self.error(
                    "E0203",
                    "an I32 may be raised only to a non-negative integer power",
                    e.exponent.span,
                )
                return nodes.Const(0, ERROR)
        elif not isinstance(base.type, Float):
            self.error("E0203", f"'^' takes a number, but this is {base.type}", e.base.span)
            return nodes.Const(0, ERROR)
        return self.expand_power(base, exponent, e.span)

    def expand_power(self, base: nodes.Operand, r: Fraction, span: Span) -> nodes.Operand:
        """x^(p/q) in basic operations both backends share: x*x*..., 1/x^n, sqrt for q = 2, and
        exp(r*log(x)) for other q."""
        t = base.type
        if isinstance(t, Float) and r.denominator == 2:
            root = self.temp(Float(t.bits, t.unit ** Fraction(1, 2)))
            self.emit(nodes.Call(root, Builtin.SQRT, (base,), span))
            return self.expand_power(root, Fraction(r.numerator), span)
        if isinstance(t, Float) and r.denominator != 1:
            self.require_dimensionless_for_pow(t, span)
            log = self.temp(Float(t.bits))
            self.emit(nodes.Call(log, Builtin.LOG, (base,), span))
            scaled = self.temp(Float(t.bits))
            self.emit(nodes.BinOp(scaled, Op.MUL, log, nodes.Const(r, Float(t.bits)), span))
            dest = self.temp(Float(t.bits, t.unit**r))
            self.emit(nodes.Call(dest, Builtin.EXP, (scaled,), span))
            return dest
        n = abs(int(r))
        if n == 0:
            if isinstance(t, Int):
                return nodes.Const(1, I32)
            assert isinstance(t, Float)
            return nodes.Const(1, Float(t.bits))
        acc = self.integer_power(base, n, span)
        if r < 0:
            assert isinstance(t, Float) and isinstance(acc.type, Float)  # 1/x^n is a float
            dest = self.temp(Float(t.bits, ONE / acc.type.unit))
            self.emit(nodes.BinOp(dest, Op.DIV, nodes.Const(1, Float(t.bits)), acc, span))
            acc = dest
        return acc

    def integer_power(self, base: nodes.Operand, n: int, span: Span) -> nodes.Operand:
        """x^n by square-and-multiply, low bit first: at most 2 log2(n) multiplications."""
        result: nodes.Operand | None = None
        square = base
        while True:
            if n & 1:
                result = square if result is None else self.multiply(result, square, span)
            n >>= 1
            if not n:
                assert result is not None  # n >= 1
                return result
            square = self.multiply(square, square, span)

    def multiply(self, a: nodes.Operand, b: nodes.Operand, span: Span) -> nodes.Temp:
        t: Type = I32
        if isinstance(a.type, Float):
            assert isinstance(b.type, Float)  # the factors of a power have one type
            t = Float(a.type.bits, a.type.unit * b.type.unit)
        dest = self.temp(t)
        self.emit(nodes.BinOp(dest, Op.MUL, a, b, span))
        return dest

    def require_dimensionless_for_pow(self, t: Float, span: Span) -> None:
        if not t.unit.is_dimensionless:
            self.error(
                "E0105",
                f"a power with a denominator other than 2 is computed as exp(r*log(x)) and needs "
                f"a dimensionless base, but the base has unit {format_unit(t.unit)}",
                span,
            )

    def convert(self, e: ast.ConvertTo, hint: Type | None) -> nodes.Operand:
        target = self.m.units.resolve(e.unit, self.diags, self.unit_vars)
        x = self.expr(e.operand, precision_only(hint))
        if target is None or isinstance(x.type, Error):
            return nodes.Const(0, ERROR)
        if isinstance(x.type, Enum):
            return self.enum_misuse("TO on", x.type, e.span)
        if not isinstance(x.type, Float):
            self.error(
                "E0203", f"TO converts a float quantity, but this is {x.type}", e.operand.span
            )
            return nodes.Const(0, ERROR)
        if not x.type.unit.same_dimension(target):
            self.error(
                "E0103",
                f"cannot convert {format_unit(x.type.unit)} to {format_unit(target)}: "
                "they are different dimensions",
                e.span,
                *self.operand_notes(e.operand, x),
                help_("TO changes the scale of a quantity, never its dimension"),
            )
            return nodes.Const(0, ERROR)
        factor = x.type.unit.scale / target.scale
        result = Float(x.type.bits, target)
        if isinstance(x, nodes.Const) and factor.rational is not None:
            return nodes.Const(
                Fraction(x.value) * factor.rational, result
            )  # exact, rounded once later
        dest = self.temp(result)
        self.emit(nodes.Convert(dest, x, factor, e.span))
        return dest

    def cast(self, e: ast.Cast, hint: Type | None) -> nodes.Operand:
        float_literals = (
            e.kind in ("F32", "F64") and self.is_open(e.operand) and has_float_literal(e.operand)
        )
        x = self.expr(e.operand, Float(int(e.kind[1:])) if float_literals else None)
        if isinstance(x.type, Error):
            return x
        if isinstance(x.type, Enum):
            return self.enum_misuse(f"{e.kind}() of", x.type, e.span)
        if e.kind == "BOOL":
            self.error(
                "E0203",
                "there is no conversion to BOOL",
                e.span,
                help_("compare instead, e.g. x != 0"),
            )
            return nodes.Const(False, BOOL)
        if e.kind == "I32":
            if isinstance(x.type, Int):
                return x
            if not isinstance(x.type, Float):
                self.error("E0203", f"I32() converts a float, not {x.type}", e.operand.span)
                return nodes.Const(0, ERROR)
            if not x.type.unit.is_dimensionless:
                self.error(
                    "E0104",
                    f"I32() needs a dimensionless value, but this has unit {format_unit(x.type.unit)}",
                    e.operand.span,
                    help_("divide by a unit value first, e.g. I32(x / 1[m])"),
                )
                return nodes.Const(0, ERROR)
            result: Type = I32
        else:
            bits = int(e.kind[1:])
            if isinstance(x.type, Int):
                result = Float(bits)
            elif isinstance(x.type, Float):
                if x.type.bits == bits:
                    return x
                result = Float(bits, x.type.unit)
            else:
                self.error("E0203", f"{e.kind}() converts a number, not {x.type}", e.operand.span)
                return nodes.Const(0, ERROR)
        dest = self.temp(result)
        self.emit(nodes.Cast(dest, x, e.span))
        return dest

    # --- calls ------------------------------------------------------------------------------

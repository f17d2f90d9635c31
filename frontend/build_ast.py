"""Grammar rules -> AST nodes (frontend/ast.py): the parser (frontend/lalr.py) calls the method
named after each rule (or its `-> alias`) with the rule's span and its kept children."""

from fractions import Fraction

from aerolang.frontend import ast
from aerolang.frontend.lexing import Token
from aerolang.frontend.syntax_errors import KEYWORDS, V2_KEYWORDS, keyword_as_name_message

from aerolang.source import Span

MAX_EXPONENT_DIGITS = 9
UNIT_ONLY_LETTERS = frozenset("\u00b5\u03bc\u03a9\u2126")  # micro sign, Greek mu, omega, ohm sign


class SyntaxProblem(Exception):
    """A syntax error found while building the AST (after the grammar accepted the tokens)."""

    def __init__(self, code: str, message: str, span: Span, help_text: str | None = None):
        super().__init__(message)
        self.code, self.message, self.span, self.help_text = code, message, span, help_text


def _upto(span: Span, last) -> Span:
    """From the start of a rule to the end of its last meaningful child: the trailing newline,
    which the rule's span includes, is not part of what a diagnostic underlines."""
    end = last.span
    return Span(span.line, span.col, end.end_line, end.end_col)


def _ident(tok: Token) -> str:
    if tok.value in V2_KEYWORDS:
        raise SyntaxProblem(
            "E0001",
            keyword_as_name_message(tok.value),
            tok.span,
            f"rename it, e.g. '{tok.value.lower()}_value'",
        )
    if tok.value in KEYWORDS:
        raise SyntaxProblem("E0001", keyword_as_name_message(tok.value), tok.span)
    if not UNIT_ONLY_LETTERS.isdisjoint(tok.value):
        raise SyntaxProblem(
            "E0001",
            f"'{tok.value}' is not a valid name: 'µ' and 'Ω' may appear only in units",
            tok.span,
        )
    return tok.value


class AstBuilder:
    """One method per grammar rule (or alias); each gets the rule's span, then its kept children."""

    # --- module and declarations -----------------------------------------------------------
    def start(self, span, *children):
        annotations = tuple(c for c in children if isinstance(c, ast.Annotation))
        rest = [c for c in children if not isinstance(c, ast.Annotation)]
        name_tok, items = rest[0], rest[1:]
        return ast.Module(_ident(name_tok), name_tok.span, annotations, tuple(items), span)

    def annotation(self, span, tok):
        return ast.Annotation(tok.value[1:], tok.span)

    def unit_decl(self, span, name, definition):
        return ast.UnitDecl(_ident(name), name.span, definition, _upto(span, definition))

    def const_decl(self, span, name, type_, value):
        return ast.ConstDecl(_ident(name), name.span, type_, value, _upto(span, value))

    def component(self, span, *children):
        annotations = tuple(c for c in children if isinstance(c, ast.Annotation))
        rest = [c for c in children if not isinstance(c, ast.Annotation)]
        name = rest[0]
        return ast.ComponentDecl(
            _ident(name), name.span, annotations, tuple(rest[1:]), _upto(span, name)
        )

    def enum_decl(self, span, name, *members):
        return ast.EnumDecl(
            _ident(name),
            name.span,
            tuple((_ident(m), m.span) for m in members),
            _upto(span, members[-1]),
        )

    def instance_decl(self, span, name, component, args):
        return ast.InstanceDecl(
            _ident(name),
            name.span,
            _ident(component),
            component.span,
            args or (),
            _upto(span, component),
        )

    def _field(self, kind, span, name, type_, init=None):
        return ast.FieldDecl(kind, _ident(name), name.span, type_, init, _upto(span, init or type_))

    def param_decl(self, span, name, type_, init):
        return self._field("PARAM", span, name, type_, init)

    def input_decl(self, span, name, type_):
        return self._field("INPUT", span, name, type_)

    def output_decl(self, span, name, type_, init):
        if init is None:
            raise SyntaxProblem(
                "E0001",
                f"OUTPUT '{name.value}' needs an initial value",
                span,
                f"write `OUTPUT {name.value}: ... = 0`",
            )
        return self._field("OUTPUT", span, name, type_, init)

    def state_decl(self, span, name, type_, init):
        return self._field("STATE", span, name, type_, init)

    def proc_decl(self, span, name, unit_vars, params, result, *body):
        return ast.ProcDecl(
            _ident(name),
            name.span,
            unit_vars or (),
            params or (),
            result,
            tuple(body),
            _upto(span, result or name),
        )

    def unit_vars(self, span, *names):
        return tuple((_ident(n), n.span) for n in names if n.type == "NAME")

    def proc_params(self, span, *params):
        return tuple(params)

    def proc_param(self, span, name, type_):
        return ast.ProcParam(_ident(name), type_, _upto(span, type_))

    def table_decl(self, span, name, arg, arg_type, result_type, breakpoints, values):
        return ast.TableDecl(
            _ident(name),
            name.span,
            _ident(arg),
            arg_type,
            result_type,
            breakpoints,
            values,
            _upto(span, values),
        )

    def table_points(self, span, *children):
        *entries, unit = children
        return ast.TablePoints(tuple(entries), unit, span)

    def table_unit(self, span, unit):
        return unit

    def loop_decl(self, span, name, period, *body):
        return ast.LoopDecl(_ident(name), name.span, period, tuple(body), _upto(span, period))

    # --- types --------------------------------------------------------------------------------
    def scalar_type(self, span, kind, unit):
        if unit is not None and kind.value in ("I32", "BOOL"):
            raise SyntaxProblem(
                "E0203",
                f"{kind.value} carries no unit",
                span,
                f"{kind.value} is dimensionless; use F32@unit or F64@unit for a quantity",
            )
        return ast.ScalarType(kind.value, unit, span)

    def named_type(self, span, name):
        return ast.NamedType(_ident(name), name.span)

    def pool_type(self, span, _lt, element, size, _gt):
        return ast.PoolType(element, size, span)

    def list_type(self, span, _lt, element, _gt):
        return ast.ListType(element, span)

    # --- units ------------------------------------------------------------------------------
    def unit_name(self, span, tok):
        return ast.UnitName(tok.value, tok.span)

    def unit_number(self, span, tok):
        return ast.UnitNumber(tok.value, tok.span)

    def unit_mul(self, span, left, right):
        return ast.UnitMul(left, right, span)

    def unit_div(self, span, left, right):
        return ast.UnitDiv(left, right, span)

    def unit_pow(self, span, base, exponent):
        return ast.UnitPow(base, exponent, span)

    def unit_exponent(self, span, numerator, denominator=None):
        if any(
            len(t.value.lstrip("-")) > MAX_EXPONENT_DIGITS
            for t in (numerator, denominator)
            if t is not None
        ):
            raise SyntaxProblem(
                "E0105", f"a unit exponent has at most {MAX_EXPONENT_DIGITS} digits", span
            )
        if denominator is not None and int(denominator.value) == 0:
            raise SyntaxProblem("E0105", "unit exponent has a zero denominator", span)
        return Fraction(
            int(numerator.value), int(denominator.value) if denominator is not None else 1
        )

    # --- statements ---------------------------------------------------------------------------
    def let_stmt(self, span, name, type_, value):
        return ast.Let(_ident(name), name.span, type_, value, _upto(span, value))

    def assign_stmt(self, span, target, value):
        return ast.Assign(target, value, _upto(span, value))

    def if_stmt(self, span, condition, *rest):
        orelse = rest[-1]
        body = [s for s in rest[:-1] if not isinstance(s, ast.IfBranch)]
        elifs = [s for s in rest[:-1] if isinstance(s, ast.IfBranch)]
        first = ast.IfBranch(condition, tuple(body), _upto(span, condition))
        return ast.If((first, *elifs), orelse, first.span)

    def elif_clause(self, span, condition, *body):
        return ast.IfBranch(condition, tuple(body), _upto(span, condition))

    def else_clause(self, span, *body):
        return tuple(body)

    def for_stmt(self, span, var, start, stop, *body):
        return ast.For(_ident(var), var.span, start, stop, tuple(body), _upto(span, stop))

    def while_stmt(self, span, condition, *body):
        return ast.While(condition, tuple(body), _upto(span, condition))

    def return_stmt(self, span, value):
        span = (
            _upto(span, value)
            if value is not None
            else Span(span.line, span.col, span.line, span.col + 6)
        )
        return ast.Return(value, span)

    def break_stmt(self, span):
        return ast.Break(Span(span.line, span.col, span.line, span.col + len("BREAK")))

    def call_stmt(self, span, call):
        if isinstance(call, ast.Cast):  # `F64(x)` on its own line reads as a call
            raise SyntaxProblem(
                "E0203",
                f"the result of {call.kind}() is not used",
                call.span,
                "a call on its own line must be a PROC call",
            )
        return ast.ExprStmt(call, call.span)

    # --- contracts ------------------------------------------------------------------------------
    def _clause(self, kind, span, clause_range, condition):
        return ast.Clause(kind, clause_range, condition, _upto(span, condition))

    def require_clause(self, span, clause_range, condition):
        return self._clause("REQUIRE", span, clause_range, condition)

    def ensure_clause(self, span, clause_range, condition):
        return self._clause("ENSURE", span, clause_range, condition)

    def invariant_clause(self, span, clause_range, condition):
        return self._clause("INVARIANT", span, clause_range, condition)

    def assert_clause(self, span, clause_range, condition):
        return self._clause("ASSERT", span, clause_range, condition)

    def clause_range(self, span, var, start, stop):
        return ast.ClauseRange(_ident(var), var.span, start, stop, span)

    def old(self, span, name):
        return ast.Old(ast.Name(_ident(name), name.span), span)

    def result(self, span):
        return ast.Result(span)

    # --- expressions --------------------------------------------------------------------------
    def _binary(self, span, left, op, right, op_span):
        return ast.Binary(op, left, right, op_span, span)

    def or_op(self, span, left, right):
        return self._binary(span, left, "OR", right, span)

    def and_op(self, span, left, right):
        return self._binary(span, left, "AND", right, span)

    def not_op(self, span, operand):
        return ast.Unary("NOT", operand, span)

    def compare(self, span, left, op, right):
        return self._binary(span, left, op.value, right, op.span)

    def binary(self, span, left, op, right):
        return self._binary(span, left, op.value, right, op.span)

    def convert_to(self, span, operand, unit):
        return ast.ConvertTo(operand, unit, span)

    def negate(self, span, operand):
        return ast.Unary("-", operand, span)

    def power(self, span, base, exponent):
        return ast.Power(base, exponent, span)

    def number(self, span, tok):
        return ast.Number(tok.value, None, tok.span)

    def quantity(self, span, tok, unit):
        return ast.Number(tok.value, unit, span)

    def true(self, span):
        return ast.Bool(True, span)

    def false(self, span):
        return ast.Bool(False, span)

    def period(self, span):
        return ast.Period(span)

    def name(self, span, tok):
        return ast.Name(_ident(tok), tok.span)

    def index(self, span, name, index):
        return ast.Index(ast.Name(_ident(name), name.span), index, span)

    def member(self, span, base, member):
        return ast.Member(ast.Name(_ident(base), base.span), _ident(member), member.span, span)

    def member_index(self, span, base, member, index):
        return ast.Index(self.member(span, base, member), index, span)

    # An assignment's target is the expression it would read as.
    target_name, target_index, target_member, target_member_index = (
        name,
        index,
        member,
        member_index,
    )

    def call(self, span, func, args):
        if func.value in ("F32", "F64", "I32", "BOOL"):
            # Where a name may also stand, the lexer reads `F64(` as a name and a call.
            if args is None or len(args) != 1 or args[0].name is not None:
                raise SyntaxProblem("E0204", f"{func.value}(...) converts exactly one value", span)
            return ast.Cast(func.value, args[0].value, span)
        return ast.Call(None, _ident(func), func.span, args or (), span)

    def method_call(self, span, receiver, func, args):
        base = ast.Name(_ident(receiver), receiver.span)
        return ast.Call(base, _ident(func), func.span, args or (), span)

    def cast(self, span, kind, operand):
        return ast.Cast(kind.value, operand, span)

    def arguments(self, span, *args):
        return tuple(
            a if isinstance(a, ast.Argument) else ast.Argument(None, a, a.span) for a in args
        )

    def named_argument(self, span, name, value):
        return ast.Argument(_ident(name), value, span)

"""Literal typing: which expressions take their precision (and, for zero, their unit) from the
context, and the hint a context gives (docs/language.md, "Types and literals")."""

from aerolang.frontend import ast
from aerolang.ir import builtins
from aerolang.ir.ops import FROM_SOURCE
from aerolang.ir.types import Bool, Error, Float, Int, Type

ARITH = {text: op for text, op in FROM_SOURCE.items() if op.is_arithmetic}
COMPARE = {text: op for text, op in FROM_SOURCE.items() if op.is_comparison}


class OpenLiterals:
    """Which expressions are literal-only, and so take their precision from the context; the
    answer is kept per node, because the lowering asks again at every operator of a chain
    `a + b + c + ...`, and walking the chain each time would take quadratic time."""

    def __init__(self):
        self._known: dict[int, bool] = {}  # by id: the AST outlives the lowering

    def __call__(self, e: ast.Expr) -> bool:
        known = self._known.get(id(e))
        if known is None:
            known = self._known[id(e)] = self._is_open(e)
        return known

    def _is_open(self, e: ast.Expr) -> bool:
        match e:
            case ast.Number() | ast.Period():
                return True
            case ast.Unary(op="-", operand=x) | ast.ConvertTo(operand=x):
                return self(x)
            case ast.Binary(op=op, left=a, right=b) if op in ARITH:
                return self(a) and self(b)
            case ast.Power(base=b):
                return self(b)
            case ast.Call(receiver=None, func=f, args=args) if (
                f in builtins.ARITY and builtins.BUILTINS[builtins.Builtin(f)].open
            ):
                return all(a.name is None and self(a.value) for a in args)
        return False


def has_float_literal(e: ast.Expr) -> bool:
    match e:
        case ast.Number(text=t, unit=u):
            return u is not None or not t.isdigit()
        case ast.Period() | ast.ConvertTo():
            return True
        case ast.Unary(operand=x) | ast.Power(base=x):
            return has_float_literal(x)
        case ast.Call(func=f, args=args):
            return f in builtins.FLOAT_ONLY or any(has_float_literal(a.value) for a in args)
        case ast.Binary(left=a, right=b):
            return has_float_literal(a) or has_float_literal(b)
    return False


def precision_only(hint: Type | None) -> Type | None:
    if isinstance(hint, Float):
        return Float(hint.bits)
    return hint if isinstance(hint, Int) else None


def partner_hint(op: str, t: Type) -> Type | None:
    """The hint for a literal beside an operand of type t."""
    if isinstance(t, Error):
        return None
    if op in "+-" or op in COMPARE:
        return t if isinstance(t, (Float, Int, Bool)) else None
    return precision_only(t)

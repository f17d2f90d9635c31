"""Types and units spelled from the parsed tree, as the source wrote them but without its layout:
no comment, line break or spacing of the source survives (issue 12: a comment inside a type
reached the generated code through the type's source text)."""

from fractions import Fraction

from aerolang.frontend import ast


def unit_text(u: ast.UnitExpr) -> str:
    """`kg*m/s^2`, `(N*m)/rad`, `m^(1/2)`: `*` and `/` associate left, so a product or quotient
    on the right of another, or under `^`, is bracketed."""
    match u:
        case ast.UnitName(name=name):
            return name
        case ast.UnitNumber(text=text):
            return text
        case ast.UnitMul(left=a, right=b) | ast.UnitDiv(left=a, right=b):
            op = "*" if isinstance(u, ast.UnitMul) else "/"
            return f"{unit_text(a)}{op}{_operand(b)}"
        case ast.UnitPow(base=base, exponent=e):
            return f"{_operand(base)}^{_exponent(e)}"
    raise AssertionError(u)


def _operand(u: ast.UnitExpr) -> str:
    return f"({unit_text(u)})" if isinstance(u, (ast.UnitMul, ast.UnitDiv)) else unit_text(u)


def _exponent(e: Fraction) -> str:
    return str(e.numerator) if e.denominator == 1 else f"({e.numerator}/{e.denominator})"


def type_text(t: ast.TypeExpr, pool_size: int | None = None) -> str:
    """`F32@deg`, `POOL<F32@m, 8>` (the size as evaluated: the source may spell it as a CONST
    or an expression), `LIST<I32>`."""
    match t:
        case ast.ScalarType(kind=kind, unit=unit):
            return kind if unit is None else f"{kind}@{unit_text(unit)}"
        case ast.PoolType(element=element):
            return f"POOL<{type_text(element)}, {'?' if pool_size is None else pool_size}>"
        case ast.ListType(element=element):
            return f"LIST<{type_text(element)}>"
        case ast.NamedType(name=name):
            return name
    raise AssertionError(t)

"""Constant evaluation: run a straight-line IR block whose operands are constants.

The block is the lowering of a constant expression (a CONST, a PARAM default, an initial value,
a period, a POOL size, a FOR bound); each instruction is computed by ir/semantics.py in its
exact mode, so `CONST C: F32 = 0.1 + 0.2` is rounded to binary32 once, at the end, and I32
arithmetic wraps exactly as it does at run time.
"""

import math
from fractions import Fraction

from aerolang.ir import nodes, semantics
from aerolang.ir.types import Bool, Enum, Float, Int


class NotConstant(Exception):
    pass


def evaluate_block(
    block: list[nodes.Instr], result: nodes.Operand, consts: dict[str, nodes.Const]
) -> nodes.Const:
    values: dict[int, semantics.Exact] = {}

    def value(op: nodes.Operand) -> semantics.Exact:
        match op:
            case nodes.Const(value=v):
                return v
            case nodes.Temp(id=i):
                return values[i]
            case nodes.ConstRef(name=name):
                return consts[name].value
        raise NotConstant("it reads a variable")

    for instr in block:
        if not isinstance(instr, semantics.COMPUTATIONS):
            raise NotConstant(f"{type(instr).__name__.lower()} is not allowed in a constant")
        values[instr.dest.id] = semantics.evaluate(instr, value, exact=True)
    if not isinstance(result.type, (Float, Int, Bool, Enum)):  # an error already reported
        raise NotConstant(f"its type is {result.type}")
    final = semantics.settle(value(result))
    if isinstance(result.type, Float) and isinstance(final, float) and math.isfinite(final):
        final = Fraction(final)
    return nodes.Const(final, result.type)

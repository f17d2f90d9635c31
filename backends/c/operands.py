"""The operands an IR instruction reads (nested blocks not included)."""

from aerolang.ir import nodes


def operands(i: nodes.Instr) -> list[nodes.Operand]:
    match i:
        case nodes.BinOp(left=a, right=b):
            return [a, b]
        case (
            nodes.UnOp(operand=a)
            | nodes.Convert(operand=a)
            | nodes.Cast(operand=a)
            | nodes.Lookup(operand=a)
        ):
            return [a]
        case nodes.Call(args=args) | nodes.ProcCall(args=args):
            return list(args)
        case nodes.Copy(value=v) | nodes.Declare(value=v):
            return [v]
        case nodes.Load(index=x):
            return [x]
        case nodes.Store(index=x, value=v):
            return [x, v]
        case nodes.Return(value=v):
            return [v] if v is not None else []
        case nodes.Logical(left=a, right=b):
            return [a, b]
        case nodes.If(branches=branches):
            return [br.condition for br in branches]
        case nodes.For(start=a, stop=b):
            return [a, b]
        case nodes.While(condition=c):
            return [c]
    return []

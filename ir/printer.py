"""A deterministic text form of the IR (`aerolangc FILE --emit ir`), for people and golden tests."""

from aerolang.ir import nodes
from aerolang.ir.floats import round_binary32
from aerolang.ir.types import Enum


def operand(op: nodes.Operand) -> str:
    match op:
        case nodes.Const(value=v, type=Enum() as t):
            return f"{t.name}.{t.members[int(v)]}"
        case nodes.Const(value=v, type=t):
            return f"{_value(v, t)}:{t}"
        case nodes.Temp(id=i):
            return f"%{i}"
        case nodes.Local(name=n):
            return n
        case nodes.FieldRef(path=path, name=n):
            return ".".join(("self", *path, n))
        case nodes.ConstRef(name=n):
            return f"@{n}"
        case nodes.Old(field=f):
            return f"old({operand(f)})"
        case nodes.Result():
            return "result"
    raise AssertionError(op)


def _value(v, t) -> str:
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    return str(v)


def _dest(d) -> str:
    return f"{operand(d)}: {d.type} = " if isinstance(d, nodes.Temp) else f"{operand(d)} = "


def instr_lines(i: nodes.Instr, indent: str) -> list[str]:
    match i:
        case nodes.BinOp(dest=d, op=op, left=a, right=b):
            return [f"{indent}{_dest(d)}{op} {operand(a)}, {operand(b)}"]
        case nodes.UnOp(dest=d, op=op, operand=a):
            return [f"{indent}{_dest(d)}{op} {operand(a)}"]
        case nodes.Convert(dest=d, operand=a, factor=f):
            return [f"{indent}{_dest(d)}convert {operand(a)} by {f}"]
        case nodes.Cast(dest=d, operand=a):
            return [f"{indent}{_dest(d)}cast {operand(a)}"]
        case nodes.Lookup(dest=d, table=t, operand=a):
            return [f"{indent}{_dest(d)}lookup {t}({operand(a)})"]
        case nodes.Call(dest=d, func=f, args=args):
            return [f"{indent}{_dest(d)}call {f}({', '.join(map(operand, args))})"]
        case nodes.ProcCall(dest=d, path=path, proc=p, args=args):
            target = ".".join(("self", *path, p))
            head = _dest(d) if d is not None else ""
            return [f"{indent}{head}call {target}({', '.join(map(operand, args))})"]
        case nodes.Copy(dest=d, value=v):
            return [f"{indent}{operand(d)} = {operand(v)}"]
        case nodes.Declare(local=l, value=v):
            return [f"{indent}let {l.name}: {l.type} = {operand(v)}"]
        case nodes.Load(dest=d, pool=p, index=x):
            return [f"{indent}{_dest(d)}load {operand(p)}[{operand(x)}]"]
        case nodes.Store(pool=p, index=x, value=v):
            return [f"{indent}store {operand(p)}[{operand(x)}] = {operand(v)}"]
        case nodes.Return(value=v):
            return [f"{indent}return" + (f" {operand(v)}" if v is not None else "")]
        case nodes.Break():
            return [f"{indent}break"]
        case nodes.Logical(dest=d, op=op, left=a, right_block=rb, right=b):
            return (
                [f"{indent}{_dest(d)}{op} {operand(a)}, {{"]
                + block_lines(rb, indent + "  ")
                + [f"{indent}}} {operand(b)}"]
            )
        case nodes.If(branches=branches, orelse=orelse):
            out = block_lines(branches[0].condition_block, indent)
            out.append(f"{indent}if {operand(branches[0].condition)} {{")
            out += block_lines(branches[0].body, indent + "  ")
            for br in branches[1:]:
                if br.condition_block.body:  # computed only when the branches before were false
                    out.append(f"{indent}}} elif {{")
                    out += block_lines(br.condition_block, indent + "  ")
                    out.append(f"{indent}}} {operand(br.condition)} {{")
                else:
                    out.append(f"{indent}}} elif {operand(br.condition)} {{")
                out += block_lines(br.body, indent + "  ")
            if orelse is not None:
                out.append(f"{indent}}} else {{")
                out += block_lines(orelse, indent + "  ")
            return out + [f"{indent}}}"]
        case nodes.For(var=v, start=a, stop=b, bounds_block=bb, body=body):
            return (
                block_lines(bb, indent)
                + [f"{indent}for {v.name} in {operand(a)}..{operand(b)} {{"]
                + block_lines(body, indent + "  ")
                + [f"{indent}}}"]
            )
        case nodes.While(condition_block=cb, condition=c, body=body):
            return (
                [f"{indent}while {{"]
                + block_lines(cb, indent + "  ")
                + [f"{indent}}} {operand(c)} {{"]
                + block_lines(body, indent + "  ")
                + [f"{indent}}}"]
            )
        case nodes.Assert(clause=c):
            return clause_lines(c, indent)
        case nodes.ContractFailed(clause=c):
            return [f"{indent}contract_failed #{c.id}"]
    raise AssertionError(i)


def clause_lines(c: nodes.Clause, indent: str) -> list[str]:
    """`require #1 [for i in 0..4] "as written" {` its block `} %n`."""
    quantifier = (
        f" for {c.range.var.name} in {c.range.start}..{c.range.stop}" if c.range is not None else ""
    )
    return (
        [f'{indent}{c.kind.lower()} #{c.id}{quantifier} "{c.text}" {{']
        + block_lines(c.block, indent + "  ")
        + [f"{indent}}} {operand(c.condition)}"]
    )


def block_lines(block: nodes.Block, indent: str) -> list[str]:
    return [line for i in block.body for line in instr_lines(i, indent)]


def print_module(m: nodes.Module) -> str:
    out = [f"module {m.name}{' @embedded' if m.embedded else ''}"]
    for c in m.consts:
        out.append(
            f"const @{c.name}: {c.type} = {operand(c.value).split(':')[0]}"
            + (
                f"  # binary32 {round_binary32(c.value.value).hex()}"
                if str(c.type).startswith("F32") and not isinstance(c.value.value, float)
                else ""
            )
        )
    for comp in m.components:
        tick = (
            f" base_tick {comp.base_tick_seconds} s" if comp.base_tick_seconds is not None else ""
        )
        out.append(f"component {comp.name}{' @embedded' if comp.embedded else ''}{tick} {{")
        for f in comp.fields:
            init = f" = {operand(f.init).split(':')[0]}" if f.init is not None else ""
            out.append(f"  {f.kind.lower()} {f.name}: {f.type}{init}")
        for inst in comp.instances:
            out.append(f"  instance {inst.name}: {inst.component}({_args(inst)})")
        for t in comp.tables:
            out.append(
                f"  table {t.name}({t.arg}: {t.arg_type}) -> {t.result_type} = "
                f"[{', '.join(map(repr, t.xs))}] -> [{', '.join(map(repr, t.ys))}]"
            )
        for p in comp.procs:
            params = ", ".join(f"{q.name}: {q.type}" for q in p.params)
            generic = f"<{', '.join(p.unit_vars)}>" if p.unit_vars else ""
            result = f" -> {p.result}" if p.result is not None else ""
            out.append(f"  proc {p.name}{generic}({params}){result} {{")
            for clause in p.clauses:
                out += clause_lines(clause, "    ")
            out += block_lines(p.body, "    ")
            out.append("  }")
        for loop in comp.loops:
            out.append(f"  loop {loop.name} period {operand(loop.period)} every {loop.every} {{")
            out += block_lines(loop.body, "    ")
            out.append("  }")
        for clause in comp.clauses:
            out += clause_lines(clause, "  ")
        out.append("}")
    for inst in m.instances:
        out.append(f"instance {inst.name}: {inst.component}({_args(inst)})")
    return "\n".join(out) + "\n"


def _args(inst: nodes.Instance) -> str:
    return ", ".join(f"{n} = {operand(v).split(':')[0]}" for n, v in inst.args)

"""The @EMBEDDED discipline (docs/language.md, "@EMBEDDED"), apart from recursion (recursion.py)
and POOL bounds (bounds.py): no dynamic memory (E0300), no unbounded loops (E0303). The rules hold
for all that embedded code can reach: the PROCs of sub-instances it calls, however deep
(`embedded_reach`, which the other two passes use too), and the memory of every sub-instance it
contains."""

from aerolang.ir import nodes
from aerolang.ir.consteval import NotConstant, evaluate_block
from aerolang.ir.types import Error, List
from aerolang.ir.walk import bodies, instructions

from aerolang.diagnostics import Diagnostics, help_, note

Reached = dict[tuple[str, str], str]  # (component, PROC) -> the embedded component that calls it


def embedded_reach(module: nodes.Module) -> Reached:
    """Every PROC of a component that is not @EMBEDDED which @EMBEDDED code calls, directly or
    through other PROCs, with the embedded component whose code reaches it first."""
    procs = {(c.name, p.name): (c, p) for c in module.components for p in c.procs}
    reached: Reached = {}
    for comp in module.components:
        if not comp.embedded:
            continue
        stack = [body for _, body in bodies(comp)]
        while stack:
            for instr in instructions(stack.pop()):
                if not isinstance(instr, nodes.ProcCall):
                    continue
                key = (instr.component, instr.proc)
                if key in reached or key not in procs or procs[key][0].embedded:
                    continue
                reached[key] = comp.name
                stack.append(procs[key][1].body)
    return reached


def check(module: nodes.Module, diags: Diagnostics) -> None:
    consts = {c.name: c.value for c in module.consts}
    comps = {c.name: c for c in module.components}
    for comp in module.components:
        if not comp.embedded:
            continue
        for f in comp.fields:
            if isinstance(f.type, List):
                diags.error(
                    "E0300",
                    f"@EMBEDDED: '{f.name}' is a LIST, which needs dynamic memory",
                    f.span,
                    help_("use a POOL<T, N> with a constant size"),
                )
        for inst in comp.instances:
            found = _list_inside(inst.component, comps, set())
            if found is not None:
                owner, field = found
                diags.error(
                    "E0300",
                    f"@EMBEDDED: sub-instance '{inst.name}' holds a LIST ('{owner}.{field.name}'), "
                    "which needs dynamic memory",
                    inst.span,
                    note(f"'{owner}.{field.name}' is declared here", field.span),
                )
        for _, body in bodies(comp):
            _check_loops(body, consts, diags, "")
    for (comp_name, proc_name), caller in embedded_reach(module).items():
        proc = next(p for p in comps[comp_name].procs if p.name == proc_name)
        _check_loops(
            proc.body,
            consts,
            diags,
            f" (PROC {comp_name}.{proc_name}, called from @EMBEDDED {caller})",
        )


def _check_loops(body: nodes.Block, consts, diags: Diagnostics, where: str) -> None:
    for instr in instructions(body):
        if isinstance(instr, nodes.While):
            diags.error(
                "E0303",
                f"@EMBEDDED: WHILE loops are unbounded{where}",
                instr.span,
                help_("use FOR i IN a..b with constant bounds"),
            )
        elif isinstance(instr, nodes.For) and not _constant_bounds(instr, consts):
            diags.error(
                "E0303",
                f"@EMBEDDED: the bounds of this FOR are not constants{where}",
                instr.span,
                help_("bound the loop by constants (literals or CONSTs) and exit early with IF"),
            )


def _list_inside(name: str, comps, seen: set[str]) -> tuple[str, nodes.Field] | None:
    """A LIST field of component `name` or of anything it contains."""
    if name in seen or name not in comps:
        return None
    seen.add(name)
    comp = comps[name]
    for f in comp.fields:
        if isinstance(f.type, List):
            return name, f
    for inst in comp.instances:
        found = _list_inside(inst.component, comps, seen)
        if found is not None:
            return found
    return None


def _constant_bounds(loop: nodes.For, consts) -> bool:
    if any(isinstance(bound.type, Error) for bound in (loop.start, loop.stop)):
        return True  # a bound that is already an error (an undefined name) is not reported again
    try:
        for bound in (loop.start, loop.stop):
            evaluate_block(list(loop.bounds_block.body), bound, consts)
    except (NotConstant, KeyError):
        return False
    return True

"""Call-graph cycles: recursion is E0301 in @EMBEDDED code (the cycle is shown) and E0400 in C;
a component that contains itself through its INSTANCEs is an error everywhere."""

from aerolang.ir import nodes
from aerolang.ir.walk import instructions

from aerolang.diagnostics import Diagnostics, help_, note
from aerolang.source import Span

Node = tuple[str, str]  # (component, proc)


def check(module: nodes.Module, diags: Diagnostics, target: str | None) -> None:
    comps = {c.name: c for c in module.components}
    _containment_cycles(module, comps, diags)
    edges: dict[Node, list[tuple[Node, Span]]] = {}
    for comp in module.components:
        for proc in comp.procs:
            edges[(comp.name, proc.name)] = [
                ((i.component, i.proc), i.span)
                for i in instructions(proc.body)
                if isinstance(i, nodes.ProcCall)
            ]
    for cycle in _cycles(edges):
        members = [n for n, _ in cycle]
        shown = " -> ".join(f"{c}.{p}" for c, p in members + [members[0]])
        closing_span = cycle[-1][1]
        embedded = any(comps[c].embedded for c, _ in members if c in comps)
        notes = [
            note(f"'{c}.{p}' calls '{cycle[(k + 1) % len(cycle)][0][1]}' here", span)
            for k, ((c, p), span) in enumerate(cycle)
        ]
        if embedded:
            diags.error(
                "E0301",
                f"recursion in @EMBEDDED code: {shown}",
                closing_span,
                *notes,
                help_("rewrite the recursion as a FOR loop with constant bounds"),
            )
        elif target == "c":
            diags.error(
                "E0400", f"the C backend does not support recursion: {shown}", closing_span, *notes
            )


def _cycles(edges: dict[Node, list[tuple[Node, Span]]]) -> list[list[tuple[Node, Span]]]:
    """One cycle through each node that lies on one, as [(node, span of its call to the next)]."""
    found: list[list[tuple[Node, Span]]] = []
    reported: set[Node] = set()
    for start in edges:
        if start in reported:
            continue
        stack = [(start, iter(edges[start]))]
        spans: list[Span] = []  # spans[k]: the call from stack[k] to stack[k + 1]
        explored: set[Node] = set()
        while stack:
            node, calls = stack[-1]
            nxt = next(calls, None)
            if nxt is None:
                stack.pop()
                explored.add(node)
                if spans:
                    spans.pop()
                continue
            callee, span = nxt
            if callee == start:
                closing = spans + [span]
                cycle = [(stack[k][0], closing[k]) for k in range(len(stack))]
                found.append(cycle)
                reported.update(n for n, _ in cycle)
                break
            on_path = any(n == callee for n, _ in stack)
            if on_path or callee in explored or callee in reported or callee not in edges:
                continue
            spans.append(span)
            stack.append((callee, iter(edges[callee])))
    return found


def _containment_cycles(module: nodes.Module, comps, diags: Diagnostics) -> None:
    for comp in module.components:
        seen = {comp.name}
        frontier = [(i, [comp.name]) for i in comp.instances]
        while frontier:
            inst, chain = frontier.pop()
            if inst.component == comp.name:
                shown = " -> ".join(chain + [comp.name])
                diags.error("E0301", f"component {comp.name} contains itself: {shown}", inst.span)
                break
            if inst.component in seen or inst.component not in comps:
                continue
            seen.add(inst.component)
            frontier.extend((i, chain + [inst.component]) for i in comps[inst.component].instances)

"""Call-graph cycles: recursion is E0301 in @EMBEDDED code (the cycle is shown) and E0400 in C;
a component that contains itself through its INSTANCEs is an error everywhere."""

from aerolang.ir import nodes
from aerolang.ir.passes.embedded import embedded_reach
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
    reach = embedded_reach(module)  # PROCs of other components that embedded code calls
    for cycle in _cycles(edges):
        members = [n for n, _ in cycle]
        shown = " -> ".join(f"{c}.{p}" for c, p in members + [members[0]])
        closing_span = cycle[-1][1]
        embedded = any((c in comps and comps[c].embedded) or (c, p) in reach for c, p in members)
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
    """One cycle through each node that lies on one, as [(node, span of its call to the next)]:
    the strongly connected components (Tarjan), then in each, for every node not yet on a
    reported cycle, the shortest cycle back to it. Linear in the calls when there is no cycle
    (a chain of 5,000 PROC calls took over 60 s with a search from every PROC)."""
    found: list[list[tuple[Node, Span]]] = []
    for component in strongly_connected(edges):
        members = set(component)
        covered: set[Node] = set()
        for start in component:
            if start in covered:
                continue
            cycle = _shortest_cycle(start, edges, members)
            if cycle is not None:
                found.append(cycle)
                covered.update(n for n, _ in cycle)
    return found


def strongly_connected(edges: dict[Node, list[tuple[Node, Span]]]) -> list[list[Node]]:
    """Tarjan's strongly connected components, iteratively (no recursion limit), each in the
    order of `edges`, the components in the order of their first node."""
    index: dict[Node, int] = {}
    low: dict[Node, int] = {}
    on_stack: set[Node] = set()
    stack: list[Node] = []
    result: list[list[Node]] = []
    for root in edges:
        if root in index:
            continue
        work = [(root, iter(edges[root]))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, calls = work[-1]
            advanced = False
            for callee, _ in calls:
                if callee not in edges:
                    continue
                if callee not in index:
                    index[callee] = low[callee] = len(index)
                    stack.append(callee)
                    on_stack.add(callee)
                    work.append((callee, iter(edges[callee])))
                    advanced = True
                    break
                if callee in on_stack:
                    low[node] = min(low[node], index[callee])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                result.append(component)
    position = {n: k for k, n in enumerate(edges)}
    for component in result:
        component.sort(key=position.__getitem__)
    result.sort(key=lambda c: position[c[0]])
    return result


def _shortest_cycle(
    start: Node, edges: dict[Node, list[tuple[Node, Span]]], members: set[Node]
) -> list[tuple[Node, Span]] | None:
    """A shortest cycle from `start` back to it inside its component (breadth first)."""
    came_from: dict[Node, tuple[Node, Span]] = {}
    frontier = [start]
    seen = {start}
    while frontier:
        following = []
        for node in frontier:
            for callee, span in edges[node]:
                if callee == start:
                    path = [(node, span)]
                    while node != start:
                        node, span = came_from[node]
                        path.append((node, span))
                    return path[::-1]
                if callee in members and callee not in seen:
                    seen.add(callee)
                    came_from[callee] = (node, span)
                    following.append(callee)
        frontier = following
    return None


def _containment_cycles(module: nodes.Module, comps, diags: Diagnostics) -> None:
    """Each component that contains itself through its INSTANCEs, with the shortest such chain
    (strongly connected components: linear for 3,000 nested sub-instances)."""
    edges: dict[Node, list[tuple[Node, Span]]] = {
        (c.name, ""): [((i.component, ""), i.span) for i in c.instances if i.component in comps]
        for c in module.components
    }
    for component in strongly_connected(edges):
        members = set(component)
        for start in component:
            cycle = _shortest_cycle(start, edges, members)
            if cycle is None:
                continue
            shown = " -> ".join([c for (c, _), _ in cycle] + [start[0]])
            diags.error("E0301", f"component {start[0]} contains itself: {shown}", cycle[-1][1])

"""Iterating over the IR: every instruction of a block, nested regions included."""

from collections.abc import Iterator

from aerolang.ir import nodes


def nested_blocks(instr: nodes.Instr) -> tuple[nodes.Block, ...]:
    match instr:
        case nodes.If(branches=branches, orelse=orelse):
            blocks = [b for br in branches for b in (br.condition_block, br.body)]
            return tuple(blocks + ([orelse] if orelse is not None else []))
        case nodes.For(bounds_block=bounds, body=body):
            return (bounds, body)
        case nodes.While(condition_block=cond, body=body):
            return (cond, body)
        case nodes.Logical(right_block=right):
            return (right,)
    return ()


def instructions(block: nodes.Block) -> Iterator[nodes.Instr]:
    stack = [iter(block.body)]
    while stack:
        instr = next(stack[-1], None)
        if instr is None:
            stack.pop()
            continue
        yield instr
        stack.extend(iter(b.body) for b in reversed(nested_blocks(instr)))


def loop_breaks(body: nodes.Block) -> int:
    """How many BREAKs leave the loop whose body this is (those of nested loops leave those)."""
    count, stack = 0, [body]
    while stack:
        for instr in stack.pop().body:
            if isinstance(instr, nodes.Break):
                count += 1
            elif not isinstance(instr, (nodes.For, nodes.While)):
                stack.extend(nested_blocks(instr))
    return count


def bodies(component: nodes.Component) -> Iterator[tuple[str, nodes.Block]]:
    """Each PROC and LOOP body of a component, with a name for messages."""
    for p in component.procs:
        yield f"PROC {p.name}", p.body
    for loop in component.loops:
        yield f"LOOP {loop.name}", loop.body

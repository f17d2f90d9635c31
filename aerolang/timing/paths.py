"""Worst-case path analysis of machine code: per function, the control-flow graph of its basic
blocks, its natural loops, and the longest path with every loop collapsed into one node whose
cost is its iteration bound times its longest iteration plus its longest exit.

Soundness rests on three facts checked here: the graph is reducible (every cycle is a natural
loop with one header, else E0511), each loop's header runs at most `trip + 1` times per entry
(`trip` when the header cannot exit, the loop being tested at the bottom), and every call is
direct (an indirect call or jump is refused). The same walk with a weight of one per
instruction gives `wcet_instructions`, the largest instruction count of any path (its own
maximum, not the count of the cycle-worst path). Calls add their callee's own bound; a tail
call (`b` to another function) ends the path with the callee's bound.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

from aerolang.timing import costs
from aerolang.timing.disasm import Function, Image, Insn

EXIT = -1  # the pseudo-node every return reaches


class Unbounded(Exception):
    """Code the analysis cannot bound (E0511): what, in which function, at which address."""

    def __init__(self, message: str, function: str, insn: Insn | None = None) -> None:
        super().__init__(message)
        self.message, self.function, self.insn = message, function, insn

    def __str__(self) -> str:
        where = f" at {self.insn.addr:#x}" if self.insn else ""
        line = f" ({self.insn.line[0]}:{self.insn.line[1]})" if self.insn and self.insn.line else ""
        return f"{self.function}{where}{line}: {self.message}"


@dataclass(frozen=True, slots=True)
class LoopInfo:
    """What a loop-bound source is told about a machine loop."""

    function: Function  # the function analysed (its entry)
    symbol: str  # the symbol whose code holds the loop (a shared tail of libgcc, say)
    header: Insn
    lines: frozenset[tuple[str, int]]  # source lines of its own blocks (nested loops excluded)
    index: int  # position among the function's loops, by header address
    insns: tuple[Insn, ...]


@dataclass(frozen=True, slots=True)
class Bound:
    trip: int  # the source loop runs its body at most this many times per entry
    assumption: str | None = None  # printed when the bound is an annotation, not from the IR


# asks for the bound of a machine loop; raises Unbounded when it has none
LoopBounds = Callable[[LoopInfo], Bound]


@dataclass(slots=True)
class Block:
    start: int
    insns: list[Insn] = field(default_factory=list)
    succs: list[tuple[int, bool]] = field(default_factory=list)  # (block, by a taken branch)
    tail: int | None = None  # address of a tail-called function


@dataclass(frozen=True, slots=True)
class FunctionBound:
    name: str
    cycles: int
    instructions: int
    stack: int  # bytes, this function's frame plus the deepest callee
    assumptions: frozenset[str]
    callees: frozenset[str]
    loops: int  # machine loops bounded in this function
    straight: bool = True  # no data-dependent branch: every conditional branch, here and in the
    # callees, only closes or leaves a counted loop (the class whose bound should be tight)


def _ret(insn: Insn) -> bool:
    """A return: bx lr, pop/ldm sp! with pc, ldr pc, [sp], #4."""
    if insn.base == "bx":
        return insn.operands.strip() == "lr"
    name = insn.base.partition(".")[0]
    if name in ("pop",) or (name.startswith("ldm") and insn.operands.startswith("sp!")):
        return "pc" in insn.registers()
    if name == "ldr" and insn.operands.startswith("pc,"):
        return re.fullmatch(r"pc,\[sp\],#\d+", insn.operands.replace(" ", "")) is not None
    return False


def _writes_pc(insn: Insn) -> bool:
    ops = insn.operands.replace(" ", "")
    return ops.startswith("pc,") or (
        "pc" in insn.registers() and not insn.base.startswith(("push", "stm"))
    )


class Analysis:
    """Bounds of the functions of one image under one cost model; memoised per entry."""

    def __init__(
        self,
        image: Image,
        model: costs.CostModel,
        bounds: LoopBounds,
        overrides: dict[str, FunctionBound] | None = None,
    ) -> None:
        self.image, self.model, self.bounds = image, model, bounds
        self.overrides = overrides or {}  # callees taken as given (step() without its loops)
        self.done: dict[int, FunctionBound] = {}
        self.active: list[str] = []

    def function(self, name: str) -> FunctionBound:
        f = self.image.functions.get(name)
        if f is None:
            raise Unbounded("no such function in the image", name)
        return self.at(f.addr, name)

    def at(self, addr: int, name: str) -> FunctionBound:
        if addr in self.done:
            return self.done[addr]
        if name in self.active:
            cycle = " -> ".join([*self.active[self.active.index(name) :], name])
            raise Unbounded(f"recursion ({cycle})", name)
        self.active.append(name)
        try:
            result = self._analyse(addr, name)
        finally:
            self.active.pop()
        self.done[addr] = result
        return result

    def _callee(self, target: int, caller: str, insn: Insn) -> FunctionBound:
        f = self.image.by_addr.get(target)
        if f is not None and f.name in self.overrides:
            return self.overrides[f.name]
        if f is not None:
            return self.at(target, f.name)
        if target not in self.image.insns:
            raise Unbounded(f"call to {target:#x}, where there is no instruction", caller, insn)
        holder = self.image.function_at(target)  # a local label of hand-written assembly
        label = f"{holder.name}+{target - holder.addr:#x}" if holder else f"{target:#x}"
        return self.at(target, label)

    # --- the graph ---------------------------------------------------------------------

    def _graph(self, entry: int, name: str) -> dict[int, Block]:
        succ: dict[int, list[tuple[int, bool]]] = {}
        tails: dict[int, int] = {}
        todo = [entry]
        while todo:
            a = todo.pop()
            if a in succ or a == EXIT:
                continue
            insn = self.image.insns.get(a)
            if insn is None:
                raise Unbounded(f"control reaches {a:#x}, where there is no instruction", name)
            if insn.base.startswith("."):
                raise Unbounded("control reaches data (a literal pool)", name, insn)
            nxt = a + insn.size
            out: list[tuple[int, bool]]
            b = insn.base
            if b == "b":
                target = insn.target
                if target is None:
                    raise Unbounded("branch without a known target", name, insn)
                if target in self.image.by_addr and target != entry:
                    tails[a] = target
                    out = [(nxt, False)] if insn.cond else []
                else:
                    out = [(target, True), (nxt, False)] if insn.cond else [(target, True)]
            elif b in ("cbz", "cbnz"):
                out = [(insn.target, True), (nxt, False)]  # type: ignore[list-item]
            elif b == "bl":
                if insn.target is None:
                    raise Unbounded("call without a known target", name, insn)
                out = [(nxt, False)]
            elif b == "blx":
                raise Unbounded("indirect call", name, insn)
            elif _ret(insn):
                out = [(EXIT, True), (nxt, False)] if insn.cond else [(EXIT, True)]
            elif b in ("bx", "tbb", "tbh") or _writes_pc(insn):
                raise Unbounded(f"indirect jump `{insn.mnemonic} {insn.operands}`", name, insn)
            elif b in ("udf", "bkpt", "svc", "wfi", "wfe"):
                raise Unbounded(f"`{insn.mnemonic}` (the path does not return)", name, insn)
            else:
                out = [(nxt, False)]
            succ[a] = out
            todo.extend(t for t, _ in out)
        # a block starts at the entry, at every branch target and after every instruction that
        # does not simply fall through
        leaders = {entry} | {t for outs in succ.values() for t, taken in outs if taken}
        for a, outs in succ.items():
            if a in tails or len(outs) != 1 or outs[0][0] != a + self.image.insns[a].size:
                leaders |= {t for t, _ in outs}
                leaders.add(a + self.image.insns[a].size)
        leaders.discard(EXIT)
        blocks: dict[int, Block] = {}
        for start in sorted(x for x in leaders if x in succ):
            block = Block(start)
            a = start
            while True:
                insn = self.image.insns[a]
                block.insns.append(insn)
                outs = succ[a]
                nxt = a + insn.size
                if a in tails:
                    block.tail = tails[a]
                    block.succs = [o for o in outs]
                    break
                if len(outs) == 1 and outs[0] == (nxt, False) and nxt not in leaders:
                    a = nxt
                    continue
                block.succs = list(outs)
                break
            blocks[start] = block
        return blocks

    # --- the bound -----------------------------------------------------------------------

    def _analyse(self, entry: int, name: str) -> FunctionBound:
        blocks = self._graph(entry, name)
        func = self.image.by_addr.get(entry) or Function(name, entry, 0)
        _make_reducible(blocks, entry, name)
        loops = _natural_loops(blocks, entry, name)
        assumptions: set[str] = set()
        callees: set[str] = set()
        calls: dict[int, FunctionBound] = {}
        for block in blocks.values():
            for insn in block.insns:
                if insn.base == "bl":
                    fb = self._callee(insn.target, name, insn)  # type: ignore[arg-type]
                    calls[insn.addr] = fb
                    callees.add(fb.name)
                    assumptions |= fb.assumptions
            if block.tail is not None:
                fb = self._callee(block.tail, name, block.insns[-1])
                calls[block.insns[-1].addr] = fb
                callees.add(fb.name)
                assumptions |= fb.assumptions
        trips: dict[int, int] = {}
        for index, (header, body) in enumerate(sorted(loops.items())):
            inner = {b for h, other in loops.items() if h != header and h in body for b in other}
            own = [i for b in sorted(body - inner) for i in blocks[b].insns]
            holder = self.image.function_at(header)
            info = LoopInfo(
                func,
                holder.name if holder else name,
                blocks[header].insns[0],
                frozenset(i.line for i in own if i.line),
                index,
                tuple(own),
            )
            bound = self.bounds(info)
            if bound.assumption:
                assumptions.add(bound.assumption)
            exiting = (
                any(t not in body for t, _ in blocks[header].succs)
                or blocks[header].tail is not None
            )
            trips[header] = max(1, max(bound.trip, 0) + (1 if exiting else 0))

        def cycle_cost(insn: Insn) -> tuple[int, int]:
            try:
                base, taken = costs.cycles(insn, self.model)
            except costs.UnknownInstruction as err:
                raise Unbounded(str(err), name, insn) from None
            fb = calls.get(insn.addr)
            return base + (fb.cycles if fb else 0), taken

        def insn_cost(insn: Insn) -> tuple[int, int]:
            fb = calls.get(insn.addr)
            return 1 + (fb.instructions if fb else 0), 0

        straight = all(fb.straight for fb in calls.values()) and all(
            len(b.succs) < 2
            or any(
                b.start in body and any(t not in body or t == h for t, _ in b.succs)
                for h, body in loops.items()
            )
            for b in blocks.values()
        )
        cycles = _longest(blocks, entry, loops, trips, cycle_cost, name)
        instructions = _longest(blocks, entry, loops, trips, insn_cost, name)
        stack = _stack(blocks, entry, calls, name)
        return FunctionBound(
            name,
            cycles,
            instructions,
            stack,
            frozenset(assumptions),
            frozenset(callees),
            len(loops),
            straight,
        )


def _sccs(blocks: dict[int, Block], nodes: set[int]) -> list[set[int]]:
    """Strongly connected components of the subgraph on `nodes` (Tarjan, iterative)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    stack: list[int] = []
    on: set[int] = set()
    out: list[set[int]] = []
    counter = 0
    for root in sorted(nodes):
        if root in index:
            continue
        work = [(root, iter([t for t, _ in blocks[root].succs if t in nodes]))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on.add(nxt)
                    work.append((nxt, iter([t for t, _ in blocks[nxt].succs if t in nodes])))
                elif nxt in on:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = set()
                while True:
                    x = stack.pop()
                    on.discard(x)
                    comp.add(x)
                    if x == node:
                        break
                out.append(comp)
    return out


def _multi_entry_cycle(
    blocks: dict[int, Block], nodes: set[int], entry: int, preds: dict[int, set[int]]
) -> tuple[set[int], list[int]] | None:
    """A cycle of the subgraph on `nodes` entered at more than one block, searched from the
    outermost level inward (inside a single-entry cycle, its entry removed)."""
    for comp in _sccs(blocks, nodes):
        cyclic = len(comp) > 1 or any(t in comp for t, _ in blocks[next(iter(comp))].succs)
        if not cyclic:
            continue
        entries = sorted(n for n in comp if n == entry or preds[n] - comp)
        if len(entries) > 1:
            return comp, entries
        if entries:
            inner = _multi_entry_cycle(blocks, comp - {entries[0]}, entry, preds)
            if inner is not None:
                return inner
    return None


def _region(blocks: dict[int, Block], comp: set[int], start: int, header: int) -> set[int]:
    """The blocks of the cycle `comp` reachable from `start` without passing `header`."""
    region, todo = {start}, [start]
    while todo:
        x = todo.pop()
        for t, _ in blocks[x].succs:
            if t in comp and t != header and t not in region:
                region.add(t)
                todo.append(t)
    return region


def _make_reducible(blocks: dict[int, Block], entry: int, name: str) -> None:
    """Node splitting: a cycle with several entries (gcc makes them from loops with early exits)
    keeps one entry as its header; for each other entry, the blocks of the cycle it reaches
    before the header are copied for the edges from outside. The paths, and so the bounds, are
    unchanged; the cycle is then a natural loop. Copies take keys below EXIT."""
    next_key = EXIT - 1
    for _ in range(64):
        preds: dict[int, set[int]] = {b: set() for b in blocks}
        for b in blocks.values():
            for t, _ in b.succs:
                if t in preds:
                    preds[t].add(b.start)
        found = _multi_entry_cycle(blocks, set(blocks), entry, preds)
        if found is None:
            return
        comp, entries = found
        order = {b: k for k, b in enumerate(_reverse_postorder(blocks, entry))}
        # the header that needs the least copying (the loop's own header, in gcc's output)
        header = min(
            entries,
            key=lambda h: (
                h != entry,
                sum(len(_region(blocks, comp, e, h)) for e in entries if e != h),
                order.get(h, len(order)),
            ),
        )
        for e in entries:
            if e in (header, entry):
                continue
            # the part of the cycle reachable from e before the header, copied for the edges
            # from outside: the copy leads only to the header or out of the cycle
            region = _region(blocks, comp, e, header)
            copies = {}
            for x in sorted(region):
                copies[x] = next_key
                next_key -= 1
            for x, k in copies.items():
                original = blocks[x]
                succs = [(copies.get(t, t), taken) for t, taken in original.succs]
                blocks[k] = Block(k, list(original.insns), succs, original.tail)
            for p in preds[e] - comp:
                blocks[p].succs = [
                    (copies[e] if t == e else t, taken) for t, taken in blocks[p].succs
                ]
            break  # the cycles again, with the copy in place
    raise Unbounded(
        "irreducible control flow (a cycle with two entries)", name, blocks[entry].insns[0]
    )


def _dominators(blocks: dict[int, Block], entry: int) -> dict[int, set[int]]:
    order = _reverse_postorder(blocks, entry)
    preds: dict[int, list[int]] = {b: [] for b in blocks}
    for b in blocks.values():
        for t, _ in b.succs:
            if t in preds:
                preds[t].append(b.start)
    dom = {b: set(blocks) for b in blocks}
    dom[entry] = {entry}
    changed = True
    while changed:
        changed = False
        for n in order[1:]:
            ps = [dom[p] for p in preds[n]]
            new = set.intersection(*ps) | {n} if ps else {n}
            if new != dom[n]:
                dom[n], changed = new, True
    return dom


def _reverse_postorder(blocks: dict[int, Block], entry: int) -> list[int]:
    seen: set[int] = set()
    post: list[int] = []
    stack = [(entry, iter([t for t, _ in blocks[entry].succs if t in blocks]))]
    seen.add(entry)
    while stack:
        node, it = stack[-1]
        nxt = next(it, None)
        if nxt is None:
            post.append(node)
            stack.pop()
        elif nxt not in seen:
            seen.add(nxt)
            stack.append((nxt, iter([t for t, _ in blocks[nxt].succs if t in blocks])))
    return post[::-1]


def _natural_loops(blocks: dict[int, Block], entry: int, name: str) -> dict[int, set[int]]:
    """header -> the blocks of its natural loop; refuses an irreducible graph."""
    dom = _dominators(blocks, entry)
    order = {b: k for k, b in enumerate(_reverse_postorder(blocks, entry))}
    loops: dict[int, set[int]] = {}
    for b in blocks.values():
        for t, _ in b.succs:
            if t not in blocks:
                continue
            if t in dom[b.start]:
                body = loops.setdefault(t, {t})
                todo = [b.start]
                while todo:
                    x = todo.pop()
                    if x not in body:
                        body.add(x)
                        todo.extend(
                            p.start for p in blocks.values() if any(s == x for s, _ in p.succs)
                        )
            elif order[t] <= order[b.start]:
                raise Unbounded(
                    "irreducible control flow (a cycle with two entries)", name, blocks[t].insns[0]
                )
    return loops


def _longest(
    blocks: dict[int, Block],
    entry: int,
    loops: dict[int, set[int]],
    trips: dict[int, int],
    cost: Callable[[Insn], tuple[int, int]],
    name: str,
) -> int:
    """Longest path from entry to a return (or tail call), loops collapsed innermost first."""
    node_cost: dict[int, int] = {}
    taken_extra: dict[int, int] = {}
    for b in blocks.values():
        total = 0
        for insn in b.insns[:-1]:
            total += cost(insn)[0]
        base, extra = cost(b.insns[-1])
        node_cost[b.start] = total + base
        taken_extra[b.start] = extra
    # innermost first: a loop's body is a superset of its inner loops'
    order = sorted(loops, key=lambda h: len(loops[h]))
    owner: dict[int, int] = {}  # block -> header of the innermost collapsed loop holding it
    collapsed_succs: dict[int, list[tuple[int, int]]] = {}  # supernode -> (target, extra)

    def rep(x: int) -> int:
        while x in owner:
            x = owner[x]
        return x

    def edges(x: int) -> list[tuple[int, int]]:
        if x in collapsed_succs:
            return collapsed_succs[x]
        return [(t, taken_extra[x] if taken else 0) for t, taken in blocks[x].succs]

    def dag_longest(
        nodes: set[int], start: int
    ) -> tuple[dict[int, int], list[tuple[int, int, int]]]:
        """dist to each node from start (node costs included) over the edges within `nodes`,
        and the edges leaving: (from, to, extra)."""
        indeg = {n: 0 for n in nodes}
        local: dict[int, list[tuple[int, int]]] = {}
        leaving: list[tuple[int, int, int]] = []
        for n in nodes:
            local[n] = []
            for t, extra in edges(n):
                r = rep(t) if t != EXIT else EXIT
                if r in nodes and r != start:
                    local[n].append((r, extra))
                    indeg[r] += 1
                else:
                    leaving.append((n, r, extra))
        dist = {start: node_cost[start]}
        ready = [n for n in nodes if indeg[n] == 0]
        seen = 0
        while ready:
            n = ready.pop()
            seen += 1
            for r, extra in local[n]:
                if n in dist:
                    cand = dist[n] + extra + node_cost[r]
                    if cand > dist.get(r, -1):
                        dist[r] = cand
                indeg[r] -= 1
                if indeg[r] == 0:
                    ready.append(r)
        if seen != len(nodes):
            raise Unbounded("a cycle that is not a natural loop", name, blocks[start].insns[0])
        return dist, leaving

    for header in order:
        nodes = {rep(b) for b in loops[header]}
        dist, leaving = dag_longest(nodes, header)
        iteration = 0
        exits: dict[int, int] = {}
        for src, dst, extra in leaving:
            if src not in dist:
                continue
            if dst == header:
                iteration = max(iteration, dist[src] + extra)
            else:
                exits[dst] = max(exits.get(dst, 0), dist[src] + extra)
        tail_exit = max(
            (dist[n] for n in nodes if n in dist and blocks.get(n) and blocks[n].tail is not None),
            default=0,
        )
        if not exits and not tail_exit:
            raise Unbounded("a loop that never exits", name, blocks[header].insns[0])
        worst_exit = max([*exits.values(), tail_exit])
        node_cost[header] = (trips[header] - 1) * iteration + worst_exit
        collapsed_succs[header] = [(t, 0) for t in exits]
        for member in loops[header]:
            if member != header and member not in owner:
                owner[member] = header
    top = {rep(b) for b in blocks}
    dist, leaving = dag_longest(top, entry)
    ends = [
        dist[n] for n in top if n in dist and (blocks[n].tail is not None or n in collapsed_succs)
    ]
    ends += [dist[src] + extra for src, dst, extra in leaving if src in dist and dst == EXIT]
    if not ends:
        raise Unbounded("the function never returns", name, blocks[entry].insns[0])
    return max(ends)


_SP_IMM = re.compile(r"^sp,\s*(?:sp,\s*)?#(\d+)$")


def _sp_delta(insn: Insn, name: str) -> int:
    """Bytes the instruction moves the stack pointer down (negative: up)."""
    b = insn.base.partition(".")[0]
    ops = insn.operands.replace(" ", "")
    if b == "push" or (b in ("stmdb", "stmfd") and ops.startswith("sp!")):
        return 4 * len(insn.registers())
    if b in ("pop",) or (b.startswith("ldm") and ops.startswith("sp!")):
        return -4 * len(insn.registers())
    if b == "vpush":
        return 4 * sum(2 if r.startswith("d") else 1 for r in insn.registers())
    if b == "vpop":
        return -4 * sum(2 if r.startswith("d") else 1 for r in insn.registers())
    if b in ("sub", "subw", "subs") and ops.startswith("sp,"):
        m = _SP_IMM.match(ops)
        if m is None:
            raise Unbounded(
                f"stack pointer moved by a run-time amount `{insn.mnemonic} {insn.operands}`",
                name,
                insn,
            )
        return int(m.group(1))
    if b in ("add", "addw", "adds") and ops.startswith("sp,"):
        m = _SP_IMM.match(ops)
        return -int(m.group(1)) if m else 0  # a restore we do not follow: the depth stays
    m = re.match(r"^\w+,\[sp,#-(\d+)\]!$", ops) or re.match(r"^\w+,\w+,\[sp,#-(\d+)\]!$", ops)
    if m and b.startswith(("str", "vstr")):
        return int(m.group(1))
    m = re.match(r"^\w+,(?:\w+,)?\[sp\],#(\d+)$", ops)
    if m and b.startswith(("ldr", "vldr")):
        return -int(m.group(1))
    return 0


def _stack(blocks: dict[int, Block], entry: int, calls: dict[int, FunctionBound], name: str) -> int:
    """Deepest stack of any path: this function's pushes plus the deepest callee at each call."""
    depth_in = {entry: 0}
    todo = [entry]
    peak = 0
    visits = 0
    while todo:
        start = todo.pop()
        visits += 1
        if visits > 64 * len(blocks) + 64:
            raise Unbounded(
                "the stack pointer does not return to its depth around a loop",
                name,
                blocks[start].insns[0],
            )
        depth = depth_in[start]
        for insn in blocks[start].insns:
            depth += _sp_delta(insn, name)
            peak = max(peak, depth)
            fb = calls.get(insn.addr)
            if fb is not None:
                peak = max(peak, depth + fb.stack)
        for t, _ in blocks[start].succs:
            if t in blocks and depth > depth_in.get(t, -1):
                depth_in[t] = depth
                todo.append(t)
    return peak

"""The path analysis on hand-written machine code (no compiler): the collapsed longest path of a
counted loop worked out by hand, the largest instruction count as its own maximum, the stack,
a cycle with two entries split into a natural loop, and each refusal (E0511 material): an
indirect jump or call, recursion, a loop without a bound or without an exit, a stack pointer
moved by a register."""

import pytest

from aerolang.timing import costs, disasm, paths

M4 = costs.CostModel("cortex-m4", 0)


def image(
    functions: dict[str, list[tuple[str, str]]], lines: dict[int, tuple[str, int]] | None = None
):
    """Functions of 2-byte instructions laid out from 0x100: (mnemonic, operands) each; a
    conditional branch is written `bne`, an IT-block instruction `addeq` after `it eq`."""
    insns: dict[int, disasm.Insn] = {}
    funcs: dict[str, disasm.Function] = {}
    addr = 0x100
    for name, body in functions.items():
        start = addr
        pending: list[str] = []
        for mnemonic, operands in body:
            cond = None
            base = mnemonic
            if pending:
                cond = pending.pop(0)
                base = mnemonic[: -len(cond)]
            elif mnemonic.startswith("b") and mnemonic[1:] in disasm.CONDITIONS:
                base, cond = "b", mnemonic[1:]
            if base == "it":
                pending = [operands] * (1 + mnemonic.count("t") - 1)
            line = (lines or {}).get(addr)
            insns[addr] = disasm.Insn(
                addr,
                2,
                mnemonic,
                base,
                operands,
                cond,
                bool(pending) or (cond is not None and base != "b"),
                line,
            )
            addr += 2
        funcs[name] = disasm.Function(name, start, addr - start)
    return disasm.Image(None, insns, funcs, {f.addr: f for f in funcs.values()})  # type: ignore[arg-type]


def no_loops(info: paths.LoopInfo) -> paths.Bound:
    raise paths.Unbounded("no bound", info.function.name, info.header)


COUNTED = {
    "f": [
        ("push", "{r4, lr}"),  # 0x100: 1 + 2
        ("movs", "r4, #0"),  # 0x102: 1
        ("adds", "r4, #1"),  # 0x104: loop header, 1
        ("cmp", "r4, #10"),  # 0x106: 1
        ("bne", "104"),  # 0x108: 1, taken 1 + 3
        ("pop", "{r4, pc}"),  # 0x10a: 1 + 2 + 3
    ]
}


def test_counted_loop_by_hand():
    img = image(COUNTED, {0x104: ("t.c", 5)})
    seen = []

    def bound(info):
        seen.append(info)
        return paths.Bound(10)

    fb = paths.Analysis(img, M4, bound).function("f")
    (info,) = seen
    assert info.header.addr == 0x104 and ("t.c", 5) in info.lines
    # the header can exit: 11 runs; an iteration is 3 + the taken refill 3, the exit 3:
    # 3 + 1 + (10 * 6 + 3) + 6
    assert fb.cycles == 73
    assert fb.instructions == 2 + 10 * 3 + 3 + 1
    assert fb.stack == 8
    assert fb.loops == 1


def test_instruction_bound_is_its_own_maximum():
    # two arms: the cycle-worst has fewer instructions (a divide) than the other
    img = image(
        {
            "g": [
                ("cmp", "r0, #0"),  # 0x100
                ("beq", "10a"),  # 0x102
                ("sdiv", "r0, r0, r1"),  # 0x104: 12 cycles
                ("b", "112"),  # 0x106
                ("nop", ""),  # 0x108 (unreached)
                ("adds", "r0, #1"),  # 0x10a: four 1-cycle instructions
                ("adds", "r0, #1"),
                ("adds", "r0, #1"),
                ("adds", "r0, #1"),
                ("bx", "lr"),  # 0x112
            ]
        }
    )
    fb = paths.Analysis(img, M4, no_loops).function("g")
    assert fb.cycles == 1 + 1 + 12 + 4 + 4  # cmp, beq not taken, sdiv, b, bx
    assert fb.instructions == 2 + 4 + 1  # cmp, beq, the four adds, bx


def test_calls_add_the_callee_and_its_stack():
    img = image(
        {
            "leaf": [("push", "{r4, r5, r6, lr}"), ("pop", "{r4, r5, r6, pc}")],
            "caller": [("push", "{r3, lr}"), ("bl", "100 <leaf>"), ("pop", "{r3, pc}")],
        }
    )
    a = paths.Analysis(img, M4, no_loops)
    leaf, caller = a.function("leaf"), a.function("caller")
    assert caller.cycles == 3 + (4 + leaf.cycles) + 6
    assert caller.instructions == 3 + leaf.instructions
    assert caller.stack == 8 + 16


@pytest.mark.parametrize(
    "body, message",
    [
        ([("mov", "r0, r1"), ("bx", "r3")], "indirect jump"),
        ([("blx", "r3"), ("bx", "lr")], "indirect call"),
        ([("sub", "sp, r3"), ("bx", "lr")], "run-time amount"),
        ([("udf", "#0")], "does not return"),
    ],
)
def test_refusals(body, message):
    with pytest.raises(paths.Unbounded, match=message):
        paths.Analysis(image({"h": body}), M4, no_loops).function("h")


def test_loop_that_never_exits_is_refused():
    img = image({"h": [("adds", "r0, #1"), ("b", "100")]})
    with pytest.raises(paths.Unbounded, match="never exits"):
        paths.Analysis(img, M4, lambda info: paths.Bound(3)).function("h")


def test_loop_without_a_bound_is_refused():
    with pytest.raises(paths.Unbounded, match="no bound"):
        paths.Analysis(image(COUNTED), M4, no_loops).function("f")


def test_recursion_is_refused():
    img = image({"r": [("push", "{lr}"), ("bl", "100 <r>"), ("pop", "{pc}")]})
    with pytest.raises(paths.Unbounded, match="recursion"):
        paths.Analysis(img, M4, no_loops).function("r")


def test_two_entry_cycle_is_split_and_bounded():
    # the cycle 0x104 <-> 0x108 is entered at both (gcc makes such cycles from loops with an
    # early exit): the DFS meets 0x108 first, so it is the header and 0x104 is copied for the
    # edge from the entry block. By hand, with 3 trips: the header [subs, b] cannot exit, so it
    # runs 3 times; an iteration is 4 instructions, the exit pass 0x108 -> 0x104 -> out is 4:
    # the loop is 2 * 4 + 4 = 12; the worst path is cmp, beq, the copy of 0x104 (2), the loop,
    # bx: 2 + 2 + 12 + 1 = 17.
    img = image(
        {
            "i": [
                ("cmp", "r0, #0"),  # 0x100
                ("beq", "108"),  # 0x102
                ("adds", "r0, #1"),  # 0x104
                ("bne", "10c"),  # 0x106
                ("subs", "r0, #1"),  # 0x108
                ("b", "104"),  # 0x10a
                ("bx", "lr"),  # 0x10c
            ]
        }
    )
    fb = paths.Analysis(img, M4, lambda info: paths.Bound(3)).function("i")
    assert fb.loops == 1
    assert fb.instructions == 17


def test_conditional_return_in_an_it_block():
    img = image(
        {"c": [("cmp", "r0, #0"), ("it", "eq"), ("bxeq", "lr"), ("adds", "r0, #1"), ("bx", "lr")]}
    )
    fb = paths.Analysis(img, M4, no_loops).function("c")
    assert fb.instructions == 5
    assert fb.cycles == 1 + 1 + 1 + 1 + 4  # the skipped bx costs 1, the last one 1 + P

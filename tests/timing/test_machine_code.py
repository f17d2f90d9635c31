"""The pieces under the bound: instruction decoding, the cycle tables, and the worst-case stack
against gcc's own frame sizes."""

import re
from fractions import Fraction
from pathlib import Path

import pytest

from aerolang.compiler import compile_source
from aerolang.timing import analyze, costs, disasm

ROOT = Path(__file__).resolve().parents[2]


def insn(
    text: str, addr: int = 0x100, size: int = 4, cond: str | None = None, in_it: bool = False
) -> disasm.Insn:
    mnemonic, _, operands = text.partition(" ")
    base = mnemonic
    if not in_it and mnemonic.startswith("b") and mnemonic[1:] in disasm.CONDITIONS:
        base, cond = "b", mnemonic[1:]
    return disasm.Insn(
        addr,
        size,
        mnemonic,
        base if not in_it else mnemonic[: -len(cond or "")] or mnemonic,
        operands,
        cond,
        in_it,
        None,
    )


M3, M4, M7 = (costs.CostModel(c, 0) for c in ("cortex-m3", "cortex-m4", "cortex-m7"))


@pytest.mark.parametrize(
    "text, model, expected",
    [
        ("add r0, r1, r2", M4, (1, 0)),
        ("mov pc, lr", M4, (4, 0)),  # 1 + P
        ("bne 0x200", M4, (1, 3)),  # not taken 1, taken 1 + P
        ("b 0x200", M4, (4, 0)),
        ("bl 0x200", M3, (4, 0)),
        ("umull r0, r1, r2, r3", M3, (5, 0)),
        ("umull r0, r1, r2, r3", M4, (1, 0)),
        ("umlal r0, r1, r2, r3", M3, (7, 0)),
        ("sdiv r0, r1, r2", M4, (12, 0)),
        ("ldr r0, [r1, #4]", M4, (2, 0)),
        ("ldrd r0, r1, [r2]", M4, (3, 0)),
        ("pop {r4, r5, pc}", M4, (7, 0)),  # 1 + N + P
        ("push {r4, r5, r6, lr}", M3, (5, 0)),
        ("vdiv.f32 s0, s1, s2", M4, (14, 0)),
        ("vsqrt.f32 s0, s1", M4, (14, 0)),
        ("vmla.f32 s0, s1, s2", M4, (3, 0)),
        ("vpush {d8, d9}", M4, (5, 0)),  # 1 + 4 words
        ("vdiv.f64 d0, d1, d2", M7, (30, 0)),
        ("vmul.f64 d0, d1, d2", M7, (7, 0)),
        ("bne 0x200", M7, (9, 0)),  # every branch mispredicted
        ("add r0, r1, r2", M7, (2, 0)),
    ],
)
def test_cycle_table(text, model, expected):
    assert costs.cycles(insn(text), model) == expected


def test_double_precision_on_a_single_precision_fpu_is_refused():
    with pytest.raises(costs.UnknownInstruction):
        costs.cycles(insn("vadd.f64 d0, d1, d2"), M4)


def test_unknown_instruction_is_refused():
    with pytest.raises(costs.UnknownInstruction):
        costs.cycles(insn("wfi", size=2), M4)


def test_wait_states_charge_fetches_and_transfers():
    ws = costs.CostModel("cortex-m4", 2)
    assert costs.cycles(insn("add r0, r1", size=2), ws) == (1 + 2, 0)
    assert costs.cycles(insn("add.w r0, r1, r2", addr=0x102), ws) == (1 + 2 * 2, 0)  # across a word
    assert costs.cycles(insn("ldr r0, [r1]", size=2), ws) == (2 + 2 + 2, 0)
    assert costs.cycles(insn("bne 0x200", size=2), ws) == (1 + 2, 3 + 4)  # the refill fetches again


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    work = tmp_path_factory.mktemp("timing-build")
    result = compile_source(
        (ROOT / "examples" / "conversions.aero").read_bytes(), "conversions.aero", "c"
    )
    timing = analyze.analyze_module(result.module, "cortex-m4f", Fraction(168 * 10**6), work=work)
    return result.module, timing, work


def test_it_blocks_are_decoded(toolchain, built):
    _, timing, _ = built
    image = disasm.read_image(timing.elf)
    conditional = [i for i in image.insns.values() if i.in_it]
    assert conditional
    for i in conditional:
        assert i.cond in disasm.CONDITIONS
        assert len(i.base) == len(i.mnemonic) - 2  # the condition removed, the rest kept
        assert i.cond not in ("al",)


def test_stack_covers_gcc_frames(toolchain, built):
    """Each loop's stack bound is at least gcc's own frame of its function (-fstack-usage)."""
    _module, timing, work = built
    frames = {}
    for su in (work / "cortex-m4").glob("*.su"):
        for line in su.read_text().splitlines():
            m = re.match(r".*:(\w+)\t(\d+)\t", line)
            if m:
                frames[m.group(1)] = int(m.group(2))
    for comp in timing.components:
        for lp in comp.loops:
            assert lp.bound.stack >= frames[lp.function]
        assert comp.step.stack >= max(lp.bound.stack for lp in comp.loops)

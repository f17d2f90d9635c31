"""Cycle cost of each Thumb-2 instruction on each core, under the cost model of docs/timing.md.

Cortex-M3 and Cortex-M4: the upper end of every range of the instruction timing tables of the
technical reference manuals (ARM DDI 0337 table 3-1 for the M3, ARM DDI 0439 table 3-1 and
table 7-1 for the M4 and its FPU): a pipeline refill P is 3, a divide 12, a long multiply on
the M3 5 or 7, a load 2 (never the pipelined 1). Flash wait states are added to every
instruction fetch and every data transfer, with no credit for a prefetch buffer or flash
accelerator (ART, flash cache).

Cortex-M7: ARM publishes no cycle table, so the model is the conservative one of docs/language.md (timing):
single issue, each instruction waits for the full result latency of the one before (no
overlap), every branch mispredicted, caches off, code and data in TCM (no wait states). The
latencies are the upper ones of ARM's own scheduling model of the core for LLVM
(ARMScheduleM7.td) and of the M4 tables where that is larger; a branch is charged 1 + 8.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from aerolang.timing.disasm import Insn

ALU = frozenset(
    "adc add addw adr and asr bfc bfi bic clz cmn cmp eor lsl lsr mov movw movt mvn neg nop orn "
    "orr rbit rev rev16 revsh ror rrx rsb sbc sbfx sub subw teq tst ubfx sxtb sxth uxtb uxth "
    "sxtab sxtah uxtab uxtah ssat usat sel pkhbt pkhtb it sev yield qadd qsub qdadd qdsub "
    "sadd8 sadd16 ssub8 ssub16 uadd8 uadd16 usub8 usub16 qadd8 qadd16 qsub8 qsub16 uqadd8 "
    "uqadd16 uqsub8 uqsub16 shadd8 shadd16 uhadd8 uhadd16 sasx ssax uasx usax usad8 usada8 "
    "ssat16 usat16 sxtb16 uxtb16".split()
)
MUL = frozenset("mul".split())
MLA = frozenset("mla mls".split())
LONG_MUL = frozenset("smull umull".split())
LONG_MLA = frozenset("smlal umlal umaal".split())
DSP_MUL = frozenset(
    "smulbb smulbt smultb smultt smulwb smulwt smlabb smlabt smlatb smlatt smlawb smlawt smlad "
    "smladx smlsd smlsdx smmul smmulr smmla smmlar smmls smmlsr smuad smuadx smusd smusdx "
    "smlalbb smlalbt smlaltb smlaltt smlald smlaldx smlsld smlsldx".split()
)
DIV = frozenset("sdiv udiv".split())
LOAD = frozenset(
    "ldr ldrb ldrh ldrsb ldrsh ldrt ldrbt ldrht ldrsbt ldrsht ldrex ldrexb ldrexh".split()
)
STORE = frozenset("str strb strh strt strbt strht strex strexb strexh".split())
LOAD_MULTIPLE = frozenset("ldm ldmia ldmfd ldmdb ldmea pop".split())
STORE_MULTIPLE = frozenset("stm stmia stmea stmdb stmfd push".split())
BRANCH = frozenset("b bl bx blx cbz cbnz".split())
TABLE_BRANCH = frozenset("tbb tbh".split())
SYSTEM = frozenset("mrs msr cpsie cpsid dmb dsb isb clrex".split())

VFP_1 = frozenset(
    "vabs vneg vcmp vcmpe vmov vmrs vmsr vadd vsub vmul vnmul vcvt vcvtr vsel vmaxnm vminnm vrinta vrintn vrintp vrintm vrintr vrintx vrintz".split()
)
VFP_MAC = frozenset("vmla vmls vnmla vnmls vfma vfms vfnma vfnms".split())
VFP_DIV = frozenset("vdiv vsqrt".split())
VFP_LOAD = frozenset("vldr".split())
VFP_STORE = frozenset("vstr".split())
VFP_MULTIPLE = frozenset("vldm vldmia vldmdb vstm vstmia vstmdb vpush vpop".split())


class UnknownInstruction(ValueError):
    """An instruction the cost tables do not cover: the analysis refuses it (E0511)."""


@dataclass(frozen=True, slots=True)
class CostModel:
    cpu: str
    wait_states: int

    def describe(self) -> list[str]:
        if self.cpu == "cortex-m7":
            return [
                "Cortex-M7 conservative model: single issue, every instruction waits for the "
                "full result latency of the previous one, every branch mispredicted (1 + 8 "
                "cycles), caches off, code and data in TCM (no wait states)",
            ]
        core = (
            "Cortex-M3 (ARM DDI 0337)" if self.cpu == "cortex-m3" else "Cortex-M4F (ARM DDI 0439)"
        )
        return [
            f"{core}: the upper end of every range of the instruction timing tables "
            "(pipeline refill P = 3, divide 12, loads 2 cycles, never pipelined)",
            f"flash with {self.wait_states} wait state(s) on every instruction fetch and data "
            "transfer, no credit for a prefetch buffer or flash accelerator",
        ]


def _base(insn: Insn) -> tuple[str, str]:
    """(operation without flag-setting `s` or data type, data type such as `f64`)."""
    name, _, dtype = insn.base.partition(".")
    if name.endswith("s") and name[:-1] in ALU | MUL | MLA | LONG_MUL | LONG_MLA:
        name = name[:-1]
    if name.startswith("vsel"):
        name = "vsel"  # the condition is part of the mnemonic, not an IT block
    if name.startswith("ldm") or name.startswith("stm"):
        name = name[:3] if name[3:] in ("", "ia", "fd", "ea", "db") else name
    return name, dtype


def _words(insn: Insn) -> int:
    """32-bit words moved by a load/store multiple (a D register is two)."""
    return sum(2 if r.startswith("d") else 1 for r in insn.registers())


def _writes_pc(insn: Insn) -> bool:
    first = insn.operands.split(",")[0].strip()
    return first == "pc" or "pc" in insn.registers()


def _is_double(insn: Insn, dtype: str) -> bool:
    if "f64" in dtype:
        return True
    return bool(re.search(r"\bd\d+\b", insn.operands)) and "f32" not in dtype


def _fetch_words(insn: Insn) -> int:
    """32-bit fetches that can bring the instruction in: two for a wide one across a word."""
    return 2 if insn.size == 4 and insn.addr % 4 == 2 else 1


def cycles(insn: Insn, model: CostModel) -> tuple[int, int]:
    """(cycles when the instruction does not branch, extra cycles when it does)."""
    if model.cpu == "cortex-m7":
        return _m7(insn)
    base, extra = _m3_m4(insn, model.cpu)
    ws = model.wait_states
    if ws:
        name, _ = _base(insn)
        transfers = 0
        if name in LOAD | STORE | VFP_LOAD | VFP_STORE:
            transfers = 2 if _is_double(insn, _base(insn)[1]) and name.startswith("v") else 1
        elif name in ("ldrd", "strd"):
            transfers = 2
        elif name in LOAD_MULTIPLE | STORE_MULTIPLE | VFP_MULTIPLE:
            transfers = _words(insn)
        elif name in TABLE_BRANCH:
            transfers = 1
        base += ws * (_fetch_words(insn) + transfers)
        # the refill after a taken branch fetches the target (up to two words) again
        extra += ws * 2 if extra else 0
    return base, extra


def _m3_m4(insn: Insn, cpu: str) -> tuple[int, int]:
    P = 3
    name, dtype = _base(insn)
    m3 = cpu == "cortex-m3"
    if name in BRANCH:
        if name in ("bl", "blx"):
            return 1 + P, 0
        if insn.cond is None and name in ("b", "bx"):
            return 1 + P, 0
        return 1, P  # conditional: 1 not taken, 1 + P taken
    if name in TABLE_BRANCH:
        return 2 + P, 0
    if name in ALU:
        return (1 + P, 0) if _writes_pc(insn) else (1, 0)
    if name in MUL or (name in DSP_MUL and not m3):
        return 1, 0
    if name in MLA:
        return 2, 0
    if name in LONG_MUL:
        return (5 if m3 else 1), 0
    if name in LONG_MLA:
        return (7 if m3 else 1), 0
    if name in DIV:
        return 12, 0
    if name in LOAD:
        return (2 + P, 0) if _writes_pc(insn) else (2, 0)
    if name in STORE:
        return 2, 0
    if name in ("ldrd", "strd"):
        return 3, 0
    if name in LOAD_MULTIPLE:
        n = len(insn.registers()) or 1
        return (1 + n + P, 0) if _writes_pc(insn) else (1 + n, 0)
    if name in STORE_MULTIPLE:
        return 1 + (len(insn.registers()) or 1), 0
    if name in SYSTEM:
        return 2 + P if name == "isb" else 2, 0
    if not m3 and name.startswith("v"):
        if _is_double(insn, dtype) and name not in {"vmov", "vldr", "vstr"} | VFP_MULTIPLE:
            raise UnknownInstruction(f"double-precision {insn} on a single-precision FPU")
        if name in VFP_1:
            return (2 if name == "vmov" and insn.operands.count(",") >= 3 else 1), 0
        if name in VFP_MAC:
            return 3, 0
        if name in VFP_DIV:
            return 14, 0
        if name in VFP_LOAD | VFP_STORE:
            return (3 if _is_double(insn, dtype) else 2), 0
        if name in VFP_MULTIPLE:
            return 1 + _words(insn), 0
    raise UnknownInstruction(f"no {cpu} cycle figure for `{insn.mnemonic}` ({insn})")


M7_BRANCH = 1 + 8


def _m7(insn: Insn) -> tuple[int, int]:
    name, dtype = _base(insn)
    if name in BRANCH or name in TABLE_BRANCH:
        return (M7_BRANCH + 1 if name in TABLE_BRANCH else M7_BRANCH), 0
    if _writes_pc(insn):  # pop {pc}, ldr pc: the load, then a mispredicted return
        if name in LOAD_MULTIPLE:
            return 1 + len(insn.registers()) + M7_BRANCH, 0
        return 3 + M7_BRANCH, 0
    if name in ALU:
        return 2, 0  # a shifted operand is read in EX1: latency 2 at worst
    if name in MUL | MLA | DSP_MUL | LONG_MUL | LONG_MLA:
        return 2, 0
    if name in DIV:
        return 12, 0
    if name in LOAD:
        return 3, 0  # slow (byte, halfword) loads: latency 2, plus the TCM access
    if name in STORE:
        return 2, 0
    if name in ("ldrd", "strd"):
        return 3, 0
    if name in LOAD_MULTIPLE | STORE_MULTIPLE:
        return 1 + (len(insn.registers()) or 1), 0
    if name in SYSTEM:
        return 3 + M7_BRANCH if name == "isb" else 3, 0
    if name.startswith("v"):
        double = _is_double(insn, dtype)
        if name in (
            "vmov",
            "vmrs",
            "vmsr",
            "vabs",
            "vneg",
            "vcvt",
            "vcvtr",
            "vcmp",
            "vcmpe",
            "vsel",
        ):
            return 3 if not double else 4, 0
        if name in ("vadd", "vsub"):
            return (4 if double else 3), 0
        if name in ("vmul", "vnmul"):
            return (7 if double else 3), 0
        if name in VFP_MAC:
            return (11 if double else 6), 0
        if name in VFP_DIV:
            return (30 if double else 16), 0
        if name in VFP_LOAD | VFP_STORE:
            return (3 if double else 2), 0
        if name in VFP_MULTIPLE:
            return 1 + _words(insn), 0
        if name in ("vmaxnm", "vminnm") or name.startswith("vrint"):
            return (4 if double else 3), 0
    raise UnknownInstruction(f"no cortex-m7 cycle figure for `{insn.mnemonic}` ({insn})")

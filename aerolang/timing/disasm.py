"""The machine code of a linked Cortex-M ELF: every Thumb instruction with its size, condition
and source line (arm-none-eabi-objdump -d -l), and the function symbols (arm-none-eabi-nm -S).

Only what the path analysis needs is decoded: the mnemonic without its condition and width
suffix, the condition (from an IT block or a conditional branch), the branch target, and the
registers of a load/store multiple. Literal pools (`.word`) are kept as data: the CFG never
reaches them.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

CONDITIONS = frozenset("eq ne cs hs cc lo mi pl vs vc hi ls ge lt gt le al".split())
_INVERSE = {
    "eq": "ne", "ne": "eq", "cs": "cc", "hs": "lo", "cc": "cs", "lo": "hs", "mi": "pl",
    "pl": "mi", "vs": "vc", "vc": "vs", "hi": "ls", "ls": "hi", "ge": "lt", "lt": "ge",
    "gt": "le", "le": "gt", "al": "al",
}  # fmt: skip
_INSN = re.compile(r"^\s*([0-9a-f]+):\t([0-9a-f ]+?)\s*\t(\S+)(?:\t(.*))?$")
_LINE = re.compile(r"^(/.*|[A-Za-z0-9_.\-/]+\.[chsS]):(\d+)(?: \(discriminator \d+\))?$")
_TARGET = re.compile(r"^([0-9a-f]+)(?: <([^>+]+)(?:\+0x([0-9a-f]+))?>)?$")


class DisasmError(RuntimeError):
    """A missing tool or output this reader does not understand."""


@dataclass(frozen=True, slots=True)
class Insn:
    addr: int
    size: int  # bytes: 2 or 4 (a `.word` of a literal pool: 4)
    mnemonic: str  # as printed, lower case, with any `.n`/`.w` removed
    base: str  # without the condition: `addlt` -> `add`, `bne` -> `b`
    operands: str
    cond: str | None  # None: always executed
    in_it: bool  # conditional through an IT block (rather than a conditional branch)
    line: tuple[str, int] | None  # (source file name, line) from the line table

    @property
    def target(self) -> int | None:
        """The address a direct branch or call goes to."""
        if self.base not in ("b", "bl", "cbz", "cbnz", "blx"):
            return None
        text = self.operands.split(",")[-1].strip()
        m = _TARGET.match(text)
        return int(m.group(1), 16) if m else None

    def registers(self) -> tuple[str, ...]:
        """The register list `{r4, r5, lr}` of a push/pop/ldm/stm/vpush/vpop (ranges expanded)."""
        m = re.search(r"\{([^}]*)\}", self.operands)
        if m is None:
            return ()
        regs: list[str] = []
        for part in m.group(1).split(","):
            part = part.strip()
            if "-" in part:
                lo, hi = part.split("-")
                prefix = lo.rstrip("0123456789")
                regs += [
                    f"{prefix}{k}"
                    for k in range(int(lo[len(prefix) :]), int(hi[len(prefix) :]) + 1)
                ]
            elif part:
                regs.append(part)
        return tuple(regs)

    def __str__(self) -> str:
        return f"{self.addr:#x}: {self.mnemonic} {self.operands}".rstrip()


@dataclass(frozen=True, slots=True)
class Function:
    name: str
    addr: int  # Thumb bit cleared
    size: int


@dataclass(frozen=True, slots=True)
class Image:
    """The decoded text of one ELF."""

    path: Path
    insns: dict[int, Insn]
    functions: dict[str, Function]
    by_addr: dict[int, Function]  # function start address -> function

    def function_at(self, addr: int) -> Function | None:
        """The function symbol whose range holds `addr`, else the nearest one before it (the
        hand-written assembly of libgcc gives some symbols no size)."""
        for f in self.functions.values():
            if f.addr <= addr < f.addr + f.size:
                return f
        before = [a for a in self.by_addr if a <= addr]
        return self.by_addr[max(before)] if before else None

    def code_bytes(self, f: Function) -> bytes:
        """The instruction encodings of a function (for matching annotations to exact code)."""
        out = bytearray()
        for a in range(f.addr, f.addr + f.size):
            i = self.insns.get(a)
            if i is not None:
                out += f"{i.mnemonic} {i.operands};".encode()
        return bytes(out)


def tool(name: str) -> str:
    found = shutil.which(name)
    if found is None:
        raise DisasmError(
            f"{name} not found on PATH; install the cross toolchain with `make toolchain`"
        )
    return found


def _strip_width(m: str) -> str:
    return m[:-2] if m.endswith((".n", ".w")) else m


def _split_condition(m: str) -> tuple[str, str | None]:
    """`beq` -> (`b`, `eq`); any other mnemonic unchanged (IT conditions are handled apart)."""
    if m.startswith("b") and len(m) == 3 and m[1:] in CONDITIONS:
        return "b", m[1:]
    return m, None


def read_image(elf: str | Path) -> Image:
    path = Path(elf)
    listing = subprocess.run(
        [tool("arm-none-eabi-objdump"), "-d", "-l", str(path)],
        capture_output=True, text=True, check=False, stdin=subprocess.DEVNULL,
    )  # fmt: skip
    if listing.returncode != 0:
        raise DisasmError(f"arm-none-eabi-objdump failed on {path}: {listing.stderr.strip()}")
    insns: dict[int, Insn] = {}
    line: tuple[str, int] | None = None
    it_conds: list[str] = []
    for text in listing.stdout.splitlines():
        if text.endswith(">:") or text.endswith("():") or not text.strip():
            if text.endswith(">:"):
                line, it_conds = None, []
            continue
        lm = _LINE.match(text.strip())
        if lm is not None:
            line = (Path(lm.group(1)).name, int(lm.group(2)))
            continue
        m = _INSN.match(text)
        if m is None:
            continue
        addr = int(m.group(1), 16)
        raw = m.group(2).split()
        size = 4 if len(raw) == 2 or (len(raw) == 1 and len(raw[0]) == 8) else 2
        mnemonic = _strip_width(m.group(3).lower())
        operands = (m.group(4) or "").split("\t@")[0].split("@")[0].strip()
        if mnemonic.startswith("."):
            insns[addr] = Insn(addr, size, mnemonic, mnemonic, operands, None, False, line)
            it_conds = []
            continue
        cond: str | None = None
        in_it = False
        base = mnemonic
        if it_conds:
            cond = it_conds.pop(0)
            in_it = True
            stem = mnemonic
            for c in (cond, *CONDITIONS):  # objdump spells the condition as the IT block does
                if c in stem[1:]:
                    k = stem.rfind(c)
                    candidate = stem[:k] + stem[k + 2 :]
                    if candidate:
                        base = candidate
                        break
        else:
            base, cond = _split_condition(mnemonic)
        if base == "it" or (base.startswith("it") and set(base[2:]) <= {"t", "e"}):
            first = operands.strip()
            pattern = "t" + base[2:]
            it_conds = [first if p == "t" else _INVERSE[first] for p in pattern]
            base = "it"
        insns[addr] = Insn(addr, size, mnemonic, base, operands, cond, in_it, line)
    functions: dict[str, Function] = {}
    nm = subprocess.run(
        [tool("arm-none-eabi-nm"), "-S", "--defined-only", str(path)],
        capture_output=True, text=True, check=False, stdin=subprocess.DEVNULL,
    )  # fmt: skip
    if nm.returncode != 0:
        raise DisasmError(f"arm-none-eabi-nm failed on {path}: {nm.stderr.strip()}")
    for text in nm.stdout.splitlines():
        fields = text.split()
        if len(fields) == 4 and fields[2] in "TtWw":
            addr = int(fields[0], 16) & ~1
            functions.setdefault(fields[3], Function(fields[3], addr, int(fields[1], 16)))
        elif len(fields) == 3 and fields[1] in "TtWw":
            addr = int(fields[0], 16) & ~1
            functions.setdefault(fields[2], Function(fields[2], addr, 0))
    by_addr: dict[int, Function] = {}
    for f in sorted(functions.values(), key=lambda f: (f.addr, -f.size, f.name)):
        by_addr.setdefault(f.addr, f)
    return Image(path, insns, functions, by_addr)

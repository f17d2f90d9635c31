"""Fuzzing the front end: random and mutated bytes through `aerolangc check`.

The property (docs/language.md, "Generated code"): whatever the bytes, `aerolangc check` ends with exit 0 or 1,
exit 1 comes with at least one coded diagnostic (`error[E....]`), there is never a traceback or an
internal error (exit 3), and every input finishes in bounded time and memory. Inputs run in a
worker process with a memory limit, so a hang or a runaway allocation is measured and reported
instead of stopping the campaign.
"""

import io
import multiprocessing as mp
import random
import re
import resource
import tempfile
import time
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

MEMORY_LIMIT = 2 * 1024**3  # bytes of address space for the worker
CODED = re.compile(r"error\[E\d{4}\]")

KEYWORDS = (
    "MODULE",
    "UNIT",
    "CONST",
    "COMPONENT",
    "INSTANCE",
    "PARAM",
    "INPUT",
    "OUTPUT",
    "STATE",
    "PROC",
    "LOOP",
    "PERIOD",
    "LET",
    "IF",
    "ELIF",
    "ELSE",
    "FOR",
    "IN",
    "WHILE",
    "RETURN",
    "END",
    "TO",
    "AND",
    "OR",
    "NOT",
    "TRUE",
    "FALSE",
    "F32",
    "F64",
    "I32",
    "BOOL",
    "POOL",
    "LIST",
    "REQUIRE",
    "ENSURE",
    "INVARIANT",
    "ASSERT",
    "@EMBEDDED",
    "@FOO",
)
PUNCTUATION = (
    "(",
    ")",
    "[",
    "]",
    "<",
    ">",
    ",",
    ":",
    "=",
    "==",
    "!=",
    "<=",
    ">=",
    "+",
    "-",
    "*",
    "/",
    "%",
    "^",
    ".",
    "..",
    "->",
    "@",
    "#",
    "\n",
    "\r\n",
    "  ",
    "\t",
    "\\\n",
    "\x00",
    "\ufeff",
    "\x0c",
)
ATOMS = (
    "x",
    "y",
    "m",
    "s",
    "kg",
    "N",
    "rad",
    "deg",
    "km",
    "ms",
    "µs",
    "Ω",
    "ohm",
    "degC",
    "°C",
    "kt",
    "ft",
    "sin",
    "clamp",
    "len",
    "sqrt",
    "abs",
    "atan2",
    "u",
    "v",
    "sub",
    "Main",
    "_",
    "é",
    "名",
    "\U0001f680",
    "0",
    "1",
    "0.5",
    "1e-3",
    "2.5E+2",
    "10",
    "2147483647",
    "2147483648",
    "1.",
    ".5",
    "1e",
    "0x1F",
    "00",
)


@dataclass(frozen=True, slots=True)
class Verdict:
    exit_code: int | None  # None: killed (time or memory limit)
    output: str
    seconds: float

    @property
    def coded(self) -> bool:
        return bool(CODED.search(self.output))

    def problem(self, time_limit: float) -> str | None:
        """What is wrong with this run, or None."""
        if self.exit_code is None:
            return f"no answer within {time_limit:.0f} s (or over the memory limit)"
        if self.exit_code not in (0, 1):
            return f"exit {self.exit_code}: {self.output.strip()[:300]}"
        if "Traceback" in self.output:
            return "a Python traceback"
        if self.exit_code == 1 and not self.coded:
            return f"exit 1 without a coded diagnostic: {self.output.strip()[:300]}"
        if self.seconds > time_limit:
            return f"took {self.seconds:.1f} s"
        return None


def check_in_process(data: bytes, workdir: Path) -> tuple[int, str]:
    """`aerolangc check` on `data`, in this process: (exit status, stdout + stderr)."""
    from aerolang.cli import main

    path = workdir / "input.aero"
    path.write_bytes(data)
    out = io.StringIO()
    with redirect_stdout(out), redirect_stderr(out):
        try:
            code = main(["check", str(path)])
        except SystemExit as exit_:  # argparse: bad command-line use
            code = exit_.code if isinstance(exit_.code, int) else 2
        except BaseException as err:
            return 99, f"escaped main(): {type(err).__name__}: {err}"
    return code, out.getvalue()


def _worker(conn) -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    with tempfile.TemporaryDirectory(prefix="aerofuzz-fe-") as tmp:
        while True:
            data = conn.recv()
            if data is None:
                return
            start = time.perf_counter()
            code, output = check_in_process(data, Path(tmp))
            conn.send((code, output[:4000], time.perf_counter() - start))


class Checker:
    """A worker process that checks inputs one at a time, killed and restarted on a timeout."""

    def __init__(self, time_limit: float = 5.0):
        self.time_limit = time_limit
        self.ctx = mp.get_context("spawn")  # a clean interpreter, not a fork of a test session
        self.proc = None
        self._start()

    def _start(self) -> None:
        self.conn, child = self.ctx.Pipe()
        self.proc = self.ctx.Process(target=_worker, args=(child,), daemon=True)
        self.proc.start()
        child.close()

    def check(self, data: bytes) -> Verdict:
        start = time.perf_counter()
        self.conn.send(data)
        if self.conn.poll(self.time_limit * 3):
            try:
                code, output, seconds = self.conn.recv()
                return Verdict(code, output, seconds)
            except EOFError:  # the worker died (memory limit)
                pass
        self.proc.kill()
        self.proc.join()
        self._start()
        return Verdict(None, "", time.perf_counter() - start)

    def close(self) -> None:
        if self.proc is not None and self.proc.is_alive():
            self.conn.send(None)
            self.proc.join(5)
            if self.proc.is_alive():
                self.proc.kill()


# --- inputs -----------------------------------------------------------------------------------
def token_soup(rng: random.Random, n: int) -> bytes:
    pool = KEYWORDS + PUNCTUATION + ATOMS
    parts = [rng.choice(pool) for _ in range(n)]
    return " ".join(parts).encode("utf-8", "surrogatepass")


def mutate(rng: random.Random, data: bytes, rounds: int = 3) -> bytes:
    """A few byte- and token-level edits of a (usually valid) program."""
    buf = bytearray(data)
    tokens = [t.encode() for t in KEYWORDS + PUNCTUATION + ATOMS]
    for _ in range(rng.randint(1, rounds)):
        op = rng.randrange(8)
        at = rng.randrange(len(buf) + 1)
        if op == 0 and buf:  # delete a range
            del buf[at : at + rng.randint(1, 20)]
        elif op == 1:  # insert a token
            buf[at:at] = rng.choice(tokens)
        elif op == 2 and buf:  # flip a byte
            buf[min(at, len(buf) - 1)] = rng.randrange(256)
        elif op == 3 and buf:  # duplicate a range
            end = min(len(buf), at + rng.randint(1, 200))
            buf[at:at] = buf[at:end]
        elif op == 4:  # truncate
            del buf[at:]
        elif op == 5:  # swap two lines
            lines = bytes(buf).split(b"\n")
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            buf = bytearray(b"\n".join(lines))
        elif op == 6:  # replace a token with another
            words = re.split(rb"(\W)", bytes(buf))
            if words:
                words[rng.randrange(len(words))] = rng.choice(tokens)
                buf = bytearray(b"".join(words))
        else:  # random bytes
            buf[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
    return bytes(buf)


def corpus(root: Path | None = None) -> list[bytes]:
    """Valid programs to mutate: the examples and a few generated programs."""
    from aerolang.fuzz.generate import generate

    programs = [generate(seed, size=0).encode() for seed in range(8)]
    if root is not None and (root / "examples").is_dir():
        programs += [p.read_bytes() for p in sorted((root / "examples").glob("*.aero"))]
    return programs


def _filled(head: str, chunk: str, tail: str, size: int) -> bytes:
    return (head + chunk * max(1, (size - len(head) - len(tail)) // len(chunk)) + tail).encode()


def big_inputs(size: int = 1 << 20) -> dict[str, bytes]:
    """Valid programs of about `size` bytes, each stressing another part of the checker: ordinary
    statements, indexed POOLs and STATEs in @EMBEDDED code (the bounds proof), calls of a generic
    PROC (unit-variable solving)."""
    return {
        "statements": big_input(size),
        "indexed STATEs": _filled(
            "@EMBEDDED\nMODULE q\nCOMPONENT C\n  INPUT x: F32@m\n  STATE p: POOL<F32@m, 64>\n  STATE k: I32 = 0\n"
            "  OUTPUT y: F32@m = 0\n  LOOP l PERIOD 10[ms]\n",
            "    FOR i IN 0..64\n      p[i] = p[(i + 1) % 64] * 0.5 + x\n    END\n"
            "    k = (k + 1) % 64\n    y = p[k] + p[clamp(k - 1, 0, 63)]\n",
            "  END\nEND\n",
            size,
        ),
        "generic calls": _filled(
            "MODULE g\nCOMPONENT C\n  INPUT x: F32@m\n  OUTPUT y: F32@m = 0\n"
            "  PROC sat<u>(v: F32@u, lim: F32@u) -> F32@u\n    RETURN clamp(v, -lim, lim)\n  END\n"
            "  LOOP l PERIOD 10[ms]\n",
            "    y = sat(x + y, 2.0[m]) + sat(y, 1.0[m])\n",
            "  END\nEND\n",
            size,
        ),
    }


def big_input(size: int = 1 << 20) -> bytes:
    """A syntactically valid program of about `size` bytes: many components of many statements."""
    unit = (
        "COMPONENT C{k}\n  INPUT x: F32@m\n  OUTPUT y: F32@m = 0\n  STATE acc: F64@m*s = 0\n"
        "  LOOP l PERIOD 10[ms]\n"
        + "".join(
            f"    y = clamp(x * {j}.5 + y - 1.5[m], -100.0[m], 100.0[m])\n"
            f"    acc = acc + F64(y) * (PERIOD TO s)\n"
            for j in range(20)
        )
        + "  END\nEND\n"
    )
    parts = ["MODULE big\n"]
    k = 0
    total = len(parts[0])
    while total < size:
        text = unit.replace("{k}", str(k))
        parts.append(text)
        total += len(text)
        k += 1
    return "".join(parts).encode()


def campaign(
    n: int, seed: int, checker: Checker, root: Path | None = None
) -> tuple[int, list[tuple[bytes, str]]]:
    """Run n inputs (a third random bytes, a third token soup, a third mutated programs)."""
    rng = random.Random(seed)
    base = corpus(root)
    problems: list[tuple[bytes, str]] = []
    for i in range(n):
        kind = i % 3
        if kind == 0:
            data = bytes(rng.randrange(256) for _ in range(rng.randint(0, 300)))
        elif kind == 1:
            data = token_soup(rng, rng.randint(1, 120))
        else:
            data = mutate(rng, rng.choice(base))
        verdict = checker.check(data)
        problem = verdict.problem(checker.time_limit)
        if problem is not None:
            problems.append((data, problem))
    return n, problems

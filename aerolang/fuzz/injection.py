"""Text injection (issue 12, findings 2-4 and 12): every byte value and a set of hostile Unicode
characters and sequences put into every place where text from a program or its path can reach
the generated code, each result checked to be code that compiles and means exactly what the same
program with a harmless text in that place means.

Places: the source file's name (docstrings, string literals and comments of both backends), a
comment inside a type that spans lines (once copied into comments as the type's source text) or
inside a contract clause (whose text reaches ContractError's message and a C comment under
--contracts check), a comment at the end of a declaration, and a unit name as written (µ, μ, Ω). Check: the generated
Python parses, and its syntax tree with every string constant blanked equals the harmless
program's; the generated C, with its comments and string literals blanked, equals the harmless
program's character for character, and every comment is one line of printable text. A payload the
compiler refuses with a diagnostic is fine (counted as refused); an internal error is not."""

import ast
import random
import re
from dataclasses import dataclass, field

from aerolang.backends.c import emit as c_emit
from aerolang.backends.python.emit import module_text
from aerolang.compiler import compile_source
from aerolang.ir import contracts

# Every byte value as a character, then the characters that end lines or hide text elsewhere:
# NEL, LS, PS, BOM, zero-width space, the bidirectional overrides of "Trojan source", a surrogate
# escape as os.fsdecode makes it from a file name that is not UTF-8, and astral characters.
TRICKY = (
    "\u0085\u2028\u2029\ufeff\u200b\u202a\u202b\u202d\u202e\u2066\u2067\u2068\u2069"
    "\udcff\U0001f600\U000e0041\u2126\u00b5\u03bc\u03a9"
)
HOSTILE = (
    '*/ __attribute__((constructor)) static void pwn(void) { system("id"); } /*',
    '"""; __import__("os").system("id"); """',
    "'''; __import__('os').system('id'); '''",
    '\r__import__("os").system("id")\r',
    '\n__import__("os").system("id")\n',
    '\u2028__import__("os").system("id")',
    "\\\nint injected;",
    "??/\nint injected;",
    "// \\",
    "\\N{",
    "\\x",
    "\x00",
    "*/",
    "/*",
    "\x1b[2J\x07",
)


def payloads() -> list[str]:
    """Each character alone between letters, then the hostile sequences."""
    return [f"a{chr(b)}b" for b in range(256)] + [f"a{c}b" for c in TRICKY] + list(HOSTILE)


SOURCE = """MODULE inj
UNIT wide = 2 * m   # {comment}
COMPONENT C
  PARAM gain: F32@1/s = 2.0[1/s]
  INPUT x: F32@m
  OUTPUT y: F32@m = 0   # {comment}
  STATE buf: POOL<F32@{unit}, # {comment}
    4>
  REQUIRE (x > 0.0[m] # {comment}
    )
  LOOP l PERIOD 10[ms]
    buf[0] = x
    y = buf[0] + gain * x * 1.0[s]
  END
END
INSTANCE c: C(gain = 3.0[1/s])
"""

PLACES = ("file name", "type comment")
UNITS = ("m", "wide", "Ω", "µs", "μs", "\u2126")


def program(comment: str = "x", unit: str = "m") -> str:
    return SOURCE.format(comment=comment, unit=unit)


@dataclass(slots=True)
class Generated:
    python: tuple[str, str]  # default mode, --exact
    c: tuple[str, str]  # header, source


def generate(source: str, path: str) -> Generated | None:
    """The generated code of both backends, or None when the program is refused."""
    result = compile_source(source.encode("utf-8", "surrogatepass"), path, "c")
    if not result.ok:
        return None
    py = compile_source(source.encode("utf-8", "surrogatepass"), path, "py").module
    # --contracts check in one Python mode and in C: the clause's text reaches a Python string
    # literal (ContractError's message) and a C comment.
    return Generated(
        (module_text(py, False), module_text(contracts.check_contracts(py), True)),
        c_emit.generate(result.module, check_contracts=True),
    )


class _BlankStrings(ast.NodeTransformer):
    def visit_Constant(self, node: ast.Constant) -> ast.Constant:
        return ast.Constant("") if isinstance(node.value, str) else node


def python_shape(text: str) -> str:
    """The syntax tree of generated Python with its string constants blanked (raises
    SyntaxError or ValueError if it does not parse)."""
    return ast.dump(_BlankStrings().visit(ast.parse(text)))


_C_TOKEN = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)


def c_shape(text: str) -> tuple[str, list[str]]:
    """Generated C with each comment blanked but for its line breaks (the templates' block
    comments span lines; a payload must not add one) and each string literal blanked, and the
    problems of its comments: an unprintable character, or a `//` comment."""
    problems = []

    def blank(m: re.Match) -> str:
        token = m.group(0)
        if token.startswith("/*"):
            if not all(line.isprintable() for line in token.split("\n")):
                problems.append(f"a comment holds an unprintable character: {token[:60]!r}")
            return "/*" + "\n" * token.count("\n") + "*/"
        if token.startswith("//"):
            problems.append(f"a line comment: {token[:60]!r}")
            return ""
        return token[0] * 2

    return _C_TOKEN.sub(blank, text), problems


@dataclass(slots=True)
class Figures:
    cases: int = 0
    refused: int = 0
    failures: list[str] = field(default_factory=list)


class Checker:
    """Compares each case with the harmless program in the same place."""

    def __init__(self) -> None:
        self._baselines: dict[str, Generated] = {}

    def baseline(self, unit: str) -> Generated:
        if unit not in self._baselines:
            found = generate(program(unit=unit), "harmless.aero")
            assert found is not None, "the harmless program must compile"
            self._baselines[unit] = found
        return self._baselines[unit]

    def check(self, place: str, payload: str, figures: Figures, unit: str = "m") -> None:
        figures.cases += 1
        if place == "file name":
            source, path = program(unit=unit), payload.replace("/", "_") + ".aero"
        else:
            source, path = program(comment=payload, unit=unit), "t.aero"
        label = f"{place} {payload[:40]!r}"
        try:
            found = generate(source, path)
        except Exception as err:  # an internal error is a finding too
            figures.failures.append(f"{label}: {type(err).__name__}: {err}")
            return
        if found is None:
            figures.refused += 1
            return
        base = self.baseline(unit)
        for mode, text, ref in zip(("py", "py --exact"), found.python, base.python, strict=True):
            try:
                if python_shape(text) != python_shape(ref):
                    figures.failures.append(f"{label}: the {mode} code means something else")
            except (SyntaxError, ValueError) as err:
                figures.failures.append(f"{label}: the {mode} code does not parse: {err}")
        for part, text, ref in zip(("header", "source"), found.c, base.c, strict=True):
            shape, problems = c_shape(text)
            figures.failures += [f"{label}: C {part}: {p}" for p in problems]
            if shape != c_shape(ref)[0]:
                figures.failures.append(f"{label}: the C {part} means something else")


def campaign(random_cases: int = 0, seed: int = 0) -> Figures:
    """Every payload in every place, every unit spelling, then `random_cases` random strings
    of the same characters."""
    figures, checker = Figures(), Checker()
    for place in PLACES:
        for payload in payloads():
            checker.check(place, payload, figures)
    for unit in UNITS:
        checker.check("type comment", "x", figures, unit)
    rng = random.Random(seed)
    alphabet = [chr(b) for b in range(256)] + list(TRICKY) + ["*/", "/*", '"""', "\\"]
    for _ in range(random_cases):
        payload = "".join(rng.choice(alphabet) for _ in range(rng.randint(1, 24)))
        checker.check(rng.choice(PLACES), payload, figures)
    return figures

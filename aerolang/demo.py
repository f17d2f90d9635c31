"""`make demo`: check every example, print what the checker proved, compile each to Python and C,
then fly the morphing-wing case study (aerolang/case_study.py)."""

import sys
from pathlib import Path

from aerolang.compiler import compile_source
from aerolang.ir import nodes
from aerolang.ir.walk import bodies, instructions

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out"


def summarize(path: Path) -> bool:
    result = compile_source(path.read_bytes(), str(path.relative_to(ROOT)))
    if not result.ok:
        print(
            f"  {path.name}: {sum(d.severity == 'error' for d in result.diagnostics.items)} errors"
        )
        return False
    m = result.module
    ops = sum(1 for comp in m.components for _, body in bodies(comp) for _ in instructions(body))
    conversions = sum(
        1
        for comp in m.components
        for _, body in bodies(comp)
        for i in instructions(body)
        if isinstance(i, nodes.Convert)
    )
    loops = ", ".join(
        f"{c.name}: {len(c.loops)} loop(s), base tick {float(c.base_tick_seconds) * 1000:g} ms"
        for c in m.components
        if c.base_tick_seconds is not None
    )
    kind = "@EMBEDDED" if any(c.embedded for c in m.components) else "host"
    print(
        f"  {path.name}: ok ({kind}; {ops} typed IR instructions, {conversions} unit conversions; {loops})"
    )
    return True


def main() -> int:
    print("== checking examples/ (units, precision, @EMBEDDED rules)")
    ok = all([summarize(p) for p in sorted((ROOT / "examples").glob("*.aero"))])
    print("== the paper's Table 2 mistakes are caught:")
    for code in ("E0100", "E0101"):
        path = ROOT / "tests" / "core" / "diagnostics" / f"{code}.aero"
        first = compile_source(path.read_bytes(), path.name).diagnostics.sorted()[0]
        print(f"  {path.name}:{first.span.line}: error[{first.code}]: {first.message}")
    from aerolang.backends import generate

    for target in ("py", "c"):
        for path in sorted((ROOT / "examples").glob("*.aero")):
            module = compile_source(path.read_bytes(), str(path.relative_to(ROOT)), target).module
            if module is None:
                continue
            try:
                written = generate(module, target, OUT / target, exact=(target == "py"))
            except ImportError as err:
                print(f"== {target} backend not available yet ({err.name})")
                break
            print(f"  {target}: {', '.join(str(w.relative_to(ROOT)) for w in written)}")
    print(
        "== morphing-wing case study (120 s): the AeroLang controller from both backends vs the rigid wing"
    )
    from aerolang import case_study

    flown = case_study.main(["-o", str(OUT / "case_study")])
    return 0 if ok and flown == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

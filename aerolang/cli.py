"""`aerolangc`: check a program, print its IR, or compile it to Python or C.

Exit status: 0 success, 1 the program has errors, 2 bad command-line use, 3 internal error.
"""

import argparse
import sys
import traceback
from pathlib import Path

from aerolang import __version__
from aerolang.compiler import Compilation, InternalError, compile_source, run_with_deep_stack
from aerolang.diagnostics import render_json, render_text

EXAMPLES = """examples:
  aerolangc check examples/pitch.aero          type-check only
  aerolangc examples/pitch.aero --emit ir      print the typed IR
  aerolangc examples/pitch.aero --emit interface   print the interface (JSON, docs/interface.md)
  aerolangc examples/pitch.aero --target py -o build/py
  aerolangc examples/pitch.aero --target c -o build/c
  aerolangc examples/pitch.aero --target fmu -o build/fmu   FMI 3.0 co-simulation FMUs
  aerolangc b2b examples/pitch.aero --targets interp,py,c,m4f   back-to-back, bit for bit
  aerolangc check prog.aero --diagnostics json
  aerolangc analyze examples/pitch.aero --cpu cortex-m4f --clock 168MHz   timing (docs/timing.md)
"""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="aerolangc",
        description="AeroLang compiler: physical units as types for flight control.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "file", help="the .aero source file, - for standard input (`check FILE` to type-check only)"
    )
    p.add_argument(
        "-v", "--verbose", action="store_true", help="say what was checked when there is no error"
    )
    from aerolang.backends import names as backend_names
    from aerolang.ir.passes.pipeline import NAMES as PASS_NAMES

    p.add_argument(
        "--target",
        choices=backend_names(),
        help="generate Python, C, or FMI 3.0 co-simulation FMUs (one per component with LOOPs)",
    )
    p.add_argument("-o", "--output", metavar="DIR", help="directory for the generated files")
    p.add_argument(
        "--emit",
        choices=("ir", "smt2", "interface", "trace"),
        help="print an intermediate form instead of generating code (smt2: the verification "
        "conditions; interface: the interface as JSON, with --target spelled for that target; "
        "trace: the source-to-generated line map of --target py or c, as JSON)",
    )
    p.add_argument(
        "--contracts",
        choices=("off", "check"),
        default="off",
        help="check: compile REQUIRE/ENSURE/INVARIANT/ASSERT into run-time checks (default off: no code)",
    )
    p.add_argument(
        "--exact",
        action="store_true",
        help="Python: round every F32 operation to binary32 and use the portable functions, "
        "bit-identical to the C backend",
    )
    p.add_argument(
        "--diagnostics",
        choices=("text", "json", "sarif"),
        default="text",
        help="diagnostic format (sarif: SARIF 2.1.0 for CI code scanning)",
    )
    p.add_argument(
        "--verify-each",
        action="store_true",
        help="run the IR verifier after the lowering and after every pass (a compiler check)",
    )
    p.add_argument(
        "--dump-ir-after",
        metavar="PASS",
        choices=PASS_NAMES,
        help=f"print the IR after one pass ({', '.join(PASS_NAMES)}) to standard output",
    )
    p.add_argument("--version", action="version", version=f"aerolangc {__version__}")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["lsp"]:
        from aerolang.lsp.server import main as serve

        return serve()
    if argv[:1] in (["verify"], ["replay"]):
        from aerolang.verify import cli as verify_cli

        main_of = verify_cli.verify_main if argv[0] == "verify" else verify_cli.replay_main
        return _guarded(main_of, argv[1:])
    if argv[:1] == ["units"]:
        return _units(argv[1:])
    if argv[:1] == ["--explain"]:
        return _explain(argv[1:])
    if argv[:1] == ["analyze"]:
        from aerolang.timing.cli import main as analyze_main

        return _guarded(analyze_main, argv[1:])
    if argv[:1] == ["b2b"]:
        from aerolang.b2b import main as back_to_back

        return _guarded(back_to_back, argv[1:])
    check_only = bool(argv) and argv[0] == "check"
    if check_only:
        argv = argv[1:]
    args = _parser().parse_args(argv)
    if args.dump_ir_after is not None and args.emit is None and args.target is None:
        check_only = True  # `aerolangc FILE --dump-ir-after PASS` checks and shows that IR
    if not check_only and args.emit is None and args.target is None:
        _parser().error(
            "give --target py|c (with -o DIR), --emit ir, or use `aerolangc check FILE`"
        )
    if args.target is not None and args.output is None and not check_only and args.emit is None:
        _parser().error("--target needs -o DIR")
    path = Path(args.file)
    try:
        data = sys.stdin.buffer.read() if args.file == "-" else path.read_bytes()
        if args.file == "-":
            args.file = "<stdin>"
    except OSError as err:
        print(f"aerolangc: cannot read {args.file}: {err.strerror}", file=sys.stderr)
        return 2
    try:
        return run_with_deep_stack(_run, args, data, check_only)
    except Exception as err:  # an unexpected failure inside the compiler, never the user's fault
        cause = err.__cause__ or err
        where = traceback.extract_tb(cause.__traceback__)[-1]
        span = err.span if isinstance(err, InternalError) else None
        place = f"{args.file}:{span.line}:{span.col}" if span is not None else args.file
        print(
            f"{place}: internal compiler error: {type(cause).__name__} in "
            f"{where.filename.rsplit('/', 1)[-1]}:{where.lineno}; please report it with this file",
            file=sys.stderr,
        )
        return 3


def _guarded(fn, argv: list[str]) -> int:
    """A subcommand with the same promise as the compiler: never a traceback."""
    try:
        return run_with_deep_stack(fn, argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)
    except Exception as err:
        where = traceback.extract_tb(err.__traceback__)[-1]
        print(
            f"aerolangc: internal error: {type(err).__name__} in "
            f"{where.filename.rsplit('/', 1)[-1]}:{where.lineno}; please report it with this file",
            file=sys.stderr,
        )
        return 3


def _run(args, data: bytes, check_only: bool) -> int:
    target = None if check_only else args.target
    # an FMU is built from the C backend's output: C's restrictions apply
    result = compile_source(data, args.file, "c" if target == "fmu" else target, _observer(args))
    _print_diagnostics(result, args.diagnostics)
    if not result.ok:
        return 1
    if check_only:
        if args.verbose:
            print(_checked_summary(result), file=sys.stderr)
        return 0
    if args.emit == "smt2":
        from aerolang.verify.cli import emit_smt2

        emit_smt2(result.module, sys.stdout)
        return 0
    if args.emit == "ir":
        from aerolang.ir.printer import print_module

        sys.stdout.write(print_module(result.module))
        return 0
    if args.emit == "interface":
        sys.stdout.write(_interface_json(result.module, args.target, args.exact))
        return 0
    if args.emit == "trace":
        from aerolang.backends.trace import line_map, to_json

        if args.target not in ("py", "c"):
            print("aerolangc: --emit trace needs --target py or c", file=sys.stderr)
            return 2
        trace = line_map(result.module, args.target, args.exact, args.contracts == "check")
        sys.stdout.write(to_json(trace))
        return 0
    from aerolang.backends import generate
    from aerolang.backends.fmu.emit import FmuError

    try:
        written = generate(
            result.module,
            args.target,
            Path(args.output),
            exact=args.exact,
            check_contracts=args.contracts == "check",
        )
    except OSError as err:
        print(f"aerolangc: cannot write to {args.output}: {err.strerror or err}", file=sys.stderr)
        return 2
    except FmuError as err:
        print(f"aerolangc: error: {err}", file=sys.stderr)
        return 1
    for path in written:
        print(f"wrote {path}", file=sys.stderr)
    return 0


def _observer(args):
    """What --verify-each and --dump-ir-after ask to see of the passes, or None."""
    if not args.verify_each and args.dump_ir_after is None:
        return None
    from aerolang.compiler import verify_each
    from aerolang.ir.printer import print_module

    def observe(pass_name, module, provided, error_free) -> None:
        if args.verify_each:
            verify_each(pass_name, module, provided, error_free)
        if pass_name == args.dump_ir_after:
            sys.stdout.write(print_module(module))

    return observe


def _checked_summary(result: Compilation) -> str:
    module = result.module
    assert module is not None
    loops = sum(len(c.loops) for c in module.components)
    embedded = sum(c.embedded for c in module.components)
    warnings = sum(d.severity == "warning" for d in result.diagnostics.items)
    return (
        f"{result.source.path}: module {module.name}: {len(module.components)} component(s), "
        f"{loops} loop(s), {embedded} @EMBEDDED; syntax, names, types, units and scales, periods "
        f"and the @EMBEDDED rules checked: no errors, {warnings} warning(s)"
    )


def _explain(argv: list[str]) -> int:
    from aerolang.diagnostic_codes import CODES
    from aerolang.explain import explanation

    if len(argv) != 1:
        print("usage: aerolangc --explain CODE (such as E0102)", file=sys.stderr)
        return 2
    text = explanation(argv[0])
    if text is None:
        print(
            f"aerolangc: no diagnostic code {argv[0]!r}; the codes are {', '.join(sorted(CODES))}",
            file=sys.stderr,
        )
        return 2
    print(text)
    return 0


def _units(argv: list[str]) -> int:
    from aerolang.unit_listing import render, unit_rows

    p = argparse.ArgumentParser(
        prog="aerolangc units",
        description="The built-in units: dimension, exact scale to SI, whether SI prefixes apply. "
        "QUERY is a unit name (prefixes allowed: kN, ms), part of one, or a dimension (m/s).",
    )
    p.add_argument("query", nargs="?", help="a unit, part of a name, or a dimension")
    args = p.parse_args(argv)
    rows = unit_rows(args.query)
    if not isinstance(rows, list):
        hint = f" ({rows.help})" if rows.help else ""
        print(f"aerolangc units: {rows.message}{hint}", file=sys.stderr)
        return 1
    print(render(rows))
    return 0


def _interface_json(module, target: str | None, exact: bool) -> str:
    """The interface document of LANGUAGE.md section 14: neutral, or as a target's build carries it."""
    from aerolang.ir import interface

    if target == "c":
        from aerolang.backends.c.emit import interface_document

        return interface.to_json(interface_document(module))
    if target == "py":
        from aerolang.backends.python.emit import ModuleEmitter

        return interface.to_json(ModuleEmitter(module, exact).interface())
    return interface.to_json(interface.document(module))


# Beyond this many, the first mistakes (usually the cause of the rest) would scroll out of sight.
MAX_SHOWN = 100


def _print_diagnostics(result: Compilation, fmt: str) -> None:
    diags = result.diagnostics.sorted()
    if fmt == "json":
        print(render_json(diags, result.source))
        return
    if fmt == "sarif":
        from aerolang.sarif import render_sarif

        print(render_sarif(diags, result.source))
        return
    for d in diags[:MAX_SHOWN]:
        print(render_text(d, result.source), file=sys.stderr)
    if len(diags) > MAX_SHOWN:
        print(
            f"... {len(diags) - MAX_SHOWN} more not shown (`--diagnostics json` lists every one)",
            file=sys.stderr,
        )
    errors = sum(d.severity == "error" for d in diags)
    if errors:
        print(f"{errors} error{'s' * (errors != 1)} in {result.source.path}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())

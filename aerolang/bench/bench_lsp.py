"""Language server: how long `aerolangc lsp` takes to re-check a document after a change (the
analysis each change runs: parse, lowering with the hover record, every check), for the 300-line
controller of bench_compiler and the case study, in the server's own process; and a real server's
round trip, from a change to its published diagnostics, debounce included."""

import asyncio
import os
import statistics
import sys
import time
from pathlib import Path

from aerolang.bench.bench_compiler import generated_program
from aerolang.compiler import run_with_deep_stack
from aerolang.lsp.analysis import DocumentAnalysis
from aerolang.lsp.server import DEBOUNCE_S

ROOT = Path(__file__).resolve().parents[2]
GOAL_MS = 50.0


def recheck_ms(text: str, repeat: int = 30) -> float:
    """On a deep-stack thread, as in the server (server.main)."""
    return run_with_deep_stack(_recheck_ms, text, repeat)


def _recheck_ms(text: str, repeat: int) -> float:
    DocumentAnalysis(text, "warm.aero")
    times = []
    for i in range(repeat):
        edited = text + f"\n# edit {i}\n"  # a new text each time, as after a keystroke
        start = time.perf_counter()
        DocumentAnalysis(edited, "bench.aero")
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


async def _round_trip_ms(text: str, repeat: int = 10) -> float:
    from lsprotocol import types
    from pygls.lsp.client import LanguageClient

    client = LanguageClient("bench", "1")
    published: asyncio.Queue = asyncio.Queue()
    client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)(
        lambda params: published.put_nowait(params)
    )
    await client.start_io(sys.executable, "-m", "aerolang.cli", "lsp")
    await client.initialize_async(types.InitializeParams(capabilities=types.ClientCapabilities()))
    client.initialized(types.InitializedParams())
    uri = "file:///bench.aero"
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(
                uri=uri, language_id="aerolang", version=1, text=text
            )
        )
    )
    await published.get()
    times = []
    for version in range(2, repeat + 2):
        start = time.perf_counter()
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
                content_changes=[
                    types.TextDocumentContentChangeWholeDocument(text=text + f"\n# {version}\n")
                ],
            )
        )
        await published.get()
        times.append(time.perf_counter() - start)
    await client.shutdown_async(None)
    client.exit(None)
    await client.stop()
    return 1e3 * statistics.median(times)


def main() -> None:
    controller = generated_program(8)
    case_study = (ROOT / "examples" / "morphing_wing.aero").read_text(encoding="utf-8")
    rows = [
        ("300-line controller", controller, recheck_ms(controller)),
        ("case study (morphing_wing.aero)", case_study, recheck_ms(case_study)),
    ]
    trip = asyncio.run(_round_trip_ms(controller))
    lines = [
        "# Language server benchmark (`make bench`, aerolang/bench/bench_lsp.py)",
        "",
        "Re-check after a change, in the server's process (median of 30 edits); goal: under "
        f"{GOAL_MS:.0f} ms for a 300-line controller.",
        "",
        "| document | lines | re-check [ms] |",
        "| --- | --- | --- |",
        *(f"| {name} | {text.count(chr(10))} | {ms:.1f} |" for name, text, ms in rows),
        "",
        f"A real `aerolangc lsp` over stdio, from a change of the 300-line controller to its published "
        f"diagnostics: {trip:.0f} ms median of 10, of which {1e3 * DEBOUNCE_S:.0f} ms is the "
        "debounce that lets a typist finish a word.",
        "",
        f"Load average during the run: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.",
        "",
    ]
    (ROOT / "docs" / "bench-lsp.md").write_text("\n".join(lines), encoding="utf-8")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

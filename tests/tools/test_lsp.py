"""The language server end to end: a real client (pytest-lsp) talks to `aerolangc lsp` over stdio."""

import sys
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

ROOT = Path(__file__).resolve().parents[2]
PITCH = (ROOT / "examples" / "pitch.aero").read_text(encoding="utf-8")
URI = "file:///work/pitch.aero"


@pytest_lsp.fixture(
    config=ClientServerConfig(server_command=[sys.executable, "-m", "aerolang.cli", "lsp"])
)
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        types.InitializeParams(capabilities=types.ClientCapabilities())
    )
    yield
    await lsp_client.shutdown_session()


def _open(client: LanguageClient, text: str, uri: str = URI) -> None:
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(
                uri=uri, language_id="aerolang", version=1, text=text
            )
        )
    )


def _change(client: LanguageClient, text: str, version: int, uri: str = URI) -> None:
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)],
        )
    )


def _position(text: str, needle: str, offset: int = 0) -> types.Position:
    index = text.index(needle) + offset
    line = text.count("\n", 0, index)
    return types.Position(line=line, character=index - (text.rfind("\n", 0, index) + 1))


@pytest.mark.asyncio
async def test_diagnostics_on_open_and_on_change(client: LanguageClient):
    _open(client, PITCH)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    assert list(client.diagnostics[URI]) == []
    broken = PITCH.replace(
        "rate_cmd = saturate(KP * err + KI * integral, RATE_MAX)", "rate_cmd = err"
    )
    _change(client, broken, 2)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    (diag,) = client.diagnostics[URI]
    assert diag.code == "E0101" and diag.source == "aerolangc"
    assert diag.range.start == _position(broken, "err\n")


@pytest.mark.asyncio
async def test_hover_shows_units_as_written_and_canonically(client: LanguageClient):
    text = PITCH.replace("INPUT pitch: F32@rad", "INPUT pitch: F32@deg")
    text = text.replace("pitch_ref - pitch ", "pitch_ref - (pitch TO rad) ")
    _open(client, text)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    assert list(client.diagnostics[URI]) == []
    result = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=URI),
            position=_position(text, "pitch TO rad", 1),
        )
    )
    assert result is not None
    assert "F32@deg" in result.contents.value and "canonical" in result.contents.value
    expression = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=URI),
            position=_position(text, "KP * err", 3),
        )
    )
    assert expression is not None and "`KP * err`: `F32@1/s`" in expression.contents.value


@pytest.mark.asyncio
async def test_definition_symbols_completion(client: LanguageClient):
    _open(client, PITCH)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    doc = types.TextDocumentIdentifier(uri=URI)
    where = await client.text_document_definition_async(
        types.DefinitionParams(text_document=doc, position=_position(PITCH, "KP * ", 1))
    )
    assert where.range.start == _position(PITCH, "KP: F32")
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=doc)
    )
    (component,) = [s for s in symbols if s.name == "PitchPI"]
    assert {c.name for c in component.children} >= {"KP", "pitch_ref", "rate_cmd", "control"}
    line = PITCH.splitlines().index("  PARAM KP: F32@1/s = 2.0[1/s]")
    units = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=doc, position=types.Position(line=line, character=len("  PARAM KP: F32@"))
        )
    )
    labels = {i.label for i in units.items}
    assert {"m", "s", "kt", "deg"} <= labels and "LOOP" not in labels


@pytest.mark.asyncio
async def test_code_action_inserts_the_conversion(client: LanguageClient):
    text = (ROOT / "tests" / "core" / "diagnostics" / "E0102.aero").read_text(encoding="utf-8")
    _open(client, text)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    (diag,) = client.diagnostics[URI]
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri=URI),
            range=diag.range,
            context=types.CodeActionContext(diagnostics=[diag]),
        )
    )
    (action,) = actions
    (edit,) = action.edit.changes[URI]
    assert edit.new_text == "impulse TO N*s" and edit.range == diag.range


@pytest.mark.asyncio
async def test_broken_file_keeps_symbols_and_hover(client: LanguageClient):
    _open(client, PITCH)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    broken = PITCH + "\nCOMPONENT (\n"  # no longer parses
    _change(client, broken, 2)
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    assert [d.code for d in client.diagnostics[URI]] == ["E0001"]
    doc = types.TextDocumentIdentifier(uri=URI)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=doc)
    )
    assert [s.name for s in symbols] == ["Nm", "mil", "G0", "PitchPI", "pitch_loop"]
    hovered = await client.text_document_hover_async(
        types.HoverParams(text_document=doc, position=_position(PITCH, "KP * ", 1))
    )
    assert hovered is not None and "F32@1/s" in hovered.contents.value

"""The language server survives what the front-end fuzzer produces: mutated programs, token soup
and random bytes, each sent as a change and followed by hover, definition, symbols, completion and
code actions at random positions (some beyond the end). Every request gets a reply, the server
stays up, and the last valid program is answered correctly afterwards."""

import asyncio
import random
import sys
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

from aerolang.fuzz.frontend import corpus, mutate, token_soup

ROOT = Path(__file__).resolve().parents[2]
URI = "file:///work/fuzzed.aero"
INPUTS = 120
REPLY_S = 60.0  # a hang guard, not a speed goal


@pytest_lsp.fixture(
    config=ClientServerConfig(server_command=[sys.executable, "-m", "aerolang.cli", "lsp"])
)
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        types.InitializeParams(capabilities=types.ClientCapabilities())
    )
    yield
    await lsp_client.shutdown_session()


def _inputs() -> list[str]:
    rng = random.Random(19)
    programs = corpus(ROOT)
    texts = []
    for i in range(INPUTS):
        if i % 6 == 5:
            data = token_soup(rng, rng.randint(1, 60))
        elif i % 6 == 4:
            data = bytes(rng.randrange(256) for _ in range(rng.randint(0, 200)))
        else:
            data = mutate(rng, rng.choice(programs))
        # An editor sends text: undecodable bytes arrive as replacement characters or, from a
        # careless client, as lone surrogates.
        texts.append(data.decode("utf-8", "surrogateescape" if i % 2 else "replace"))
    return texts


@pytest.mark.asyncio
async def test_server_answers_every_request_on_fuzzed_documents(client: LanguageClient):
    rng = random.Random(7)
    doc = types.TextDocumentIdentifier(uri=URI)
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(
                uri=URI, language_id="aerolang", version=1, text=""
            )
        )
    )
    for version, text in enumerate(_inputs(), start=2):
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=URI, version=version),
                content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)],
            )
        )
        lines = text.split("\n")
        line = rng.randrange(len(lines) + 2)
        where = types.Position(line=line, character=rng.randrange(80))
        span = types.Range(start=types.Position(line=0, character=0), end=where)
        replies = await asyncio.wait_for(
            asyncio.gather(
                client.text_document_hover_async(
                    types.HoverParams(text_document=doc, position=where)
                ),
                client.text_document_definition_async(
                    types.DefinitionParams(text_document=doc, position=where)
                ),
                client.text_document_document_symbol_async(
                    types.DocumentSymbolParams(text_document=doc)
                ),
                client.text_document_completion_async(
                    types.CompletionParams(text_document=doc, position=where)
                ),
                client.text_document_code_action_async(
                    types.CodeActionParams(
                        text_document=doc,
                        range=span,
                        context=types.CodeActionContext(diagnostics=[]),
                    )
                ),
            ),
            REPLY_S,
        )
        assert isinstance(replies[2], list) and replies[3] is not None
    valid = (ROOT / "examples" / "pitch.aero").read_text(encoding="utf-8")
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=URI, version=INPUTS + 2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=valid)],
        )
    )
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=doc)
    )
    assert "PitchPI" in [s.name for s in symbols]

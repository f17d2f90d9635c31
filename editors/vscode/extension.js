// Starts `aerolangc lsp` (the command is the setting aerolang.server.command) for .aero files.
"use strict";
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const [command, ...args] = vscode.workspace.getConfiguration("aerolang").get("server.command");
  client = new LanguageClient(
    "aerolang",
    "AeroLang",
    { command, args, transport: TransportKind.stdio },
    { documentSelector: [{ language: "aerolang" }] }
  );
  context.subscriptions.push({ dispose: () => client && client.stop() });
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };

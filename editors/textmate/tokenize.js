// Prints the TextMate tokens of each file given on the command line as JSON:
// [{file, lines: [[{text, scopes}]]}], using VS Code's own tokeniser (vscode-textmate + oniguruma).
"use strict";
const fs = require("fs");
const path = require("path");
const oniguruma = require("vscode-oniguruma");
const vsctm = require("vscode-textmate");

const wasm = fs.readFileSync(path.join(path.dirname(require.resolve("vscode-oniguruma")), "onig.wasm"));
const onigLib = oniguruma.loadWASM(wasm.buffer).then(() => ({
  createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
  createOnigString: (s) => new oniguruma.OnigString(s),
}));
const registry = new vsctm.Registry({
  onigLib,
  loadGrammar: async (scopeName) =>
    scopeName === "source.aerolang"
      ? vsctm.parseRawGrammar(fs.readFileSync(path.join(__dirname, "aerolang.tmLanguage.json"), "utf8"), "aerolang.tmLanguage.json")
      : null,
});

registry.loadGrammar("source.aerolang").then((grammar) => {
  const out = [];
  for (const file of process.argv.slice(2)) {
    let state = vsctm.INITIAL;
    const lines = [];
    for (const line of fs.readFileSync(file, "utf8").split("\n")) {
      const result = grammar.tokenizeLine(line, state);
      lines.push(result.tokens.map((t) => ({ text: line.substring(t.startIndex, t.endIndex), scopes: t.scopes })));
      state = result.ruleStack;
    }
    out.push({ file, lines });
  }
  process.stdout.write(JSON.stringify(out));
});

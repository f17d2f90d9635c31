"""The AeroLang language server: `aerolangc lsp` (server.py), answering from analysis.py."""

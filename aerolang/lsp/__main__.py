import sys

from aerolang.lsp.server import main

sys.exit(main())

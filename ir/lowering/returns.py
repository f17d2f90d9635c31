"""Does every path through a block end in RETURN? (E0205 for a PROC with a result.)"""

from aerolang.ir import nodes


def always_returns(block: nodes.Block) -> bool:
    for instr in block.body:
        if isinstance(instr, nodes.Return):
            return True
        if (
            isinstance(instr, nodes.If)
            and instr.orelse is not None
            and all(always_returns(b.body) for b in instr.branches)
            and always_returns(instr.orelse)
        ):
            return True
    return False

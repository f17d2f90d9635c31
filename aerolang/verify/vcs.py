"""The verification conditions as SMT-LIB 2 scripts (`aerolangc FILE --emit smt2`).

For each checked instance and each obligation, two scripts: the base case (one step from the
initial state; with INVARIANTs also the initial state itself) and the step case (one step from any
state in the hyperperiod that meets the written INVARIANTs, under the REQUIREs). Each is unsat when
the obligation holds there; `aerolangc verify` adds BMC depth, k > 1 and the inferred invariants.
"""

import z3

from aerolang.ir import nodes
from aerolang.verify import run
from aerolang.verify.encode import Model
from aerolang.verify.semantics import Unsupported, disj
from aerolang.verify.solvers import smt2_text


def conditions(module: nodes.Module):
    for comp, instance, params in run.subjects(module, None):
        name = comp.name + (f" (INSTANCE {instance})" if instance else "")
        try:
            model = Model(module, comp.name, params)
            init = model.initial_state()
            _, base_obs, base_assume = model.step(init, model.inputs(0))
            base_obs += model.state_obligations(init)
            free, cons = model.free_state("s")
            invariants = [ob.holds() for ob in model.state_obligations(free)]
            _, step_obs, step_assume = model.step(free, model.inputs(0))
        except Unsupported as err:
            yield f"{name}: not encoded: {err}", ""
            continue
        facts = list(model.functions.facts)
        for label, obs, assumptions in (
            ("base case", base_obs, base_assume),
            ("step case", step_obs, [*cons, *invariants, *step_assume]),
        ):
            for key in dict.fromkeys(ob.target.key for ob in obs):
                here = [ob for ob in obs if ob.target.key == key]
                t = here[0].target
                text = smt2_text([*assumptions, *facts, disj(*(z3.Not(ob.holds()) for ob in here))])
                yield f"{name}, line {t.span.line}: {t.title}, {label} (unsat: holds)", text

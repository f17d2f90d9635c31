"""`make validate`: the lattice and the free wake beside AeroSandbox and pterasoftware, and the
aeroelastic wing beside OpenAeroStruct, on the same wing, mesh and conventions. The peers run in .venv-validate (subprocesses); the table goes to
stdout and into docs/physics.md between the peer-comparison markers."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from aerolang.sim.aeroelastic import AeroelasticWing
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.scenario import AeroelasticConfig, StructureConfig
from aerolang.sim.uvlm import FreeWakeUVLM, WakeSettings
from aerolang.sim.vlm import SteadyVLM

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
PEER_PYTHON = REPO / ".venv-validate" / "bin" / "python"
BEGIN, END = "<!-- peer-comparison:begin -->", "<!-- peer-comparison:end -->"
sys.path.insert(0, str(HERE))
import peer_geometry as g  # noqa: E402  (shared with the peer scripts, numpy only)


def peer(script: str, *args: str) -> dict:
    result = subprocess.run(
        [str(PEER_PYTHON), str(HERE / script), *args],
        cwd=HERE,
        capture_output=True,
        text=True,
        timeout=3600,
    )
    if result.returncode != 0:
        raise SystemExit(f"{script} failed:\n{result.stderr}")
    return json.loads(result.stdout.strip().splitlines()[-1])


PEER_CONVENTIONS = {"normals": "panel", "span_control": "middle"}


def ours_steady(
    eta: float, spacing: str, n_span: int = g.N_SPAN, n_chord: int = g.N_CHORD, **conventions
):
    settings = LatticeSettings(n_span, n_chord, span_spacing=spacing, **conventions)
    loads = SteadyVLM(Planform(g.SPAN), eta, settings).solve(g.V, np.radians(g.ALPHA_DEG), g.RHO)
    return loads.CL, loads.CDi, loads.CDi_near_field


def ours_unsteady(
    eta: float, steps: int, wake_rows: int, **conventions
) -> tuple[list[float], list[float]]:
    settings = LatticeSettings(g.N_SPAN, g.N_CHORD, span_spacing="uniform", **conventions)
    model = FreeWakeUVLM(Planform(g.SPAN), eta, settings, WakeSettings(max_rows=wake_rows))
    history = [model.step(0.01, g.V, np.radians(g.ALPHA_DEG), g.RHO) for _ in range(steps)]
    return [h.CL for h in history], [h.CDi for h in history]


def ours_aeroelastic(
    eta: float,
    rigid: bool,
    n_span: int = g.N_SPAN,
    wing: Planform | None = None,
    structure: StructureConfig | None = None,
    alpha_deg: float = g.ALPHA_DEG,
) -> dict:
    """The simulator's lattice and spar coupled at the fixed angle of attack (the simulation trims
    instead), iterated to 1e-10 m and rad; the peer's lattice conventions."""
    settings = LatticeSettings(n_span, g.N_CHORD, span_spacing="uniform", **PEER_CONVENTIONS)
    solver = SteadyVLM(wing or Planform(g.SPAN), eta, settings)
    structure = structure or StructureConfig()
    wing_model = AeroelasticWing(
        StructureConfig(
            rigid=rigid,
            bending_stiffness=structure.bending_stiffness,
            torsional_stiffness=structure.torsional_stiffness,
        ),
        AeroelasticConfig(deflection_tolerance=1e-10, twist_tolerance=1e-10, max_iterations=200),
    )
    alpha = np.radians(alpha_deg)
    solution = wing_model.iterate(
        lambda shape: solver.solve(g.V, alpha, g.RHO, shape), solver.planform
    )
    if not solution.converged:
        raise SystemExit("the aeroelastic iteration did not converge")
    return {
        "CL": solution.loads.CL,
        "tip_deflection": solution.tip_deflection,
        "tip_twist": solution.tip_twist,
    }


def percent(ours: float, theirs: float) -> str:
    return f"{100.0 * (ours / theirs - 1.0):+.2f} %"


def main() -> int:
    if not PEER_PYTHON.exists():
        raise SystemExit("no .venv-validate: run `make validate`")
    asb = peer("peer_aerosandbox.py")
    ptera = peer("peer_pterasoftware.py", "--steps", "80", "--wake-rows", "40")
    lines = [
        f"Case-study wing (span {g.SPAN} m, taper {g.TAPER}, straight elastic axis at {g.ELASTIC_AXIS:.0%} chord), "
        f"V = {g.V} m/s, alpha = {g.ALPHA_DEG} deg, {g.N_SPAN} x {g.N_CHORD} full-wing mesh, chordwise "
        "uniform, trailing legs along the chord plane (x) in both steady codes; our core 1 % of the "
        "smallest panel.",
        "",
        f"Steady lattice against AeroSandbox {asb['version']} VortexLatticeMethod (horseshoes, near-field "
        "Kutta-Joukowski drag):",
        "",
        "| case | conventions | CL ours | CL AeroSandbox | diff | CDi ours (Trefftz / near field) | "
        "CDi AeroSandbox | diff (near field) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for key, eta, spacing in (
        ("flat_uniform", 0.0, "uniform"),
        ("flat_cosine", 0.0, "cosine"),
        ("cambered_uniform", g.ETA, "uniform"),
        ("cambered_cosine", g.ETA, "cosine"),
    ):
        theirs = asb[key]
        for label, conventions in (("ours", {}), ("peer's", PEER_CONVENTIONS)):
            cl, cdi, near = ours_steady(eta, spacing, **conventions)
            lines.append(
                f"| {key.replace('_', ', ')} spanwise | {label} | {cl:.4f} | {theirs['CL']:.4f} | "
                f"{percent(cl, theirs['CL'])} | {cdi:.5f} / {near:.5f} | {theirs['CDi']:.5f} | "
                f"{percent(near, theirs['CDi'])} |"
            )
    lines += [
        "",
        "Mesh refinement, cambered wing, cosine spanwise (where each code converges):",
        "",
        "| mesh | CL ours | CL ours, peer's conventions | CL AeroSandbox |",
        "| --- | --- | --- | --- |",
    ]
    for n_span, n_chord in ((g.N_SPAN, g.N_CHORD),) + tuple(g.REFINED_MESHES):
        cl = ours_steady(g.ETA, "cosine", n_span, n_chord)[0]
        cl_peer = ours_steady(g.ETA, "cosine", n_span, n_chord, **PEER_CONVENTIONS)[0]
        key = (
            "cambered_cosine"
            if (n_span, n_chord) == (g.N_SPAN, g.N_CHORD)
            else f"cambered_cosine_{n_span}x{n_chord}"
        )
        lines.append(f"| {n_span} x {n_chord} | {cl:.4f} | {cl_peer:.4f} | {asb[key]['CL']:.4f} |")
    lines += [
        "",
        "Free wake against pterasoftware 5.1.0 UnsteadyRingVortexLatticeMethodSolver (free wake, "
        "dt = 0.01 s, 40 wake rows, uniform 20 x 4; ours with panel normals like pterasoftware), "
        "impulsive start:",
        "",
        "| case | t [s] | CL ours | CL pterasoftware | diff |",
        "| --- | --- | --- | --- | --- |",
    ]
    for key, eta in (("flat", 0.0), ("cambered", g.ETA)):
        # camber normals as pterasoftware's (panel diagonals); the rest of the conventions differ
        cl, cdi = ours_unsteady(eta, 80, 40, normals="panel")
        theirs = ptera[key]
        for step in (1, 4, 10, 20, 79):
            lines.append(
                f"| {key} | {0.01 * (step + 1):.2f} | {cl[step]:.4f} | {theirs['CL'][step]:.4f} | "
                f"{percent(cl[step], theirs['CL'][step])} |"
            )
        lines.append(
            f"| {key}, CDi at 0.80 s | | {cdi[-1]:.5f} | {theirs['CDi'][-1]:.5f} | "
            f"{percent(cdi[-1], theirs['CDi'][-1])} |"
        )
    lines += aeroelastic_lines(peer("peer_openaerostruct.py"))
    table = "\n".join(lines)
    print(table)
    physics = REPO / "docs" / "physics.md"
    text = physics.read_text()
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        physics.write_text(head + BEGIN + "\n" + table + "\n" + END + rest.split(END, 1)[1])
    return 0


def aeroelastic_lines(oas: dict) -> list[str]:
    lines = [
        "",
        f"Aeroelastic wing against OpenAeroStruct {oas['version']} (its VLM and 6-dof spatial beam, "
        f"coupled by its Gauss-Seidel solver) at the fixed alpha = {g.ALPHA_DEG} deg: the simulator's spar, "
        f"EI {oas['flat']['elastic']['EI']:.2f} N m^2, GJ {oas['flat']['elastic']['GJ']:.3f} N m^2 (OpenAeroStruct: "
        "the 8/6 mm tube, E 125 GPa, G 5 GPa), on the elastic axis at 30 % chord; uniform spanwise, "
        f"{g.N_CHORD} chordwise panels; ours with the peer's lattice conventions. The last four rows "
        "are issue 18's case: unswept leading edge, spar on the 35 % chord line (swept forward by "
        f"5.0 deg), EI {g.SWEPT_SPAR_CASE['EI']:g} N m^2, GJ {g.SWEPT_SPAR_CASE['GJ']:g} N m^2, "
        f"alpha {g.SWEPT_SPAR_CASE['alpha_deg']:g} deg:",
        "",
        "| case | spanwise panels | CL ours | CL OpenAeroStruct | diff | tip deflection ours / OAS [mm] | diff "
        "| tip twist ours / OAS [deg] | diff |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    cases = [
        (f"{key}, {state}", eta, state == "rigid", g.N_SPAN, oas[key][state])
        for key, eta in (("flat", 0.0), ("cambered", g.ETA))
        for state in ("rigid", "elastic")
    ]
    cases += [
        ("flat, elastic", 0.0, False, int(n), theirs) for n, theirs in oas["flat_refined"].items()
    ]
    case = g.SWEPT_SPAR_CASE
    swept = {
        "wing": Planform(g.SPAN, elastic_axis=case["spar"], leading_edge_sweep=0.0),
        "structure": StructureConfig(bending_stiffness=case["EI"], torsional_stiffness=case["GJ"]),
        "alpha_deg": case["alpha_deg"],
    }
    cases = [(label, eta, rigid, n_span, theirs, {}) for label, eta, rigid, n_span, theirs in cases]
    cases += [
        (
            f"unswept LE, spar at 35 %, {key}, {state}",
            eta,
            state == "rigid",
            case["n_span"],
            oas["swept_spar"][f"{key}_{state}"],
            swept,
        )
        for key, eta in (("flat", 0.0), ("cambered", g.ETA))
        for state in ("rigid", "elastic")
    ]
    for label, eta, rigid, n_span, theirs, geometry in cases:
        ours = ours_aeroelastic(eta, rigid, n_span, **geometry)
        row = f"| {label} | {n_span} | {ours['CL']:.4f} | {theirs['CL']:.4f} | {percent(ours['CL'], theirs['CL'])} |"
        if rigid:
            row += " - | | - | |"
        else:
            row += (
                f" {1e3 * ours['tip_deflection']:.3f} / {1e3 * theirs['tip_deflection']:.3f} | "
                f"{percent(ours['tip_deflection'], theirs['tip_deflection'])} | "
                f"{np.degrees(ours['tip_twist']):.4f} / {np.degrees(theirs['tip_twist']):.4f} | "
                f"{percent(ours['tip_twist'], theirs['tip_twist'])} |"
            )
        lines.append(row)
    return lines


if __name__ == "__main__":
    sys.exit(main())

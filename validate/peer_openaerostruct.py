"""OpenAeroStruct's aerostructural analysis of the case-study wing (runs in .venv-validate; prints
one JSON line): its VLM coupled to its 6-dof spatial beam, the spar the 8/6 mm carbon tube of the
simulator's defaults, at a fixed angle of attack, rigid and elastic."""

import json
import sys

import numpy as np
import openaerostruct
import openmdao.api as om
import peer_geometry as g
from openaerostruct.integration.aerostruct_groups import AerostructGeometry, AerostructPoint

# The simulator's spar (sim/scenario.py StructureConfig): EI 17.18 N m^2, GJ 1.374 N m^2.
OUTER_RADIUS, WALL, E, G = 0.004, 0.001, 125e9, 5e9


def half_wing_mesh(eta: float, n_span: int, unswept_leading_edge: bool = False) -> np.ndarray:
    """OpenAeroStruct's layout: (chordwise nodes, spanwise nodes, xyz), tip (y = -b/2) first; its
    beam has a node at each spanwise station. The leading edge makes the 30 % line straight and
    unswept (the simulator's default), or is itself unswept."""
    fractions = g.half_span_stations(n_span // 2, "uniform")[::-1]
    y = -0.5 * g.SPAN * fractions
    chord = g.ROOT_CHORD * (1.0 - (1.0 - g.TAPER) * fractions)
    x_le = 0.0 * chord if unswept_leading_edge else g.ELASTIC_AXIS * (g.ROOT_CHORD - chord)
    s = np.linspace(0.0, 1.0, g.N_CHORD + 1)
    m, p = eta * g.THICKNESS, g.CAMBER_POSITION
    camber = np.where(
        s < p, m / p**2 * (2 * p * s - s * s), m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * s - s * s)
    )
    mesh = np.zeros((g.N_CHORD + 1, y.size, 3))
    mesh[:, :, 0] = x_le[None, :] + s[:, None] * chord[None, :]
    mesh[:, :, 1] = y[None, :]
    mesh[:, :, 2] = camber[:, None] * chord[None, :]
    return mesh


def analyse(
    eta: float,
    rigid: bool,
    n_span: int,
    spar: float = g.ELASTIC_AXIS,
    unswept_leading_edge: bool = False,
    alpha_deg: float = g.ALPHA_DEG,
    stiffness: tuple[float, float] | None = None,
) -> dict:
    """One aerostructural analysis; `stiffness` (EI, GJ) sets E and G of the same tube."""
    section = np.pi / 4 * (OUTER_RADIUS**4 - (OUTER_RADIUS - WALL) ** 4)
    young, shear = (
        (E, G) if stiffness is None else (stiffness[0] / section, stiffness[1] / (2 * section))
    )
    surface = {
        "name": "wing",
        "symmetry": True,
        "S_ref_type": "projected",
        "fem_model_type": "tube",
        "mesh": half_wing_mesh(eta, n_span, unswept_leading_edge),
        "twist_cp": np.zeros(2),
        "radius_cp": np.full(2, OUTER_RADIUS),
        "thickness_cp": np.full(2, WALL),
        # A rigid wing: the same tube a million times stiffer.
        "E": young * (1e6 if rigid else 1.0),
        "G": shear * (1e6 if rigid else 1.0),
        "yield": 1e9,
        "mrho": 1600.0,
        "fem_origin": spar,
        "wing_weight_ratio": 1.0,
        "struct_weight_relief": False,
        "distributed_fuel_weight": False,
        "exact_failure_constraint": False,
        "CL0": 0.0,
        "CD0": 0.0,
        "k_lam": 0.05,
        "t_over_c_cp": np.array([g.THICKNESS]),
        "c_max_t": 0.3,
        "with_viscous": False,
        "with_wave": False,
    }
    prob = om.Problem(reports=False)
    ivc = om.IndepVarComp()
    for name, value, units in (
        ("v", g.V, "m/s"),
        ("alpha", alpha_deg, "deg"),
        ("Mach_number", 0.0, None),
        ("re", 1e5, "1/m"),
        ("rho", g.RHO, "kg/m**3"),
        ("CT", 0.0, "1/s"),
        ("R", 1.0, "m"),
        ("W0", 1.0, "kg"),
        ("speed_of_sound", 340.0, "m/s"),
        ("load_factor", 1.0, None),
        ("empty_cg", np.zeros(3), "m"),
    ):
        ivc.add_output(name, val=value, units=units)
    prob.model.add_subsystem("prob_vars", ivc, promotes=["*"])
    prob.model.add_subsystem("wing", AerostructGeometry(surface=surface))
    point = AerostructPoint(surfaces=[surface])
    prob.model.add_subsystem(
        "point",
        point,
        promotes_inputs=[
            "v",
            "alpha",
            "Mach_number",
            "re",
            "rho",
            "CT",
            "R",
            "W0",
            "speed_of_sound",
            "empty_cg",
            "load_factor",
        ],
    )
    for source, target in (
        ("local_stiff_transformed", "point.coupled.wing.local_stiff_transformed"),
        ("nodes", "point.coupled.wing.nodes"),
        ("mesh", "point.coupled.wing.mesh"),
        ("radius", "point.wing_perf.radius"),
        ("thickness", "point.wing_perf.thickness"),
        ("nodes", "point.wing_perf.nodes"),
        ("t_over_c", "point.wing_perf.t_over_c"),
        ("cg_location", "point.total_perf.wing_cg_location"),
        ("structural_mass", "point.total_perf.wing_structural_mass"),
    ):
        prob.model.connect(f"wing.{source}", target)
    prob.setup()
    solver = prob.model.point.coupled.nonlinear_solver  # OpenAeroStruct's NLBGS with Aitken
    solver.options["atol"], solver.options["iprint"] = 1e-10, -1
    prob.run_model()
    disp = prob.get_val("point.coupled.wing.disp")  # per node: dx dy dz, rotations about x y z
    return {
        "CL": float(prob.get_val("point.wing_perf.CL")[0]),
        "CDi": float(prob.get_val("point.wing_perf.CDi")[0]),
        "tip_deflection": float(disp[0, 2]),
        "tip_twist": float(disp[0, 4]),  # about +y: nose up positive
        "EI": young * section,
        "GJ": shear * 2 * section,
    }


def main() -> None:
    """The flat and the cambered wing on the validation mesh (full-wing spanwise panels N_SPAN),
    rigid and elastic, and the elastic flat wing on finer spanwise meshes."""
    result = {"version": openaerostruct.__version__}
    for key, eta in (("flat", 0.0), ("cambered", g.ETA)):
        result[key] = {
            "rigid": analyse(eta, True, g.N_SPAN),
            "elastic": analyse(eta, False, g.N_SPAN),
        }
    result["flat_refined"] = {str(n): analyse(0.0, False, n) for n in g.AEROELASTIC_REFINED_SPANS}
    # issue 18's case: unswept leading edge, spar on the (forward-swept) 35 % chord line
    case = g.SWEPT_SPAR_CASE
    result["swept_spar"] = {
        f"{key}_{state}": analyse(
            eta,
            state == "rigid",
            case["n_span"],
            case["spar"],
            True,
            case["alpha_deg"],
            (case["EI"], case["GJ"]),
        )
        for key, eta in (("flat", 0.0), ("cambered", g.ETA))
        for state in ("rigid", "elastic")
    }
    print(json.dumps(result))


if __name__ == "__main__":
    sys.exit(main())

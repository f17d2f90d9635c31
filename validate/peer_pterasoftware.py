"""pterasoftware's unsteady ring-vortex lattice with a free wake on the case-study wing (uniform
20 x 4 mesh, dt = 0.01 s, wake truncated at a given number of rows): the lift history of the
impulsive start and the time per step. Prints one JSON line."""

import argparse
import json
import logging
import sys
import time

import peer_geometry as g
import pterasoftware as ps

DT = 0.01


def airplane(camber: bool) -> ps.geometry.airplane.Airplane:
    foil = (
        ps.geometry.airfoil.Airfoil(name="camber", outline_A_lp=g.camber_outline())
        if camber
        else ps.geometry.airfoil.Airfoil(name="naca0001")
    )
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=foil,
        num_spanwise_panels=g.N_SPAN // 2,
        chord=g.ROOT_CHORD,
        spanwise_spacing="uniform",
        control_surface_symmetry_type="symmetric",
    )
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=foil,
        num_spanwise_panels=None,
        chord=g.ROOT_CHORD * g.TAPER,
        Lp_Wcsp_Lpp=(g.tip_leading_edge_x(), g.SPAN / 2, 0.0),
        control_surface_symmetry_type="symmetric",
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip],
        symmetric=True,
        symmetryNormal_G=(0.0, 1.0, 0.0),
        symmetryPoint_G_Cg=(0.0, 0.0, 0.0),
        num_chordwise_panels=g.N_CHORD,
        chordwise_spacing="uniform",
    )
    return ps.geometry.airplane.Airplane(
        wings=[wing], s_ref=0.5 * g.SPAN * g.ROOT_CHORD * (1 + g.TAPER)
    )


def run(
    camber: bool, steps: int, wake_rows: int, free: bool
) -> tuple[list[float], list[float], float]:
    """Lift and drag coefficient histories and the wall time of the whole run [s]."""
    plane = airplane(camber)
    wing_movement = ps.movements.wing_movement.WingMovement(
        base_wing=plane.wings[0],
        wing_cross_section_movements=[
            ps.movements.wing_cross_section_movement.WingCrossSectionMovement(
                base_wing_cross_section=section
            )
            for section in plane.wings[0].wing_cross_sections
        ],
    )
    movement = ps.movements.movement.Movement(
        airplane_movements=[
            ps.movements.airplane_movement.AirplaneMovement(
                base_airplane=plane, wing_movements=[wing_movement]
            )
        ],
        operating_point_movement=ps.movements.operating_point_movement.OperatingPointMovement(
            base_operating_point=ps.operating_point.OperatingPoint(
                rho=g.RHO, vCg__E=g.V, alpha=g.ALPHA_DEG
            )
        ),
        delta_time=DT,
        num_steps=steps,
        max_wake_rows=wake_rows,
    )
    problem = ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)
    solver = ps.unsteady_ring_vortex_lattice_method.UnsteadyRingVortexLatticeMethodSolver(problem)
    start = time.process_time()
    solver.run(prescribed_wake=not free, calculate_streamlines=False, show_progress=False)
    elapsed = time.process_time() - start
    cl, cd = [], []
    for step in range(steps):
        coefficients = solver._get_steady_problem_at(step).airplanes[0].forceCoefficients_W
        cd.append(float(-coefficients[0]))
        cl.append(float(-coefficients[2]))
    return cl, cd, elapsed


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--wake-rows", type=int, default=40)
    parser.add_argument("--steps", type=int, default=80)
    parser.add_argument("--timing-only", action="store_true")
    args = parser.parse_args()
    logging.disable(logging.WARNING)
    results = {"version": "5.1.0"}
    run(False, 3, args.wake_rows, free=True)  # numba compiles its kernels on the first run
    for camber in () if args.timing_only else (False, True):
        cl, cd, _ = run(camber, args.steps, args.wake_rows, free=True)
        results["cambered" if camber else "flat"] = {"CL": cl, "CDi": cd}
    # time per step with the wake at its full length: difference of two runs
    short = run(True, args.wake_rows, args.wake_rows, free=True)[2]
    long = run(True, 2 * args.wake_rows, args.wake_rows, free=True)[2]
    results["step_ms"] = 1e3 * (long - short) / args.wake_rows
    print(json.dumps(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""AeroSandbox's VortexLatticeMethod on the case-study wing: lift and induced drag, and its time
per solve (geometry, influence matrix and forces included). Prints one JSON line."""

import argparse
import json
import sys
import time

import aerosandbox as asb
import aerosandbox.numpy as anp
import peer_geometry as g


def wing(camber: bool) -> asb.Airplane:
    airfoil = (
        asb.Airfoil("camber", coordinates=g.camber_outline()) if camber else asb.Airfoil("naca0001")
    )
    sections = [
        asb.WingXSec(xyz_le=[0.0, 0.0, 0.0], chord=g.ROOT_CHORD, airfoil=airfoil),
        asb.WingXSec(
            xyz_le=[g.tip_leading_edge_x(), g.SPAN / 2, 0.0],
            chord=g.ROOT_CHORD * g.TAPER,
            airfoil=airfoil,
        ),
    ]
    w = asb.Wing(symmetric=True, xsecs=sections)
    return asb.Airplane(
        wings=[w],
        s_ref=0.5 * g.SPAN * g.ROOT_CHORD * (1 + g.TAPER),
        b_ref=g.SPAN,
        c_ref=0.5 * g.ROOT_CHORD * (1 + g.TAPER),
    )


def spacing(kind: str):
    def stations(start, stop, n):
        return start + (stop - start) * g.half_span_stations(n - 1, kind)

    return stations


def solve(
    camber: bool,
    span_spacing: str,
    core: float = 1e-4,
    n_span: int = g.N_SPAN,
    n_chord: int = g.N_CHORD,
) -> dict:
    analysis = asb.VortexLatticeMethod(
        airplane=wing(camber),
        op_point=asb.OperatingPoint(velocity=g.V, alpha=g.ALPHA_DEG),
        spanwise_resolution=n_span // 2,
        spanwise_spacing_function=spacing(span_spacing),
        chordwise_resolution=n_chord,
        chordwise_spacing_function=anp.linspace,
        vortex_core_radius=core,
        align_trailing_vortices_with_wind=False,
    )
    return analysis.run()  # CD: its near-field Kutta-Joukowski drag (inviscid: induced)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--timing-only", action="store_true")
    timing_only = parser.parse_args().timing_only
    results = {}
    for camber in () if timing_only else (False, True):
        for span_spacing in ("uniform", "cosine"):
            out = solve(camber, span_spacing)
            results[f"{'cambered' if camber else 'flat'}_{span_spacing}"] = {
                "CL": float(out["CL"]),
                "CDi": float(out["CD"]),
            }
    for n_span, n_chord in () if timing_only else g.REFINED_MESHES:
        out = solve(True, "cosine", n_span=n_span, n_chord=n_chord)
        results[f"cambered_cosine_{n_span}x{n_chord}"] = {
            "CL": float(out["CL"]),
            "CDi": float(out["CD"]),
        }
    best = float("inf")
    for _ in range(5):
        start = time.process_time()
        for _ in range(20):
            solve(True, "cosine")
        best = min(best, (time.process_time() - start) / 20)
    results["time_ms"] = 1e3 * best
    results["version"] = asb.__version__
    print(json.dumps(results))


if __name__ == "__main__":
    sys.exit(main())

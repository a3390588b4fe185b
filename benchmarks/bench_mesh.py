"""Benchmark of the mesh-excitation model (not a test): prints times and ratios.

For the paper's pair with the example modifications (tip relief on both gears, lead crowning on the
pinion: contact loss at the relieved tips) and the default model (48 coupled slices, 64 positions,
the finite-element bodies and their computed coupling):

* the one-off finite-element model of each gear (no cache; what a new geometry costs once),
* one full mesh cycle with a warm FE cache (best of 7, interleaved with the same cycle without the
  coupling of the pairs through the bodies, ``foundation_coupling = 0``: the structure of the model
  before issue 9, whose cost was the reference of the 1.2x budget),
* a 20-torque Harris map,
* the straightforward reference implementation of tests/mesh_reference.py (per-point compliance
  calls, plain active set) on the first 8 positions of the same grid, scaled to 64 positions,
* the point-contact cycle (with the compiled Newton kernel when Numba is installed, and then also with the
  NumPy Newton), and the line cycle with the Weber-Banaschek Hertz law,
* the hunting-tooth cycle (147 meshes) with ISO 1328-1 grade-6 errors on both gears against one mesh
  cycle (target: under 20 x; :func:`hunting_cost`),

all in the same process, on one thread (BLAS threads pinned to 1 before NumPy is imported). The FE
results go to a temporary cache directory.

Run: ``python benchmarks/bench_mesh.py`` (``--hunting``: only the hunting-cycle line)
"""

from __future__ import annotations

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from mesh_reference import reference_mesh_cycle  # noqa: E402

from geardyn.config import load_case  # noqa: E402
from geardyn.gear import GearErrors, realise  # noqa: E402
from geardyn.mesh import harris_map, hunting_cycle, mesh_cycle, prepare_slices  # noqa: E402
from geardyn.mesh.body import FE_RADII, body_neighbours  # noqa: E402
from geardyn.tooth import FEMeshSettings, fe_support, tooth_fe  # noqa: E402


def best(fn, n=5):
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return min(ts), out


def fe_cost(pair, n_pairs: int) -> None:
    """The one-off FE model of each gear as the mesh model builds it (no cache), best of 2."""
    for g in pair.gears:
        mesh = FEMeshSettings(neighbours=body_neighbours(g, n_pairs))
        runs = [tooth_fe(g, n_radii=FE_RADII, mesh=mesh, cache=False, **fe_support(g)) for _ in range(2)]
        r = min(runs, key=lambda x: x.seconds["total"])
        parts = ", ".join(f"{k} {v:.2f}" for k, v in r.seconds.items() if k != "total")
        print(f"FE model of the {g.name:6s}    : {r.seconds['total']:8.2f} s one-off ({r.mesh['elements']} elements, "
              f"{r.mesh['dofs']} unknowns, {len(r.offsets) // 2} neighbours each side, {FE_RADII} radii; {parts})")


def interleaved(fns: dict, n: int = 7) -> dict:
    """Best of ``n`` of each function, the runs interleaved (a busy machine slows them alike)."""
    best = {k: float("inf") for k in fns}
    for _ in range(n):
        for k, fn in fns.items():
            t = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t)
    return best


def main() -> None:
    warnings.simplefilter("ignore")
    os.environ["GEARDYN_CACHE"] = tempfile.mkdtemp(prefix="geardyn_bench_")
    case = load_case(ROOT / "examples" / "paper_table1.toml")
    pair, mods = case.pair, case.modifications
    model = replace(case.mesh_model, contact="line")  # the sliced line-contact model
    torque = case.operating.torque
    res = mesh_cycle(pair, mods, torque, model)       # warm-up (imports, the FE models into the cache)
    fe_cost(pair, res.grid.n_pairs)
    uncoupled = replace(model, foundation_coupling=0.0)
    mesh_cycle(pair, mods, torque, uncoupled)
    t = interleaved({"default": lambda: mesh_cycle(pair, mods, torque, model),
                     "uncoupled": lambda: mesh_cycle(pair, mods, torque, uncoupled)})
    t_cycle = t["default"]
    torques = np.linspace(100.0, 2000.0, 20)
    t0 = time.perf_counter()
    for tq in torques:
        mesh_cycle(pair, mods, float(tq), model)
    t_harris = time.perf_counter() - t0
    t0 = time.perf_counter()
    harris_map(pair, mods, torques, model)
    t_harris_shared = time.perf_counter() - t0

    n_ref = 8
    ref_model = replace(model, positions=n_ref)
    t0 = time.perf_counter()
    lte_ref, _ = reference_mesh_cycle(pair, mods, torque, ref_model)
    t_ref = (time.perf_counter() - t0) * model.positions / n_ref
    fast8 = mesh_cycle(pair, mods, torque, ref_model)
    err = float(np.max(np.abs(fast8.lte / lte_ref - 1.0)))

    n_loaded = int((res.loads > 0).sum())
    n_zone = int((res.fraction > 0).sum())
    print(f"pair: paper Table 1, torque {torque:g} N m, slices {model.slices}, positions {model.positions}, "
          f"slice coupling {model.slice_coupling}, body {model.body}, coupling of the pairs computed")
    print(f"contact loss: {n_zone - n_loaded} of {n_zone} slice contacts in the zone carry no load")
    print(f"one mesh cycle, warm cache : {t_cycle * 1e3:8.1f} ms (target <= 200 ms)")
    print(f"  without the pair coupling: {t['uncoupled'] * 1e3:8.1f} ms (the pre-issue-9 structure; default / this = "
          f"{t_cycle / t['uncoupled']:.2f}, budget 1.2)")
    print(f"20 independent mesh cycles : {t_harris:8.2f} s")
    print(f"Harris map, 20 torques     : {t_harris_shared:8.2f} s (torque-independent work shared; "
          f"{t_harris / t_harris_shared:.2f} x faster)")
    print(f"reference implementation   : {t_ref:8.2f} s per cycle (8 positions timed, scaled x{model.positions // n_ref})")
    print(f"speed-up fast / reference  : {t_ref / t_cycle:8.1f} x")
    print(f"max relative LTE difference fast vs reference (8 positions): {err:.2e}")
    plate = replace(model, slice_coupling="plate")
    t0 = time.perf_counter()
    mesh_cycle(pair, mods, torque, plate)       # cold: the tooth plates and the slice kernels are built once
    t_plate_cold = time.perf_counter() - t0
    t_plate, _ = best(lambda: mesh_cycle(pair, mods, torque, plate))
    t_cycle2, _ = best(lambda: mesh_cycle(pair, mods, torque, model))
    print(f"plate-coupled mesh cycle   : {t_plate * 1e3:8.1f} ms warm ({t_plate / t_cycle2:.2f} x the Pasternak cycle "
          f"{t_cycle2 * 1e3:.1f} ms; target <= 1.2 x); first cycle {t_plate_cold:.2f} s (plates and kernels)")
    point = replace(model, contact="point")
    wb = replace(model, hertz="weber_banaschek")
    tp = interleaved({"point": lambda: mesh_cycle(pair, mods, torque, point),
                      "line": lambda: mesh_cycle(pair, mods, torque, model),
                      "wb": lambda: mesh_cycle(pair, mods, torque, wb)}, n=5)
    from geardyn.mesh.point_newton import jit_available

    path = "compiled Newton kernel (geardyn[fast])" if jit_available() else "NumPy Newton (no Numba)"
    print(f"point-contact mesh cycle   : {tp['point'] * 1e3:8.1f} ms ({tp['point'] / tp['line']:.2f} x the line cycle "
          f"{tp['line'] * 1e3:.1f} ms, interleaved; target <= 1.3 x; {path})")
    if jit_available():
        def numpy_point():
            os.environ["GEARDYN_NO_JIT"] = "1"
            try:
                mesh_cycle(pair, mods, torque, point)
            finally:
                del os.environ["GEARDYN_NO_JIT"]
        tn = interleaved({"numpy": numpy_point, "line": lambda: mesh_cycle(pair, mods, torque, model)}, n=5)
        print(f"  with the NumPy Newton    : {tn['numpy'] * 1e3:8.1f} ms ({tn['numpy'] / tn['line']:.2f} x the line cycle, "
              "GEARDYN_NO_JIT=1)")
    print(f"Weber-Banaschek line cycle : {tp['wb'] * 1e3:8.1f} ms ({tp['wb'] / tp['line']:.2f} x the linear Hertz cycle)")
    print(f"auto (the example's choice): {mesh_cycle(pair, mods, torque, case.mesh_model).contact_reason}")
    hunting_cost(case)


def hunting_cost(case) -> None:
    """The hunting-tooth cycle of the paper's pair (lcm(21, 49) = 147 meshes) with grade-6 errors and a runout
    against one mesh cycle, both with their own slice setup (warm FE cache), best of 5, interleaved; and the
    same without the setup (the batched solve over the meshes alone against the cycle's)."""
    pair, mods, torque = case.pair, case.modifications, case.operating.torque
    model = replace(case.mesh_model, contact="line")
    devs = {"pinion": realise(GearErrors(accuracy_grade=6, seed=1, runout=5e-6), pair.pinion, 0),
            "wheel": realise(GearErrors(accuracy_grade=6, seed=1), pair.wheel, 1)}
    mesh_cycle(pair, mods, torque, model)
    setup = prepare_slices(pair, mods, model)
    t = interleaved({"mesh": lambda: mesh_cycle(pair, mods, torque, model),
                     "hunting": lambda: hunting_cycle(pair, mods, devs, torque, model),
                     "mesh_solve": lambda: mesh_cycle(pair, mods, torque, model, setup=setup),
                     "hunting_solve": lambda: hunting_cycle(pair, mods, devs, torque, model, setup=setup)}, n=5)
    h = hunting_cycle(pair, mods, devs, torque, model, setup=setup)
    print(f"hunting cycle, 147 meshes  : {t['hunting']:8.2f} s ({t['hunting'] / t['mesh']:.1f} x one mesh cycle "
          f"{t['mesh'] * 1e3:.1f} ms; target < 20 x); with the setup given: {t['hunting_solve']:.2f} s "
          f"({t['hunting_solve'] / t['mesh_solve']:.1f} x the cycle's solve {t['mesh_solve'] * 1e3:.1f} ms); "
          f"{h.fallback} of {h.lte.size} positions to the exact solver; LTE p-p {np.ptp(h.lte) * 1e6:.2f} um")


if __name__ == "__main__":
    if "--hunting" in sys.argv:
        warnings.simplefilter("ignore")
        os.environ["GEARDYN_CACHE"] = tempfile.mkdtemp(prefix="geardyn_bench_")
        hunting_cost(load_case(ROOT / "examples" / "paper_table1.toml"))
    else:
        main()

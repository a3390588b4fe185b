"""Newton solution of the coupled point-contact positions (geardyn.mesh.point_newton) against the
fixed point it replaces, and its exact tangent against central differences."""

from __future__ import annotations

import warnings

import numpy as np

import geardyn.mesh.point as point_module
from geardyn.gear.modifications import Modification
from geardyn.mesh import EllipseTruncationWarning, MeshModel, point_contact_cycle

SMALL = MeshModel(slices=24, positions=16)
MODS = {"pinion": Modification(tip_relief=35e-6, tip_relief_length=2.5e-3, lead_crowning=20e-6),
        "wheel": Modification(tip_relief=35e-6, tip_relief_length=2.5e-3)}


def _cycle(pair, torque, mods=MODS, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EllipseTruncationWarning)
        return point_contact_cycle(pair, mods, torque, SMALL, return_details=True, **kw)


def test_newton_matches_the_coupled_fixed_point(pair, monkeypatch):
    """Same equations, two solvers: the Newton positions against the Anderson fixed point (converged
    to 1e-10 W in the slice loads), ellipse, switched and line pairs mixed (helical pair, tip
    relief + crowning, light and heavy load)."""
    for torque in (300.0, 2000.0):
        r_n, d_n = _cycle(pair, torque)
        with monkeypatch.context() as m:
            m.setattr(point_module, "solve_point_position", lambda prob, start=None: None)
            r_f, d_f = _cycle(pair, torque)
        assert (d_n.mode == 1).any() and d_n.switched.any()
        assert np.array_equal(d_n.mode, d_f.mode) and np.array_equal(d_n.switched, d_f.switched)
        assert np.allclose(r_n.lte, r_f.lte, rtol=1e-9, atol=0)
        assert np.max(np.abs(r_n.loads - r_f.loads)) < 1e-9 * r_n.total_load
        assert np.allclose(r_n.loads.sum(axis=(1, 2)), r_n.total_load, rtol=1e-12)
        # the fixed point's tangent is a central difference of two fixed points (h = 1e-4 W)
        assert np.allclose(r_n.tangent_stiffness, r_f.tangent_stiffness, rtol=1e-3)


def test_newton_tangent_is_the_derivative_of_the_lte(pair):
    """dW/d delta from the Jacobian (implicit function theorem) against the central difference of
    the LTE in the load, eps = 1e-5, at the positions where no pair changes branch or contact set
    between the three loads: within 1e-6 (the difference's own error: truncation ~eps^2, round-off
    ~1e-11 W / (eps W))."""
    eps = 1e-5
    r0, d0 = _cycle(pair, 500.0)
    rp, dp = _cycle(pair, 500.0 * (1 + eps))
    rm, dm = _cycle(pair, 500.0 * (1 - eps))
    same = np.all((dp.mode == dm.mode) & (dp.mode == d0.mode), axis=1)
    same &= np.all(((rp.loads > 0) == (r0.loads > 0)) & ((rm.loads > 0) == (r0.loads > 0)), axis=(1, 2))
    mixed = same & (d0.mode == 1).any(axis=1) & ((d0.mode > 0).sum(axis=1) > 1)
    assert mixed.sum() >= 6
    fd = 2 * eps * r0.total_load / (rp.lte - rm.lte)
    assert np.allclose(r0.tangent_stiffness[same], fd[same], rtol=1e-6)


def test_newton_with_scaled_compliance_and_hertz_only(spur):
    """compliance_scale enters the position matrix as scale (M - C_h) + C_h: with 0 (Hertz only) a
    crowned spur pair in single contact follows W = K (delta - e0)^1.5, whose secant/tangent
    stiffness ratio is 2/3 (the secant taken from e0, the smallest separation)."""
    mods = {"pinion": Modification(lead_crowning=20e-6)}
    r, d = _cycle(spur, 50.0, mods=mods, compliance_scale=0.0)
    single = ((r.load_share > 0).sum(axis=1) == 1) & (d.mode == 1).any(axis=1)
    assert single.sum() >= 3
    assert np.allclose(r.mesh_stiffness[single] / r.tangent_stiffness[single], 2 / 3, rtol=1e-9)


def test_harris_map_shares_the_torque_independent_pair_laws(pair):
    """The torques of a Harris map reuse one setup and its point-pair laws (nominal points, fit
    limits, line-law offsets; geardyn.mesh.point_setup.cycle_laws), in any order of the torques:
    the same numbers as independent cycles."""
    from dataclasses import replace

    from geardyn.mesh import harris_map, prepare_slices

    model = replace(SMALL, contact="point")
    torques = np.array([2000.0, 200.0, 800.0, 2000.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EllipseTruncationWarning)
        hm = harris_map(pair, MODS, torques, model)
        setup = prepare_slices(pair, MODS, model)
        for k, t in enumerate(torques):
            r = point_contact_cycle(pair, MODS, float(t), model, setup=replace(setup))
            assert hm.lte_pp[k] == np.ptp(r.lte) and hm.stiffness_mean[k] == r.mesh_stiffness.mean()


def test_kept_laws_and_problems_give_the_cold_results(pair):
    """Repeated cycles with fresh setups of the same pair and modifications reuse the kept pair laws
    and position problems (geardyn.mesh.point_setup.cycle_laws, recognised by the shared compliance
    arrays and equal gaps): bit-identical to a cycle with the memories cleared; a setup with other
    gaps (same modifications) is not mistaken for them."""
    from dataclasses import replace

    import geardyn.mesh.point_setup as setup_module
    from geardyn.mesh import prepare_slices

    def cold(setup, torque):
        setup_module._LAWS.clear()
        return point_contact_cycle(pair, MODS, torque, SMALL, setup=setup, warn=False)

    for torque in (300.0, 2000.0):
        ref = cold(prepare_slices(pair, MODS, SMALL), torque)
        for _ in range(2):
            r = point_contact_cycle(pair, MODS, torque, SMALL, setup=prepare_slices(pair, MODS, SMALL), warn=False)
            assert np.array_equal(r.lte, ref.lte) and np.array_equal(r.loads, ref.loads)
            assert np.array_equal(r.tangent_stiffness, ref.tangent_stiffness)
    s = prepare_slices(pair, MODS, SMALL)
    shifted = replace(s, gaps=s.gaps + 2e-6 * (s.grid.face / s.grid.face.max())[None, None, :] ** 2)
    r = point_contact_cycle(pair, MODS, 1000.0, SMALL, setup=shifted, warn=False)
    ref = cold(shifted, 1000.0)
    assert np.array_equal(r.lte, ref.lte) and np.array_equal(r.loads, ref.loads)
    assert not np.allclose(r.lte, point_contact_cycle(pair, MODS, 1000.0, SMALL, setup=s, warn=False).lte, rtol=1e-6)


def test_without_numba_the_numpy_newton_runs(pair, monkeypatch):
    """Numba is optional (extra ``fast``): with it made unimportable, ``import geardyn`` and a point
    cycle work, the compiled kernel is reported unavailable and the cycle gives exactly the numbers of
    the NumPy Newton (GEARDYN_NO_JIT=1 in this process)."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    code = ("import sys, warnings; sys.modules['numba'] = None; import numpy as np; "
            "from conftest import paper_spec; from geardyn.gear import pair_geometry; "
            "from geardyn.mesh import MeshModel, point_contact_cycle; from geardyn.mesh.point_newton import jit_available; "
            "from test_point_newton import MODS, SMALL; warnings.simplefilter('ignore'); "
            "r = point_contact_cycle(pair_geometry(paper_spec()), MODS, 1000.0, SMALL); "
            "import json; print(json.dumps([jit_available(), r.lte.tolist()]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).parent).stdout
    available, lte = json.loads(out)
    monkeypatch.setenv("GEARDYN_NO_JIT", "1")
    r = _cycle(pair, 1000.0)[0]
    assert available is False and np.array_equal(np.array(lte), r.lte)

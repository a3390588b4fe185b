"""The compiled Newton of the point-contact positions (geardyn.mesh.point_kernel, Numba) against the
NumPy Newton it replaces (geardyn.mesh.point_newton.solve_point_position_numpy): the same equations
and steps, so every position's approach, tangent and slice loads agree to rounding, and the same
branches, contact sets and step counts."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest

import geardyn.mesh.point as point_module
import geardyn.mesh.point_newton as newton_module
from geardyn.gear.modifications import Modification
from geardyn.mesh import EllipseTruncationWarning, MeshModel, point_contact_cycle

pytest.importorskip("numba")

SMALL = MeshModel(slices=24, positions=16)
MODS = {"pinion": Modification(tip_relief=35e-6, tip_relief_length=2.5e-3, lead_crowning=20e-6),
        "wheel": Modification(tip_relief=35e-6, tip_relief_length=2.5e-3)}


def _compare(monkeypatch, run):
    """Run a cycle with every position solved by both Newtons (the NumPy result recorded); the
    largest differences and the branches seen."""
    seen = {"n": 0, "lte": 0.0, "tan": 0.0, "load": 0.0, "branches": set()}

    def both(prob, start=None):
        ref = newton_module.solve_point_position_numpy(prob, start)
        new = newton_module.solve_point_position(prob, start)
        assert (ref is None) == (new is None)
        if ref is None:
            return None
        seen["n"] += 1
        seen["lte"] = max(seen["lte"], abs(new.delta - ref.delta) / abs(ref.delta))
        seen["tan"] = max(seen["tan"], abs(new.tangent - ref.tangent) / abs(ref.tangent))
        seen["load"] = max(seen["load"], float(np.abs(new.loads - ref.loads).max()) / prob.W)
        assert new.iterations == ref.iterations and new.beyond == ref.beyond
        assert new.w_pairs.keys() == ref.w_pairs.keys()
        assert max(abs(new.w_pairs[j] - ref.w_pairs[j]) for j in ref.w_pairs) <= 1e-12 * prob.W
        assert np.array_equal(new.loads > 0, ref.loads > 0)
        for j, pp in prob.point.items():
            seen["branches"].add("beyond" if ref.beyond[j] else ("ellipse" if ref.w_pairs[j] > 0 else "zero"))
        return ref

    assert newton_module.jit_available()
    with monkeypatch.context() as m:
        m.setattr(point_module, "solve_point_position", both)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", EllipseTruncationWarning)
            run()
    assert seen["n"] > 0
    assert seen["lte"] <= 1e-12 and seen["tan"] <= 1e-12 and seen["load"] <= 1e-12, seen
    return seen


@pytest.mark.parametrize("torque", [300.0, 1000.0, 4000.0])
def test_kernel_equals_numpy_newton_on_the_example(example_file, monkeypatch, torque):
    """The example file (paper pair, tip relief + 20 um crowning, its own slices and positions)."""
    from geardyn.config import load_case

    case = load_case(example_file)
    model = replace(case.mesh_model, contact="point")
    seen = _compare(monkeypatch, lambda: point_contact_cycle(case.pair, case.modifications, torque, model))
    assert "ellipse" in seen["branches"] or "beyond" in seen["branches"]


@pytest.mark.parametrize("torque,scale", [(50.0, 0.0), (1000.0, 1.0)])
def test_kernel_equals_numpy_newton_crowned_spur(spur, monkeypatch, torque, scale):
    """Crowned spur pair, Hertz only (compliance_scale 0) and the full compliance."""
    mods = {"pinion": Modification(lead_crowning=20e-6)}
    seen = _compare(monkeypatch, lambda: point_contact_cycle(spur, mods, torque, SMALL, compliance_scale=scale))
    assert "ellipse" in seen["branches"]


@pytest.mark.parametrize("torque", [300.0, 2000.0])
def test_kernel_equals_numpy_newton_beyond_and_zero_pairs(pair, monkeypatch, torque):
    """Helical pair with pairs beyond their fit limit and unloaded (ZERO) point pairs."""
    seen = _compare(monkeypatch, lambda: point_contact_cycle(pair, MODS, torque, SMALL))
    assert {"beyond", "zero"} <= seen["branches"]


def test_no_jit_switch_runs_the_numpy_newton(pair, monkeypatch):
    """GEARDYN_NO_JIT=1 (read at each call) gives the NumPy Newton's numbers exactly."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EllipseTruncationWarning)
        fast = point_contact_cycle(pair, MODS, 1000.0, SMALL)
        monkeypatch.setenv("GEARDYN_NO_JIT", "1")
        assert not newton_module.jit_available()
        slow = point_contact_cycle(pair, MODS, 1000.0, SMALL)
        monkeypatch.setattr(point_module, "solve_point_position", newton_module.solve_point_position_numpy)
        ref = point_contact_cycle(pair, MODS, 1000.0, SMALL)
    assert np.array_equal(slow.lte, ref.lte) and np.array_equal(slow.loads, ref.loads)
    assert np.allclose(fast.lte, ref.lte, rtol=1e-12, atol=0)
    assert np.allclose(fast.tangent_stiffness, ref.tangent_stiffness, rtol=1e-12, atol=0)

"""The hunting-tooth cycle with manufacturing errors (geardyn.mesh.hunting, .error_gaps, .batched)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from geardyn.gear import GearErrors, realise
from geardyn.mesh import (MeshModel, error_mesh_cycle, hunting_cycle, hunting_meshes, line_cycle, mesh_cycle,
                          order_kind, prepare_slices, solve_batch)
from geardyn.mesh.load_distribution import solve_load_distribution
from geardyn.paper import paper_modifications


MODEL = MeshModel(slices=16, positions=16, contact="line")


@pytest.fixture(scope="module")
def setup(pair):
    return prepare_slices(pair, {}, MODEL)


def test_pure_runout_is_a_first_order_sinusoid(pair, setup):
    """Unmodified pair, eccentric pinion: the unloaded TE is -e cos(theta1 + phi) exactly (every flank moves
    by the same amount along the line of action), the loaded TE follows it, and its spectrum has the
    eccentricity's amplitude at pinion order 1 and nothing between the mesh orders elsewhere."""
    e, phi = 4e-6, math.radians(30.0)
    devs = {"pinion": realise(GearErrors(runout=e, runout_phase=phi), pair.pinion)}
    h = hunting_cycle(pair, {}, devs, 1000.0, MODEL, setup=setup)
    theta = h.pinion_angle
    assert np.max(np.abs(h.curve("nlte") + e * np.cos(theta + phi))) < 1e-16
    plain = mesh_cycle(pair, {}, 1000.0, MODEL, setup=setup)
    lte0 = np.tile(plain.lte, h.n_meshes)
    assert np.max(np.abs(h.curve("lte") - lte0 + e * np.cos(theta + phi))) < 1e-15
    o, a = h.orders()
    assert a[np.isclose(o, 1.0)][0] == pytest.approx(e, rel=1e-9)
    mesh_orders = np.isclose(o / pair.pinion.teeth, np.round(o / pair.pinion.teeth)) & (o >= pair.pinion.teeth - 1e-9)
    others = ~mesh_orders & ~np.isclose(o, 1.0)
    assert a[others].max() < 1e-9 * e


def test_wheel_runout_appears_at_the_wheel_order(pair, setup):
    e = 3e-6
    devs = {"wheel": realise(GearErrors(runout=e), pair.wheel, 1)}
    h = hunting_cycle(pair, {}, devs, 1000.0, MODEL, setup=setup)
    theta2 = h.pinion_angle * pair.pinion.base_radius / pair.wheel.base_radius
    assert np.max(np.abs(h.curve("nlte") - e * np.cos(theta2))) < 1e-16
    o, a = h.orders()
    assert a[np.isclose(o, 21 / 49)][0] == pytest.approx(e, rel=1e-9)
    assert order_kind(float(o[np.argmax(a)]), 21, 49) == "wheel shaft 1"


def test_single_pitch_deviation_gives_a_step_at_its_tooth(spur):
    """Spur pair: teeth k .. k+4 of the pinion lie d behind their places (f_pt = +d at k, -d at k+5). The
    unloaded TE is d cos(alpha_t) exactly while only those teeth are in contact, i.e. for pinion roll
    R = m p_bt + mu (modulo a pinion turn, z1 p_bt) between the exit of tooth k-1, (k - 1 + eps_alpha) p_bt,
    and the entry of tooth k+5, (k + 5) p_bt, and 0 elsewhere: once in each of the 7 pinion turns."""
    k, d = 6, 5e-6
    f = np.zeros(21)
    f[k], f[k + 5] = d, -d
    model = dataclasses.replace(MODEL, positions=32)
    devs = {"pinion": realise(GearErrors(single_pitch_deviations=f), spur.pinion)}
    h = hunting_cycle(spur, {}, devs, 1000.0, model)
    p = spur.transverse_base_pitch
    R = np.mod(h.pinion_angle * spur.pinion.base_radius, 21 * p)
    lo, hi = (k - 1 + spur.eps_alpha) * p, (k + 5) * p
    near = (np.abs(R - lo) < 1e-9) | (np.abs(R - hi) < 1e-9)
    step = np.where((R > lo) & (R < hi), d * math.cos(spur.pinion.transverse_pressure_angle), 0.0)
    nlte = h.curve("nlte")
    assert np.max(np.abs(nlte - step)[~near]) < 1e-16
    assert (step > 0).sum() == (nlte > 0).sum() > 7 * 20              # resolved, seven times


def test_zero_errors_repeat_the_mesh_cycle(pair):
    """With errors set to zero every mesh of the hunting period is the mesh cycle (to round-off)."""
    mods = paper_modifications(lead_crowning=0.0)
    s = prepare_slices(pair, mods, MODEL)
    plain = line_cycle(pair, mods, 1000.0, MODEL, setup=s)
    zero = {"pinion": realise(GearErrors(), pair.pinion), "wheel": realise(GearErrors(), pair.wheel, 1)}
    h = hunting_cycle(pair, mods, zero, 1000.0, MODEL, setup=s)
    assert h.n_meshes == hunting_meshes(pair) == 147
    for name in ("lte", "nlte", "tangent_stiffness"):
        ref = getattr(plain, name)
        assert np.max(np.abs(getattr(h, name) - ref[None])) <= 1e-12 * np.max(np.abs(ref))
    assert np.max(np.abs(h.loads - plain.loads[None])) <= 1e-10 * plain.loads.max()
    o, a = h.orders()
    z1 = pair.pinion.teeth
    h1 = np.abs(np.fft.rfft(plain.lte))[1] * 2 / plain.lte.size
    assert a[np.isclose(o, z1)][0] == pytest.approx(h1, rel=1e-9)
    assert a[~np.isclose(o / z1, np.round(o / z1))].max() < 1e-10 * h1


def test_hunting_matches_line_cycles_with_the_gaps_of_each_mesh(pair):
    """Grade-6 errors, modified flanks (contact loss at the relieved tips): each mesh of the batched solve is
    the line cycle of its own gaps (the exact active-set LCP)."""
    mods = paper_modifications(lead_crowning=0.0)
    s = prepare_slices(pair, mods, MODEL)
    devs = {"pinion": realise(GearErrors(accuracy_grade=6, seed=4, runout=3e-6), pair.pinion),
            "wheel": realise(GearErrors(accuracy_grade=6, seed=4), pair.wheel, 1)}
    h = hunting_cycle(pair, mods, devs, 800.0, MODEL, setup=s, slope=2e-6 / pair.face_width)
    for m in (0, 1, 50, 146):
        r = line_cycle(pair, mods, 800.0, MODEL, setup=dataclasses.replace(s, gaps=h.gaps[m]))
        assert np.max(np.abs(r.lte - h.lte[m])) <= 1e-12 * np.max(np.abs(r.lte))
        assert np.max(np.abs(r.loads - h.loads[m])) <= 1e-9 * r.loads.max()
        assert np.max(np.abs(r.tangent_stiffness - h.tangent_stiffness[m])) <= 1e-9 * r.tangent_stiffness.max()
    one = error_mesh_cycle(pair, mods, devs, 800.0, MODEL, slope=2e-6 / pair.face_width, mesh=50, setup=s)
    assert np.max(np.abs(one.lte - h.lte[50])) <= 1e-12 * np.max(np.abs(one.lte))
    assert np.array_equal(h.mesh(50).loads, h.loads[50])


def test_batched_path_equals_the_per_mesh_path_over_the_period(pair):
    """Grade-7 errors with a runout and a misalignment on modified flanks: at every position the meshes end in
    different contact sets, with contact loss; the batched solve (shared base inverse, predicted warm starts)
    equals the exact warm-started LCP of each mesh on its own (:func:`line_cycle` with its gaps) in every mesh
    of the period, to 1e-12."""
    mods = paper_modifications()
    s = prepare_slices(pair, mods, MODEL)
    devs = {"pinion": realise(GearErrors(accuracy_grade=7, seed=11, runout=4e-6), pair.pinion),
            "wheel": realise(GearErrors(accuracy_grade=7, seed=11), pair.wheel, 1)}
    h = hunting_cycle(pair, mods, devs, 600.0, MODEL, setup=s, slope=-3e-6 / pair.face_width)
    zone = h.fraction > 0
    loaded = h.loads > 0
    assert (zone[None] & ~loaded).sum(axis=(2, 3)).min() > 0                 # contact loss in every mesh position
    n_sets = [len({m.tobytes() for m in loaded[:, i]}) for i in range(loaded.shape[1])]
    assert min(n_sets) > 10                                                 # the meshes' contact sets differ
    for m in range(h.n_meshes):
        r = line_cycle(pair, mods, 600.0, MODEL, setup=dataclasses.replace(s, gaps=h.gaps[m]))
        assert np.max(np.abs(r.lte - h.lte[m])) <= 1e-12 * np.max(np.abs(r.lte))
        assert np.max(np.abs(r.loads - h.loads[m])) <= 1e-12 * r.loads.max()
        assert np.array_equal(r.loads > 0, loaded[m])
        assert np.max(np.abs(r.tangent_stiffness - h.tangent_stiffness[m])) <= 1e-12 * r.tangent_stiffness.max()


def test_batch_solver_against_the_exact_solver():
    """Random SPD problems with random gaps: every row's KKT point is the active-set solver's, also when the
    block pivoting is cut short (rows handed to the exact solver)."""
    rng = np.random.default_rng(2)
    n, M = 30, 40
    B = rng.normal(size=(n, n))
    C = (B @ B.T + n * np.eye(n)) * 1e-10
    E = rng.uniform(0.0, 2e-6, size=(M, n))
    for rounds in (30, 1):
        sol = solve_batch(C, E, 5e3, np.ones((M, n), bool), max_rounds=rounds)
        for m in range(M):
            ref = solve_load_distribution(C, E[m], 5e3)
            assert np.max(np.abs(sol.loads[m] - ref.loads)) <= 1e-9 * 5e3
            assert sol.approach[m] == pytest.approx(ref.approach, rel=1e-12)
            act = ref.loads > 0
            kt = np.linalg.solve(C[np.ix_(act, act)], np.ones(act.sum())).sum()
            assert sol.tangent[m] == pytest.approx(kt, rel=1e-10)
    assert solve_batch(C, E, 5e3, np.ones((M, n), bool), max_rounds=1).fallback > 0


def test_contact_point_is_refused(pair):
    from geardyn.errors import GeardynInputError

    with pytest.raises(GeardynInputError, match="mesh_model.contact = 'point': must be 'line' or 'auto'"):
        hunting_cycle(pair, {}, {}, 1000.0, dataclasses.replace(MODEL, contact="point"))


def test_measured_topography_of_one_tooth(spur):
    """A measured flank of pinion tooth 3 with 2 um removed everywhere: the unloaded TE is 2 um exactly where
    tooth 3 is alone in contact (the single-contact zone, once in each of the 7 pinion turns), 0 elsewhere."""
    from geardyn.gear import Topography, ToothTopography

    p = spur.pinion
    t = Topography(np.array([p.start_active_roll - 1e-3, p.end_active_roll + 1e-3]), np.array([-0.03, 0.03]),
                   np.full((2, 2), 2e-6))
    devs = {"pinion": realise(GearErrors(topography=(ToothTopography(3, t),)), p)}
    h = hunting_cycle(spur, {}, devs, 1000.0, MODEL)
    nlte = h.nlte                                                         # (M, n_pos)
    in_contact = np.isfinite(h.gaps).any(axis=3)                          # (M, n_pos, n_pairs)
    alone3 = (in_contact.sum(axis=2) == 1) & ((h.pinion_tooth[:, None, :] == 3) & in_contact).any(axis=2)
    assert alone3.sum() > 0 and len({int(m) // 21 for m in np.nonzero(alone3)[0]}) == 7
    assert np.max(np.abs(nlte[alone3] - 2e-6)) < 1e-18
    assert np.max(np.abs(nlte[~alone3])) < 1e-18


def test_error_gaps_equal_the_tooth_deviations_point_by_point(pair, setup):
    """The gaps of :func:`error_gaps` (per-tooth coefficients times shape functions, one matrix product per grid
    pair) equal the deviations evaluated point by point with ``ToothDeviations.flank`` and ``pitch_offset``
    and the runouts, for grade-5 errors on both gears, a runout and a measured (non-uniform) topography."""
    from geardyn.gear import Topography, ToothTopography
    from geardyn.mesh import error_gaps
    from geardyn.mesh.error_gaps import tooth_pairs

    w = pair.wheel
    rr = np.array([w.start_active_roll - 1e-3, w.end_active_roll + 1e-3])
    topo = Topography(rr, np.array([-0.03, 0.03]), np.array([[0.0, 1e-6], [3e-6, -2e-6]]))
    devs = {"pinion": realise(GearErrors(accuracy_grade=5, seed=3, runout=4e-6, runout_phase=0.3), pair.pinion, 0),
            "wheel": realise(GearErrors(accuracy_grade=5, seed=4, topography=(ToothTopography(5, topo),)), w, 1)}
    meshes = np.array([0, 3, 5, 6, 40, 146])
    g = error_gaps(pair, setup.grid, setup.zone, devs, 2e-5, meshes)
    grid, s1 = setup.grid, setup.zone.roll
    tp, tw = tooth_pairs(pair, meshes, grid.n_pairs)
    rb1, rb2 = pair.pinion.base_radius, pair.wheel.base_radius
    ref = np.zeros_like(g)
    for a, m in enumerate(meshes):
        th1 = (m * grid.base_pitch + grid.mesh_position) / rb1
        for j in range(grid.n_pairs):
            p, q = devs["pinion"], devs["wheel"]
            ref[a, :, j, :] = (p.flank(tp[a, j], s1[:, j, :], grid.face) + p.pitch_offset(tp[a, j])
                               - p.runout_offset(th1)[:, None]
                               + q.flank(tw[a, j], pair.line_of_action_length - s1[:, j, :], grid.face)
                               - q.pitch_offset(tw[a, j]) + q.runout_offset(th1 * rb1 / rb2)[:, None]
                               + 2e-5 * grid.face)
    assert (tw == 5).any()
    assert np.max(np.abs(g - ref)) < 1e-18

r"""Point-contact (Hertz ellipse) load distribution over the mesh cycle of a crowned pair.

Last stage of the point-contact model of ``docs/point_contact.md`` (section 3): lead crowning (or
a topography with curvature across the face) turns the line contact of two involute helicoids into
a point contact that spreads into an ellipse under load (paper §3.1). The data flow is

1. :mod:`geardyn.contact.flank_curvature`: curvature of both flanks and of their separation at the
   contact point (:func:`contact_point_curvature`, the paper's A, B);
2. :mod:`geardyn.contact.hertz.depth`: the Hertz law of that ellipse with the approach measured relative to
   the points at the line model's reference depth ``kappa b`` (:class:`DepthCorrectedLaw`: the
   deformation below it is the tooth compliance);
3. this module, the **point-contact mesh cycle** (:func:`point_contact_cycle`): per tooth pair the
   nominal contact point is the smallest separation along the contact line; the depth-corrected
   Hertz law is in series with the tooth/foundation compliance of the slice model; the pairs share
   the load with a common approach; a pair whose ellipse no longer fits between the face ends /
   tip / start of active profile continues with the line (slice) model from the state reached at
   the fit limit (continuous pair law, :class:`EllipseTruncationWarning`). The result is a
   :class:`geardyn.mesh.cycle.MeshResult` with ``contact_model = "point"`` (diagnostics:
   :class:`PointContactDetails`).

The ``(xi, eta)`` frame of the contact point is that of :mod:`geardyn.contact.flank_curvature`. All
values SI; loads and approaches of the mesh model are in the transverse convention of
``docs/conventions.md`` (Hertz itself acts along the normal: ``F_n = W / cos(beta_b)``,
``delta_t = delta_n / cos(beta_b)``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..contact import HertzValidityWarning
from ..errors import GeardynInputError
from ..gear import Modification, PairGeometry
from .line import PositionCoupling, WarmStart, setup_systems, solve_position
from .model import MeshModel, MeshResult
from .point_coupled import coupled_common_approach, coupled_slice_loads, coupled_tangent
from .point_newton import NewtonPosition, PositionProblem, solve_point_position
from .point_pairs import LinePair, PointPair, point_pair, solve_common_approach
from .point_setup import NominalPoints, PointSetting, PositionLaws, cycle_laws, nominal_points, point_setting
from .slices import SliceSetup, prepare_slices, total_load

__all__ = ["EllipseTruncationWarning", "PointContactDetails", "ellipse_fit_limits", "point_contact_cycle"]

MODE_NONE, MODE_POINT, MODE_LINE = 0, 1, 2


class EllipseTruncationWarning(HertzValidityWarning):
    """The contact ellipse of some tooth pair would run over the face end, tip or start of active
    profile: beyond that load those pairs follow the line (slice) model."""


@dataclass(frozen=True)
class PointContactDetails:
    """Per position and tooth pair diagnostics of a point-contact mesh cycle.

    Attributes (arrays of shape (n_pos, n_pairs))
    ----------
    mode : ndarray of int
        0 no contact line, 1 point (ellipse) model, 2 line (slice) model.
    switched : ndarray of bool
        Point-contact pairs loaded beyond the fit limit of their ellipse (they follow the line law
        from the point law's approach at the limit; ``mode`` is then 2).
    face, roll : ndarray
        Nominal contact point: face position z [m] and pinion roll s1 [m] (nan without one).
    a, b : ndarray
        Semi-axes of the ellipse at the pair's load [m] (nan for line/no contact, 0 unloaded).
    half_extent : ndarray
        Half-extent of the ellipse along the contact line [m].
    available : ndarray
        Distance from the contact point to the nearer end of the contact line [m].
    A, B : ndarray
        Curvature coefficients of the separation [1/m] (nan if not a point contact).
    depth_factor : ndarray
        Approach at the reference depth / Hertz half-space approach, ``r`` of
        :func:`ellipse_depth_factor` (nan if not a point contact; 1 with
        ``reference_depth = "half_space"``).
    """

    mode: NDArray[np.int64]
    switched: NDArray[np.bool_]
    face: NDArray[np.float64]
    roll: NDArray[np.float64]
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    half_extent: NDArray[np.float64]
    available: NDArray[np.float64]
    A: NDArray[np.float64]
    B: NDArray[np.float64]
    depth_factor: NDArray[np.float64]

    @property
    def point_share(self) -> float:
        """Share of the loaded pair-positions computed with the ellipse model [-]."""
        loaded = self.mode > 0
        return float((self.mode == MODE_POINT).sum() / max(int(loaded.sum()), 1))

    def to_dict(self) -> dict[str, Any]:
        def plain(x: NDArray[Any]) -> Any:
            return np.where(np.isfinite(x), x, np.nan).tolist() if x.dtype.kind == "f" else x.tolist()
        return {"mode": plain(self.mode), "switched": plain(self.switched), "face_m": plain(self.face),
                "roll_m": plain(self.roll), "a_m": plain(self.a), "b_m": plain(self.b),
                "half_extent_m": plain(self.half_extent), "available_m": plain(self.available),
                "A_per_m": plain(self.A), "B_per_m": plain(self.B), "depth_factor": plain(self.depth_factor),
                "point_share": self.point_share}


@dataclass
class _CycleState:
    """Per-position results filled by the cycle."""

    lte: NDArray[np.float64]
    nlte: NDArray[np.float64]
    k_tan: NDArray[np.float64]
    loads: NDArray[np.float64]
    iters: NDArray[np.int64]
    mode: NDArray[np.int64]
    switched: NDArray[np.bool_]
    det: dict[str, NDArray[np.float64]]
    worst: tuple[float, float, float] | None = None
    warm: WarmStart | None = None          # warm start of the line-only positions

    @classmethod
    def empty(cls, n_pos: int, n_pairs: int, n_s: int) -> _CycleState:
        shape2 = (n_pos, n_pairs)
        return cls(lte=np.empty(n_pos), nlte=np.empty(n_pos), k_tan=np.empty(n_pos),
                   loads=np.zeros((n_pos, n_pairs, n_s)), iters=np.zeros(n_pos, dtype=np.int64),
                   mode=np.zeros(shape2, dtype=np.int64), switched=np.zeros(shape2, dtype=bool),
                   det={k: np.full(shape2, np.nan) for k in ("face", "roll", "a", "b", "ext", "avail", "A", "B", "r")})


def point_contact_cycle(pair: PairGeometry, mods: dict[str, Modification] | None = None, torque: float = 1000.0,
                        model: MeshModel | None = None, *, compliance_scale: float = 1.0, return_details: bool = False,
                        warn: bool = True, reference_depth: str = "line", setup: SliceSetup | None = None) -> Any:
    """TVMS and LTE over one mesh cycle with the Hertz point-contact (ellipse) model.

    Parameters
    ----------
    pair : PairGeometry
    mods : dict, optional
        ``{"pinion": Modification, "wheel": Modification}``.
    torque : float
        Pinion torque T1 [N m], > 0.
    model : MeshModel, optional
        Resolution and options (``contact`` is ignored here: this is the point model).
    compliance_scale : float
        Factor on the tooth/foundation compliance (1: physical; 0: Hertz only, a verification
        limit). The line-model pairs keep their Hertz line term unscaled.
    return_details : bool
        Also return :class:`PointContactDetails`.
    warn : bool
        Emit :class:`EllipseTruncationWarning` when some pairs switch to the line model.
    reference_depth : {"line", "half_space"}
        ``"line"`` (default): the Hertz approach is measured relative to the points at depth
        ``kappa b`` (:class:`~geardyn.contact.DepthCorrectedLaw`, ``kappa`` of
        :func:`~geardyn.contact.line_reference_depth_ratio`), consistent with the line model's Hertz
        compliance; ``"half_space"``: the classical Hertz approach (for comparison; it double counts
        the deformation below the contact that the tooth compliance already represents,
        ``docs/point_contact.md``).
    setup : SliceSetup, optional
        Torque-independent data of the same pair, modifications and model
        (:func:`geardyn.mesh.slices.prepare_slices`), to reuse across torques.

    Returns
    -------
    MeshResult, or (MeshResult, PointContactDetails)
        ``contact_model = "point"``; ``loads`` per slice (the ellipse pressure integrated over
        each slice), ``iterations`` = Newton steps of each position (the exact tangent from the
        same Jacobian; :mod:`geardyn.mesh.point_newton`).

    Raises
    ------
    GeardynInputError
        As :func:`geardyn.mesh.mesh_cycle`; ``compliance_scale`` negative or not finite.
    """
    model = model or MeshModel()
    model.check()
    if not (math.isfinite(compliance_scale) and compliance_scale >= 0.0):
        raise GeardynInputError("compliance_scale", compliance_scale, ">= 0")
    if reference_depth not in ("line", "half_space"):
        raise GeardynInputError("reference_depth", reference_depth, "'line' or 'half_space'")
    if model.hertz != "linear":
        raise GeardynInputError("mesh_model.hertz", model.hertz, "'linear' with the point-contact model",
                                "its depth law is calibrated to the linear Hertz term (docs/hertz.md)")
    mods = {k: v for k, v in (mods or {}).items() if v is not None}
    W = total_load(pair, torque)
    s = setup if setup is not None else prepare_slices(pair, mods, model)
    st = point_setting(pair, s, W, compliance_scale, reference_depth)
    pts, laws = cycle_laws(st, mods)
    n_pos, n_pairs, n_s = s.grid.pinion_roll.shape
    state = _CycleState.empty(n_pos, n_pairs, n_s)
    for i in range(n_pos):
        point, line = _position_pairs(i, st, pts, laws[i], state)
        _solve_and_record(i, point, line, st, state, laws[i])
    if warn:
        _warn_cycle(st, state)
    res = MeshResult(pair=pair, grid=s.grid, fraction=s.zone.fraction, torque=float(torque), total_load=W,
                     lte=state.lte, nlte=state.nlte, mesh_stiffness=W / (state.lte - state.nlte),
                     tangent_stiffness=state.k_tan, loads=state.loads, gaps=s.gaps, contact_model="point",
                     iterations=state.iters, model=model)
    if not return_details:
        return res
    d = state.det
    details = PointContactDetails(mode=state.mode, switched=state.switched, face=d["face"], roll=d["roll"], a=d["a"],
                                  b=d["b"], half_extent=d["ext"], available=d["avail"], A=d["A"], B=d["B"],
                                  depth_factor=d["r"])
    return res, details


def ellipse_fit_limits(pair: PairGeometry, mods: dict[str, Modification] | None, model: MeshModel,
                       setup: SliceSetup | None = None) -> NDArray[np.float64]:
    """The largest load [N] of each tooth pair at each position whose contact ellipse still fits
    between the face ends, the tip and the start of active profile (load independent; the
    ``w_max`` of section 3 of ``docs/point_contact.md``).

    Returns an (n_pos, n_pairs) array: ``nan`` where the pair has no contact line, 0 where its
    separation is not a point contact or its point lies on an edge of the active flank.
    """
    mods = {k: v for k, v in (mods or {}).items() if v is not None}
    s = setup if setup is not None else prepare_slices(pair, mods, model)
    st = point_setting(pair, s, 1.0, 1.0, "line")
    pts = nominal_points(st, mods)
    out = np.full(s.grid.pinion_roll.shape[:2], np.nan)
    dz, z = s.grid.slice_width, s.grid.face
    for c_i, (i, j, idx, zc, s1c) in enumerate(pts.slots):
        pp = point_pair(pair, pts.laws, c_i, s1c, zc, float(pts.e0[c_i]), idx, z, dz, s.zone.fraction[i, j, idx],
                        None, st.cb)
        out[i, j] = 0.0 if pp is None else pp.w_max
    return out


def _position_pairs(i: int, st: PointSetting, pts: NominalPoints, laws: PositionLaws, state: _CycleState
                    ) -> tuple[dict[int, PointPair], dict[int, LinePair]]:
    """The pair laws of position ``i`` at the load ``W`` (a point pair whose fit limit can be
    reached continues with its line law); diagnostics into ``state``."""
    det = state.det
    for c_i in pts.by_pos.get(i, ()):
        _, j, _, zc, s1c = pts.slots[c_i]
        det["face"][i, j], det["roll"][i, j] = zc, s1c
        pp = laws.point.get(j)
        if pp is None:
            state.mode[i, j] = MODE_LINE
            continue
        state.mode[i, j] = MODE_POINT
        det["A"][i, j], det["B"][i, j] = pts.laws["A"][c_i], pts.laws["B"][c_i]
        det["r"][i, j] = pts.laws["r"][c_i]
        det["ext"][i, j], det["avail"][i, j] = 0.0, pp.available
        if pp.w_max < st.W:      # the fit limit can be reached: continue with the line law
            if pp.cont is None:
                pp.continue_with_line(laws.cont[j])
        else:
            pp.cont, pp.delta_sw = None, math.inf
    return laws.point, laws.line


def _solve_and_record(i: int, point: dict[int, PointPair], line: dict[int, LinePair], st: PointSetting,
                      state: _CycleState, laws: PositionLaws | None = None) -> None:
    """Common approach of position ``i`` and the loads, tangent stiffness and diagnostics it gives."""
    s = st.slices
    cross = None if s.cross is None else PositionCoupling(s.cross.scaled(st.compliance_scale), i)
    if not point:
        # line model only: the exact coupled LCP of the line model
        jj, kk = np.nonzero(s.zone.mask[i])
        sol = solve_position({j: lp.C for j, lp in line.items()}, jj, kk, s.gaps[i], cross, st.W, state.warm)
        state.warm = sol.warm
        state.loads[i, jj, kk] = sol.loads
        delta, n_eval, kt = sol.approach, sol.iterations, sol.tangent
    else:
        nw = solve_point_position(_problem(i, point, st, laws), _previous_loads(i, point, line, state, st.W, True))
        if nw is not None:
            state.loads[i][s.zone.mask[i]] = nw.loads
            _record_newton(i, point, nw, state, float(s.grid.pinion_angle[i]))
            delta, n_eval, kt = nw.delta, nw.iterations, nw.tangent
        else:
            delta, n_eval, kt = _fixed_point(i, point, line, st, state, cross)
    state.iters[i] = n_eval
    state.lte[i] = delta
    e_all = s.gaps[i][s.zone.mask[i]]
    state.nlte[i] = min([float(e_all.min())] + [pp.e0 for pp in point.values()])
    state.k_tan[i] = kt


def _problem(i: int, point: dict[int, PointPair], st: PointSetting, laws: PositionLaws | None = None) -> PositionProblem:
    """Position ``i`` as the Newton problem of :mod:`geardyn.mesh.point_newton` (its torque-independent
    arrays kept with the position's laws ``laws`` when given, for the next torque or cycle)."""
    hit = laws.memo.get("problem") if laws is not None else None
    if hit is not None:
        M, e, c_h, rows = hit
        return PositionProblem(M=M, e=e, c_h=c_h, rows=rows, point=point, W=st.W, memo=laws.memo)
    s = st.slices
    sy = setup_systems(s)
    jj, kk = sy.pair[i], sy.slice[i]
    c_h = st.c_h_unit / (s.grid.slice_width * s.zone.fraction[i, jj, kk])
    M = sy.matrix[i]
    if st.compliance_scale != 1.0:
        M = st.compliance_scale * M
        M[np.diag_indices_from(M)] += (1.0 - st.compliance_scale) * c_h
    cuts = np.flatnonzero(np.diff(jj)) + 1
    starts = np.concatenate([[0], cuts])
    stops = np.concatenate([cuts, [jj.size]])
    rows = {int(jj[a]): slice(int(a), int(b)) for a, b in zip(starts, stops)}
    e = s.gaps[i, jj, kk]
    if laws is not None:
        laws.memo["problem"] = (M, e, c_h, rows)
    return PositionProblem(M=M, e=e, c_h=c_h, rows=rows, point=point, W=st.W,
                           memo=None if laws is None else laws.memo)


def _record_newton(i: int, point: dict[int, PointPair], nw: NewtonPosition, state: _CycleState,
                   angle: float) -> None:
    """Slice loads, switched pairs and ellipse sizes of a Newton solution."""
    det = state.det
    for j, pp in point.items():
        wj = nw.w_pairs[j]
        if nw.beyond[j]:
            state.mode[i, j], state.switched[i, j] = MODE_LINE, True
            a1 = pp.ext1 * wj ** (1.0 / 3.0)
            w = state.worst
            if w is None or a1 / pp.available > w[0] / max(w[1], 1e-300):
                state.worst = (a1, pp.available, angle)
        elif wj > 0:
            a, b = (v * wj ** (1.0 / 3.0) for v in pp.ab1)
            det["a"][i, j], det["b"][i, j] = a, b
            det["ext"][i, j] = pp.ext1 * wj ** (1.0 / 3.0)
        else:
            det["a"][i, j] = det["b"][i, j] = det["ext"][i, j] = 0.0


def _fixed_point(i: int, point: dict[int, PointPair], line: dict[int, LinePair], st: PointSetting,
                 state: _CycleState, cross: PositionCoupling | None) -> tuple[float, int, float]:
    """The fixed point of :func:`coupled_common_approach` (or the uncoupled common approach):
    the fallback where the Newton solution finds no consistent state."""
    s = st.slices
    guess = (state.lte[i - 1], state.k_tan[i - 1]) if i > 0 else None
    coupled = cross is not None and len(point) + len(line) > 1
    if coupled:
        start = _previous_loads(i, point, line, state, st.W)
        delta, n_eval, w_pairs, pts, lns = coupled_common_approach(point, line, cross, st.W, guess, start)
    else:
        (delta, n_eval, w_pairs), pts, lns = solve_common_approach(point, line, st.W, guess), point, line
    _mark_switched(i, pts, delta, w_pairs, state, float(s.grid.pinion_angle[i]))
    k_pairs = _record_pairs(i, pts, lns, delta, w_pairs, state)
    if coupled:
        kt = coupled_tangent(point, line, cross, st.W, delta, sum(k_pairs.values()),
                             start=coupled_slice_loads(pts, lns, delta, w_pairs))
    else:
        kt = sum(k_pairs.values())
    return delta, n_eval, kt


def _previous_loads(i: int, point: dict[int, Any], line: dict[int, LinePair], state: _CycleState,
                    W: float, extrapolate: bool = False) -> NDArray[np.float64] | None:
    """The slice loads of the previous position on this position's slices (pair by pair in the
    order of the pair numbers), scaled to ``W``: the start of the coupled fixed point;
    ``extrapolate``: linearly extrapolated from the two previous positions (negative loads cut)."""
    if i == 0:
        return None
    idx = {**{j: pp.idx for j, pp in point.items()}, **{j: lp.idx for j, lp in line.items()}}
    x = np.concatenate([state.loads[i - 1, j, idx[j]] for j in sorted(idx)])
    if extrapolate and i >= 2:
        x = np.maximum(2.0 * x - np.concatenate([state.loads[i - 2, j, idx[j]] for j in sorted(idx)]), 0.0)
    total = float(x.sum())
    return x * (W / total) if total > 0 else None


def _mark_switched(i: int, point: dict[int, PointPair], delta: float, w_pairs: dict[int, float],
                   state: _CycleState, angle: float) -> None:
    """Point pairs loaded beyond their fit limit follow the line law: mode and the worst case."""
    for j, pp in point.items():
        if pp.beyond(delta):
            state.mode[i, j], state.switched[i, j] = MODE_LINE, True
            a1 = pp.ext1 * w_pairs[j] ** (1.0 / 3.0)
            w = state.worst
            if w is None or a1 / pp.available > w[0] / max(w[1], 1e-300):
                state.worst = (a1, pp.available, angle)


def _record_pairs(i: int, point: dict[int, Any], line: dict[int, LinePair], delta: float,
                  w_pairs: dict[int, float], state: _CycleState) -> dict[int, float]:
    """Slice loads and ellipse sizes of every pair at the common approach; returns each pair's own
    tangent stiffness [N/m]."""
    det = state.det
    kt: dict[int, float] = {}
    for j, pp in point.items():
        wj = w_pairs[j]
        if pp.beyond(delta):
            f = pp.cont.loads(delta - pp.shift)  # type: ignore[union-attr]
            state.loads[i, j, pp.idx] = f
            kt[j] = pp.cont.tangent(f)  # type: ignore[union-attr]
            continue
        state.loads[i, j, pp.idx] = pp.shape(wj) * wj if wj > 0 else 0.0
        kt[j] = 0.0
        if wj > 0:
            kt[j] = pp.tangent(wj)
            a, b = (v * wj ** (1.0 / 3.0) for v in pp.ab1)
            det["a"][i, j], det["b"][i, j] = a, b
            det["ext"][i, j] = pp.ext1 * wj ** (1.0 / 3.0)
        else:
            det["a"][i, j] = det["b"][i, j] = det["ext"][i, j] = 0.0
    for j, lp in line.items():
        f = lp.loads(delta)
        state.loads[i, j, lp.idx] = f
        kt[j] = lp.tangent(f)
    return kt


def _warn_cycle(st: PointSetting, state: _CycleState) -> None:
    if state.worst is not None:
        worst = state.worst
        n_sw = int(state.switched.sum())
        warnings.warn(EllipseTruncationWarning(
            f"point contact: at {n_sw} of {int((state.mode > 0).sum())} pair-positions the contact ellipse reached "
            f"the face end / tip / start of active profile (worst: untruncated half-extent {worst[0] * 1e3:.4g} mm "
            f"along the contact line vs {worst[1] * 1e3:.4g} mm available, pinion angle "
            f"{math.degrees(worst[2]):.4f} deg); Hertz point contact does not hold beyond that: those pairs follow "
            "the line (slice) model from the fit limit on (docs/point_contact.md)"), stacklevel=3)

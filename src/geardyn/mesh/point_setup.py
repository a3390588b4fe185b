"""Torque-independent data of the point-contact mesh cycle (``docs/point_contact.md``, section 3):
the nominal contact point of every pair-position with its Hertz law (:func:`nominal_points`) and the
pair laws of every position (:func:`position_laws`), kept per setup (:func:`cycle_laws`) so that the
torques of a Harris map share them."""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..contact import line_contact_stiffness, line_reference_depth_ratio, point_contact_laws
from ..gear import Modification, PairGeometry, flank_deviation
from .point_pairs import LinePair, PointPair, parabola_vertex, point_pair
from .slices import SliceSetup

__all__ = ["NominalPoints", "PointSetting", "PositionLaws", "cycle_laws", "nominal_points", "point_setting",
           "position_laws"]


@dataclass(frozen=True)
class PointSetting:
    """Load-independent constants of one point-contact cycle."""

    pair: PairGeometry
    slices: SliceSetup
    W: float
    compliance_scale: float
    cb: float
    c_h_unit: float
    kappa: float
    materials: tuple[float, float, float, float]


@dataclass(frozen=True)
class NominalPoints:
    """Nominal contact point of every pair-position in contact (pass 1), with its Hertz law.

    ``slots[c] = (i, j, idx, z_c, s1_c)``: position, pair, its slices in contact, face position and
    pinion roll of the point; ``e0[c]`` the separation there; ``laws`` the curvature and Hertz law of
    all points at once (None without any); ``by_pos[i]`` the slots of position ``i``.
    """

    slots: list[tuple[int, int, NDArray[np.intp], float, float]]
    e0: NDArray[np.float64]
    laws: dict[str, NDArray[np.float64]] | None
    by_pos: dict[int, list[int]]


def point_setting(pair: PairGeometry, s: SliceSetup, W: float, compliance_scale: float,
             reference_depth: str) -> PointSetting:
    cb = math.cos(pair.base_helix_angle)
    m1, m2 = pair.pinion.spec.material, pair.wheel.spec.material
    mat = (m1.youngs_modulus, m1.poisson_ratio, m2.youngs_modulus, m2.poisson_ratio)
    c_h_unit = 1.0 / (line_contact_stiffness(1.0, *mat) * cb)
    kappa = line_reference_depth_ratio(*mat) if reference_depth == "line" else math.inf
    return PointSetting(pair=pair, slices=s, W=W, compliance_scale=compliance_scale, cb=cb,
                    c_h_unit=c_h_unit, kappa=kappa, materials=mat)


def nominal_points(st: PointSetting, mods: dict[str, Modification]) -> NominalPoints:
    """Pass 1: the nominal contact point of every pair-position (smallest separation along the
    contact line, refined by a parabola through three slices), then curvature and Hertz law of all
    of them at once (vectorised over the pair-positions)."""
    pair, s = st.pair, st.slices
    z = s.grid.face
    n_pos, n_pairs, _ = s.grid.pinion_roll.shape
    slots: list[tuple[int, int, NDArray[np.intp], float, float]] = []
    e_slice = []
    for i in range(n_pos):
        for j in range(n_pairs):
            idx = np.flatnonzero(s.zone.mask[i, j])
            if idx.size == 0:
                continue
            e = s.gaps[i, j, idx]
            k = int(np.argmin(e))
            zc, _ = parabola_vertex(z[idx], e, k)
            s1c = float(np.interp(zc, z[idx], s.zone.roll[i, j, idx])) if idx.size > 1 else float(s.zone.roll[i, j, idx[0]])
            slots.append((i, j, idx, zc, s1c))
            e_slice.append(float(e[k]))
    by_pos: dict[int, list[int]] = {}
    for c_i, sl in enumerate(slots):
        by_pos.setdefault(sl[0], []).append(c_i)
    s1v = np.array([t[4] for t in slots])
    zcv = np.array([t[3] for t in slots])
    # separation at the refined point (exact; never above the smallest slice gap: near a relief
    # kink the parabola through three slices is not the gap)
    e0v = np.minimum(np.array(e_slice),
                     (flank_deviation(mods.get("pinion"), pair.pinion, s1v, zcv)
                      + flank_deviation(mods.get("wheel"), pair.wheel, pair.line_of_action_length - s1v, zcv)) / st.cb)
    laws = point_contact_laws(pair, mods, s.grid.sigma, s1v, zcv, st.materials, st.kappa) if slots else None
    return NominalPoints(slots=slots, e0=e0v, laws=laws, by_pos=by_pos)


@dataclass(frozen=True)
class PositionLaws:
    """Torque-independent pair laws of one position: ``point`` (with ``cont[j]``, the line law of
    the same slices, continued beyond ``w_max``) and ``line``; ``memo`` keeps what the cycle derives
    from them once (the position's Newton problem arrays, :mod:`geardyn.mesh.point`)."""

    point: dict[int, PointPair]
    line: dict[int, LinePair]
    cont: dict[int, LinePair]
    memo: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)


_LAWS: dict[int, tuple[Any, Any, tuple, NDArray[np.float64], NominalPoints, list[PositionLaws]]] = {}
_LAWS_MEMORY = 4


def cycle_laws(st: PointSetting, mods: dict[str, Modification]) -> tuple[NominalPoints, list[PositionLaws]]:
    """Nominal points and pair laws of every position (torque independent): kept for the last
    :data:`_LAWS_MEMORY` compliance parts (the arrays :func:`geardyn.mesh.slices.prepare_slices`
    shares between the setups of one pair and model), recognised by those arrays (same objects), the
    modifications, the compliance scale, the reference depth and equal gaps; so the torques of a
    Harris map and repeated cycles of one pair and modifications share them."""
    s = st.slices
    try:
        key = (st.compliance_scale, st.kappa, tuple(sorted(mods.items())))
        hash(key)
    except TypeError:
        key = None
    hit = _LAWS.get(id(s.C_pair)) if key is not None else None
    if (hit is not None and hit[0]() is s.C_pair and hit[1]() is s.zone.fraction and hit[2] == key
            and np.array_equal(hit[3], s.gaps)):
        return hit[4], hit[5]
    pts = nominal_points(st, mods)
    laws = [position_laws(i, st, pts) for i in range(s.grid.pinion_roll.shape[0])]
    if key is not None:
        _LAWS.pop(id(s.C_pair), None)
        _LAWS[id(s.C_pair)] = (weakref.ref(s.C_pair), weakref.ref(s.zone.fraction), key, s.gaps.copy(), pts, laws)
        while len(_LAWS) > _LAWS_MEMORY:
            _LAWS.pop(next(iter(_LAWS)))
    return pts, laws


def position_laws(i: int, st: PointSetting, pts: NominalPoints) -> PositionLaws:
    """The pair laws of position ``i``: a :class:`PointPair` where the separation is a point
    contact that fits, else a :class:`LinePair`."""
    s = st.slices
    dz, z = s.grid.slice_width, s.grid.face
    point: dict[int, PointPair] = {}
    line: dict[int, LinePair] = {}
    cont: dict[int, LinePair] = {}
    for c_i in pts.by_pos.get(i, ()):
        _, j, idx, zc, s1c = pts.slots[c_i]
        e = s.gaps[i, j, idx]
        frac = s.zone.fraction[i, j, idx]
        a, b = int(idx[0]), int(idx[-1]) + 1
        C = s.C_pair[i, j][a:b, a:b] if b - a == idx.size else s.C_pair[i, j][np.ix_(idx, idx)]
        c_h = st.c_h_unit / (dz * frac)
        dg = np.diag_indices(idx.size)
        ct = C * st.compliance_scale            # (C - diag(c_h)) * scale
        ct[dg] -= c_h * st.compliance_scale
        C_line = ct.copy()
        C_line[dg] += c_h
        pp = point_pair(st.pair, pts.laws, c_i, s1c, zc, float(pts.e0[c_i]), idx, z, dz, frac, ct, st.cb)
        if pp is None:
            line[j] = LinePair(idx=idx, e=e, C=C_line)
        else:
            point[j], cont[j] = pp, LinePair(idx=idx, e=e, C=C_line)
    return PositionLaws(point=point, line=line, cont=cont)

"""The hunting-tooth cycle: the loaded tooth contact over every tooth pair combination.

With manufacturing errors each tooth pair meshes differently, and the mesh excitation repeats only
after ``N_h = lcm(z1, z2)`` meshes (:func:`~geardyn.mesh.error_gaps.hunting_meshes`; 147 for the
paper's 21/49 pair, 7 pinion turns). :func:`hunting_cycle` solves the exact load distribution at
every position of every mesh of that period. The torque- and error-independent work is done once:
the contact grid, the zone and the compliance matrices (:func:`geardyn.mesh.prepare_slices`), and at
each position the compliance matrix of its points, the same in every mesh; only the gaps change
(:func:`~geardyn.mesh.error_gaps.error_gaps`), and all meshes of a position are solved together,
sharing the inverse of the position's compliance (:meth:`geardyn.mesh.systems.PositionSystems.inverse`)
and its Schur complement on the points out of contact in every mesh
(:func:`geardyn.mesh.batched.solve_batch`), each mesh warm-started from the contact set that its loads
and approach, extrapolated from its two previous positions, give at the position (:func:`_predicted_sets`).
With the load-dependent Hertz law every mesh is a line cycle of its own
(:func:`geardyn.mesh.line_cycle` with the gaps of the mesh).

:func:`error_mesh_cycle` is one mesh cycle with the errors of one mesh of the period (``cycle =
"mesh"``). The transmission error and the mesh stiffness over the hunting period are functions of the
pinion angle ``theta1 = (m p_bt + mu) / r_b1``; :meth:`HuntingResult.orders` gives the one-sided
amplitude spectrum of the loaded TE in orders of the pinion speed (``docs/errors_and_misalignment.md``).
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..contact import ContactGrid
from ..errors import GeardynInputError
from ..gear import Modification, PairGeometry, ToothDeviations
from .batched import solve_batch
from .error_gaps import error_gaps, hunting_meshes, tooth_pairs
from .line import line_cycle, setup_systems
from .model import ARCSEC_PER_RAD, MeshModel, MeshResult
from .slices import SliceSetup, prepare_slices, total_load

__all__ = ["HuntingResult", "error_mesh_cycle", "hunting_cycle", "order_kind", "require_line_model"]


def require_line_model(model: MeshModel, why: str = "manufacturing errors or misalignment") -> MeshModel:
    """The line model for errors (slice gaps): ``contact = "point"`` is refused, ``auto`` becomes ``line``."""
    if model.contact == "point":
        raise GeardynInputError("mesh_model.contact", "point", "'line' or 'auto'", f"{why} are gaps of the slices "
                                "of the line model")
    return dataclasses.replace(model, contact="line")


@dataclass(frozen=True, eq=False)
class HuntingResult:
    """The mesh excitation over the hunting period (SI; transverse line of action).

    Attributes
    ----------
    pair : PairGeometry
    grid : ContactGrid
        The contact grid of one mesh (positions over one base pitch).
    fraction : ndarray (n_pos, n_pairs, n_slices)
        Share of each slice inside the contact zone.
    torque, total_load : float
        T1 [N m], ``W = T1 / r_b1`` [N].
    meshes : ndarray of int (M,)
        The meshes solved (``0 .. N_h - 1`` for the whole period).
    lte, nlte, mesh_stiffness, tangent_stiffness : ndarray (M, n_pos)
        Loaded and unloaded TE [m], secant ``W / (LTE - NLTE)`` and tangent stiffness [N/m].
    loads : ndarray (M, n_pos, n_pairs, n_slices)
        Slice loads [N].
    gaps : ndarray (M, n_pos, n_pairs, n_slices)
        Initial separations [m] (inf out of contact).
    pinion_tooth, wheel_tooth : ndarray of int (M, n_pairs)
        The teeth of the grid's pair ``j`` in each mesh.
    model : MeshModel
    iterations : ndarray (M, n_pos)
        Block solves (or active-set iterations) per position.
    fallback : int
        Mesh positions handed to the exact active-set solver (:mod:`geardyn.mesh.batched`).
    misalignment_slope : float
        The misalignment gap per unit face position used [m/m].
    """

    pair: PairGeometry
    grid: ContactGrid
    fraction: NDArray[np.float64]
    torque: float
    total_load: float
    meshes: NDArray[np.intp]
    lte: NDArray[np.float64]
    nlte: NDArray[np.float64]
    mesh_stiffness: NDArray[np.float64]
    tangent_stiffness: NDArray[np.float64]
    loads: NDArray[np.float64]
    gaps: NDArray[np.float64]
    pinion_tooth: NDArray[np.intp]
    wheel_tooth: NDArray[np.intp]
    model: MeshModel = field(default_factory=MeshModel)
    iterations: NDArray[np.int64] | None = None
    fallback: int = 0
    misalignment_slope: float = 0.0

    @property
    def n_meshes(self) -> int:
        return int(self.meshes.size)

    @property
    def pinion_angle(self) -> NDArray[np.float64]:
        """Pinion rotation from the start of the hunting cycle (M * n_pos,) [rad]."""
        g = self.grid
        return ((self.meshes[:, None] * g.base_pitch + g.mesh_position[None, :]) / self.pair.pinion.base_radius).ravel()

    def curve(self, name: str) -> NDArray[np.float64]:
        """``lte``, ``nlte``, ``mesh_stiffness`` or ``tangent_stiffness`` over the period, (M * n_pos,)."""
        return np.asarray(getattr(self, name)).ravel()

    @property
    def pair_loads(self) -> NDArray[np.float64]:
        """Load of each tooth pair (M * n_pos, n_pairs) [N]."""
        return self.loads.sum(axis=3).reshape(-1, self.loads.shape[2])

    def mesh(self, k: int = 0) -> MeshResult:
        """The :class:`MeshResult` of the ``k``-th mesh solved."""
        W = self.total_load
        it = np.zeros(self.lte.shape[1], np.int64) if self.iterations is None else self.iterations[k]
        return MeshResult(pair=self.pair, grid=self.grid, fraction=self.fraction, torque=self.torque, total_load=W,
                          lte=self.lte[k], nlte=self.nlte[k], mesh_stiffness=self.mesh_stiffness[k],
                          tangent_stiffness=self.tangent_stiffness[k], loads=self.loads[k], gaps=self.gaps[k],
                          contact_model="line", iterations=it, model=self.model,
                          contact_reason="manufacturing errors: the line model (errors are slice gaps)")

    def orders(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(order, amplitude)``: the one-sided amplitude [m] of the loaded TE at the harmonics
        ``h = 1 .. N/2 - 1`` of the hunting period (``N = M n_pos`` samples), in orders of the pinion speed
        ``h z1 / M`` (resolution ``z1 / M``; mesh orders at multiples of ``z1``)."""
        te = self.curve("lte")
        n = te.size
        amp = np.abs(np.fft.rfft(te))[1:(n + 1) // 2] * 2.0 / n
        h = np.arange(1, amp.size + 1)
        return h * self.pair.pinion.teeth / self.n_meshes, amp

    def summary(self, lines: int = 12) -> dict[str, Any]:
        """Scalars of the period and its largest spectral lines (the ``hunting`` block of ``mesh.json``)."""
        lte, k = self.curve("lte"), self.curve("mesh_stiffness")
        rb = self.pair.pinion.base_radius
        o, a = self.orders()
        z1, z2 = self.pair.pinion.teeth, self.pair.wheel.teeth
        top = np.argsort(a)[::-1][:lines]
        at = {}
        for name, step in (("mesh", z1), ("pinion_shaft", 1), ("wheel_shaft", z1 / z2)):
            for j in (1, 2, 3):
                idx = int(round(j * step * self.n_meshes / z1)) - 1
                at[f"{name}_order{j}_um"] = float(a[idx] * 1e6) if 0 <= idx < a.size else None
        return {"meshes": self.n_meshes, "pinion_revolutions": self.n_meshes / z1, "wheel_revolutions": self.n_meshes / z2,
                "positions_per_mesh": int(self.lte.shape[1]), "order_resolution": z1 / self.n_meshes,
                "lte_pp_um": float(np.ptp(lte) * 1e6), "lte_mean_um": float(lte.mean() * 1e6),
                "lte_pp_arcsec": float(np.ptp(lte) / rb * ARCSEC_PER_RAD),
                "nlte_pp_um": float(np.ptp(self.curve("nlte")) * 1e6),
                "mesh_stiffness_mean_N_per_um": float(k.mean() * 1e-6),
                "mesh_stiffness_pp_N_per_um": float(np.ptp(k) * 1e-6),
                "max_line_load_N_per_mm": float((self.loads / (self.grid.slice_width
                                                               * np.where(self.fraction > 0, self.fraction, 1.0))
                                                 ).max() * 1e-3),
                "amplitudes": at, "fallback_positions": int(self.fallback),
                "largest_orders": [{"order": float(o[i]), "amplitude_um": float(a[i] * 1e6),
                                    "kind": order_kind(float(o[i]), z1, z2)} for i in top]}

    def to_dict(self) -> dict[str, Any]:
        """Summary plus the curves over the period (JSON-ready, um, N/um, deg)."""
        d = self.summary()
        d.update({"pinion_angle_deg": np.degrees(self.pinion_angle).tolist(),
                  "lte_um": (self.curve("lte") * 1e6).tolist(), "nlte_um": (self.curve("nlte") * 1e6).tolist(),
                  "mesh_stiffness_N_per_um": (self.curve("mesh_stiffness") * 1e-6).tolist()})
        return d


def order_kind(order: float, z1: int, z2: int, tol: float = 1e-6) -> str:
    """What a spectral line at ``order`` (pinion orders) is: ``mesh k``, ``pinion shaft j``, ``wheel shaft
    j`` or a sideband ``mesh k +- x`` (``x`` in pinion orders).

    >>> order_kind(42.0, 21, 49), order_kind(2.0, 21, 49), order_kind(21.0 + 3 / 7, 21, 49)
    ('mesh 2', 'pinion shaft 2', 'mesh 1 + 0.428571')
    """
    k = int(round(order / z1))
    off = order - k * z1
    if abs(off) < tol:
        return f"mesh {k}"
    if k == 0:
        j = order
        if abs(j - round(j)) < tol:
            return f"pinion shaft {int(round(j))}"
        jw = order * z2 / z1
        if abs(jw - round(jw)) < tol:
            return f"wheel shaft {int(round(jw))}"
        return f"order {order:g}"
    return f"mesh {k} {'+' if off > 0 else '-'} {abs(off):g}"


def _hunting_gaps(pair: PairGeometry, s: SliceSetup, deviations: dict[str, ToothDeviations | None], slope: float,
                  meshes: NDArray[np.intp]) -> NDArray[np.float64]:
    out = error_gaps(pair, s.grid, s.zone, deviations, slope, meshes)
    out += s.gaps[None]
    return out


def error_mesh_cycle(pair: PairGeometry, mods: dict[str, Modification], deviations: dict[str, ToothDeviations | None],
                     torque: float, model: MeshModel, *, slope: float = 0.0, mesh: int = 0,
                     setup: SliceSetup | None = None) -> MeshResult:
    """One mesh cycle (line model) with the errors of mesh ``mesh`` of the hunting period and the
    misalignment gap ``slope`` per unit face position [m/m]."""
    model = require_line_model(model)
    s = setup if setup is not None else prepare_slices(pair, mods, model)
    gaps = _hunting_gaps(pair, s, deviations, slope, np.array([mesh]))[0]
    res = line_cycle(pair, mods, torque, model, setup=dataclasses.replace(s, gaps=gaps))
    return dataclasses.replace(res, contact_reason="manufacturing errors or misalignment: the line model (they are "
                                                   "slice gaps)")


def hunting_cycle(pair: PairGeometry, mods: dict[str, Modification], deviations: dict[str, ToothDeviations | None],
                  torque: float, model: MeshModel, *, slope: float = 0.0, setup: SliceSetup | None = None,
                  meshes: NDArray[np.intp] | None = None) -> HuntingResult:
    """The loaded tooth contact over the hunting period (module docstring).

    Parameters
    ----------
    pair, mods, torque, model
        As :func:`geardyn.mesh.mesh_cycle` (line model; ``contact = "point"`` is refused).
    deviations : dict
        ``{"pinion": ToothDeviations, "wheel": ToothDeviations}`` (:func:`geardyn.gear.realise`).
    slope : float
        Misalignment gap per unit face position [m/m].
    setup : SliceSetup, optional
        The torque-independent data of the same pair, modifications and model.
    meshes : array of int, optional
        The meshes to solve (default: the whole period, ``0 .. lcm(z1, z2) - 1``).
    """
    model = require_line_model(model, "the hunting cycle's errors")
    W = total_load(pair, torque)
    s = setup if setup is not None else prepare_slices(pair, mods, model)
    meshes = np.arange(hunting_meshes(pair)) if meshes is None else np.asarray(meshes, dtype=np.intp)
    gaps = _hunting_gaps(pair, s, deviations, slope, meshes)
    if s.hertz is not None:
        out = _per_mesh(pair, mods, torque, model, s, gaps)
    else:
        out = _batched(s, gaps, W)
    lte, nlte, k_t, loads, it, fallback = out
    tp, tw = tooth_pairs(pair, meshes, s.grid.n_pairs)
    n_single = int(((loads > 0).sum(axis=(2, 3)) == 1).sum())
    if n_single:
        warnings.warn(f"hunting cycle: at {n_single} mesh positions the whole load sits on one slice; the line model "
                      "does not resolve such a point contact (use more slices)", UserWarning, stacklevel=2)
    return HuntingResult(pair=pair, grid=s.grid, fraction=s.zone.fraction, torque=float(torque), total_load=W,
                         meshes=meshes, lte=lte, nlte=nlte, mesh_stiffness=W / (lte - nlte), tangent_stiffness=k_t,
                         loads=loads, gaps=gaps, pinion_tooth=tp, wheel_tooth=tw, model=model, iterations=it,
                         fallback=fallback, misalignment_slope=float(slope))


def _batched(s: SliceSetup, gaps: NDArray[np.float64], W: float) -> tuple:
    """All meshes position by position (:func:`geardyn.mesh.batched.solve_batch`), each position warm-started
    from the contact sets predicted from the two previous ones (:func:`_predicted_sets`)."""
    M = gaps.shape[0]
    n_pos, n_pairs, n_s = s.grid.pinion_roll.shape
    lte, nlte, k_t = np.empty((M, n_pos)), np.empty((M, n_pos)), np.empty((M, n_pos))
    loads = np.zeros((M, n_pos, n_pairs, n_s))
    it = np.zeros((M, n_pos), np.int64)
    fallback = 0
    sy = setup_systems(s)
    flat_loads = loads.reshape(M, n_pos, n_pairs * n_s)              # views: a point by its flat index
    flat_gaps = gaps.reshape(M, n_pos, n_pairs * n_s)
    for i in range(n_pos):
        flat, C = sy.flat[i], sy.matrix[i]
        E = flat_gaps[:, i, flat]
        cand = (_predicted_sets(flat_loads[:, max(i - 2, 0):i], lte[:, max(i - 2, 0):i], flat, C, E) if i
                else np.ones((M, flat.size), bool))
        sol = solve_batch(C, E, W, cand, inverse=sy.inverse(i))
        flat_loads[:, i, flat] = sol.loads
        lte[:, i], nlte[:, i], k_t[:, i], it[:, i] = sol.approach, E.min(axis=1), sol.tangent, sol.rounds
        fallback += sol.fallback
    return lte, nlte, k_t, loads, it, fallback


def _predicted_sets(loads: NDArray[np.float64], approach: NDArray[np.float64], flat: NDArray[np.intp],
                    C: NDArray[np.float64], E: NDArray[np.float64]) -> NDArray[np.bool_]:
    """The warm start of a position from the loads (M, 1 or 2, n_flat) and approaches (M, 1 or 2) of the previous
    ones: both extrapolated linearly (from the last one alone after the first), ``F* = 2 F_-1 - F_-2``,
    ``delta* = 2 delta_-1 - delta_-2``; a point is in the set where ``F* > 0`` or, for the others, where the gap
    that these loads give at this position, ``C max(F*, 0) + e - delta*``, is negative (points new to the zone:
    no load, their gap decides). Only the start of the exact solve: the result does not depend on it. On the
    paper's pair with grade-6 errors this needs 1.41 block solves per mesh and position, against 1.88 when the
    signed slack (load, or gap over its scale) is extrapolated instead, and 3.0 from the previous set plus the
    new points (``docs/errors_and_misalignment.md``)."""
    F1, d1 = loads[:, -1, flat], approach[:, -1]
    if loads.shape[1] == 2:
        F1, d1 = 2.0 * F1 - loads[:, 0, flat], 2.0 * d1 - approach[:, 0]
    g = np.maximum(F1, 0.0) @ C + E - d1[:, None]
    return (F1 > 0.0) | (g < 0.0)


def _per_mesh(pair: PairGeometry, mods: dict[str, Modification], torque: float, model: MeshModel, s: SliceSetup,
              gaps: NDArray[np.float64]) -> tuple:
    """Every mesh as a line cycle of its own (the load-dependent Hertz law: no shared factorisation)."""
    rs = [line_cycle(pair, mods, torque, model, setup=dataclasses.replace(s, gaps=g)) for g in gaps]
    return (np.array([r.lte for r in rs]), np.array([r.nlte for r in rs]), np.array([r.tangent_stiffness for r in rs]),
            np.array([r.loads for r in rs]), np.array([r.iterations for r in rs]), 0)


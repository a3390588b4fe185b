"""The gaps that manufacturing errors and misalignment add to the sliced pair, mesh by mesh.

Over the hunting period (``lcm(z1, z2)`` meshes) the tooth pairs in contact change from mesh to
mesh while the contact geometry and the compliance of every mesh position stay the same; only the
initial separations differ. In mesh ``m`` (the ``m``-th base pitch of pinion roll from the start of
the hunting cycle) the contact grid's pair ``j`` (:mod:`geardyn.contact.lines`: pair 0 the entering
one) is the ``q = m - j``-th tooth pair to have entered, pinion tooth ``q mod z1`` with wheel tooth
``q mod z2`` (:func:`tooth_pairs`). Its gap along the transverse line of action at a slice with
pinion roll ``s1``, wheel roll ``s2`` and face position ``z`` gains (:func:`error_gaps`)

    dev_1(k1; s1, z) + dev_2(k2; s2, z)                 profile and helix deviations, topographies
  + cos(alpha_t) (F_p1[k1] - F_p2[k2])                   cumulative pitch deviations (tooth behind: later)
  - e1 cos(theta1 + phi1) + e2 cos(theta2 + phi2)        runouts (theta: the gears' rotations)
  + m_z z                                                misalignment (gap per unit face position)

(conventions of :mod:`geardyn.gear.errors`; ``docs/errors_and_misalignment.md``). The misalignment
slope ``m_z`` is ``F_beta_x / b`` with the equivalent misalignment of :class:`Misalignment`
(:meth:`Misalignment.gap_slope`) plus the tilt of the system deflection.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..contact import ContactGrid
from ..errors import GeardynInputError, check_number
from ..gear import PairGeometry, ToothDeviations
from .slices import Zone

__all__ = ["Misalignment", "error_gaps", "hunting_meshes", "tooth_pairs"]


@dataclass(frozen=True)
class Misalignment:
    """Misalignment of the gear axes (SI).

    Attributes
    ----------
    f_sigma_beta : float
        Out-of-plane deviation of the axes ``f_Sigma_beta`` over the bearing span [m] (ISO/TR 10064-3;
        tangential to the pitch circles): along the transverse line of action ``cos(alpha_wt)`` of it.
    f_sigma_delta : float
        In-plane deviation (inclination) of the axes ``f_Sigma_delta`` over the bearing span [m] (along the
        line of centres): along the transverse line of action ``sin(alpha_wt)`` of it.
    bearing_span : float or None
        The length ``L`` over which ``f_Sigma_beta`` and ``f_Sigma_delta`` are given [m]; required with either.
    equivalent : float
        Equivalent mesh misalignment ``F_beta_x`` [m]: the gap it opens along the transverse line of action
        from the face end at ``-b/2`` to the one at ``+b/2`` (positive: open towards ``+z``).
    from_system_deflection : bool
        Add the relative tilt of the gears that the deflection of the shafts, bearings (and housing) under the
        gear loads produces, iterated with the load distribution (:mod:`geardyn.drivetrain.misalignment`).
    tolerance : float
        The deflection loop stops when the largest change of a slice load is below ``tolerance`` times the
        largest slice load.
    max_iterations : int
        LTCA runs with the deflection at most (beyond the rigid one).
    """

    f_sigma_beta: float = 0.0
    f_sigma_delta: float = 0.0
    bearing_span: float | None = None
    equivalent: float = 0.0
    from_system_deflection: bool = False
    tolerance: float = 1e-4
    max_iterations: int = 20

    def check(self) -> None:
        """Finite numbers; a positive bearing span with either axis deviation; tolerance in (0, 0.1);
        at least one iteration."""
        p = "misalignment"
        for name in ("f_sigma_beta", "f_sigma_delta", "equivalent"):
            check_number(f"{p}.{name}", getattr(self, name), unit="m")
        if self.f_sigma_beta or self.f_sigma_delta or self.bearing_span is not None:
            if self.bearing_span is None:
                raise GeardynInputError(f"{p}.bearing_span", None, "given (> 0)", "f_sigma_beta and f_sigma_delta "
                                        "are deviations over the bearing span (ISO/TR 10064-3)")
            check_number(f"{p}.bearing_span", self.bearing_span, gt=0.0, unit="m")
        check_number(f"{p}.tolerance", self.tolerance, gt=0.0, lt=0.1)
        check_number(f"{p}.max_iterations", self.max_iterations, ge=1, integer=True)

    @property
    def is_zero(self) -> bool:
        return not (self.f_sigma_beta or self.f_sigma_delta or self.equivalent or self.from_system_deflection)

    def equivalent_total(self, pair: PairGeometry) -> float:
        """``F_beta_x`` [m] of the given deviations: ``equivalent + (b/L) (f_Sigma_delta sin(alpha_wt) +
        f_Sigma_beta cos(alpha_wt))`` (without the system deflection)."""
        self.check()
        out = float(self.equivalent)
        if self.bearing_span is not None:
            a = pair.working_pressure_angle
            out += pair.face_width / self.bearing_span * (self.f_sigma_delta * math.sin(a)
                                                           + self.f_sigma_beta * math.cos(a))
        return out

    def gap_slope(self, pair: PairGeometry) -> float:
        """The gap per unit face position [m/m] of :meth:`equivalent_total`."""
        return self.equivalent_total(pair) / pair.face_width


def hunting_meshes(pair: PairGeometry) -> int:
    """Meshes of the hunting period, ``lcm(z1, z2)`` (after them every tooth pair repeats).

    >>> from geardyn.paper import paper_pair
    >>> hunting_meshes(paper_pair())
    147
    """
    return math.lcm(pair.pinion.teeth, pair.wheel.teeth)


def tooth_pairs(pair: PairGeometry, meshes: NDArray[np.intp], n_pairs: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Pinion and wheel tooth (M, n_pairs) of the grid's pair ``j`` in each mesh of ``meshes`` (M,)."""
    q = np.asarray(meshes, dtype=np.intp)[:, None] - np.arange(n_pairs)[None, :]
    return q % pair.pinion.teeth, q % pair.wheel.teeth


def error_gaps(pair: PairGeometry, grid: ContactGrid, zone: Zone, deviations: dict[str, ToothDeviations | None],
               slope: float, meshes: NDArray[np.intp]) -> NDArray[np.float64]:
    """The gap [m] that the errors and the misalignment add at every slice of every mesh position of each
    mesh in ``meshes`` (M,): shape (M, n_pos, n_pairs, n_slices) (module docstring; finite also outside the
    contact zone, where the modifications' gaps are infinite).

    Parameters
    ----------
    deviations : dict
        ``{"pinion": ToothDeviations, "wheel": ToothDeviations}`` (entries may be missing or None).
    slope : float
        Misalignment gap per unit face position ``m_z`` [m/m].
    """
    meshes = np.asarray(meshes, dtype=np.intp)
    n_pos, n_pairs, n_s = grid.pinion_roll.shape
    tp, tw = tooth_pairs(pair, meshes, n_pairs)
    out = np.zeros((meshes.size, n_pos, n_pairs, n_s))
    s1 = zone.roll
    rolls = {"pinion": (s1, tp, 1.0), "wheel": (pair.line_of_action_length - s1, tw, -1.0)}
    theta1 = (meshes[:, None] * grid.base_pitch + grid.mesh_position[None, :]) / pair.pinion.base_radius
    angles = {"pinion": theta1, "wheel": theta1 * pair.pinion.base_radius / pair.wheel.base_radius}
    z = grid.face[None, None, None, :]
    for name, (roll, tooth, sign) in rolls.items():
        d = deviations.get(name)
        if d is None or d.is_zero:
            continue
        _add_tooth_terms(out, d, tooth, roll, grid.face, sign)
        if d.runout:
            out -= sign * d.runout_offset(angles[name])[:, :, None, None]
    if slope:
        out += slope * z
    return out


def _add_tooth_terms(out: NDArray[np.float64], d: ToothDeviations, tooth: NDArray[np.intp], roll: NDArray[np.float64],
                     face: NDArray[np.float64], sign: float) -> None:
    """Add to ``out`` (M, n_pos, n_pairs, n_s) the flank deviations of each mesh's teeth ``tooth`` (M, n_pairs) at
    the rolls ``roll`` (n_pos, n_pairs, n_s) and face positions ``face`` (n_s,), and ``sign`` times their pitch
    offsets: :meth:`ToothDeviations.flank` + :meth:`ToothDeviations.pitch_offset`, written as the per-tooth
    coefficients of the shape functions ``u, 4u^2, v, 4v^2, 1`` (the same for every tooth) times those
    functions, one matrix product per grid pair; the measured topographies on the meshes of their teeth."""
    u = (roll - d.roll_mid) / d.roll_range
    v = np.broadcast_to(face / d.face_width, u.shape)
    basis = np.stack([u, 4.0 * u * u, v, 4.0 * v * v, np.ones_like(u)])            # (5, n_pos, n_pairs, n_s)
    coef = np.stack([d.profile_slope, d.profile_form, d.helix_slope, d.helix_form,
                     sign * d.pitch_offset(np.arange(d.teeth))], axis=1)[tooth]     # (M, n_pairs, 5)
    M, (n_pos, n_pairs, n_s) = tooth.shape[0], u.shape
    for j in range(n_pairs):
        out[:, :, j, :] += (coef[:, j, :] @ basis[:, :, j, :].reshape(5, n_pos * n_s)).reshape(M, n_pos, n_s)
    for t, table in d.topography.items():
        for m, j in zip(*np.nonzero(tooth == t)):
            out[m, :, j, :] += table(roll[:, j, :], np.broadcast_to(face, (n_pos, n_s)))

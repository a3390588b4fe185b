"""Tooth-pair laws of the point-contact model: the load of one tooth pair against the common
approach of the gears.

* :class:`PointPair`: a pair whose flanks touch at a point; the Hertz law of its contact ellipse
  (approach measured at the line model's reference depth) in series with the tooth/foundation
  compliance of its slices contracted with the ellipse's load shape; beyond the load at which the
  ellipse reaches a face end, the tip or the start of active profile (``w_max``) the pair follows
  the line law of the same slices, shifted to be continuous there;
* :class:`LinePair`: a pair treated by the line (slice) model, an exact LCP at a prescribed approach;
* :func:`solve_common_approach`: the approach at which the pairs together carry the load.

Loads and approaches in the transverse convention of ``docs/conventions.md``; the Hertz law acts
along the normal (``F_n = W / cos(beta_b)``, ``delta_t = delta_n / cos(beta_b)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import cho_factor, cho_solve, solve_triangular
from scipy.linalg.lapack import dpotrs
from scipy.optimize import brentq, nnls

from ..gear import PairGeometry
from .lcp import solve_warm

__all__ = ["LinePair", "PointPair", "parabola_vertex", "point_pair", "solve_common_approach"]


@dataclass
class PointPair:
    """Load-independent data of one tooth pair treated as a point contact (transverse convention)."""

    idx: NDArray[np.intp]          # slices of the pair in contact
    e0: float                      # separation at the nominal contact point [m]
    kp: float                      # W_t = kp * delta_t^1.5 (Hertz, transverse) [N/m^1.5]
    ext1: float                    # half-extent along the line at W_t = 1 N [m]
    wid1: float                    # half-extent across the line at W_t = 1 N [m]
    ab1: tuple[float, float]       # semi-axes at W_t = 1 N [m]
    xi_lo: NDArray[np.float64]     # slice interval ends along the line, relative to the point [m]
    xi_hi: NDArray[np.float64]
    ct: NDArray[np.float64]        # tooth + foundation compliance of the slices [m/N]
    w_max: float                   # largest load whose ellipse fits [N]
    available: float
    cont: LinePair | None = None  # line-model law of the same slices, beyond w_max
    xi_ends: NDArray[np.float64] | None = None   # (xi_lo, xi_hi) stacked (2 n,), set in __post_init__
    delta_sw: float = math.inf     # approach at w_max [m]
    _shift: float | None = None

    def __post_init__(self) -> None:
        self.xi_ends = np.concatenate([self.xi_lo, self.xi_hi])

    def continue_with_line(self, lp: LinePair) -> None:
        """Beyond ``w_max`` the pair follows the line law, shifted to be continuous at ``w_max``."""
        self.cont = lp
        self.delta_sw = self.approach(self.w_max)

    @property
    def shift(self) -> float:
        """``delta_point(w_max) - delta_line(w_max)`` [m] (0 without a line branch); computed when
        first needed (one LCP at the prescribed load ``w_max``)."""
        if self.cont is None:
            return 0.0
        if self._shift is None:
            lp = self.cont
            # candidates: the slices whose gap is below the approach reached at the fit limit
            # (a superset of the line model's contact at that load); negatives are dropped
            # (the exact LCP from that warm start, geardyn.mesh.lcp: C is a positive definite block)
            cand = lp.e - lp.e0 <= self.delta_sw - self.e0
            self._shift = self.delta_sw - solve_warm(lp.C, lp.e, self.w_max,
                                                     cand if cand.any() else np.ones(lp.e.size, dtype=bool)).approach
        return self._shift

    def beyond(self, delta: float) -> bool:
        """True when the approach ``delta`` lies beyond the fit limit (line-law branch)."""
        return self.cont is not None and delta > self.delta_sw

    def shape(self, w_t: float) -> NDArray[np.float64]:
        """Share of the load on each slice: the Hertz pressure integrated across the minor axis is
        parabolic along the line, ``q = 3W/(4c) (1 - xi^2/c^2)``; exact integral over each slice."""
        c = self.ext1 * w_t ** (1.0 / 3.0) if w_t > 0 else 0.0
        if c <= 0.0:
            f = np.zeros(self.idx.size)
            f[np.argmin(np.maximum(self.xi_lo, 0) - np.minimum(self.xi_hi, 0))] = 1.0
            return f
        lo = np.minimum(np.maximum(self.xi_lo / c, -1.0), 1.0)
        hi = np.minimum(np.maximum(self.xi_hi / c, -1.0), 1.0)
        g = (hi - lo) - (hi**3 - lo**3) / 3.0
        return g / g.sum()

    def tooth_deflection(self, w_t: float) -> float:
        f = self.shape(w_t)
        return float(f @ self.ct @ f) * w_t

    def approach(self, w_t: float) -> float:
        """Approach of the pair [m] at its load ``w_t`` [N] (beyond ``w_max``: an upper bound)."""
        if w_t <= 0.0:
            return self.e0
        if self.cont is not None and w_t > self.w_max:
            return self.cont.approach(w_t) + self.shift
        return self.e0 + (w_t / self.kp) ** (2.0 / 3.0) + self.tooth_deflection(w_t)

    def load(self, delta: float) -> float:
        """Load [N] at the common approach ``delta`` [m] (0 if ``delta <= e0``).

        Solves ``(W/kp)^(2/3) + T(W) = delta - e0`` (monotone in W) by a safeguarded Newton
        iteration from the last solution (first slope ``(2/3)(W/kp)^(2/3)/W + T(W)/W``, then secant
        slopes); bisection keeps the iterate inside the bracket, and brentq finishes if it has not
        converged in 12 steps.
        """
        if self.beyond(delta):
            return self.cont.load(delta - self.shift)  # type: ignore[union-attr]
        d = delta - self.e0
        if d <= 0.0:
            return 0.0
        lo, hi = 0.0, self.kp * d**1.5          # Hertz alone: the upper bound of W
        w = min(max(getattr(self, "_w_last", 0.0), 1e-12 * hi), hi)
        w_prev = r_prev = None
        for _ in range(12):
            h = (w / self.kp) ** (2.0 / 3.0)
            t = self.tooth_deflection(w)
            r = h + t - d
            if abs(r) <= 1e-14 * d:
                self._w_last = w
                return w
            if r > 0:
                hi = w
            else:
                lo = w
            slope = (2.0 / 3.0) * h / w + t / w
            if w_prev is not None and w != w_prev and (r - r_prev) / (w - w_prev) > 0:
                slope = (r - r_prev) / (w - w_prev)        # secant: superlinear
            w_prev, r_prev = w, r
            w_new = w - r / slope
            w = w_new if lo < w_new < hi else 0.5 * (lo + hi)

        def g(x: float) -> float:
            return (x / self.kp) ** (2.0 / 3.0) + self.tooth_deflection(x) - d
        w = brentq(g, lo, hi, xtol=1e-300, rtol=1e-14, maxiter=200)
        self._w_last = w
        return w

    def tangent(self, w_t: float) -> float:
        """dW/d delta [N/m] at load ``w_t > 0``."""
        h = 1e-4 * w_t
        dt = (self.tooth_deflection(w_t + h) - self.tooth_deflection(w_t - h)) / (2 * h)
        dh = (2.0 / 3.0) * (w_t / self.kp) ** (2.0 / 3.0) / w_t
        return 1.0 / (dh + dt)


@dataclass
class LinePair:
    """One tooth pair treated by the line model: exact LCP at a prescribed approach."""

    idx: NDArray[np.intp]
    e: NDArray[np.float64]
    C: NDArray[np.float64]

    def __post_init__(self) -> None:
        self._L: NDArray[np.float64] | None = None
        self._act: NDArray[np.bool_] | None = None
        self._fac: Any = None
        self.e0 = float(self.e.min())

    def loads(self, delta: float) -> NDArray[np.float64]:
        """Slice loads of ``min 1/2 F^T C F + (e - delta)^T F, F >= 0`` (the LCP at a prescribed
        approach; unique, ``C`` being positive definite).

        First the contact set of the last call is tried: ``C_AA F_A = delta - e_A`` (cached
        Cholesky factor), accepted when it satisfies the complementarity conditions (``F_A > 0``,
        gaps ``C_IA F_A + e_I - delta >= 0`` to round-off), which makes it the solution; otherwise
        NNLS on the Cholesky factor of ``C``.
        """
        if delta <= self.e0:
            return np.zeros(self.e.size)
        if self._act is not None:
            act = self._act
            fa = dpotrs(self._fac[0], delta - self.e[act], lower=1)[0]    # cho_solve without its checks
            if np.all(fa > 0.0):
                f = np.zeros(self.e.size)
                f[act] = fa
                gap = self.C[~act][:, act] @ fa + self.e[~act] - delta
                if np.all(gap >= -1e-12 * (delta - self.e0)):
                    return f
        if self._L is None:
            self._L = np.linalg.cholesky(self.C)
        rhs = -solve_triangular(self._L, self.e - delta, lower=True, check_finite=False)
        f, _ = nnls(self._L.T, rhs)
        act = f > 0.0
        if act.any():
            self._act = act
            self._fac = cho_factor(self.C[np.ix_(act, act)], lower=True, check_finite=False)
        return f

    def load(self, delta: float) -> float:
        return float(self.loads(delta).sum())

    def approach(self, w_t: float) -> float:
        """Approach at which the pair alone carries ``w_t`` (for the bracket)."""
        hi = self.e0 + w_t * float(np.max(np.diag(self.C))) + 1e-12
        while self.load(hi) < w_t:
            hi = self.e0 + 2.0 * (hi - self.e0)
        return hi

    def tangent(self, f: NDArray[np.float64]) -> float:
        act = f > 0
        if not act.any():
            return 0.0
        fac = cho_factor(self.C[np.ix_(act, act)], lower=True, check_finite=False)
        return float(cho_solve(fac, np.ones(int(act.sum())), check_finite=False).sum())


def parabola_vertex(z: NDArray[np.float64], e: NDArray[np.float64], k: int) -> tuple[float, float]:
    """Vertex of the parabola through the three gaps around slice k (k itself at an end)."""
    if k == 0 or k == e.size - 1 or e.size < 3:
        return float(z[k]), float(e[k])
    e0, e1, e2 = e[k - 1], e[k], e[k + 1]
    den = e0 - 2 * e1 + e2
    if den <= 0.0:
        return float(z[k]), float(e[k])
    dzs = z[k + 1] - z[k]
    t = 0.5 * (e0 - e2) / den
    t = min(max(t, -0.5), 0.5)
    return float(z[k] + t * dzs), float(min(e1 - 0.25 * (e0 - e2) * t, e1))


def point_pair(pair: PairGeometry, pts: dict[str, NDArray[np.float64]] | None, n: int, s1: float, zc: float,
                e0: float, idx: NDArray[np.intp], z: NDArray[np.float64], dz: float, frac: NDArray[np.float64],
                ct: NDArray[np.float64], cb: float) -> PointPair | None:
    """Point-contact data of one pair (``n``-th of the pass-1 points), or None when the separation
    is not a point contact here."""
    if pts is None or not pts["ok"][n]:
        return None
    p, w = pair.pinion, pair.wheel
    s2 = pair.line_of_action_length - s1
    # room across the line (the ellipse's minor direction): involute arc to tip and SAP, both flanks
    arc = min((p.end_active_roll**2 - s1**2) / (2 * p.base_radius), (s1**2 - p.start_active_roll**2) / (2 * p.base_radius),
              (w.end_active_roll**2 - s2**2) / (2 * w.base_radius), (s2**2 - w.start_active_roll**2) / (2 * w.base_radius))
    if arc <= 0.0:
        return None                   # the point lies on an edge of the active flank: edge contact
    # approach at the reference depth, in the transverse convention: F_n = W/cb, delta_t = delta_n/cb
    # delta_n = (F_n / K_d)^(2/3)  ->  W = K_d cb (cb delta_t)^1.5; semi-axes ~ F_n^(1/3)
    kp_t = float(pts["kp"][n]) * cb ** 2.5
    f13 = cb ** (-1.0 / 3.0)
    a_n, b_n = float(pts["a1"][n]) * f13, float(pts["b1"][n]) * f13
    th = float(pts["theta"][n])
    ext1 = math.sqrt((a_n * math.cos(th)) ** 2 + (b_n * math.sin(th)) ** 2)
    wid1 = math.sqrt((a_n * math.sin(th)) ** 2 + (b_n * math.cos(th)) ** 2)
    # ends of the contact line inside the zone; a partial end slice (cut by the tip or the SAP) is
    # taken as cut on its outer side
    lo_face = z[idx[0]] - 0.5 * dz + (1.0 - frac[0]) * dz
    hi_face = z[idx[-1]] + 0.5 * dz - (1.0 - frac[-1]) * dz
    avail = min(zc - lo_face, hi_face - zc) / cb
    if avail <= 0.0:
        return None
    w_max = min((avail / ext1) ** 3, (arc / wid1) ** 3)
    xi_lo = (z[idx] - 0.5 * dz - zc) / cb
    xi_hi = (z[idx] + 0.5 * dz - zc) / cb
    return PointPair(idx=idx, e0=e0, kp=kp_t, ext1=ext1, wid1=wid1, ab1=(a_n, b_n), xi_lo=xi_lo,
                      xi_hi=xi_hi, ct=ct, w_max=w_max, available=avail)


def solve_common_approach(point: dict[int, PointPair], line: dict[int, LinePair], W: float,
                           guess: tuple[float, float] | None = None) -> tuple[float, int, dict[int, float]]:
    """Common approach delta with sum_j W_j(delta) = W; pairs with delta <= e0 carry nothing.

    Safeguarded secant on the monotone, piecewise smooth residual inside the bracket
    ``[min e0_j, approach at which one pair alone carries W]``; the first iterate is ``guess``
    (the previous position's approach, the bracket's end otherwise), the second a Newton step with
    the previous position's tangent stiffness; bisection whenever the secant leaves the bracket.
    """
    pairs: dict[int, Any] = {**point, **line}
    lo = min(p.e0 for p in pairs.values())
    # one pair alone carries W at its approach(W): the sum is >= W there. Prefer a pair whose
    # law is explicit (a point pair that stays inside its fit limit) over one needing an LCP.
    cheap = [p for p in point.values() if p.cont is None]
    src = cheap if cheap else [min(pairs.values(), key=lambda p: p.e0)]
    hi = min(p.approach(W) for p in src)
    count = [0]
    last: dict[int, float] = {}

    def f(d: float) -> float:
        count[0] += 1
        last.clear()
        last.update({j: p.load(d) for j, p in pairs.items()})
        return sum(last.values()) - W

    a, b = lo, hi
    x0 = guess[0] if guess is not None and lo < guess[0] < hi else hi
    f0 = f(x0)
    if f0 == 0.0 or (x0 == hi and f0 <= 0.0):
        return x0, count[0], dict(last)
    if f0 < 0.0:
        a = x0
    else:
        b = x0
    kt = guess[1] if guess is not None and guess[1] > 0.0 else W / max(hi - lo, 1e-300)
    x1 = x0 - f0 / kt
    if not a < x1 < b:
        x1 = 0.5 * (a + b)
    x = x1
    for _ in range(200):
        f1 = f(x1)
        x = x1
        if abs(f1) <= 1e-13 * W or b - a <= 1e-15 * b:
            break
        if f1 < 0.0:
            a = x1
        else:
            b = x1
        x = x1 - f1 * (x1 - x0) / (f1 - f0) if f1 != f0 else 0.5 * (a + b)
        if not a < x < b:
            x = 0.5 * (a + b)
        x0, f0, x1 = x1, f1, x
    else:
        f(x)                          # not converged in 200 steps: loads consistent with x
    return x, count[0], dict(last)

r"""Newton solution of one position of the point-contact model with the pairs coupled through the
gear bodies (``docs/point_contact.md``, section 3, "Coupling"): the equations that the fixed point of
:func:`geardyn.mesh.point_coupled.coupled_common_approach` converges to, solved at once.

Points of the position: the slices of every pair in contact, in the order of the position's
compliance matrix ``M`` (:mod:`geardyn.mesh.systems`: pair by pair, slice by slice; blocks of the
line model with their Hertz term, the body coupling ``X`` off the diagonal blocks). Loads ``F``,
common approach ``delta``:

* **ellipse pair** ``j`` (unknown: its Hertz approach ``d_j >= 0``, ``W_j = k_j d_j^1.5``,
  ``F_j = W_j f_j(W_j)`` with the parabolic load shape ``f_j``):
  ``e0_j + d_j + f_j^T (N F)_j = delta``, ``N`` = ``M`` without the Hertz line term on the ellipse
  pairs' own diagonal (their tooth compliance ``W f^T C_t f`` and the coupling ``f^T sigma_j``);
* **line pair** (unknowns: the loads of its contact slices): ``(M F)_a + e_a = delta``;
* **point pair beyond its fit limit** (the continued line law, shifted by ``shift_j`` and by the
  coupling contracted with its own load shares, ``s_j = F_j^T sigma_j / 1^T F_j``):
  ``(C_j F_j)_a + e_a + shift_j + s_j = delta``;
* ``1^T F = W``; gaps ``>= 0`` where a slice (or a whole ellipse pair) carries nothing.

Newton steps on the bordered system ``[[J, -1], [1^T G, 0]]`` (``J`` the exact Jacobian of the
residuals in the unknowns, ``G = dF/d unknowns``), with the contact sets and branches updated like a
primal active set (negative loads dropped, violated gaps added, a pair past ``w_max`` continued with
the line law and back) until the step changes no load by more than :data:`NEWTON_TOL` ``W`` and every
condition holds. The **tangent stiffness** is exact from the same matrix:
``dW/d delta = 1 / b`` with ``[[J, -1], [1^T G, 0]] [a; b] = [0; 1]`` (implicit function theorem on
the converged branch; no central difference). ``None`` when no consistent state is found in
:data:`MAX_STEPS` steps (the caller then uses the fixed point).

:func:`solve_point_position` runs the compiled version of the same Newton
(:mod:`geardyn.mesh.point_kernel`, the optional extra ``geardyn[fast]``: Numba) where it is installed
and ``GEARDYN_NO_JIT`` is not set to ``1``, else :func:`solve_point_position_numpy`, the NumPy reference
(both give the same steps and results to rounding, ``tests/test_point_kernel.py``).
"""

from __future__ import annotations

import os
from bisect import bisect_left
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from scipy.linalg.lapack import dgesv

from .point_pairs import PointPair

__all__ = ["MAX_STEPS", "NEWTON_TOL", "NewtonPosition", "PositionProblem", "solve_point_position",
           "solve_point_position_numpy", "jit_available"]

NEWTON_TOL = 1e-11
"""Convergence: largest load change of the last Newton step over W (the step is still applied:
with the quadratic convergence of Newton the loads are then exact to about its square)."""
MAX_STEPS = 60
EARLY_CHECK = 1e-5
"""Below this step (over W) the contact set and branches are checked before converging."""

ZERO, ELLIPSE, BEYOND = 0, 1, 2
_sum = np.add.reduce           # ndarray.sum without its Python wrapper (hot loop)


@dataclass(frozen=True)
class PositionProblem:
    """One position of the point-contact model.

    Attributes
    ----------
    M : ndarray (n, n)
        Compliance of the position's slices [m/N] (line-model blocks with the Hertz line term, the
        body coupling between pairs), scaled by ``compliance_scale`` as the cycle uses it.
    e : ndarray (n,)
        Initial gaps of the slices [m].
    c_h : ndarray (n,)
        Hertz line compliance of each slice [m/N] (on the diagonal of ``M``).
    rows : dict pair -> slice
        Each pair's range of points.
    point : dict pair -> PointPair
        The pairs with a point contact (with ``cont`` where ``w_max < W``).
    W : float
        Total load [N].
    memo : dict, optional
        Where the torque-independent arrays of the compiled kernel are kept (the position's laws'
        memory, :mod:`geardyn.mesh.point_setup`: the same pairs, rows and point pairs each time).
    """

    M: NDArray[np.float64]
    e: NDArray[np.float64]
    c_h: NDArray[np.float64]
    rows: dict[int, slice]
    point: dict[int, PointPair]
    W: float
    memo: dict | None = None

    @cached_property
    def line_slices(self) -> NDArray[np.bool_]:
        """The points of the line pairs (the pairs without a point contact)."""
        out = np.zeros(self.e.size, dtype=bool)
        for j, r in self.rows.items():
            if j not in self.point:
                out[r] = True
        return out


@dataclass(frozen=True)
class NewtonPosition:
    """Solution of :func:`solve_point_position`.

    Attributes
    ----------
    delta : float
        Common approach [m].
    loads : ndarray (n,)
        Slice loads [N] (order of the points).
    w_pairs : dict pair -> float
        Load of each pair [N].
    beyond : dict pair -> bool
        Point pairs on the continued line law.
    tangent : float
        ``dW/d delta`` [N/m].
    iterations : int
        Newton steps.
    """

    delta: float
    loads: NDArray[np.float64]
    w_pairs: dict[int, float]
    beyond: dict[int, bool]
    tangent: float
    iterations: int


def _shape(pp: PointPair, w: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Load shape ``f`` at ``w > 0`` and ``w df/dW`` (exact; ``f`` as :meth:`PointPair.shape`)."""
    x = pp.xi_ends * (1.0 / (pp.ext1 * w ** (1.0 / 3.0)))
    np.minimum(np.maximum(x, -1.0, out=x), 1.0, out=x)
    x2 = x * x
    u = x - x * x2 / 3.0                                # primitive of 1 - x^2
    v = x - x * x2                                      # x (1 - x^2)
    k = pp.idx.size
    g = u[k:] - u[:k]
    q = v[:k] - v[k:]                                   # c dg/dc (0 where clipped)
    gs = _sum(g)
    f = g / gs
    return f, (q - f * _sum(q)) / (3.0 * gs)            # W df/dW = (c/3) df/dc


def _start(prob: PositionProblem, x: NDArray[np.float64] | None) -> tuple[dict, dict, NDArray, NDArray]:
    """Branches, ellipse approaches, loads and contact set from the start loads ``x``."""
    n = prob.e.size
    if x is None:
        x = np.empty(n)
        for r in prob.rows.values():
            x[r] = prob.W / len(prob.rows) / (r.stop - r.start)
    F = np.zeros(n)
    active = np.zeros(n, dtype=bool)
    branch: dict[int, int] = {}
    d: dict[int, float] = {}
    for j, r in prob.rows.items():
        pp = prob.point.get(j)
        wj = float(x[r].sum())
        if pp is not None and not (pp.cont is not None and wj > pp.w_max):
            branch[j] = ELLIPSE if wj > 0 else ZERO
            d[j] = (wj / pp.kp) ** (2.0 / 3.0) if wj > 0 else 0.0
            continue
        if pp is not None:
            branch[j] = BEYOND
        act = x[r] > 0
        if pp is not None and act.any():   # a truncated ellipse spreads along the line: neighbours too
            act[1:] |= act[:-1].copy()
            act[:-1] |= x[r][1:] > 0
        active[r] = act if act.any() else True
        F[r] = np.where(active[r], x[r], 0.0)
    return branch, d, F, active


def jit_available() -> bool:
    """True when the compiled Newton (:mod:`geardyn.mesh.point_kernel`, the optional extra
    ``geardyn[fast]``: Numba) is installed and not switched off by ``GEARDYN_NO_JIT=1``."""
    if os.environ.get("GEARDYN_NO_JIT", "") not in ("", "0"):
        return False
    if not _KERNEL:
        from .point_kernel import AVAILABLE, newton_kernel
        _KERNEL.append(newton_kernel if AVAILABLE else None)     # Numba absent: the NumPy Newton
    return _KERNEL[0] is not None


_KERNEL: list = []                  # the compiled kernel once loaded (or None without Numba)


def solve_point_position(prob: PositionProblem, start: NDArray[np.float64] | None = None) -> NewtonPosition | None:
    """The position's loads, approach and tangent stiffness (module docstring), or None: the
    compiled kernel where available (:func:`jit_available`), else :func:`solve_point_position_numpy`
    (the reference; both solve the same equations with the same steps)."""
    if not jit_available():
        return solve_point_position_numpy(prob, start)
    n = prob.e.size
    packed = prob.memo.get("kernel") if prob.memo is not None else None
    if packed is None:
        packed = _kernel_arrays(prob)
        if prob.memo is not None:
            prob.memo["kernel"] = packed
    bounds, point, par, xi, keys, where = packed
    cont = np.zeros(len(keys), dtype=np.bool_)
    shift = np.zeros(len(keys))
    for q, pp in where:                             # the load-dependent part: a line law beyond w_max
        cont[q] = pp.cont is not None
        shift[q] = pp.shift
    x = np.empty(n) if start is None else np.ascontiguousarray(start, dtype=np.float64)
    if x.shape != (n,):                             # the kernel does not check its indices
        raise ValueError(f"start loads of shape {x.shape}, the position has {n} points")
    ok, delta, F, w, branch, tangent, it = _KERNEL[0](
        np.ascontiguousarray(prob.M), prob.e, prob.c_h, float(prob.W), x, start is not None, bounds[0], bounds[1],
        point, par[0], par[1], par[2], par[3], cont, shift, xi[0], xi[1], NEWTON_TOL, EARLY_CHECK, MAX_STEPS)
    if not ok:
        return None
    return NewtonPosition(delta=float(delta), loads=F, w_pairs={j: float(w[q]) for q, j in enumerate(keys)},
                          beyond={keys[q]: bool(branch[q] == BEYOND) for q, _ in where},
                          tangent=float(tangent), iterations=int(it))


def _kernel_arrays(prob: PositionProblem) -> tuple:
    """The torque-independent kernel arrays of a position: pair ranges, point flags, the shape-law
    parameters (e0, kp, ext1, w_max), the slice ends along the line, the pair keys, and
    ``(q, PointPair)`` of the point pairs."""
    n, rows = prob.e.size, prob.rows
    P = len(rows)
    bounds = np.empty((2, P), dtype=np.int64)
    point = np.zeros(P, dtype=np.bool_)
    par = np.zeros((4, P))
    xi = np.zeros((2, n))
    where = []
    for q, (j, r) in enumerate(rows.items()):
        bounds[0, q], bounds[1, q] = r.start, r.stop
        pp = prob.point.get(j)
        if pp is not None:
            point[q] = True
            par[:, q] = pp.e0, pp.kp, pp.ext1, pp.w_max
            xi[0, r], xi[1, r] = pp.xi_lo, pp.xi_hi
            where.append((q, pp))
    return bounds, point, par, xi, list(rows), where


# long function: one Newton loop (assembly, step, active-set updates) sharing its state
def solve_point_position_numpy(prob: PositionProblem, start: NDArray[np.float64] | None = None) -> NewtonPosition | None:
    """The position's loads, approach and tangent stiffness (module docstring), or None (the NumPy
    reference of the compiled kernel).

    Parameters
    ----------
    prob : PositionProblem
    start : ndarray (n,), optional
        Start loads [N] (e.g. the previous position's, scaled to ``W``); default: ``W`` shared
        equally by the pairs.
    """
    W, M, e, c_h = prob.W, prob.M, prob.e, prob.c_h
    n = e.size
    branch, d, F, active = _start(prob, start)
    diag = float(M.diagonal().max())
    tol_g = 1e-12 * diag * W
    n_cache: dict[tuple[int, ...], NDArray[np.float64]] = {}
    for it in range(1, MAX_STEPS + 1):
        ell = [j for j, b in branch.items() if b == ELLIPSE]
        shapes = {}
        for j in ell:
            pp, r = prob.point[j], prob.rows[j]
            wj = pp.kp * d[j] ** 1.5
            f, wfp = _shape(pp, wj)
            shapes[j] = (wj, f, wfp)
            F[r] = wj * f
        for j, b in branch.items():
            if b == ZERO:
                F[prob.rows[j]] = 0.0
        key = tuple(ell)
        N = n_cache.get(key)
        if N is None:                        # M without the Hertz line term of the ellipse pairs
            N = M.copy()
            for j in ell:
                k = np.arange(prob.rows[j].start, prob.rows[j].stop)
                N[k, k] -= c_h[k]
            n_cache[key] = N
        NF = N @ F
        act_idx = active.nonzero()[0]
        p = len(ell)
        m = p + act_idx.size
        Rw = np.empty((m, n))
        R = np.empty(m)
        for k, j in enumerate(ell):
            r, (wj, f, wfp) = prob.rows[j], shapes[j]
            Rw[k] = f @ N[r]
            R[k] = prob.point[j].e0 + d[j] + f @ NF[r]
        Rw[p:] = N[act_idx]
        R[p:] = NF[act_idx] + e[act_idx]
        sj_of: dict[int, tuple[float, NDArray[np.float64]]] = {}
        act_list = None
        for j, b in branch.items():
            if b != BEYOND:
                continue
            r = prob.rows[j]
            Fj = F[r]
            S = float(_sum(Fj))
            if S <= 0.0:
                return None
            t = Fj @ N[r]                        # N symmetric: its own block's part is t[r]
            sig = NF[r] - t[r]
            sj = float(Fj @ sig) / S
            sj_of[j] = (sj, sig)
            if act_list is None:
                act_list = act_idx.tolist()
            a, b = p + bisect_left(act_list, r.start), p + bisect_left(act_list, r.stop)   # its rows (sorted)
            t /= S
            t[r] = (sig - sj) / S
            own = Rw[a:b, r] + t[r]
            Rw[a:b] = t
            Rw[a:b, r] = own
            R[a:b] += prob.point[j].shift + sj - sig[act_idx[a - p:b - p] - r.start]
        J = np.zeros((m + 1, m + 1))
        J[:m, p:m] = Rw[:, act_idx]
        J[:m, m] = -1.0
        J[m, p:m] = 1.0
        for k, j in enumerate(ell):
            r, (wj, f, wfp) = prob.rows[j], shapes[j]
            dw = 1.5 * wj / d[j]
            J[:m, k] = Rw[:, r] @ (dw * (f + wfp))
            J[k, k] += 1.0 + dw / wj * float(wfp @ NF[r])
            J[m, k] = dw
        rhs = np.zeros((m + 1, 2))           # the Newton step and the tangent's dDelta/dW
        rhs[:m, 0] = -R
        rhs[m] = W - _sum(F), 1.0
        lu, piv, both, info = dgesv(J, rhs, overwrite_a=1, overwrite_b=1)
        if info != 0:
            return None
        sol = both[:, 0]
        step = float(np.abs(sol[p:m]).max()) if m > p else 0.0
        for k, j in enumerate(ell):
            step = max(step, abs(1.5 * shapes[j][0] / d[j] * sol[k]))
        delta = float(sol[m])
        if step <= NEWTON_TOL * W:           # converged on this contact set: check it
            if _check(prob, branch, d, F, active, NF, sj_of, delta, shapes, tol_g, 0.0) is None:
                b = float(both[m, 1])
                _last_step(prob, ell, shapes, d, F, act_idx, sol[:m])
                w_pairs = {j: (shapes[j][0] if branch.get(j) == ELLIPSE else float(F[r].sum()))
                           for j, r in prob.rows.items()}
                return NewtonPosition(delta=delta, loads=F.copy(), w_pairs=w_pairs,
                                      beyond={j: branch[j] == BEYOND for j in prob.point}, tangent=1.0 / b,
                                      iterations=it)
            continue
        if step <= EARLY_CHECK * W:          # nearly converged: clear violations first
            margin = 10.0 * step
            _check(prob, branch, d, F, active, NF, sj_of, delta, shapes, max(tol_g, margin * diag), margin)
        for k, j in enumerate(ell):
            d[j] += float(sol[k])
            if d[j] <= 0.0:
                branch[j], d[j] = ZERO, 0.0
        F[act_idx] += sol[p:m]
        neg = act_idx[F[act_idx] <= 0.0]
        if neg.size:
            active[neg] = False
            F[neg] = 0.0
            for j, b in branch.items():
                r = prob.rows[j]
                if b == BEYOND and not active[r].any():
                    branch[j], d[j] = ZERO, 0.0        # unloaded: re-enters through the gap check
    return None


def _last_step(prob: PositionProblem, ell: list[int], shapes: dict, d: dict, F: NDArray[np.float64],
               act_idx: NDArray[np.intp], step: NDArray[np.float64]) -> None:
    """Apply the converged (tiny) Newton step to the loads unless it would empty a contact."""
    p = len(ell)
    new = F[act_idx] + step[p:]
    dj = [d[j] + float(step[k]) for k, j in enumerate(ell)]
    if (new <= 0.0).any() or any(x <= 0.0 for x in dj):
        return
    F[act_idx] = new
    for k, j in enumerate(ell):
        pp, r = prob.point[j], prob.rows[j]
        d[j] = dj[k]
        wj = pp.kp * dj[k] ** 1.5
        f, wfp = _shape(pp, wj)
        shapes[j] = (wj, f, wfp)
        F[r] = wj * f


def _check(prob: PositionProblem, branch: dict, d: dict, F: NDArray, active: NDArray, NF: NDArray,
           sj_of: dict, delta: float, shapes: dict, tol_g: float, margin: float) -> str | None:
    """The complementarity and branch conditions at a converged state (violations beyond the
    gap tolerance ``tol_g`` [m], load limits passed by more than ``margin`` [N]); updates the state
    and returns what changed (None: all hold)."""
    gap = NF + prob.e - delta                  # line pairs; point pairs corrected or masked below
    may = prob.line_slices.copy()              # slices that may enter a line-law contact set
    changed = None
    for j, pp in prob.point.items():
        r, b = prob.rows[j], branch[j]
        if b == ZERO:
            k0 = int(np.argmin(np.maximum(pp.xi_lo, 0) - np.minimum(pp.xi_hi, 0)))
            excess = delta - pp.e0 - NF[r][k0]
            if excess > tol_g:
                branch[j], d[j], changed = ELLIPSE, excess, "enter"
        elif b == ELLIPSE:
            if pp.cont is not None and shapes[j][0] > pp.w_max + margin:
                branch[j], changed = BEYOND, "beyond"
                active[r] = F[r] > 0.0
        elif float(F[r].sum()) <= pp.w_max - margin:
            branch[j], changed = ELLIPSE, "back"
            d[j] = (float(F[r].sum()) / pp.kp) ** (2.0 / 3.0)
            active[r] = False
        else:
            sj, sig = sj_of[j]
            gap[r] += pp.shift + sj - sig
            may[r] = True
    viol = may & ~active & (gap < -tol_g)
    if viol.any():
        active[viol] = True
        changed = "gap"
    return changed

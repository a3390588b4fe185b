r"""The Newton solve of one point-contact position (:mod:`geardyn.mesh.point_newton`) as compiled
(Numba, nopython) functions on plain arrays: the same equations, start, contact-set and branch logic,
stopping rule and exact tangent as ``solve_point_position_numpy``, without its some 80 NumPy calls
per step (``docs/point_contact.md``, section 8).

Imported only by :func:`geardyn.mesh.point_newton.solve_point_position`, lazily (Numba is the
optional extra ``geardyn[fast]``; without it that module's NumPy Newton runs). Compiled once per
machine and kept in Numba's cache (``cache=True``).

Layout: the pairs of the position in the order of its points (``start``, ``stop`` their ranges of
points; ``point`` True for a pair with a point contact, whose ``e0``, ``kp``, ``ext1``, ``w_max``,
``cont`` (line law beyond ``w_max``) and ``shift`` are those of its
:class:`geardyn.mesh.point_pairs.PointPair`; line pairs carry zeros); ``xi_lo``, ``xi_hi`` (n,) the
slice ends of the point pairs along their lines, relative to the nominal point [m] (zeros elsewhere).
Branches: 0 no load, 1 ellipse, 2 beyond the fit limit (line law), -1 a line pair.
"""

from __future__ import annotations

import numpy as np

try:
    from numba import njit
    AVAILABLE = True
except ImportError:                  # the optional extra is absent: the NumPy Newton is used instead
    AVAILABLE = False

    def njit(**_options):            # plain Python functions (importable, e.g. for the doctest collection)
        return lambda fn: fn

__all__ = ["AVAILABLE", "newton_kernel"]

ZERO, ELLIPSE, BEYOND, LINE = 0, 1, 2, -1


@njit(cache=True)
def _shape(xi_lo, xi_hi, a, b, ext1, w, f, wfp):
    """Load shape ``f`` and ``W df/dW`` of one ellipse pair at ``w > 0`` into ``f[a:b]``, ``wfp[a:b]``."""
    s = 1.0 / (ext1 * w ** (1.0 / 3.0))
    gs = 0.0
    qs = 0.0
    for i in range(a, b):
        lo = min(max(xi_lo[i] * s, -1.0), 1.0)
        hi = min(max(xi_hi[i] * s, -1.0), 1.0)
        g = (hi - hi * hi * hi / 3.0) - (lo - lo * lo * lo / 3.0)
        q = (lo - lo * lo * lo) - (hi - hi * hi * hi)
        f[i] = g
        wfp[i] = q
        gs += g
        qs += q
    for i in range(a, b):
        f[i] = f[i] / gs
        wfp[i] = (wfp[i] - f[i] * qs) / (3.0 * gs)


@njit(cache=True)
def _start(W, x, has_x, start, stop, point, kp, w_max, cont):
    """Branches, ellipse approaches, loads and contact set from the start loads ``x`` (as ``_start``
    of the NumPy Newton)."""
    n = x.size
    P = start.size
    if not has_x:
        x = np.empty(n)
        for q in range(P):
            for i in range(start[q], stop[q]):
                x[i] = W / P / (stop[q] - start[q])
    F = np.zeros(n)
    active = np.zeros(n, dtype=np.bool_)
    branch = np.full(P, LINE, dtype=np.int64)
    d = np.zeros(P)
    for q in range(P):
        a, b = start[q], stop[q]
        wj = 0.0
        for i in range(a, b):
            wj += x[i]
        if point[q] and not (cont[q] and wj > w_max[q]):
            branch[q] = ELLIPSE if wj > 0 else ZERO
            d[q] = (wj / kp[q]) ** (2.0 / 3.0) if wj > 0 else 0.0
            continue
        if point[q]:
            branch[q] = BEYOND
        anyact = False
        for i in range(a, b):
            act = x[i] > 0
            if point[q]:                  # a truncated ellipse spreads along the line: neighbours too
                act = act or (i > a and x[i - 1] > 0) or (i < b - 1 and x[i + 1] > 0)
            active[i] = act
            anyact = anyact or act
        for i in range(a, b):
            if not anyact:
                active[i] = True
            F[i] = x[i] if active[i] else 0.0
    return branch, d, F, active


@njit(cache=True)
def _rows(N, NF, F, e, d, act_idx, ell, start, stop, e0, f):
    """Residual rows ``R`` and their derivatives in the loads ``Rw`` (m, n): one row per ellipse
    pair, one per contact slice (the line law, before the correction of the beyond pairs)."""
    n = e.size
    p = ell.size
    m = p + act_idx.size
    Rw = np.zeros((m, n))
    R = np.empty(m)
    for k in range(p):
        q = ell[k]
        s = e0[q] + d[q]
        for i in range(start[q], stop[q]):
            s += f[i] * NF[i]
            for c in range(n):
                Rw[k, c] += f[i] * N[i, c]
        R[k] = s
    for k in range(act_idx.size):
        i = act_idx[k]
        for c in range(n):
            Rw[p + k, c] = N[i, c]
        R[p + k] = NF[i] + e[i]
    return Rw, R


@njit(cache=True)
def _beyond_rows(Rw, R, N, NF, F, act_idx, p, branch, start, stop, shift, sig, sj):
    """The rows of the contact slices of the pairs beyond their fit limit: the continued line law
    with the coupling contracted with the pair's load shares; ``sig``, ``sj`` kept for the check.
    False if such a pair carries nothing."""
    n = NF.size
    t = np.empty(n)
    for q in range(start.size):
        if branch[q] != BEYOND:
            continue
        a0, b0 = start[q], stop[q]
        S = 0.0
        for i in range(a0, b0):
            S += F[i]
        if S <= 0.0:
            return False
        for c in range(n):
            t[c] = 0.0
        for i in range(a0, b0):
            for c in range(n):
                t[c] += F[i] * N[i, c]
        s = 0.0
        for i in range(a0, b0):
            sig[i] = NF[i] - t[i]
            s += F[i] * sig[i]
        sj[q] = s / S
        for c in range(n):
            t[c] /= S
        for i in range(a0, b0):
            t[i] = (sig[i] - sj[q]) / S
        a = p + np.searchsorted(act_idx, a0)
        b = p + np.searchsorted(act_idx, b0)
        for row in range(a, b):
            for c in range(n):
                if a0 <= c < b0:
                    Rw[row, c] = Rw[row, c] + t[c]
                else:
                    Rw[row, c] = t[c]
            R[row] += shift[q] + sj[q] - sig[act_idx[row - p]]
    return True


@njit(cache=True)
def _jacobian(Rw, R, NF, F, W, d, wj, act_idx, ell, start, stop, f, wfp):
    """The bordered system ``[[J, -1], [1^T G, 0]]`` and its two right-hand sides (the Newton
    step, the tangent's ``dDelta/dW``)."""
    p = ell.size
    m = p + act_idx.size
    J = np.zeros((m + 1, m + 1))
    for row in range(m):
        for k in range(act_idx.size):
            J[row, p + k] = Rw[row, act_idx[k]]
        J[row, m] = -1.0
    for k in range(act_idx.size):
        J[m, p + k] = 1.0
    for k in range(p):
        q = ell[k]
        dw = 1.5 * wj[q] / d[q]
        for row in range(m):
            s = 0.0
            for i in range(start[q], stop[q]):
                s += Rw[row, i] * (dw * (f[i] + wfp[i]))
            J[row, k] = s
        s = 0.0
        for i in range(start[q], stop[q]):
            s += wfp[i] * NF[i]
        J[k, k] += 1.0 + dw / wj[q] * s
        J[m, k] = dw
    rhs = np.zeros((m + 1, 2))
    for row in range(m):
        rhs[row, 0] = -R[row]
    rhs[m, 0] = W - F.sum()
    rhs[m, 1] = 1.0
    return J, rhs


@njit(cache=True)
def _check(branch, d, F, active, NF, e, delta, sig, sj, wj, line_mask, start, stop, point, e0, kp,
           w_max, cont, shift, xi_lo, xi_hi, tol_g, margin):
    """The complementarity and branch conditions at a converged state (as ``_check`` of the NumPy
    Newton); updates the state, True if anything changed."""
    gap = NF + e - delta
    may = line_mask.copy()
    changed = False
    for q in range(start.size):
        if not point[q]:
            continue
        a, b = start[q], stop[q]
        if branch[q] == ZERO:
            k0, best = a, np.inf
            for i in range(a, b):
                v = max(xi_lo[i], 0.0) - min(xi_hi[i], 0.0)
                if v < best:
                    k0, best = i, v
            excess = delta - e0[q] - NF[k0]
            if excess > tol_g:
                branch[q], d[q], changed = ELLIPSE, excess, True
        elif branch[q] == ELLIPSE:
            if cont[q] and wj[q] > w_max[q] + margin:
                branch[q], changed = BEYOND, True
                for i in range(a, b):
                    active[i] = F[i] > 0.0
        else:
            S = 0.0
            for i in range(a, b):
                S += F[i]
            if S <= w_max[q] - margin:
                branch[q], changed = ELLIPSE, True
                d[q] = (S / kp[q]) ** (2.0 / 3.0)
                for i in range(a, b):
                    active[i] = False
            else:
                for i in range(a, b):
                    gap[i] += shift[q] + sj[q] - sig[i]
                    may[i] = True
    for i in range(e.size):
        if may[i] and not active[i] and gap[i] < -tol_g:
            active[i] = True
            changed = True
    return changed


@njit(cache=True)
def _apply(sol, p, m, ell, act_idx, branch, d, F, active, start, stop):
    """Apply a Newton step; drop the slices (and pairs) it leaves without load."""
    for k in range(p):
        q = ell[k]
        d[q] += sol[k, 0]
        if d[q] <= 0.0:
            branch[q], d[q] = ZERO, 0.0
    for k in range(act_idx.size):
        i = act_idx[k]
        F[i] += sol[p + k, 0]
        if F[i] <= 0.0:
            active[i] = False
            F[i] = 0.0
    for q in range(start.size):
        if branch[q] == BEYOND and not active[start[q]:stop[q]].any():
            branch[q], d[q] = ZERO, 0.0


@njit(cache=True)
def _last_step(sol, p, ell, act_idx, d, F, wj, start, stop, kp, ext1, xi_lo, xi_hi, f, wfp):
    """Apply the converged (tiny) Newton step unless it would empty a contact."""
    for k in range(act_idx.size):
        if F[act_idx[k]] + sol[p + k, 0] <= 0.0:
            return
    for k in range(p):
        if d[ell[k]] + sol[k, 0] <= 0.0:
            return
    for k in range(act_idx.size):
        F[act_idx[k]] += sol[p + k, 0]
    for k in range(p):
        q = ell[k]
        d[q] += sol[k, 0]
        wj[q] = kp[q] * d[q] ** 1.5
        _shape(xi_lo, xi_hi, start[q], stop[q], ext1[q], wj[q], f, wfp)
        for i in range(start[q], stop[q]):
            F[i] = wj[q] * f[i]


@njit(cache=True)
def _loads(M, c_h, F, branch, d, wj, start, stop, kp, ext1, xi_lo, xi_hi, f, wfp):
    """The loads of the current branches, ``N`` (``M`` without the ellipse pairs' Hertz line term)
    and ``N F``; returns the ellipse pairs."""
    P = start.size
    ell = np.empty(P, dtype=np.int64)
    p = 0
    N = M.copy()
    for q in range(P):
        if branch[q] == ELLIPSE:
            ell[p] = q
            p += 1
            wj[q] = kp[q] * d[q] ** 1.5
            _shape(xi_lo, xi_hi, start[q], stop[q], ext1[q], wj[q], f, wfp)
            for i in range(start[q], stop[q]):
                F[i] = wj[q] * f[i]
                N[i, i] -= c_h[i]
        elif branch[q] == ZERO:
            F[start[q]:stop[q]] = 0.0
    return ell[:p], N, N @ F


@njit(cache=True)
def newton_kernel(M, e, c_h, W, x, has_x, start, stop, point, e0, kp, ext1, w_max, cont, shift,
                  xi_lo, xi_hi, tol, early, max_steps):
    """One position (module docstring): ``(ok, delta, loads, w_pairs, branch, tangent, steps)``.

    Parameters
    ----------
    M : ndarray (n, n)
        Compliance of the position's slices [m/N] (:class:`geardyn.mesh.point_newton.PositionProblem`).
    e, c_h : ndarray (n,)
        Initial gaps [m], Hertz line compliances [m/N].
    W : float
        Total load [N].
    x : ndarray (n,), has_x : bool
        Start loads [N] (used when ``has_x``; else ``W`` shared equally by the pairs).
    start, stop, point, e0, kp, ext1, w_max, cont, shift, xi_lo, xi_hi
        The pairs and their shape laws (module docstring; SI: m, N/m^1.5, m at 1 N, N, m).
    tol, early, max_steps
        ``NEWTON_TOL``, ``EARLY_CHECK`` (over ``W``), ``MAX_STEPS`` of the NumPy Newton.

    Returns
    -------
    ok : bool (False: no consistent state), delta [m], loads (n,) [N], w_pairs (P,) [N], branch (P,),
    tangent ``dW/d delta`` [N/m], steps.

    Notes
    -----
    The bordered system is solved by LAPACK's LU (``np.linalg.solve``: ``dgesv``, as in the NumPy
    Newton); a singular one (or one with non-finite entries) ends the solve without a result (as
    ``info != 0`` there; the caller then uses the fixed point)."""
    n, P = e.size, start.size
    branch, d, F, active = _start(W, x, has_x, start, stop, point, kp, w_max, cont)
    tol_g = 1e-12 * np.diag(M).max() * W
    line_mask = np.zeros(n, dtype=np.bool_)
    for q in range(P):
        if not point[q]:
            line_mask[start[q]:stop[q]] = True
    wj, sj, f, wfp, sig = np.zeros(P), np.zeros(P), np.zeros(n), np.zeros(n), np.zeros(n)
    for it in range(1, max_steps + 1):
        ell, N, NF = _loads(M, c_h, F, branch, d, wj, start, stop, kp, ext1, xi_lo, xi_hi, f, wfp)
        act_idx = np.nonzero(active)[0]
        p = ell.size
        m = p + act_idx.size
        Rw, R = _rows(N, NF, F, e, d, act_idx, ell, start, stop, e0, f)
        if not _beyond_rows(Rw, R, N, NF, F, act_idx, p, branch, start, stop, shift, sig, sj):
            break
        J, rhs = _jacobian(Rw, R, NF, F, W, d, wj, act_idx, ell, start, stop, f, wfp)
        try:
            sol = np.linalg.solve(J, rhs)
        except Exception:
            break
        step = 0.0
        for k in range(p, m):
            step = max(step, abs(sol[k, 0]))
        for k in range(p):
            step = max(step, abs(1.5 * wj[ell[k]] / d[ell[k]] * sol[k, 0]))
        delta = sol[m, 0]
        args = (e, delta, sig, sj, wj, line_mask, start, stop, point, e0, kp, w_max, cont, shift, xi_lo, xi_hi)
        if step <= tol * W:              # converged on this contact set: check it
            if not _check(branch, d, F, active, NF, *args, tol_g, 0.0):
                _last_step(sol, p, ell, act_idx, d, F, wj, start, stop, kp, ext1, xi_lo, xi_hi, f, wfp)
                w_pairs = np.empty(P)
                for q in range(P):
                    w_pairs[q] = wj[q] if branch[q] == ELLIPSE else F[start[q]:stop[q]].sum()
                return True, delta, F, w_pairs, branch, 1.0 / sol[m, 1], it
            continue
        if step <= early * W:            # nearly converged: clear violations first
            margin = 10.0 * step
            _check(branch, d, F, active, NF, *args, max(tol_g, margin * np.diag(M).max()), margin)
        _apply(sol, p, m, ell, act_idx, branch, d, F, active, start, stop)
    return False, 0.0, F, np.zeros(P), branch, 0.0, max_steps

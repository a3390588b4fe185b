r"""The exact load distribution of one mesh position for many gap vectors at once.

Over the hunting period every mesh position has the same compliance matrix ``C`` (the teeth are
alike; the errors only shift the flanks) and a different gap vector ``e_m`` per mesh. The contact
LCP of :mod:`geardyn.mesh.load_distribution`,

    g = C F + e_m - delta 1 >= 0,   F >= 0,   g F = 0,   1^T F = W,

is solved for all meshes together (:func:`solve_batch`). On a working set ``A`` (complement ``I``)

    delta = (W + 1^T C_AA^-1 e_A) / (1^T C_AA^-1 1),   F_A = C_AA^-1 (delta 1 - e_A),

and ``C_AA^-1 r`` comes from the one factorisation of the position, ``H = C^-1``, by the Schur
complement of the few points out of contact,

    C_AA^-1 r = H_AA r - H_AI (H_II)^-1 H_IA r,

a batched solve of size ``|I|`` per mesh (when ``|I| > |A|``, ``C_AA`` is solved directly instead,
batched too). The points ``I0`` out of every mesh's set are eliminated once per round for all meshes,
``H0 = H - H_:I0 (H_I0I0)^-1 H_I0:`` (on the other points the inverse of their compliance), so that each
mesh's small system has only its own points out of contact beyond them, ``I \ I0`` (about half of
``I`` over the hunting period of the paper's pair). The right-hand sides ``[1, e_m]`` of all meshes
are the columns of one matrix product with ``H0``. The contact sets of the meshes differ (with ISO
grade-6 errors 60-120 distinct sets among the 147 meshes of a position), so a factorisation per
distinct set would not be shared much; the base set is what they do share. Each mesh's set is updated by block pivoting: all points with a negative load are
dropped and all inactive points with a negative gap (at the loads clipped to zero) are added at once
(after :data:`SIMULTANEOUS_ROUNDS` rounds the gaps only once no load is negative). A
mesh is done when the KKT conditions hold to the tolerance of the exact solver (loads ``>= -tol W``,
gaps ``>= -tol scale``, ``scale = max(C_kk) W + spread(e)``): the solution of this strictly convex
problem is unique, so it is the exact solver's. A mesh whose sets cycle is handed to the exact
active-set solver (:func:`geardyn.mesh.load_distribution.solve_load_distribution`, warm-started from
its last set) after ``max_rounds`` rounds; the count is reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .load_distribution import solve_load_distribution

__all__ = ["BatchSolution", "set_solve", "solve_batch"]

_BUCKETS = (0, 8, 16, 32, 64, 128, 256, 512, 1 << 30)
"""Sizes of the small systems solved together (a system of ``k`` unknowns goes to the first bucket >= k)."""

MAX_ROUNDS = 30
"""Block-pivoting rounds before a mesh is handed to the exact active-set solver."""

SIMULTANEOUS_ROUNDS = 5
"""Rounds in which a mesh drops its negative loads and adds its violated gaps at once; after them the gaps are
added only once no load is negative (the slower rule that cycles less)."""


@dataclass(frozen=True)
class BatchSolution:
    """Load distributions of one position for M gap vectors.

    Attributes
    ----------
    loads : ndarray (M, n)
        Point loads [N].
    approach : ndarray (M,)
        ``delta`` [m].
    tangent : ndarray (M,)
        ``1^T C_LL^-1 1`` on the loaded points [N/m].
    active : ndarray of bool (M, n)
        Final working sets.
    rounds : ndarray of int (M,)
        Block solves of each mesh.
    fallback : int
        Meshes solved by the exact active-set solver instead.
    scale : ndarray (M,)
        The gap scale of the tolerance, ``max(C_kk) W + spread(e)`` [m].
    """

    loads: NDArray[np.float64]
    approach: NDArray[np.float64]
    tangent: NDArray[np.float64]
    active: NDArray[np.bool_]
    rounds: NDArray[np.int64]
    fallback: int
    scale: NDArray[np.float64] | None = None


def _padded(sets: NDArray[np.bool_], want: bool) -> tuple[NDArray[np.intp], NDArray[np.bool_]]:
    """Indices (T, k) of the points with ``sets == want`` of each row, padded (``valid`` False)."""
    count = (sets == want).sum(axis=1)
    k = int(count.max()) if count.size else 0
    order = np.argsort(sets != want, axis=1, kind="stable")[:, :k]
    return order, np.arange(k)[None, :] < count[:, None]


def _sub_solve(M: NDArray[np.float64], idx: NDArray[np.intp], valid: NDArray[np.bool_],
               rhs: NDArray[np.float64]) -> NDArray[np.float64]:
    """``M[idx, idx]^-1 rhs`` row by row (T, k, c) on the ``valid`` entries (the padding: an uncoupled identity
    block, gathered from ``M`` bordered by unit points, one for each padded column; its entries of the result
    are not meaningful)."""
    n, K = M.shape[0], idx.shape[1]
    count = valid.sum(axis=1)
    out = np.zeros(rhs.shape)
    aug = np.zeros((n + K, n + K))
    aug[:n, :n] = M
    aug[n:, n:] = np.eye(K)
    idx = np.where(valid, idx, n + np.arange(K)[None, :])
    groups = np.searchsorted(np.asarray(_BUCKETS), count)     # rows of similar size together: little padding
    for g in np.unique(groups[count > 0]):
        sel = np.flatnonzero(groups == g)
        k = int(count[sel].max())
        ii = idx[sel, :k]
        out[sel, :k] = np.linalg.solve(aug[ii[:, :, None], ii[:, None, :]], rhs[sel, :k])
    return out


def _apply(A: NDArray[np.float64], X: NDArray[np.float64]) -> NDArray[np.float64]:
    """``A @ X[t]`` for every row ``t`` of ``X`` (T, n, c) as one matrix product (n, n) x (n, T c)."""
    T, n, c = X.shape
    return (A @ X.transpose(1, 0, 2).reshape(n, T * c)).reshape(n, T, c).transpose(1, 0, 2)


def _base_inverse(H: NDArray[np.float64], sets: NDArray[np.bool_]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """``(H0, I0)``: the points ``I0`` out of every working set of ``sets`` (T, n) and ``H0`` (n, n), whose block
    on the other points ``B`` is ``C_BB^-1 = H_BB - H_BI0 (H_I0I0)^-1 H_I0B`` (its rows and columns ``I0``
    are not used). Each row's Schur complement then only needs its inactive points outside ``I0``."""
    common = ~sets.any(axis=0)
    if not common.any() or common.all():
        return H, np.zeros(H.shape[0], dtype=bool)
    X = H[:, common]
    H0 = H - X @ np.linalg.solve(X[common], X.T)
    return 0.5 * (H0 + H0.T), common


def set_solve(C: NDArray[np.float64], H: NDArray[np.float64], sets: NDArray[np.bool_],
              R: NDArray[np.float64]) -> NDArray[np.float64]:
    """``C_AA^-1 R_A`` for the working set of each row (zero outside it).

    Parameters
    ----------
    C, H : ndarray (n, n)
        The compliance matrix and its inverse.
    sets : ndarray of bool (T, n)
    R : ndarray (T, n, c)
        Right-hand sides.

    Returns
    -------
    ndarray (T, n, c)
    """
    T, n, c = R.shape
    out = np.zeros((T, n, c))
    if T == 0:
        return out
    n_a = sets.sum(axis=1)
    schur = n - n_a <= n_a
    if schur.any():
        s, r = sets[schur], R[schur]
        H0, common = _base_inverse(H, s)
        y = _apply(H0, np.where(s[:, :, None], r, 0.0))
        I, valid = _padded(s | common[None, :], False)
        if I.shape[1]:
            t = _sub_solve(H0, I, valid, np.take_along_axis(y, I[:, :, None], axis=1))
            z = np.zeros_like(y)                       # t scattered onto the inactive points
            rows = np.broadcast_to(np.arange(s.shape[0])[:, None], I.shape)
            z[rows[valid], I[valid]] = t[valid]
            y = y - _apply(H0, z)
        out[schur] = np.where(s[:, :, None], y, 0.0)
    if (~schur).any():
        s, r = sets[~schur], R[~schur]
        A, valid = _padded(s, True)
        x = _sub_solve(C, A, valid, np.take_along_axis(r, A[:, :, None], axis=1))
        full = np.zeros((s.shape[0], n, c))
        rows = np.broadcast_to(np.arange(s.shape[0])[:, None], A.shape)
        full[rows[valid], A[valid]] = x[valid]
        out[~schur] = full
    return out


def _schur_columns(H: NDArray[np.float64], sets: NDArray[np.bool_],
                   E: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``u = C_AA^-1 1`` and ``v = C_AA^-1 e_A`` (T, n; zero outside the sets) by the Schur complement of the
    base inverse (:func:`_base_inverse`), the right-hand sides of all rows as the columns of one matrix
    product (layout (n, T, 2): no transposed copies)."""
    T, n = sets.shape
    H0, common = _base_inverse(H, sets)
    m = sets.T.astype(float)
    R = np.empty((n, T, 2))
    R[:, :, 0] = m
    R[:, :, 1] = E.T * m
    Y = (H0 @ R.reshape(n, 2 * T)).reshape(n, T, 2)
    rows, cols = np.nonzero(~sets & ~common[None, :])      # each row's points out of its set, beyond the base
    if rows.size:
        count = np.bincount(rows, minlength=T)
        pos = np.arange(rows.size) - (np.cumsum(count) - count)[rows]
        k = int(count.max())
        idx, valid, rhs = np.zeros((T, k), np.intp), np.zeros((T, k), bool), np.zeros((T, k, 2))
        idx[rows, pos], valid[rows, pos], rhs[rows, pos] = cols, True, Y[cols, rows]
        t = _sub_solve(H0, idx, valid, rhs)
        Z = np.zeros((n, T, 2))
        Z[cols, rows] = t[rows, pos]
        Y -= (H0 @ Z.reshape(n, 2 * T)).reshape(n, T, 2)
    return Y[:, :, 0].T * sets, Y[:, :, 1].T * sets


def _loads(C: NDArray[np.float64], H: NDArray[np.float64], sets: NDArray[np.bool_], E: NDArray[np.float64],
           W: float) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(F (T, n), delta (T,), 1^T C_AA^-1 1 (T,))`` on the working sets (the Schur complement for the rows
    with at most as many points out of the set as in it, :func:`set_solve` for the others)."""
    n_a = sets.sum(axis=1)
    schur = sets.shape[1] - n_a <= n_a
    if schur.all():
        u, v = _schur_columns(H, sets, E)
    else:
        x = set_solve(C, H, sets, np.stack([np.ones_like(E), E], axis=2))
        u, v = x[:, :, 0], x[:, :, 1]
        if schur.any():
            u[schur], v[schur] = _schur_columns(H, sets[schur], E[schur])
    su = u.sum(axis=1)
    delta = (W + v.sum(axis=1)) / su
    return np.where(sets, delta[:, None] * u - v, 0.0), delta, su


def solve_batch(C: NDArray[np.float64], E: NDArray[np.float64], W: float, candidates: NDArray[np.bool_],
                tol: float = 1e-12, max_rounds: int = MAX_ROUNDS,
                inverse: NDArray[np.float64] | None = None) -> BatchSolution:
    """Exact load distributions of one position for every row of ``E`` (module docstring).

    Parameters
    ----------
    C : ndarray (n, n)
        Compliance matrix of the position's points [m/N] (symmetric positive definite).
    E : ndarray (M, n)
        Finite gaps of the points in each mesh [m].
    W : float
        Total load [N].
    candidates : ndarray of bool (M, n)
        Initial working sets (e.g. the previous position's contact sets plus the new points).
    inverse : ndarray (n, n), optional
        ``C^-1`` (symmetric) if known (:meth:`geardyn.mesh.systems.PositionSystems.inverse`).
    """
    M, n = E.shape
    if inverse is None:
        H = np.linalg.inv(C)
        H = 0.5 * (H + H.T)
    else:
        H = inverse
    scale = float(np.max(np.diag(C))) * W + (E.max(axis=1) - E.min(axis=1)) + 1e-300
    A = np.array(candidates, dtype=bool, copy=True)
    F, delta, tangent = np.zeros((M, n)), np.zeros(M), np.zeros(M)
    rounds = np.zeros(M, dtype=np.int64)
    done = np.zeros(M, dtype=bool)
    for r in range(max_rounds):
        todo = np.flatnonzero(~done)
        if todo.size == 0:
            break
        S = A[todo]
        empty = ~S.any(axis=1)
        S[empty, np.argmin(E[todo[empty]], axis=1)] = True
        Ft, dt, su = _loads(C, H, S, E[todo], W)
        rounds[todo] += 1
        neg = (Ft < -tol * W) & S
        bad = neg.any(axis=1)
        Fo = np.maximum(Ft, 0.0)
        g = Fo @ C + E[todo] - dt[:, None]
        viol = (g < -tol * scale[todo, None]) & ~S
        if r >= SIMULTANEOUS_ROUNDS:
            viol[bad] = False
        more = viol.any(axis=1)
        S &= ~neg
        S |= viol
        A[todo] = S
        fin = np.flatnonzero(~bad & ~more)
        m = todo[fin]
        F[m], delta[m], tangent[m], done[m] = Fo[fin], dt[fin], su[fin], True
        zero = m[((F[m] <= 0.0) & A[m]).any(axis=1)]            # a point of the set at exactly zero load
        if zero.size:
            tangent[zero] = _loads(C, H, F[zero] > 0.0, E[zero], W)[2]
    rest = np.flatnonzero(~done)
    for m in rest:
        sol = solve_load_distribution(C, E[m], W, tol=tol, initial_active=A[m] if A[m].any() else None)
        F[m], delta[m], A[m] = sol.loads, sol.approach, sol.active
        tangent[m] = _loads(C, H, (sol.loads > 0.0)[None], E[m][None], W)[2][0]
    return BatchSolution(loads=F, approach=delta, tangent=tangent, active=A, rounds=rounds, fallback=int(rest.size),
                         scale=scale)

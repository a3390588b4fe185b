r"""All positions of a point-contact mesh cycle solved together: the Newton method of
:mod:`geardyn.mesh.point_newton` batched over the positions (``docs/point_contact.md``, section 8).

The equations, unknowns, branches (ellipse, unloaded, continued line law beyond ``w_max``) and
contact-set updates are those of :func:`geardyn.mesh.point_newton.solve_point_position`, written on
padded arrays: every position's slices in the order of its compliance matrix, padded to the largest
position (``n`` slots), the tooth pairs as ``P`` columns, branches and contact sets as integer and
boolean arrays. One Newton step for all unconverged positions at once:

* the ellipse load shapes of every ellipse pair (one vectorised expression over slots and positions);
* ``N F`` and ``T = Phi N`` (``Phi``: each pair's load shares, the ellipse's shape ``f`` or the
  continued line law's ``F_j / S_j``), from which the residuals and the exact Jacobian of every row
  type follow (a line slice ``N[a, :]``; a slice of a pair beyond its fit limit ``T_j`` plus its own
  block; an ellipse pair ``T_j``; the columns of an ellipse pair's approach ``d_j``: ``N G`` and
  ``T G`` with ``G = dF/d d``);
* the unknowns compacted (loaded slices first), the bordered systems of all positions solved by one
  ``np.linalg.solve`` (two right-hand sides: the step and the tangent's ``dDelta/dW``);
* the contact-set and branch checks of :func:`~geardyn.mesh.point_newton` vectorised.

Every position starts from the load ``W`` shared equally by its pairs (the default start of
:func:`solve_point_position`: no position needs its neighbour's solution). A position that is not
converged after :data:`BATCH_STEPS` steps, or whose system is singular, is marked failed; the cycle
then solves it with the sequential solver (counted in the details). The tolerances are those of
the sequential solver (:data:`~geardyn.mesh.point_newton.NEWTON_TOL`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .point_newton import EARLY_CHECK, NEWTON_TOL
from .point_pairs import PointPair

__all__ = ["BATCH_STEPS", "BatchedPositions", "BatchedSolution", "batched_positions", "solve_batched"]

BATCH_STEPS = 8
"""Newton steps of the batched solve before a position is left to the sequential solver (which
starts from the previous position's loads: a few steps where the equal-share start needs more)."""
GROUPS = 3
"""The live positions are solved in this many groups of similar size (less padding)."""

ZERO, ELLIPSE, BEYOND = 0, 1, 2


@dataclass(frozen=True, eq=False)
class BatchedPositions:
    """Torque-independent padded arrays of the positions with a point pair (``B`` positions, ``n``
    slots, ``P`` pairs).

    Attributes
    ----------
    pos : ndarray of int (B,)
        Mesh positions.
    M : ndarray (B, n, n)
        Compliance of the slots [m/N] (scaled as the cycle uses it; padding zero).
    c_h, e : ndarray (B, n)
        Hertz line compliance [m/N] and initial gap [m] of each slot.
    pair : ndarray of int (B, n)
        Pair of each slot (0 for padding); ``valid`` the real slots; ``onehot`` (B, n, P).
    xi_lo, xi_hi : ndarray (B, n)
        Slice ends along the line relative to the contact point of a point pair [m].
    has_pp : ndarray of bool (B, P)
        Pairs with a point contact; ``kp``, ``e0``, ``ext1``, ``w_max`` their laws (1 elsewhere).
    k0 : ndarray of int (B, P)
        Slot of the slice nearest the contact point (re-entry of an unloaded ellipse pair).
    n_slots : ndarray of int (B,)
        Real slots per position; ``diag`` the largest diagonal entry of ``M``.
    point : list of dict
        The :class:`PointPair` of each position (their continued line laws and offsets).
    """

    pos: NDArray[np.intp]
    M: NDArray[np.float64]
    c_h: NDArray[np.float64]
    e: NDArray[np.float64]
    pair: NDArray[np.intp]
    valid: NDArray[np.bool_]
    onehot: NDArray[np.float64]
    xi_lo: NDArray[np.float64]
    xi_hi: NDArray[np.float64]
    has_pp: NDArray[np.bool_]
    kp: NDArray[np.float64]
    e0: NDArray[np.float64]
    ext1: NDArray[np.float64]
    w_max: NDArray[np.float64]
    k0: NDArray[np.intp]
    n_slots: NDArray[np.intp]
    diag: NDArray[np.float64]
    point: list[dict[int, PointPair]]


@dataclass(frozen=True)
class BatchedSolution:
    """Result of :func:`solve_batched` (per batched position).

    ``ok`` converged positions; ``delta`` approach [m]; ``loads`` (B, n) slot loads [N];
    ``w_pairs`` (B, P) pair loads [N]; ``beyond`` (B, P) pairs on the continued line law;
    ``tangent`` dW/d delta [N/m]; ``iterations`` Newton steps.
    """

    ok: NDArray[np.bool_]
    delta: NDArray[np.float64]
    loads: NDArray[np.float64]
    w_pairs: NDArray[np.float64]
    beyond: NDArray[np.bool_]
    tangent: NDArray[np.float64]
    iterations: NDArray[np.int64]


# long function: one pass filling the padded arrays position by position
def batched_positions(problems: list[tuple[int, Any]], n_pairs: int) -> BatchedPositions:
    """The padded arrays of the positions ``problems`` = ``[(i, PositionProblem), ...]``."""
    B = len(problems)
    n = max(p.e.size for _, p in problems)
    M = np.zeros((B, n, n))
    c_h, e, xi_lo, xi_hi = (np.zeros((B, n)) for _ in range(4))
    pair = np.zeros((B, n), dtype=np.intp)
    valid = np.zeros((B, n), dtype=bool)
    has_pp = np.zeros((B, n_pairs), dtype=bool)
    kp, e0, ext1, w_max = (np.ones((B, n_pairs)) for _ in range(4))
    k0 = np.zeros((B, n_pairs), dtype=np.intp)
    n_slots = np.zeros(B, dtype=np.intp)
    for b, (_, prob) in enumerate(problems):
        m = prob.e.size
        n_slots[b] = m
        M[b, :m, :m] = prob.M
        c_h[b, :m], e[b, :m] = prob.c_h, prob.e
        valid[b, :m] = True
        for j, r in prob.rows.items():
            pair[b, r] = j
            pp = prob.point.get(j)
            if pp is None:
                continue
            has_pp[b, j] = True
            kp[b, j], e0[b, j], ext1[b, j], w_max[b, j] = pp.kp, pp.e0, pp.ext1, pp.w_max
            xi_lo[b, r], xi_hi[b, r] = pp.xi_lo, pp.xi_hi
            k0[b, j] = r.start + int(np.argmin(np.maximum(pp.xi_lo, 0) - np.minimum(pp.xi_hi, 0)))
    onehot = (pair[:, :, None] == np.arange(n_pairs)) & valid[:, :, None]
    diag = np.max(np.diagonal(M, axis1=1, axis2=2), axis=1)
    return BatchedPositions(pos=np.array([i for i, _ in problems], dtype=np.intp), M=M, c_h=c_h, e=e, pair=pair,
                            valid=valid, onehot=onehot.astype(float), xi_lo=xi_lo, xi_hi=xi_hi, has_pp=has_pp,
                            kp=kp, e0=e0, ext1=ext1, w_max=w_max, k0=k0, n_slots=n_slots, diag=diag,
                            point=[p.point for _, p in problems])


@dataclass
class _State:
    """Branches, ellipse approaches, slot loads and contact sets of the live positions."""

    branch: NDArray[np.int64]      # (B, P)
    d: NDArray[np.float64]         # (B, P)
    F: NDArray[np.float64]         # (B, n)
    active: NDArray[np.bool_]      # (B, n)


def _start(bp: BatchedPositions, cont: NDArray[np.bool_], W: float) -> _State:
    """``W`` shared equally by the pairs of each position (:func:`point_newton._start` without loads)."""
    present = bp.onehot.sum(axis=1)                                   # slots per pair (B, P)
    n_present = (present > 0).sum(axis=1)
    w0 = W / n_present[:, None]
    x = np.where(bp.valid, (w0 / np.maximum(present, 1))[np.arange(bp.pos.size)[:, None], bp.pair], 0.0)
    ell = bp.has_pp & ~(cont & (w0 > bp.w_max))
    branch = np.where(ell, ELLIPSE, np.where(bp.has_pp, BEYOND, -1))
    d = np.where(ell, (w0 / bp.kp) ** (2.0 / 3.0), 0.0)
    active = bp.valid & ~_take(ell, bp.pair)
    return _State(branch=branch, d=d, F=np.where(active, x, 0.0), active=active)


def _take(a: NDArray[Any], idx: NDArray[np.intp]) -> NDArray[Any]:
    """``a[b, idx[b, k]]`` (per-pair values at the slots)."""
    return np.take_along_axis(a, idx, axis=1)


def _shapes(bp: BatchedPositions, li: NDArray[np.intp], st: _State, ell: NDArray[np.bool_]) -> tuple:
    """Ellipse loads ``w`` (B, P) and, on the slots of the ellipse pairs, the load shape ``f`` and
    ``w df/dW`` (as :func:`point_newton._shape`); the slot mask of the ellipse pairs."""
    pair = bp.pair[li]
    w = np.where(ell, bp.kp[li] * np.maximum(st.d, 0.0) ** 1.5, 0.0)
    ell_slot = _take(ell, pair) & bp.valid[li]
    c = np.where(ell_slot, _take(bp.ext1[li] * np.cbrt(w), pair), 1.0)
    lo = np.clip(bp.xi_lo[li] / c, -1.0, 1.0)
    hi = np.clip(bp.xi_hi[li] / c, -1.0, 1.0)
    g = np.where(ell_slot, (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.0, 0.0)
    q = np.where(ell_slot, lo * (1.0 - lo * lo) - hi * (1.0 - hi * hi), 0.0)
    oh = bp.onehot[li]
    gs = np.einsum("bn,bnp->bp", g, oh)
    qs = np.einsum("bn,bnp->bp", q, oh)
    gs_s = _take(np.where(gs > 0, gs, 1.0), pair)
    f = g / gs_s
    wfp = (q - f * _take(qs, pair)) / (3.0 * gs_s)
    return w, f, wfp, ell_slot


# long function: the residuals and exact Jacobian of every row type, on the compacted unknowns
def _assemble(bp: BatchedPositions, li: NDArray[np.intp], st: _State, W: float, shift: NDArray[np.float64]) -> tuple:
    """The bordered Newton systems of the live positions ``li`` (module docstring) and what the
    checks need."""
    B, P = li.size, bp.kp.shape[1]
    ell = st.branch == ELLIPSE
    beyond = st.branch == BEYOND
    w, f, wfp, ell_slot = _shapes(bp, li, st, ell)
    pair = bp.pair[li]
    F = np.where(ell_slot, _take(w, pair) * f, st.F)
    F = np.where(_take(st.branch == ZERO, pair) & bp.valid[li], 0.0, F)
    st.F = F
    M, oh = bp.M[li], bp.onehot[li]
    ch_ell = bp.c_h[li] * ell_slot                       # N = M - diag(c_h) on the ellipse slots
    NF = np.einsum("bij,bj->bi", M, F) - ch_ell * F
    S = np.einsum("bn,bnp->bp", F, oh)
    S_safe = np.where(S > 0, S, 1.0)
    Phi = np.swapaxes(oh * (F[:, :, None] / S_safe[:, None, :]), 1, 2)             # (B, P, n)
    T = Phi @ M - Phi * ch_ell[:, None, :]
    dw = np.where(ell, 1.5 * w / np.where(ell, st.d, 1.0), 0.0)
    G = oh * (_take(dw, pair) * (f + wfp) * ell_slot)[:, :, None]            # dF/dd (B, n, P)
    NG = M @ G - ch_ell[:, :, None] * G
    TG = T @ G
    PhiNF = np.einsum("bpn,bn->bp", Phi, NF)
    sj = PhiNF - S * np.einsum("bpn,bpn->bp", Phi, T)
    wfpNF = np.einsum("bn,bnp->bp", wfp * NF, oh)
    # compacted unknowns: the loaded slots first
    order = np.argsort(~st.active, axis=1, kind="stable")
    ma = max(int(st.active.sum(axis=1).max()), 1)
    ua = order[:, :ma]
    va = _take(st.active, ua)
    ja = _take(pair, ua)
    bi = np.arange(B)[:, None]
    Mg = M[bi[:, :, None], ua[:, :, None], ua[:, None, :]]
    Tc = np.take_along_axis(T, ua[:, None, :], axis=2)                              # (B, P, ma)
    T_row = np.take_along_axis(Tc, ja[:, :, None], axis=1)                          # (B, ma, ma)
    S_row, sj_row, sh_row = _take(S_safe, ja), _take(sj, ja), _take(shift[li], ja)
    brow = _take(beyond, ja) & va
    same = ja[:, :, None] == ja[:, None, :]
    NFc = _take(NF, ua)
    Jaa = np.where(brow[:, :, None], T_row + same * (Mg + (NFc[:, None, :] - sj_row[:, :, None]) / S_row[:, :, None]
                                                      - 2.0 * T_row), Mg)
    K = ma + P + 1
    J = np.zeros((B, K, K))
    vv = va[:, :, None] & va[:, None, :]
    J[:, :ma, :ma] = np.where(vv, Jaa, 0.0)
    ee = ell[:, :, None] & ell[:, None, :]
    Jae = np.where(brow[:, :, None], np.take_along_axis(TG, ja[:, :, None], axis=1), _take(NG, ua[:, :, None]))
    J[:, :ma, ma:ma + P] = np.where(va[:, :, None] & ell[:, None, :], Jae, 0.0)
    J[:, ma:ma + P, :ma] = np.where(ell[:, :, None] & va[:, None, :], Tc, 0.0)
    own = 1.0 + dw / np.where(ell, w, 1.0) * wfpNF
    J[:, ma:ma + P, ma:ma + P] = np.where(ee, TG, 0.0) + np.where(ell, own, 0.0)[:, :, None] * np.eye(P)
    J[:, :ma, K - 1] = -1.0 * va
    J[:, ma:ma + P, K - 1] = -1.0 * ell
    J[:, K - 1, :ma] = va
    J[:, K - 1, ma:ma + P] = dw
    idx = np.arange(ma)
    J[:, idx, idx] += ~va                               # unused slots and pairs: identity rows
    J[:, ma + np.arange(P), ma + np.arange(P)] += ~ell
    ec = _take(bp.e[li], ua)
    Ra = np.where(brow, ec + sh_row + sj_row + S_row * np.take_along_axis(Tc, ja[:, None, :], axis=1)[:, 0, :],
                  NFc + ec)
    Re = bp.e0[li] + st.d + PhiNF
    rhs = np.zeros((B, K, 2))
    rhs[:, :ma, 0] = -np.where(va, Ra, 0.0)
    rhs[:, ma:ma + P, 0] = -np.where(ell, Re, 0.0)
    rhs[:, K - 1, 0] = W - F.sum(axis=1)
    rhs[:, K - 1, 1] = 1.0
    T_slot = np.take_along_axis(T, pair[:, None, :], axis=1)[:, 0, :]
    bad = (beyond & ~(S > 0)).any(axis=1)
    return J, rhs, dict(ua=ua, va=va, ma=ma, ell=ell, w=w, dw=dw, NF=NF, S=S, sj=sj, T_slot=T_slot, bad=bad)


def _solve(J: NDArray[np.float64], rhs: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """All systems at once; one by one (singular ones marked) if the batch fails."""
    try:
        return np.linalg.solve(J, rhs), np.zeros(J.shape[0], dtype=bool)
    except np.linalg.LinAlgError:
        out = np.zeros_like(rhs)
        sing = np.zeros(J.shape[0], dtype=bool)
        for b in range(J.shape[0]):
            try:
                out[b] = np.linalg.solve(J[b], rhs[b])
            except np.linalg.LinAlgError:
                sing[b] = True
        return out, sing


def _check(bp: BatchedPositions, li: NDArray[np.intp], st: _State, a: dict, delta: NDArray[np.float64],
           tol_g: NDArray[np.float64], margin: NDArray[np.float64], shift: NDArray[np.float64],
           cont: NDArray[np.bool_], run: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The complementarity and branch conditions of :func:`point_newton._check` at the positions
    ``run``: updates ``st`` there and returns where something changed."""
    pair, valid = bp.pair[li], bp.valid[li]
    NF, S, br = a["NF"], a["S"], st.branch
    r2 = run[:, None]
    excess = delta[:, None] - bp.e0[li] - np.take_along_axis(NF, bp.k0[li], axis=1)
    enter = r2 & (br == ZERO) & (excess > tol_g[:, None])
    to_beyond = r2 & (br == ELLIPSE) & cont[li] & (a["w"] > bp.w_max[li] + margin[:, None])
    back = r2 & (br == BEYOND) & (S <= bp.w_max[li] - margin[:, None])
    stay = (br == BEYOND) & ~back
    st.d = np.where(enter, excess, np.where(back, (np.maximum(S, 0.0) / bp.kp[li]) ** (2.0 / 3.0), st.d))
    st.branch = np.where(enter | back, ELLIPSE, np.where(to_beyond, BEYOND, br))
    slot_beyond = _take(to_beyond, pair) & valid
    active = np.where(slot_beyond, st.F > 0.0, st.active) & ~(_take(back, pair) & valid)
    stay_slot = _take(stay, pair) & valid
    gap = np.where(stay_slot, bp.e[li] - delta[:, None] + _take(shift[li] + a["sj"], pair) + _take(S, pair) * a["T_slot"],
                   NF + bp.e[li] - delta[:, None])
    may = (valid & ~_take(bp.has_pp[li], pair)) | stay_slot
    viol = r2 & may & ~active & (gap < -tol_g[:, None])
    st.active = active | viol
    return enter.any(axis=1) | to_beyond.any(axis=1) | back.any(axis=1) | viol.any(axis=1)


def _update(st: _State, a: dict, sol: NDArray[np.float64], rows: NDArray[np.bool_], onehot: NDArray[np.float64]) -> None:
    """The Newton step at ``rows`` (negative loads dropped, emptied pairs unloaded)."""
    ua, va, ma, ell = a["ua"], a["va"], a["ma"], a["ell"]
    P = ell.shape[1]
    r2 = rows[:, None]
    d = st.d + np.where(ell & r2, sol[:, ma:ma + P, 0], 0.0)
    zero = ell & r2 & (d <= 0.0)
    st.branch = np.where(zero, ZERO, st.branch)
    st.d = np.where(zero, 0.0, d)
    bi = np.arange(ua.shape[0])[:, None]
    Fa = st.F[bi, ua] + np.where(va & r2, sol[:, :ma, 0], 0.0)
    neg = va & r2 & (Fa <= 0.0)
    st.F[bi, ua] = np.where(neg, 0.0, Fa)
    act = st.active[bi, ua]
    st.active[bi, ua] = act & ~neg
    emptied = (st.branch == BEYOND) & (np.einsum("bn,bnp->bp", st.active * 1.0, onehot) == 0) & neg.any(axis=1)[:, None]
    st.branch = np.where(emptied, ZERO, st.branch)
    st.d = np.where(emptied, 0.0, st.d)


def _last_step(bp: BatchedPositions, li: NDArray[np.intp], st: _State, a: dict,
               sol: NDArray[np.float64]) -> NDArray[np.float64]:
    """Apply the converged (tiny) step unless it would empty a contact (``point_newton._last_step``);
    returns the pair loads (B, P)."""
    ua, va, ma, ell = a["ua"], a["va"], a["ma"], a["ell"]
    P = ell.shape[1]
    bi = np.arange(ua.shape[0])[:, None]
    new = st.F[bi, ua] + np.where(va, sol[:, :ma, 0], 0.0)
    dj = st.d + np.where(ell, sol[:, ma:ma + P, 0], 0.0)
    ok = ~((va & (new <= 0.0)).any(axis=1) | (ell & (dj <= 0.0)).any(axis=1))
    st.F[bi, ua] = np.where(ok[:, None] & va, new, st.F[bi, ua])
    st.d = np.where(ok[:, None] & ell, dj, st.d)
    w, f, _, ell_slot = _shapes(bp, li, st, ell)
    st.F = np.where(ell_slot, _take(w, bp.pair[li]) * f, st.F)
    S = np.einsum("bn,bnp->bp", st.F, bp.onehot[li])
    return np.where(ell, w, S)


def solve_batched(bp: BatchedPositions, W: float, cont: NDArray[np.bool_], shift: NDArray[np.float64]
                  ) -> BatchedSolution:
    """The Newton solution of every position of ``bp`` at the load ``W`` [N].

    ``cont`` (B, P): point pairs that continue with their line law beyond ``w_max`` (``w_max < W``);
    ``shift`` (B, P): their offsets [m] (:attr:`PointPair.shift`; nan: computed here when a pair
    first passes its fit limit, written into the array). Positions not converged in
    :data:`BATCH_STEPS` steps have ``ok`` False.
    """
    B0, n = bp.e.shape
    P = bp.kp.shape[1]
    st = _start(bp, cont, W)
    out = BatchedSolution(ok=np.zeros(B0, dtype=bool), delta=np.full(B0, np.nan), loads=np.zeros((B0, n)),
                          w_pairs=np.zeros((B0, P)), beyond=np.zeros((B0, P), dtype=bool), tangent=np.full(B0, np.nan),
                          iterations=np.zeros(B0, dtype=np.int64))
    live = np.arange(B0)
    for it in range(1, BATCH_STEPS + 1):
        if live.size == 0:
            break
        for b, j in zip(*np.nonzero((st.branch[live] == BEYOND) & np.isnan(shift[live]))):
            shift[live[b], j] = bp.point[live[b]][j].shift          # computed when first needed
        by_size = live[np.argsort(st.active[live].sum(axis=1), kind="stable")]
        groups = np.array_split(by_size, GROUPS if live.size >= 4 * GROUPS else 1)
        live = np.sort(np.concatenate([g[_step(bp, st, g, it, W, cont, shift, out)] for g in groups]))
    return out


# long function: one Newton step of a group (assembly, solve, checks, the converged positions out, update)
def _step(bp: BatchedPositions, st: _State, live: NDArray[np.intp], it: int, W: float, cont: NDArray[np.bool_],
          shift: NDArray[np.float64], out: BatchedSolution) -> NDArray[np.bool_]:
    """One step at the positions ``live``; returns which of them go on."""
    P = bp.kp.shape[1]
    sub = _State(branch=st.branch[live], d=st.d[live], F=st.F[live], active=st.active[live])
    J, rhs, a = _assemble(bp, live, sub, W, shift)
    sol, sing = _solve(J, rhs)
    ma, K = a["ma"], J.shape[1]
    step = np.maximum(np.max(np.abs(sol[:, :ma, 0]) * a["va"], axis=1),
                      np.max(np.abs(a["dw"] * sol[:, ma:ma + P, 0]) * a["ell"], axis=1))
    delta = sol[:, K - 1, 0]
    fail = sing | a["bad"] | ~np.isfinite(step) | ~np.isfinite(delta)
    conv = ~fail & (step <= NEWTON_TOL * W)
    early = ~fail & ~conv & (step <= EARLY_CHECK * W)
    margin = np.where(early, 10.0 * step, 0.0)
    tol_g = 1e-12 * bp.diag[live] * W
    tol = np.where(early, np.maximum(tol_g, margin * bp.diag[live]), tol_g)
    changed = _check(bp, live, sub, a, delta, tol, margin, shift, cont, conv | early)
    done = conv & ~changed
    if done.any():
        k = np.flatnonzero(done)
        fin = _State(branch=sub.branch[k], d=sub.d[k], F=sub.F[k], active=sub.active[k])
        ak = {key: (v[k] if isinstance(v, np.ndarray) and v.ndim and v.shape[0] == live.size else v)
              for key, v in a.items()}
        w_pairs = _last_step(bp, live[k], fin, ak, sol[k])
        g = live[k]
        out.ok[g], out.delta[g], out.loads[g], out.w_pairs[g] = True, delta[k], fin.F, w_pairs
        out.beyond[g], out.tangent[g], out.iterations[g] = fin.branch == BEYOND, 1.0 / sol[k, K - 1, 1], it
    _update(sub, a, sol, ~fail & ~conv, bp.onehot[live])
    st.branch[live], st.d[live], st.F[live], st.active[live] = sub.branch, sub.d, sub.F, sub.active
    return ~(done | fail)

"""The panels and rules of :mod:`vep_exact.quadrature` for one integral on Python floats.

:func:`vep_exact.quadrature.panels` lays out the panels of a batch of integrals over [max(s_m, -S*), 0]
(graded towards both ends, the t^2 substitution at the square-root end s_m, geometric panels
towards a non-analytic s = 0, split around complex singularities); for a single integral the same
layout is a few Python loops, and the nodes of every panel fit in one small array.  Used by the
one-amplitude moduli (:mod:`vep_exact.moduli_scalar`, paper eq. ``G''integral``).
"""

from __future__ import annotations

import bisect

import numpy as np

from .context import FLOAT64
from .quadrature import _edges

__all__ = ["nodes", "general_panels", "general_nodes", "general_sums"]

EPS = float(np.finfo(float).eps)

# the two Gauss-Legendre rules of a float64 panel on [0, 1], fine first, as one row of nodes
_XF, _WF = FLOAT64.gauss_legendre(24)
_XC, _WC = FLOAT64.gauss_legendre(16)
_NF = len(_XF)
_X_REG = np.concatenate([_XF, _XC])
_W_REG = np.concatenate([_WF, _WC])
_X_SING = _X_REG * _X_REG            # s = lo + W tau^2 on the panel at the square-root end
_W_SING = 2 * _X_REG * _W_REG
_W_REG2 = np.zeros((len(_X_REG), 2))   # column 0: the fine rule's weights, column 1: the coarse rule's
_W_REG2[:_NF, 0] = _W_REG[:_NF]
_W_REG2[_NF:, 1] = _W_REG[_NF:]
_W_SING2 = np.zeros((len(_X_REG), 2))
_W_SING2[:_NF, 0] = _W_SING[:_NF]
_W_SING2[_NF:, 1] = _W_SING[_NF:]
_RULE_FACTOR = 3.0 ** (-2 * (len(_XF) - len(_XC)))  # quadrature._rule_error


_EDGES = list(_edges(1e6, FLOAT64))  # the panel edges from an end (quadrature._edges), a prefix of these


def nodes(sm, Sstar):
    """The nodes (panels x 40: 24 fine, then 16 coarse) and widths of the panels of quadrature.panels for
    one amplitude (graded towards both ends, no grading towards s = 0), and the row of the t^2 panel at
    s_m (-1 if s_m lies below -S*)."""
    has_sing = sm > -Sstar
    half = -sm / 2 if has_sing else Sstar
    m = bisect.bisect_left(_EDGES, half) + 1          # quadrature._edges(half): up to the first edge >= half
    ed = [min(half, t) for t in _EDGES[:m]]
    lo = [-e for e in ed[1:]]
    wd = [ed[i + 1] - ed[i] for i in range(m - 1)]
    j = -1
    if has_sing:
        j = len(lo)
        lo += [sm + e for e in ed[:-1]]
        wd += wd[:m - 1]
    wd_a = np.array(wd)
    S = np.multiply.outer(wd_a, _X_REG)
    S += np.array(lo)[:, None]
    if j >= 0:
        S[j] = sm + wd[j] * _X_SING
    return S, wd_a, j


def general_panels(sm, Sstar, n, pts):
    """[(lo, width, singular, level, graded)] of quadrature.panels for one amplitude of the general power law:
    the fixed panels, the geometric ones towards s = 0 (non-integer n, quadrature._graded_ratios), every
    panel split in equal parts until the complex singularities ``pts`` lie outside its Bernstein ellipse
    (quadrature._split_for_singularities)."""
    from .quadrature import _graded_ratios, _required_rho

    has_sing = sm > -Sstar
    half = -sm / 2 if has_sing else Sstar
    m = bisect.bisect_left(_EDGES, half) + 1
    ed = [min(half, t) for t in _EDGES[:m]]
    out = []
    graded = n != round(n)
    if graded:
        h0 = min(half, 0.25)
        grading = _graded_ratios(n, FLOAT64)
        fracs = [1.0]
        for r, _ in grading:
            fracs.append(fracs[-1] / r)
        out.append((-h0 * fracs[-1], h0 * fracs[-1], False, grading[-1][1] if grading else 0, 1))
        for k in range(len(grading) - 1, -1, -1):
            out.append((-h0 * fracs[k], h0 * (fracs[k] - fracs[k + 1]), False, grading[k][1], 1))
        start = 1
    else:
        start = 0
    for i in range(start, m - 1):
        t0, t1 = max(ed[i], 0.25) if graded else ed[i], ed[i + 1]
        if t1 > t0:
            out.append((-t1, t1 - t0, False, 0, 0))
    if has_sing:
        for i in range(m - 1):
            if ed[i + 1] > ed[i]:
                out.append((sm + ed[i], ed[i + 1] - ed[i], i == 0, 0, 0))
    if not len(pts):
        return out
    rho = _required_rho(FLOAT64)
    A = (rho + 1 / rho) / 2
    B = (rho - 1 / rho) / 2
    wmax = max(p[1] for p in out) * A
    lo_all = min(p[0] for p in out)
    cand = pts[(pts.real > lo_all - wmax) & (pts.real < wmax)]
    cand = list(zip(cand.real.tolist(), cand.imag.tolist()))
    split = []
    for lo, w, sg, lev, gr in out:
        parts = 1
        reach = w * A
        near = [(x, y) for x, y in cand if lo - reach < x < lo + w + reach]
        while near and parts < 4096:
            hw = w / parts / 2
            ax, by = hw * A, hw * B
            inside = False
            for i in range(parts):
                c = lo + hw * (2 * i + 1)
                for x, y in near:
                    if ((x - c) / ax) ** 2 + (y / by) ** 2 < 1:
                        inside = True
                        break
                if inside:
                    break
            if not inside:
                break
            parts *= 2
        for i in range(parts):
            split.append((lo + w * i / parts, w * (i + 1) / parts - w * i / parts, sg and i == 0, lev, gr))
    return split


_LEVEL_RULES = {}


def _level_rule(lev):
    """(nodes fine+coarse, weight matrix (K, 2), t^2 nodes, t^2 weight matrix, fine count, rule factor) of a level."""
    out = _LEVEL_RULES.get(lev)
    if out is None:
        from .quadrature import _rules

        (xf, wf), (xc, wc) = _rules(FLOAT64, lev)
        xf, wf, xc, wc = (np.asarray(a, dtype=float) for a in (xf, wf, xc, wc))
        X = np.concatenate([xf, xc])
        W = np.concatenate([wf, wc])
        nf = len(xf)
        W2 = np.zeros((len(X), 2))
        W2[:nf, 0], W2[nf:, 1] = W[:nf], W[nf:]
        Ws2 = np.zeros((len(X), 2))
        Ws2[:nf, 0], Ws2[nf:, 1] = (2 * X * W)[:nf], (2 * X * W)[nf:]
        out = (X, W2, X * X, Ws2, nf, 3.0 ** (-2 * (nf - len(xc))))
        _LEVEL_RULES[lev] = out
    return out


def general_nodes(pans):
    """The nodes of the panels ``pans`` (general_panels) as one flat array, and the groups to sum them:
    [(level, graded, offset, panel count, widths, row of the t^2 panel or -1)]; a graded group keeps
    its fine rule only (quadrature.level_sums)."""
    groups = {}
    for p in pans:
        groups.setdefault((p[3], p[4]), []).append(p)
    chunks, meta, off = [], [], 0
    for (lev, gr), members in groups.items():
        X, W2, Xs, Ws2, nf, _ = _level_rule(lev)
        if gr:
            X, Xs = X[:nf], Xs[:nf]
        lo = np.array([p[0] for p in members])
        wd = np.array([p[1] for p in members])
        S = np.multiply.outer(wd, X)
        S += lo[:, None]
        j = -1
        for i, p in enumerate(members):
            if p[2]:
                j = i
                S[i] = p[0] + p[1] * Xs
        chunks.append(S.ravel())
        meta.append((lev, gr, off, len(members), wd, j))
        off += S.size
    return np.concatenate(chunks), meta


def general_sums(f, meta):
    """(sum, error) of the integrand values f at general_nodes' nodes: per group the fine sum, its
    error the difference to the coarse rule (graded groups: the quadrature tolerance per panel)."""
    total, err, n_graded = 0.0, 0.0, 0
    tol = 10.0 ** -(17 + 1)          # quadrature.level_sums, target_digits = 17
    for lev, gr, off, P, wd, j in meta:
        X, W2, Xs, Ws2, nf, factor = _level_rule(lev)
        K = nf if gr else len(X)
        F = f[off:off + P * K].reshape(P, K)
        r = F @ W2[:K]
        if j >= 0:
            r[j] = F[j] @ Ws2[:K]
        q, q2 = (wd @ r).tolist()
        total += q
        if gr:
            err += tol * P * abs(q)
            n_graded += P
        else:
            err += max(abs(q - q2) * factor, 4 * EPS * abs(q))
    return total, err + tol * n_graded * abs(total)

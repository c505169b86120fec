"""The panels and rules of :mod:`vep_exact.quadrature` for one integral on Python floats.

:func:`vep_exact.quadrature.panels` lays out the panels of a batch of integrals over [max(s_m, -S*), 0]
(graded towards both ends, the t^2 substitution at the square-root end s_m, geometric panels
towards a non-analytic s = 0, split around complex singularities); for a single integral the same
layout is a few Python loops, and the nodes of every panel fit in one small array.  Used by the
one-amplitude moduli (:mod:`vep_exact.moduli_scalar`, paper eq. ``G''integral``).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from .context import FLOAT64
from .quadrature import _edges

__all__ = ["nodes", "affine_layout", "general_panels", "general_nodes", "general_sums", "left_nodes", "general_quad",
           "pieces_horner"]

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


_AFFINE = {}


def affine_layout(sm, Sstar):
    """The panels of :func:`nodes` as (h, A, B, W): nodes S = A + h B (flat), and the fine and coarse
    weights times the panel widths W[:, 0] + h W[:, 2], W[:, 1] + h W[:, 3], with h = -s_m/2 (s_m > -S*)
    or S*.  Every panel edge is a fixed edge of quadrature._edges or an integer multiple of h, so one layout
    serves every amplitude of the same panel count: kept per (panel count, s_m > -S*).

    >>> h, A, B, W = affine_layout(-3.0, 40.0)
    >>> S, wd, j = nodes(-3.0, 40.0)
    >>> bool(np.allclose(A + h * B, S.ravel(), rtol=0, atol=1e-15))
    True
    >>> bool(np.isclose((W[:, 0] + h * W[:, 2]).sum(), 3.0, rtol=1e-14))   # the fine rule integrates 1 over [s_m, 0]
    True
    """
    has_sing = sm > -Sstar
    h = -sm / 2 if has_sing else Sstar
    m = bisect.bisect_left(_EDGES, h) + 1
    hit = _AFFINE.get((m, has_sing))
    if hit is None:
        hit = _AFFINE[(m, has_sing)] = _affine(m, has_sing)
    return (h,) + hit


def _affine(m, has_sing):
    """(A, B, W) of :func:`affine_layout` for m edges [e_0 .. e_(m-2), h] on each side."""
    ed = [(e, 0.0) for e in _EDGES[:m - 1]] + [(0.0, 1.0)]          # edge = c0 + c1 h
    pans = [((-ed[i + 1][0], -ed[i + 1][1]), (ed[i + 1][0] - ed[i][0], ed[i + 1][1] - ed[i][1]), False)
            for i in range(m - 1)]
    if has_sing:   # s_m = -2 h: the edges s_m + e_i, the t^2 substitution on the first panel
        pans += [((ed[i][0], ed[i][1] - 2.0), (ed[i + 1][0] - ed[i][0], ed[i + 1][1] - ed[i][1]), i == 0)
                 for i in range(m - 1)]
    A, B, W = [], [], []
    for (l0, l1), (w0, w1), sg in pans:
        x, Wq = (_X_SING, _W_SING2) if sg else (_X_REG, _W_REG2)
        A.append(w0 * x + l0)
        B.append(w1 * x + l1)
        W.append(np.hstack([w0 * Wq, w1 * Wq]))
    return np.concatenate(A), np.concatenate(B), np.ascontiguousarray(np.vstack(W))


def general_panels(sm, Sstar, n, pts, half=None, right=True, left=True):
    """[(lo, width, singular, level, graded)] of quadrature.panels for one amplitude of the general power law
    (``pts``: the complex singularities as (real, imaginary) pairs):
    the fixed panels, the geometric ones towards s = 0 (non-integer n, quadrature._graded_ratios), every
    panel split in equal parts until the complex singularities ``pts`` lie outside its Bernstein ellipse
    (quadrature._split_for_singularities).  The part towards s = 0 covers [-half, 0] (default: -s_m/2, or
    S* when s_m <= -S*), the part towards s_m the rest; ``right`` / ``left`` keep only one of them."""
    has_sing = sm > -Sstar
    if half is None:
        half = -sm / 2 if has_sing else Sstar
    m = bisect.bisect_left(_EDGES, half) + 1
    ed = [min(half, t) for t in _EDGES[:m]]
    out = []
    graded = n != round(n)
    start = 0
    if right and graded:
        h0 = min(half, 0.25)
        grading, fracs = _grading(n)
        out.append((-h0 * fracs[-1], h0 * fracs[-1], False, grading[-1][1] if grading else 0, 1))
        for k in range(len(grading) - 1, -1, -1):
            out.append((-h0 * fracs[k], h0 * (fracs[k] - fracs[k + 1]), False, grading[k][1], 1))
        start = 1
    for i in range(start, m - 1 if right else 0):
        t0, t1 = max(ed[i], 0.25) if graded else ed[i], ed[i + 1]
        if t1 > t0:
            out.append((-t1, t1 - t0, False, 0, 0))
    if has_sing and left:
        wl = -sm - half
        if wl != half:
            m = bisect.bisect_left(_EDGES, wl) + 1
            ed = [min(wl, t) for t in _EDGES[:m]]
        for i in range(m - 1):
            if ed[i + 1] > ed[i]:
                out.append((sm + ed[i], ed[i + 1] - ed[i], i == 0, 0, 0))
    if not len(pts) or not out:
        return out
    A, B = _ellipse_axes()
    wmax = max(p[1] for p in out) * A
    lo_all = min(p[0] for p in out)
    cand = [(x, y) for x, y in pts if lo_all - wmax < x < wmax]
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
_GRADING = {}
_AXES = []


def _grading(n):
    """(quadrature._graded_ratios(n), the panel fractions 1, 1/r_0, 1/(r_0 r_1), ...), kept per n."""
    out = _GRADING.get(n)
    if out is None:
        from .quadrature import _graded_ratios

        grading = _graded_ratios(n, FLOAT64)
        fracs = [1.0]
        for r, _ in grading:
            fracs.append(fracs[-1] / r)
        out = _GRADING[n] = (grading, fracs)
    return out


def _ellipse_axes():
    """The half axes (A, B) per unit half width of the Bernstein ellipse quadrature._required_rho."""
    if not _AXES:
        from .quadrature import _required_rho

        rho = _required_rho(FLOAT64)
        _AXES.extend([(rho + 1 / rho) / 2, (rho - 1 / rho) / 2])
    return _AXES[0], _AXES[1]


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


_TEMPLATES = {}


def _template(lev, gr, sg):
    """(nodes on [0, 1], fine weights, coarse weights) of one panel kind: level, graded (fine rule only),
    t^2 substitution at the square-root end."""
    key = (lev, gr, sg)
    out = _TEMPLATES.get(key)
    if out is None:
        X, W2, Xs, Ws2, nf, _ = _level_rule(lev)
        x, W = (Xs, Ws2) if sg else (X, W2)
        if gr:
            x, W = x[:nf], W[:nf]
        out = _TEMPLATES[key] = (x, W[:, 0].copy(), W[:, 1].copy())
    return out


def general_nodes(pans):
    """The nodes of the panels ``pans`` (general_panels) as one flat array, and what general_sums needs:
    (per-node group label, fine and coarse weights times the panel width, the groups (level, graded,
    panel count)); a graded group keeps its fine rule only (quadrature.level_sums)."""
    groups = {}
    labels, xs, wf, wc, lo, wd, cnt = [], [], [], [], [], [], []
    for p in pans:
        key = (p[3], p[4])
        gi = groups.get(key)
        if gi is None:
            gi = groups[key] = [len(groups), 0]
        gi[1] += 1
        x, f, c = _template(p[3], p[4], p[2])
        xs.append(x)
        wf.append(f)
        wc.append(c)
        lo.append(p[0])
        wd.append(p[1])
        cnt.append(len(x))
        labels.append(gi[0])
    cnt = np.array(cnt)
    wrep = np.repeat(np.array(wd), cnt)
    S = np.repeat(np.array(lo), cnt)
    S += wrep * np.concatenate(xs)
    lab = np.repeat(np.array(labels), cnt)
    meta = (lab, np.concatenate(wf) * wrep, np.concatenate(wc) * wrep,
            [(lev, gr, gi[1]) for (lev, gr), gi in groups.items()])
    return S, meta


def general_sums(f, meta):
    """(sum, error) of the integrand values f at general_nodes' nodes: per group the fine sum, its
    error the difference to the coarse rule (graded groups: the quadrature tolerance per panel)."""
    lab, wf, wc, groups = meta
    G = len(groups)
    qf = np.bincount(lab, weights=f * wf, minlength=G).tolist()
    qc = np.bincount(lab, weights=f * wc, minlength=G).tolist()
    total, err, n_graded = 0.0, 0.0, 0
    tol = 10.0 ** -(17 + 1)          # quadrature.level_sums, target_digits = 17
    for g, (lev, gr, P) in enumerate(groups):
        q = qf[g]
        total += q
        if gr:
            err += tol * P * abs(q)
            n_graded += P
        else:
            err += max(abs(q - qc[g]) * _level_rule(lev)[5], 4 * EPS * abs(q))
    return total, err + tol * n_graded * abs(total)


_LEFT = {}


def left_nodes(sm, half, pts):
    """The panels of general_panels(sm, ..., half=half, right=False) (graded towards the square-root end s_m,
    level 0, one group) as (nodes, fine weights, coarse weights, rule factor) built from offsets kept per
    panel count, or None when a complex singularity of ``pts`` comes near them (then general_panels splits)."""
    wl = -sm - half
    m = bisect.bisect_left(_EDGES, wl) + 1
    if pts:
        A, B = _ellipse_axes()
        ed = [min(wl, t) for t in _EDGES[:m]]
        for i in range(m - 1):
            hw = (ed[i + 1] - ed[i]) / 2
            c = sm + ed[i] + hw
            for x, y in pts:
                if ((x - c) / (hw * A)) ** 2 + (y / (hw * B)) ** 2 < 1:
                    return None   # general_panels splits this panel
    hit = _LEFT.get(m)
    if hit is None:
        X, W2, Xs, Ws2, nf, factor = _level_rule(0)
        offs, wfs, wcs = [], [], []
        for i in range(m - 2):
            lo, w = _EDGES[i], _EDGES[i + 1] - _EDGES[i]
            x, W = (Xs, Ws2) if i == 0 else (X, W2)
            offs.append(lo + w * x)
            wfs.append(w * W[:, 0])
            wcs.append(w * W[:, 1])
        cat = (lambda a: np.concatenate(a) if a else np.zeros(0))
        hit = _LEFT[m] = (cat(offs), cat(wfs), cat(wcs), X, W2, Xs, Ws2, factor)
    off, wf, wc, X, W2, Xs, Ws2, factor = hit
    lo = _EDGES[m - 2]
    w = wl - lo
    x, W = (Xs, Ws2) if m == 2 else (X, W2)
    S = np.concatenate([off, lo + w * x])
    S += sm
    return S, np.concatenate([wf, w * W[:, 0]]), np.concatenate([wc, w * W[:, 1]]), factor


def general_quad(fam, g, sm, Lpm, Um, Sstar):
    """(q, error of q) of q = int sqrt(D E)/gamma^2 U_Y w ds over [max(s_m, -S*), 0] for the general power law
    (moduli_scalar._PowerN ``fam``; quadrature.quad's panels and rules, one amplitude).

    The part towards s = 0 ends at a fixed point (S* itself when s_m <= -S*, an integer there; else the
    largest panel edge below -s_m/2): its nodes, Lp and w are kept per yield function, and only the part
    towards s_m is evaluated anew."""
    if sm <= -Sstar:
        H = Sstar
    else:
        # a quarter below 30 (so that the part towards s_m stays about half of [s_m, 0]), else a panel edge
        hs = -sm / 2
        if hs < 30.25:
            H = math.floor(4 * hs) / 4 if hs >= 0.25 else None
        else:
            H = _EDGES[bisect.bisect_right(_EDGES, hs) - 1]
    with np.errstate(all="ignore"):
        if H is None:
            S, meta = general_nodes(general_panels(sm, Sstar, fam.n, fam.pts))
            L, w = fam.L_nodes(S)
            return general_sums(np.sqrt(np.maximum(Lpm - L, 0.0) / g * ((Um + L) / g)) * w, meta)
        Lr, wr, mr = fam.right_part(H)
        q, e = general_sums(np.sqrt(np.maximum(Lpm - Lr, 0.0) / g * ((Um + Lr) / g)) * wr, mr)
        if sm > -Sstar:
            left = left_nodes(sm, H, fam.pts)
            if left is None:
                S, meta = general_nodes(general_panels(sm, Sstar, fam.n, fam.pts, half=H, right=False))
            else:
                S, wf, wc, factor = left
            L, w = fam.L_nodes(S, deep=-H < fam.ps.s_A_f)
            f = np.sqrt(np.maximum(Lpm - L, 0.0) / g * ((Um + L) / g)) * w
            if left is None:
                q2, e2 = general_sums(f, meta)
            else:
                q2, q2c = float(f @ wf), float(f @ wc)
                e2 = max(abs(q2 - q2c) * factor, 4 * EPS * abs(q2))
            q, e = q + q2, e + e2
    return q, e


def pieces_horner(rows, h, base, M):
    """An integrand's piecewise table at the nodes: the polynomial rows[base + floor(h)] (powers of u on [-1, 1],
    u = 2 (h - floor(h)) - 1, floor(h) clipped to [0, M - 1]) at each node, by Horner (power_strain.float_pieces)."""
    j = np.floor(h)
    np.clip(j, 0, M - 1, out=j)
    u = h - j
    u *= 2
    u -= 1
    C = rows[j.astype(np.intp) + base]
    K = C.shape[1]
    ser = C[:, K - 1] * u
    for k in range(K - 2, 0, -1):
        ser += C[:, k]
        ser *= u
    ser += C[:, 0]
    return ser

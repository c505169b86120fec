"""Graded Gauss-Legendre panels: a batch of integrals over [a, 0] with an error estimate, written against a context.

Like mpmath's ``ctx.quad`` this knows nothing about foams; it is the quadrature
of the moduli (paper eq. ``G''integral``, integrated in the variable s of
:mod:`vep_exact.cycle_moduli`) and of the large-amplitude asymptotes, and the
contexts expose it as ``ctx.quad``.  :func:`quad` integrates, for every row i
of a batch, f over [max(a_i, -depth_i), 0] (shift the variable for another upper end):

* the panels are graded towards both ends (widths 1/4, 3/4, 9/4, ... from
  each end, ratio 3, then constant: :func:`_edges`), so that a square-root
  branch point at a (removed by the substitution s = a + w tau^2 on the first
  panel, ``sqrt_lower=True``) or a singularity just outside the interval stays
  half a panel width away from every panel;
* ``graded_upper=p > 0``: the integrand is not analytic at 0 (a part like
  (-s)^(p+2)): geometrically shrinking panels towards 0
  (:func:`_graded_ratios`);
* ``singular_points``: complex singularities of the integrand near the real
  axis: every panel is split until they lie outside its Bernstein ellipse
  (:func:`_split_for_singularities`);
* each panel is summed by two Gauss-Legendre rules (24 and 16 nodes in
  float64; in mp sized to the digits: :func:`_rules`) whose difference gives
  the error estimate (:func:`_rule_error`).

Its accuracy and cost are measured in docs/performance_moduli.md.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

__all__ = ["quad", "panels", "level_sums", "target_digits", "magnitude", "error_number"]


def quad(ctx, f, a, depth, *, sqrt_lower=False, graded_upper=0.0, singular_points=None):
    """int_{max(a_i, -depth_i)}^{0} f ds for every row i of a batch, and an absolute error estimate.

    Parameters
    ----------
    ctx : a number context (``FLOAT64`` or ``mp(dps)``)
    f : callable f(s, rows) -> values of the shape of s
        The integrand of the rows ``rows`` (an index array into the batch) at nodes s of shape
        (len(rows), panels, nodes).
    a : 1-d array of ctx, the lower ends (a_i < 0)
    depth : 1-d array, truncation: the interval is cut at -depth where a is below it
        (an integrand that decays like e^s is then below e^-depth of its size at 0)
    sqrt_lower : the integrand has a square-root branch point at a (where a > -depth): substitute
        s = a + w tau^2 on the panel next to it
    graded_upper : p > 0 when the integrand carries a non-analytic part ~ (-s)^(p+2) at 0
    singular_points : complex array of singularities off the real axis, or None

    Returns
    -------
    (values of ctx, ndarray of float error estimates), one per row.
    """
    lo, hi, sg, levels = panels(a, ctx.array(depth), ctx, graded_upper, singular_points)
    if not sqrt_lower:
        sg = np.zeros_like(sg)
    return level_sums(lo, hi, sg, levels, f, ctx)


def _edges(hmax, ctx):
    """Distances of the panel edges from an end of the interval: widths 0.25, 0.75, 2.25, ... (ratio 3,
    so that a singularity just outside the interval stays a panel half-width away), then constant
    (30 in float64, 8 in mp, where the Gauss rules are shorter relative to the digits; 16 in mp where
    the decaying factor e^s makes that accurate enough), up to hmax.  The lower half of an interval
    [s_m, 0] is at most S*/2 long, so only the upper half (distance = depth in s) reaches the width 16."""
    cap = 30.0 if not ctx.is_mp else 8.0
    deep = math.inf
    if ctx.is_mp:
        # beyond a distance d from s = 0 the integrand carries the factor e^s <= e^-d, so a panel of width
        # 16 (Gauss error ~ 8^(2N)/(2N)! relative for e^s-like integrands) is accurate enough there
        N = len(_rules(ctx)[0][0])
        log_err16 = 2 * N * math.log(8.0) - math.lgamma(2 * N + 1)
        deep = (ctx.dps + 3) * math.log(10) + log_err16
    out = [0.0, 0.25]
    w = 0.75
    while out[-1] < hmax:
        out.append(out[-1] + min(w, 16.0 if out[-1] >= deep else cap))
        w *= 3
    return tuple(out)


def _required_rho(ctx):
    """Bernstein parameter a singularity of the integrand must exceed for a panel: rho^-2N below the target,
    and at least 3 (the convergence rate :func:`_rule_error` assumes)."""
    N = len(_rules(ctx)[0][0])
    return max(3.0, 10.0 ** ((target_digits(ctx) + 2) / (2 * N)))


def _ellipse_clear(a, b, pts, rho):
    """True where no point of ``pts`` (complex, (K,)) lies inside the Bernstein ellipse rho of [a, b] (arrays)."""
    c = (a + b) / 2
    h = (b - a) / 2
    A = (rho + 1 / rho) / 2
    B = (rho - 1 / rho) / 2
    with np.errstate(all="ignore"):
        X = (pts.real[None, :] - c[:, None]) / (h[:, None] * A)
        Y = pts.imag[None, :] / (h[:, None] * B)
        inside = X * X + Y * Y < 1
    return ~np.any(inside & (h[:, None] > 0), axis=1)


def _split_for_singularities(lo, hi, sg, levels, pts, ctx):
    """Split panels (columns) into equal parts until every complex singularity ``pts`` of the integrand lies
    outside the Bernstein ellipse of :func:`_required_rho` of each part, for every amplitude."""
    rho = _required_rho(ctx)
    A = (rho + 1 / rho) / 2
    cols_lo, cols_hi, cols_sg, cols_lev = [], [], [], []
    width = hi - lo
    for j in range(lo.shape[1]):
        a = np.asarray(ctx.to_float(lo[:, j]), dtype=float)
        b = np.asarray(ctx.to_float(hi[:, j]), dtype=float)
        ab = np.unique(np.stack([a, b], axis=1), axis=0)
        ab = ab[ab[:, 1] > ab[:, 0]]
        m = 1
        if len(ab):
            reach = float((ab[:, 1] - ab[:, 0]).max()) * A
            near = pts[(pts.real > ab[:, 0].min() - reach) & (pts.real < ab[:, 1].max() + reach)]
            while len(near) and m < 4096:
                ok = True
                for i in range(m):
                    ai = ab[:, 0] + (ab[:, 1] - ab[:, 0]) * i / m
                    bi = ab[:, 0] + (ab[:, 1] - ab[:, 0]) * (i + 1) / m
                    if not np.all(_ellipse_clear(ai, bi, near, rho)):
                        ok = False
                        break
                if ok:
                    break
                m *= 2
        for i in range(m):
            # the fractions of the panel at the working precision (a float i/m would round in mp)
            fa = ctx.convert(i) / m if ctx.is_mp else i / m
            fb = ctx.convert(i + 1) / m if ctx.is_mp else (i + 1) / m
            cols_lo.append(lo[:, j] + width[:, j] * fa)
            cols_hi.append(lo[:, j] + width[:, j] * fb)
            cols_sg.append(sg[:, j] & (i == 0))
            cols_lev.append(levels[j])
    return (np.stack(cols_lo, axis=1), np.stack(cols_hi, axis=1), np.stack(cols_sg, axis=1),
            np.asarray(cols_lev, dtype=int).reshape(-1, 2))


def panels(sm, Sstar, ctx, graded_top=0.0, singular_points=None):
    """Panel edges on [max(sm, -S*), 0] graded towards both ends; bool: bottom end is the singular s_m.

    ``graded_top`` (> 0: the exponent n of a power law with non-integer n, whose
    integrands are not analytic at s = 0): add geometrically shrinking panels
    towards s = 0, with the ratios of :func:`_graded_ratios`.
    ``singular_points`` (complex array): singularities of the integrand off the real axis (a power law
    with n > 2: where x^n = 1, x = 1 - e^s); every panel is split until they lie outside its Bernstein
    ellipse of :func:`_required_rho` (:func:`_split_for_singularities`).
    Returns (lo, hi, singular) arrays of shape (N, P) and ``levels`` (P, 2): per panel the rule level of
    :func:`_rules` (-1, 0, 1; only graded panels differ from 0) and 1 if it is graded towards s = 0.
    """
    N = len(sm)
    L = ctx.where(sm > -Sstar, -sm, Sstar + 0 * sm)
    has_sing = np.asarray(sm > -Sstar, dtype=bool)
    half = ctx.where(has_sing, L / 2, L)
    edges = _edges(float(np.max(np.asarray(ctx.to_float(half), dtype=float))), ctx)
    tops = list(edges)
    los, his, sing, levels = [], [], [], []
    if graded_top:
        # geometric panels [-a_k, -a_(k+1)] inside the first fixed panel, a_0 = h0 = min(half, 0.25),
        # with ratios from _graded_ratios: each panel resolves the (-s)^(n+2) part to the working precision
        h0 = ctx.where(half < 0.25, half, 0.25 + 0 * half)
        grading = _graded_ratios(graded_top, ctx)
        fracs = [1.0]
        for r, _ in grading:
            fracs.append(fracs[-1] / r)
        los.append(-h0 * fracs[-1])
        his.append(0 * h0)
        sing.append(np.zeros(N, dtype=bool))
        levels.append((grading[-1][1] if grading else 0, 1))
        for k in range(len(grading) - 1, -1, -1):
            los.append(-h0 * fracs[k])
            his.append(-h0 * fracs[k + 1])
            sing.append(np.zeros(N, dtype=bool))
            levels.append((grading[k][1], 1))
        tops = list(edges[1:])
        # first fixed panel now starts at -h0: make the top sequence start there
        tops[0] = 0.25
    # upper half: panels [-min(t_{j+1}, half), -min(t_j, half)]
    for t0, t1 in zip(tops[:-1], tops[1:]):
        hi_ = -ctx.where(half < t0, half, t0 + 0 * half)
        lo_ = -ctx.where(half < t1, half, t1 + 0 * half)
        los.append(lo_)
        his.append(hi_)
        sing.append(np.zeros(N, dtype=bool))
    # lower half (only when s_m is inside): panels [sm + min(t_j, half), sm + min(t_{j+1}, half)]
    for j, (t0, t1) in enumerate(zip(edges[:-1], edges[1:])):
        lo_ = ctx.where(has_sing, sm + ctx.where(half < t0, half, t0 + 0 * half), 0 * sm)
        hi_ = ctx.where(has_sing, sm + ctx.where(half < t1, half, t1 + 0 * half), 0 * sm)
        los.append(lo_)
        his.append(hi_)
        sing.append(has_sing & (j == 0))
    levels += [(0, 0)] * (len(los) - len(levels))
    lo = np.stack(los, axis=1)
    hi = np.stack(his, axis=1)
    sg = np.stack(sing, axis=1)
    levels = np.asarray(levels, dtype=int).reshape(-1, 2)
    # drop panels that are empty for every amplitude
    keep = np.any(np.asarray(hi - lo > 0, dtype=bool), axis=0)
    lo, hi, sg, levels = lo[:, keep], hi[:, keep], sg[:, keep], levels[keep]
    if singular_points is not None and len(singular_points):
        lo, hi, sg, levels = _split_for_singularities(lo, hi, sg, levels, singular_points, ctx)
    return lo, hi, sg, levels


def _bernstein(r):
    q = (r + 1) / (r - 1)
    return q + math.sqrt(q * q - 1)


@lru_cache(maxsize=64)
def _graded_ratio_cache(n, dps, nodes, half_nodes, double_nodes):
    digits = 17.0 if dps is None else dps + 3.0
    tol = 10.0 ** -(digits + 2)  # the (-s)^(n+2) part has a coefficient O(1) relative to the integral
    a = 1.0  # in units of h0 = min(half, 0.25)
    out = []
    while (0.25 * a) ** (n + 2) > tol:
        size = (0.25 * a) ** (n + 2)
        # options (ratio, level): level 1 (half the nodes) only on panels at most h0/16 from s = 0, where
        # the other end s_m is >= 32 half-widths away and the analytic part needs few nodes; among the
        # options whose singular part passes, the fewest nodes per unit of log(a)
        best = (2.0, 0, math.inf)
        # graded panels are summed with the fine rule only (level_sums), so a panel costs N evaluations
        for level, N, evals in ((-1, double_nodes[0], double_nodes[0]), (0, nodes[0], nodes[0]),
                                (1, half_nodes[0], half_nodes[0])):
            if level == 1 and a > 1 / 16:
                continue
            for cand in (64.0, 32.0, 16.0, 8.0, 4.0, 2.0):
                if _bernstein(cand) ** (-2 * N) * size <= tol:
                    cost = evals / math.log(cand)  # function evaluations per unit of log(a)
                    if cost < best[2]:
                        best = (cand, level, cost)
                    break
        out.append(best[:2])
        a /= best[0]
    return tuple(out)


def _graded_ratios(n, ctx):
    """Ratios a_k/a_(k+1) of the panels graded towards the non-analytic end s = 0 (power law, non-integer n).

    On a panel [a/r, a] the part ~ (-s)^(n+2) of the integrand (its size a^(n+2)) is integrated by a
    Gauss rule of N nodes with relative error ~ rho(r)^(-2N), rho the Bernstein parameter of the
    singularity at s = 0 (rho = q + sqrt(q^2 - 1), q = (r + 1)/(r - 1)).  Each panel takes, among the
    rule levels (-1: double, 0: standard, 1: half size, the last only at most h0/16 from s = 0) and the
    largest r in {2, ..., 64} for which rho^(-2N) a^(n+2) is below 10^-(digits+2), the choice with the
    fewest function evaluations per unit of log(a), until a^(n+2) itself is below that (the last panel
    [-a, 0] then needs no grading).  Returns ((r, level), ...) from s = -h0 towards 0.
    """
    def counts(level):
        (xf, _), (xc, _) = _rules(ctx, level)
        return (len(xf), len(xc))

    # the ratios depend on the precision only through the node counts in mp (one cache entry per dps)
    return _graded_ratio_cache(float(n), None if not ctx.is_mp else ctx.dps, counts(0), counts(1), counts(-1))


def _legendre_fixed(X, n, bits):
    """(P_n(x), P_{n-1}(x)) by the three-term recurrence in fixed point: integers scaled by 2^bits."""
    p0, p1 = 1 << bits, X
    for k in range(1, n):
        p0, p1 = p1, ((2 * k + 1) * ((X * p1) >> bits) - k * p0) // (k + 1)
    return p1, p0


def _newton_fixed(X, n, bits):
    """One Newton step towards a root of P_n from X (fixed point at ``bits``): x - P_n (x^2 - 1)/(n (x P_n - P_n-1))."""
    pn, pm = _legendre_fixed(X, n, bits)
    den = n * (((X * pn) >> bits) - pm)
    return X - ((pn * (((X * X) >> bits) - (1 << bits))) // den)


def _gauss_legendre_fixed(n, prec):
    """Gauss-Legendre nodes and weights on [-1, 1], n nodes, as integers scaled by 2^(prec + 40) (x > 0 half).

    The roots of P_n are refined by Newton's method from float64 (Tricomi's asymptotic guess, then float64
    Newton steps) with the working precision doubled at each step, so that only the last step and the
    weight cost the full precision; the recurrence runs on Python integers (no mpf objects).  Weights w = 2 (1 - x^2) /
    (n P_n-1(x))^2.  The same nodes as mpmath's ``GaussLegendre.calc_nodes``, far faster at hundreds of digits.
    """
    guard = 40
    top = prec + guard
    k = np.arange(1, n // 2 + 1)
    x = np.cos(np.pi * (4 * k - 1) / (4 * n + 2)) * (1 - 1 / (8.0 * n * n) + 1 / (8.0 * n ** 3))
    for _ in range(3):  # float64 Newton: ~1e-16
        p0, p1 = np.ones_like(x), x.copy()
        for j in range(1, n):
            p0, p1 = p1, ((2 * j + 1) * x * p1 - j * p0) / (j + 1)
        x = x - p1 * (x * x - 1) / (n * (x * p1 - p0))
    nodes = []
    lose = math.log2(n) + 2
    for xf in x:
        bits, acc = 60, 44.0   # float64 roots: 44 correct bits at least
        X = int(round(float(xf) * 2.0 ** bits))
        while acc < top - lose:
            # a step from acc correct bits gives 2 acc - log2(P''/2P') >= 2 acc - 2 log2 n correct bits, less
            # the recurrence's rounding (log2 n bits) at the working precision nb
            nb = int(min(2 * acc - 2 * math.log2(n) - 8, top))
            X = _newton_fixed(X << (nb - bits) if nb >= bits else X >> (bits - nb), n, nb)
            bits, acc = nb, nb - lose
        X <<= top - bits
        pn, pm = _legendre_fixed(X, n, top)
        one = 1 << top
        one_minus_x2 = one - ((X * X) >> top)
        # w = 2 (1 - x^2)/(n P_n-1)^2 in fixed point
        W = (2 * one_minus_x2 << (2 * top)) // ((n * pm) ** 2)
        nodes.append((X, W))
    return nodes, top


def _mp_nodes(ctx, degree):
    """Gauss-Legendre rule of 3 2^(degree-1) nodes on [0, 1] at the context's precision (cached per dps)."""
    key = (ctx.dps, degree)
    cache = _mp_nodes.cache
    if key not in cache:
        m = ctx.mp
        n = 3 * 2 ** (degree - 1)
        fixed, top = _gauss_legendre_fixed(n, m.prec)
        xs, ws = [], []
        for X, W in fixed:
            xv = m.ldexp(m.mpf(X), -top)
            wv = m.ldexp(m.mpf(W), -top - 1)
            xs += [(1 + xv) / 2, (1 - xv) / 2]
            ws += [wv, wv]
        if n % 2:
            # the root x = 0 (n odd); the weight 2/(n P_n-1(0))^2
            pm = m.mpf(1)
            for j in range(1, n - 1, 2):
                pm = -pm * j / (j + 1)
            xs.append(m.mpf(1) / 2)
            ws.append(1 / (n * pm) ** 2)
        cache[key] = (np.array(xs, dtype=object), np.array(ws, dtype=object))
    return cache[key]


_mp_nodes.cache = {}


def _rules(ctx, level=0):
    """Two Gauss-Legendre rules on [0, 1] (the second, coarser, gives the error estimate); level 1: half
    size, level -1: double size (both only for the panels graded towards s = 0, see _graded_ratios).

    mp: the panels converge like 3^-2n (see :func:`_rule_error`), about 0.95 digit per
    node, so n >= (dps - 8)/log10(9) nodes keep the truncation below 10^-(dps-3)
    (this bound takes over from 0.5 dps + 6 above 53 digits)."""
    if not ctx.is_mp:
        sizes = {-1: (48, 32), 0: (24, 16), 1: (12, 8)}[level]
        return ctx.gauss_legendre(sizes[0]), ctx.gauss_legendre(sizes[1])
    n_needed = max(0.5 * ctx.dps + 6, (ctx.dps - 8) / math.log10(9))
    degree = 1
    while 3 * 2 ** (degree - 1) < n_needed:
        degree += 1
    degree -= level
    return _mp_nodes(ctx, degree), _mp_nodes(ctx, degree - 1)


def _rule_error(q, q2, ctx, level=0):
    """Error estimate of the fine rule from its difference d = q - q2 with the coarse one.

    :func:`panels` keeps every singularity of the integrand at least half a panel
    width outside its panel; the nearest is the square-root branch point at s_m seen
    from the panel next to the t^2 panel (Bernstein ellipse parameter rho = 3).
    Gauss-Legendre with n nodes then errs by about C n^-1.5 rho^-2n, so the fine rule
    (n_f nodes) errs by at most |d| 3^-2(n_f - n_c) (with the margin (n_f/n_c)^1.5:
    2.8 in mp, 1.8 in float64), never below 4 ulp of q.
    """
    d = magnitude(ctx, q - q2)
    qa = magnitude(ctx, q)
    (x_fine, _), (x_coarse, _) = _rules(ctx, level)
    est = d * error_number(ctx, 3) ** (-2 * (len(x_fine) - len(x_coarse)))
    return np.maximum(est, 4 * error_number(ctx, ctx.eps) * qa)


def _panel_sums(lo, hi, sing, f, ctx, level=0, fine_only=False):
    """Sums over the panels of each amplitude with the two rules of :func:`_rules`.

    ``f(s_nodes, rows)`` evaluates the integrand at nodes of shape (R, k, n) for
    the amplitudes ``rows``.  Panels of zero width are compacted away: the
    amplitudes are grouped by their number of active panels (singular panels:
    s = lo + width tau^2).
    """
    N = lo.shape[0]
    width = hi - lo
    active = np.asarray(width > 0, dtype=bool)
    order = np.argsort(~active, axis=1, kind="stable")
    lo = np.take_along_axis(lo, order, axis=1)
    width = np.take_along_axis(width, order, axis=1)
    sing = np.take_along_axis(sing, order, axis=1)
    counts = active.sum(axis=1)
    out = []
    rules = _rules(ctx, level)
    for (x, wts) in (rules[:1] if fine_only else rules):
        x = ctx.array(x) if ctx.is_mp else x  # mp nodes as an object array of mpf
        tot = ctx.zeros_like(np.zeros(N))
        for k in np.unique(counts):
            rows = np.nonzero(counts == k)[0]
            if k == 0:
                continue
            tau = x[None, None, :]
            sg = sing[rows, :k]
            W = width[rows, :k, None]
            L0 = lo[rows, :k, None]
            s_nodes = L0 + W * tau
            # sum_panels width * sum_nodes f * weight: the weights of a singular panel (s = lo + width tau^2)
            # carry its Jacobian 2 tau, so no product per node with the width
            if np.any(sg):
                Ws = width[rows, :k][sg][:, None]
                s_nodes[sg] = lo[rows, :k][sg][:, None] + Ws * (x * x)[None, :]
                wsing = 2 * x * wts
                Wt = np.where(sg[:, :, None], wsing[None, None, :], wts[None, None, :])
                per_panel = np.sum(f(s_nodes, rows) * Wt, axis=2)
            elif ctx.is_mp:  # object arrays: numpy's matmul does not take them
                per_panel = np.sum(f(s_nodes, rows) * wts[None, None, :], axis=2)
            else:
                per_panel = f(s_nodes, rows) @ wts
            tot[rows] = np.sum(per_panel * W[:, :, 0], axis=1)
        out.append(tot)
    return out if not fine_only else [out[0], None]


def level_sums(lo, hi, sing, levels, f, ctx):
    """Panel sums of f grouped by the rule level of each panel: (sum, error estimate of the sum).

    ``levels`` has a row (rule level, graded) per panel.  The panels graded towards s = 0 are summed with
    the fine rule only: their ratios
    and rules were chosen (:func:`_graded_ratios`) so that the non-analytic part errs by less than
    10^-(digits+2) of the integral on each of them, and every other singularity is at least 3 (s_m),
    32 (level 1) or rho of :func:`_required_rho` (complex points) half-widths away; their estimate is that
    bound, 10^-(digits+1) of the sum per panel.  The other panels get the two-rule estimate."""
    total = None
    err = 0.0
    digits = target_digits(ctx)
    graded_cols = levels[:, 1] == 1
    for lev, graded in np.unique(levels, axis=0):
        cols = (levels[:, 0] == lev) & (levels[:, 1] == graded)
        base, graded = int(lev), bool(graded)
        q, q2 = _panel_sums(lo[:, cols], hi[:, cols], sing[:, cols], f, ctx, base, fine_only=graded)
        total = q if total is None else total + q
        if graded:
            err = err + error_number(ctx, 10) ** -(digits + 1) * int(cols.sum()) * magnitude(ctx, q)
        else:
            err = err + _rule_error(q, q2, ctx, base)
    if np.any(graded_cols):
        # the graded panels' bound is relative to the whole integral
        err = err + error_number(ctx, 10) ** -(digits + 1) * int(graded_cols.sum()) * magnitude(ctx, total)
    return total, err


def magnitude(ctx, x):
    """|x| as error numbers: float64 values in float64, mpf numbers in mp (no exponent range: an error
    of 1e-400 at 400 digits does not read 0)."""
    if not ctx.is_mp:
        return np.abs(np.asarray(ctx.to_float(x), dtype=float))
    return np.abs(np.asarray(ctx.array(x), dtype=object))


def error_number(ctx, x):
    """A scalar of the error arithmetic: float in float64, an mpf in mp (see :func:`magnitude`)."""
    return float(x) if not ctx.is_mp else ctx.mp.mpf(x)


def target_digits(ctx):
    """Decimal digits the quadratures aim at: 17 in float64, dps + 3 in mp."""
    return 17.0 if not ctx.is_mp else ctx.dps + 3.0


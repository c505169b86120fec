"""The storage and loss moduli G', G'' of the periodic cycle under eps = gamma sin(omega t).

Paper, section "Oscillating shear" (subsection "Storage and loss moduli:
predictions", eq. ``G''integral``).  Derivations (checked by the tests against
independent quadratures of the time signal and against higher precision):

    G' = (omega/(pi gamma)) int_0^T sigma sin(omega t) dt,
    G'' = (omega/(pi gamma)) int_0^T sigma cos(omega t) dt, with
    sigma = mu U + eta epsdot.  The viscous term adds eta*omega to G'' and 0 to
    G' (the paper prints G'' = eta at low amplitude: it holds for omega = 1 only,
    see docs/errata.md).  Using U(t + T/2) = -U(t) and integrating by parts along
    the up-leg (U is a function of eps there):

        G'    = (2 mu/(pi gamma^2)) int_{-U_m}^{U_m} sqrt(gamma^2 - eps_up(U)^2) dU
        G''_el = -(2 mu/(pi gamma^2)) int_{-U_m}^{U_m} eps_up(U) dU
               = (2 mu/(pi gamma^2)) int_{U_y}^{U_m} U h(U)/(1 - h(U)) dU.

The elastic part of G' is a circular-segment area (:mod:`vep_exact.circular_segment`):
(x - sin x)/(2 pi) mu with x = 4 asin(sqrt((U_m + U_y)/(2 gamma))).  The G''
integral is a closed form of the family's parametrisation where it has one
(``G2``: Linear, PowerLaw, Sin2); the plastic part of G' is a quadrature
(``ctx.quad``, :mod:`vep_exact.quadrature`) in s = log((U_Y - U)/(U_Y - U_y)),
with the t^2 substitution removing the square-root singularity at U = U_m,
panels graded towards s = 0 where the family is not analytic there and split
around its complex singularities (the parametrisation's ``graded_top`` and
``singular_points``).  Abrupt yield function (Heaviside: U_m = U_Y, no plastic
area in dU), ``yf.abrupt_moduli``:

    G' = mu (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)),
    G'' = (4 mu/pi)(U_Y/gamma)(1 - U_Y/gamma) + eta omega     (gamma > U_Y).

The large-amplitude expansions are :mod:`vep_exact.asymptotes`.  Every result
carries an error estimate that bounds the observed error (the panel rules
converge like 3^-2n, so the fine rule errs by at most |d| 3^-2(n_f - n_c), d
the difference of the two rules).  Yield functions without a closed-form
parametrisation (CustomYield) go through their loading_strain in U: accurate
while U_Y - U_m >> eps U_Y (the error estimate says so), not in deep
saturation.  Measured accuracy and speed: docs/accuracy.md and
docs/performance_moduli.md (bench/bench_moduli.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import precision as _precision
from .circular_segment import segment_angle, x_minus_sin
from .context import as_context
from .cycle import _cycle_state, _gamma_array, _material, _omega, _scale_back, _unit_scale
from .errors import InvalidParameter
from . import moduli_scalar as _scalar
from .quadrature import error_number, magnitude, target_digits

__all__ = ["storage_modulus", "loss_modulus", "moduli", "ModuliResult", "storage_deficit", "MAX_MODULI_DPS"]


@dataclass(frozen=True)
class _PlasticRows:
    """The plastic amplitudes of a cycle state and the truncation depth S* of their integrals in s."""

    idx: np.ndarray       # rows of the state that are plastic
    sm: object
    Um: object
    Lpm: object
    gf: np.ndarray        # their amplitudes as float64
    Sstar_f: np.ndarray   # truncation depth of each amplitude


def _plastic_rows(st, ctx, extra, log_weight):
    """The shared set-up of the two quadratures: S* = digits ln 10 + extra + log_weight log(max(gamma/U_Y, 1))
    (the integrands decay like e^s, times a power of gamma), or None without plastic amplitudes."""
    sp = st.sp
    idx = np.nonzero(~st.elastic)[0]
    if len(idx) == 0:
        return None
    sm = st.sm[idx]
    gf = np.asarray(ctx.to_float(st.gamma[idx]), dtype=float)
    Sstar_f = target_digits(ctx) * math.log(10) + extra + log_weight * np.log(np.maximum(gf / float(sp.UY), 1.0))
    return _PlasticRows(idx, sm, st.Um[idx], st.Lpm[idx], gf, Sstar_f)


def _gprime_plastic(st, ctx):
    """(2/(pi gamma^2)) int_{U_y}^{U_m} sqrt(gamma^2 - eps_up^2) dU over the plastic amplitudes, and its error."""
    sp = st.sp
    out = ctx.zeros_like(st.gamma)
    err = _zero_errors(ctx, len(st.gamma))
    pr = _plastic_rows(st, ctx, 4.0, 0.5)
    if pr is None:
        return out, err

    g = st.gamma[pr.idx]

    def f(s_nodes, rows):
        D, E, w = sp.DE(pr.sm[rows][:, None, None], pr.Lpm[rows][:, None, None], pr.Um[rows][:, None, None], s_nodes)
        if ctx.is_mp:  # no exponent range in mp: sqrt(D E), divided by gamma once after the quadrature
            return ctx.sqrt(ctx.where(D > 0, D, 0 * D) * E) * w
        gr = g[rows][:, None, None]
        with np.errstate(all="ignore"):
            # sqrt(D E)/gamma as sqrt((D/gamma)(E/gamma)): D and E are ~ gamma, whose square under- or
            # overflows float64 beyond 1e+-154 (an integral of size gamma^2 then reads 0 or inf)
            return ctx.sqrt(ctx.where(D > 0, D, 0 * D) / gr * (E / gr)) * w

    q, e_rule = ctx.quad(f, pr.sm, pr.Sstar_f, sqrt_lower=True, graded_upper=sp.graded_top,
                         singular_points=sp.singular_points)
    # q = int sqrt(D E) w ds / gamma (float64), int sqrt(D E) w ds (mp)
    if ctx.is_mp:
        out[pr.idx] = 2 * (q / g) / (ctx.pi * g)
        e_quad = e_rule / pr.gf * 2 / (math.pi * pr.gf)
    else:
        out[pr.idx] = 2 * q / (ctx.pi * g)
        e_quad = e_rule * 2 / (math.pi * pr.gf)
    # tail beyond S*: int sqrt(D E) w ds <= 2 gamma a e^{-S*}
    tail = 2 * 2 * float(sp.a) * _exp_neg(ctx, pr.Sstar_f) / (math.pi * pr.gf)
    truncated = np.asarray(ctx.to_float(pr.sm), dtype=float) < -pr.Sstar_f
    err[pr.idx] = e_quad + tail * truncated
    return out, err


def _gsecond_quad(st, ctx):
    """I2 = int_{U_y}^{U_m} U h/(1-h) dU by quadrature in s (yield functions without a closed form).

    s_m > -S*: the bounded integrand U h w/(1-h) on [s_m, 0].  s_m <= -S*
    (deep saturation; the integrand tends to a constant and does not decay), by
    parts: I2 = U_m Lp_m - (U_m^2 - U_y^2)/2 - int_{s_m}^0 Lp(s) w ds, whose
    integrand decays like |s| e^s (truncated at -S*, tail bounded).
    """
    sp = st.sp
    out = ctx.zeros_like(st.gamma)
    err = _zero_errors(ctx, len(st.gamma))
    pr = _plastic_rows(st, ctx, 6.0, 1.0)
    if pr is None:
        return out, err
    idx, Um, Lpm, Sstar_f = pr.idx, pr.Um, pr.Lpm, pr.Sstar_f
    trunc = np.asarray(pr.sm <= ctx.array(-Sstar_f), dtype=bool)

    def f(s_nodes, rows):
        with np.errstate(all="ignore"):
            direct = sp.U(s_nodes, ctx) * sp.r(s_nodes, ctx)
            parts = sp.Lp(s_nodes, ctx) * sp.a * ctx.exp(s_nodes)
        return ctx.where(trunc[rows][:, None, None], parts, direct)

    q, e = ctx.quad(f, pr.sm, Sstar_f, graded_upper=sp.graded_top, singular_points=sp.singular_points)
    byparts = Um * Lpm - (Um * Um - sp.Uy * sp.Uy) / 2 - q
    out[idx] = ctx.where(trunc, byparts, q)
    tail = (Sstar_f + 2) * _exp_neg(ctx, Sstar_f) * float(sp.a) * float(sp.a) * 4
    err[idx] = e + np.where(trunc, tail, 0.0) + np.where(trunc, 8 * error_number(ctx, ctx.eps) * magnitude(
        ctx, Um * Lpm), 0.0)
    return out, err


def _zero_errors(ctx, n):
    """n zero error estimates: float64, or mpf numbers in mp (:func:`vep_exact.quadrature.magnitude`)."""
    return np.zeros(n) if not ctx.is_mp else magnitude(ctx, ctx.zeros_like(np.zeros(n)))


def _exp_neg(ctx, S):
    """e^-S of float depths S as error numbers (mp: e^-S ~ 10^-dps does not underflow there)."""
    return np.exp(-S) if not ctx.is_mp else magnitude(ctx, ctx.exp(ctx.array(-np.asarray(S, dtype=float))))


# ----------------------------------------------------------------------------- moduli
@dataclass(frozen=True)
class ModuliResult:
    """First-harmonic moduli of the periodic cycle (paper eq. ``G''integral``).

    Attributes
    ----------
    gamma : array
        Strain amplitudes.
    omega : number
    storage, loss : arrays
        G' and G'' (Pa), numbers of ``ctx``.
    error_estimate : ndarray of float (float64), of mpf numbers (mp: no exponent range, so that an
        error of 1e-400 at 400 digits does not read 0; rounded up to 3 significant digits)
        Estimated absolute error (Pa) of the worse of G' and G'' per amplitude
        (max of ``storage_error`` and ``loss_error``).
    storage_error, loss_error : ndarray of float
        Estimated absolute errors (Pa) of G' and of G'' separately: the
        difference of two Gauss-Legendre rules (24 and 16 nodes per panel in
        float64), the bound of the truncated tail, and 8 ulp of the value.
    U_m : array
        Elastic-strain amplitude of each cycle.
    ctx : the number context.
    method : "direct" (every amplitude computed exactly) or "interpolated" (the float64 sweep path of
        :mod:`vep_exact.amplitude_interpolant`; the errors then include the measured interpolation error).

    Examples
    --------
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> r = moduli(Material(1.0, 0.0, Heaviside(1.0)), [0.5, 2.0])
    >>> r.storage.tolist(), r.U_m.tolist()            # elastic below U_Y; G' = mu/2 at 2 U_Y
    ([1.0, 0.5], [0.5, 1.0])
    >>> bool(np.all(r.error_estimate < 1e-13))
    True
    """

    gamma: object
    omega: object
    storage: object
    loss: object
    error_estimate: np.ndarray
    U_m: object
    ctx: object
    storage_error: np.ndarray = None
    loss_error: np.ndarray = None
    method: str = "direct"
    #: with ``U0``: the mean stress mu U_mean of each cycle (Pa) and how it is reached from U0 ("exact",
    #: "geometric", "algebraic"; :func:`vep_exact.cycle.periodic_cycle`); None from rest
    mean_stress: object = None
    approach: object = None
    #: U_Y - U_m and its log per amplitude, from the root of eq. (C) without cancellation (the log stays
    #: finite where the gap underflows); None on the interpolated path
    saturation_gap: object = None
    log_saturation_gap: object = None

    def records(self):
        from .moduli_records import moduli_records

        recs = moduli_records(self.gamma, self.storage, self.loss, self.error_estimate, self.U_m)
        if self.mean_stress is not None:   # a prepared state: its mean stress and approach per cycle
            for r, m, a in zip(recs, np.atleast_1d(self.mean_stress), np.atleast_1d(self.approach)):
                r.update({"mean_stress": m, "approach": a})
        return recs




def _normalised_moduli(yf, g, ctx):
    """(G'/mu, G''_elastic-plastic/mu, error estimate, U_m) for amplitudes g (1-d array of ctx)."""
    if yf.abrupt:
        g1, g2 = yf.abrupt_moduli(g, ctx)
        err = _zero_errors(ctx, len(g))
        return g1, g2, (err, err), yf.abrupt_cycle(g, ctx)[0], None
    st = _cycle_state(yf, g, ctx)
    sp = st.sp
    el = st.elastic
    gp = ctx.where(el, 2 * sp.UY + 0 * g, g)
    p = (st.Um + sp.Uy) / (2 * gp)
    qv = st.Lpm / (2 * gp)
    x = segment_angle(p, ctx.where(el, 0.5 + 0 * g, qv), ctx)
    g1_el = x_minus_sin(x, ctx) / (2 * ctx.pi)
    g1_pl, e1 = _gprime_plastic(st, ctx)
    g1 = ctx.where(el, 1 + 0 * g, g1_el + g1_pl)
    I2 = sp.G2(ctx.where(el, -1 + 0 * g, st.sm), ctx)
    if I2 is None:
        I2, e2 = _gsecond_quad(st, ctx)
    else:
        e2 = _zero_errors(ctx, len(g))
    g2 = ctx.where(el, 0 * g, 2 * (I2 / gp) / (ctx.pi * gp))
    gpf = np.asarray(ctx.to_float(gp), dtype=float)
    e2 = e2 / gpf * 2 / (math.pi * gpf)
    e2 = e2 + sp.loss_error(g2)
    # the root s_m of eq. (C) carries an error ds = 4 eps |s_m|: G''_ep, whose integral ends at U_m, moves
    # by (2/(pi gamma^2)) U_m h(U_m) |dLp/ds| ds (the integrand U h/(1-h) dU at its end; Sin2 deep in
    # saturation: |s_m| ulp of the value); G' is that of the cycle of an amplitude off by
    # d gamma = (|dU/ds| + |dLp/ds|) ds / 2, and |d log G'/d log gamma| <= 2 (-3/2 at large amplitude)
    pl = ~el
    if np.any(pl):
        smf = np.asarray(ctx.to_float(st.sm), dtype=float)
        with np.errstate(all="ignore"):
            s_at = ctx.where(pl, st.sm, -1 + 0 * g)
            slope = np.abs(np.asarray(ctx.to_float(sp.dLp_ds(s_at, ctx)), dtype=float))
            wf = np.asarray(ctx.to_float(sp.a * ctx.exp(s_at)), dtype=float)
            ds = 4 * error_number(ctx, ctx.eps) * np.abs(smf)  # findroot: relative tolerance 4 eps in s
            Umf = np.asarray(ctx.to_float(st.Um), dtype=float)
            hm = np.abs(np.asarray(ctx.to_float(ctx.array(sp.yf.h(st.Um, ctx))), dtype=float))
            e2 = e2 + np.where(pl, 2 / math.pi * (Umf / gpf) * (np.minimum(hm, 1.0) * slope / gpf) * ds, 0.0)
            g1f = np.abs(np.asarray(ctx.to_float(g1), dtype=float))
            e1 = e1 + np.where(pl, 2 * g1f * (wf + slope) * ds / (2 * gpf), 0.0)
    if not sp.exact:
        # U(s) is held as U_y - a expm1(s): near saturation w = U_Y - U keeps only eps U_Y absolutely
        w = np.asarray(ctx.to_float(sp.a * ctx.exp(st.sm)), dtype=float)
        extra = np.where(el, 0.0, error_number(ctx, ctx.eps) * float(sp.UY) / np.maximum(w, 1e-300)) * 1e-2
        e1 = e1 + extra
        e2 = e2 + extra
    return g1, g2, (e1, e2), st.Um, st.sm


#: float64 sweeps are computed in blocks of this many amplitudes: the quadrature's node arrays
#: (amplitudes x panels x nodes) then stay in cache and memory stays bounded for 10^6 amplitudes
CHUNK = 1024


def _chunked_moduli(yf, g, ctx):
    """:func:`_normalised_moduli` in blocks of :data:`CHUNK` amplitudes (float64; mp in one go).

    Returns (G'/mu, G''_ep/mu, (error of G'/mu, error of G''/mu), U_m, s_m or None)."""
    N = len(g)
    if ctx.is_mp or N <= CHUNK or yf.abrupt:  # abrupt: closed forms, no node arrays
        return _normalised_moduli(yf, g, ctx)
    parts = [_normalised_moduli(yf, g[i:i + CHUNK], ctx) for i in range(0, N, CHUNK)]
    g1 = np.concatenate([p[0] for p in parts])
    g2 = np.concatenate([p[1] for p in parts])
    e1 = np.concatenate([np.broadcast_to(np.asarray(p[2][0], dtype=float), (len(p[0]),)) for p in parts])
    e2 = np.concatenate([np.broadcast_to(np.asarray(p[2][1], dtype=float), (len(p[0]),)) for p in parts])
    Um = np.concatenate([p[3] for p in parts])
    sm = None if parts[0][4] is None else np.concatenate([p[4] for p in parts])
    return g1, g2, (e1, e2), Um, sm


#: float64: where G''_ep/mu ~ (gamma/U_Y)^p is a normal number but the loss integral int U h/(1-h) dU
#: ~ (gamma/U_Y)^(p+2) leaves the float64 range (p the small-amplitude exponent: below 10^(-290/(p+2)),
#: above 10^(-325/p), where it underflows), the amplitudes are computed at :data:`SMALL_RATIO_DPS` digits, whose numbers have
#: no exponent limit, and rounded to float64
SMALL_RATIO_DPS = 20


def _small_ratio_rows(yu, gu, g1, g2, e1, e2, Um, ctx):
    """The float64 results with the amplitudes of the band above (see :data:`SMALL_RATIO_DPS`) recomputed in mp."""
    if ctx.is_mp or yu.abrupt:
        return g1, g2, e1, e2, Um
    p = float(yu.small_amplitude_exponent())
    r = np.asarray(gu, dtype=float) / float(yu.U_Y_in(ctx))
    rows = np.nonzero((r < 10.0 ** (-290 / (p + 2))) & (r > 10.0 ** (-325 / p)))[0]
    if len(rows) == 0:
        return g1, g2, e1, e2, Um
    law = yu.small_amplitude_law(ctx)
    if law is not None:
        # h ~ c0 |U|^n: in this band the first-order law (eq. ``eq:G-low-amplitude``) is exact to a relative
        # (gamma/U_Y)^n < 1e-280, far below float64's rounding, and costs no quadrature
        return _small_amplitude_law_rows(law, rows, gu, g1, g2, e1, e2, Um)
    from .context import mp as _mp

    m = _mp(SMALL_RATIO_DPS)
    h1, h2, (f1, f2), hUm, _ = _normalised_moduli(yu, m.array(np.asarray(gu, dtype=float)[rows]), m)
    g1, g2, Um = (np.array(v, dtype=float) for v in (g1, g2, Um))
    e1 = np.array(np.broadcast_to(np.asarray(e1, dtype=float), g1.shape))
    e2 = np.array(np.broadcast_to(np.asarray(e2, dtype=float), g1.shape))
    g1[rows] = np.asarray(m.to_float(h1), dtype=float)
    g2[rows] = np.asarray(m.to_float(h2), dtype=float)
    Um[rows] = np.asarray(m.to_float(hUm), dtype=float)
    # the mp estimates plus the rounding to float64 (the 32 ulp of each value are added by moduli)
    e1[rows] = np.asarray(f1, dtype=float)
    e2[rows] = np.asarray(f2, dtype=float)
    return g1, g2, e1, e2, Um


def _small_amplitude_law_rows(law, rows, gu, g1, g2, e1, e2, Um):
    """Rows of the small-ratio band from the first-order law h ~ c0 |U|^n, U_y = 0 (float64):
    G'/mu = 1 - 2 c0 B_n gamma^n/(pi (n+1)), G''_ep/mu = 2 c0 gamma^n/(pi (n+2)), U_m = gamma - c0 gamma^(n+1)/(2(n+1)),
    B_n = sqrt(pi) Gamma((n+3)/2)/(2 Gamma(n/2 + 2)) (see :func:`vep_exact.asymptotes.moduli_asymptotes`)."""
    n, c0 = float(law[0]), float(law[1])
    g = np.asarray(gu, dtype=float)[rows]
    with np.errstate(under="ignore"):
        cg = c0 * np.power(g, n)     # pow is correctly rounded to ~1 ulp (exp(n log g) would lose |n log g| ulp)
    Bn = math.sqrt(math.pi) * math.exp(math.lgamma((n + 3) / 2) - math.lgamma(n / 2 + 2)) / 2
    g1, g2, Um = (np.array(v, dtype=float) for v in (g1, g2, Um))
    e1 = np.array(np.broadcast_to(np.asarray(e1, dtype=float), g1.shape))
    e2 = np.array(np.broadcast_to(np.asarray(e2, dtype=float), g1.shape))
    g1[rows] = 1 - 2 * Bn * cg / (math.pi * (n + 1))
    g2[rows] = 2 * cg / (math.pi * (n + 2))
    Um[rows] = g - g * cg / (2 * (n + 1))
    # the neglected second order is ~ c0 gamma^n < 1e-280 relative; pow, the products and lgamma round to a few ulp
    # (the 32 ulp of each value are added by moduli)
    e1[rows] = 8 * np.finfo(float).eps * np.abs(g1[rows])
    e2[rows] = 8 * np.finfo(float).eps * g2[rows]
    return g1, g2, e1, e2, Um


def moduli(material, gamma, omega=1, ctx=None, dps=None, method="auto", *, U0=None, certify=False, executor=None,
           progress=None, chunk=None) -> ModuliResult:
    """Storage and loss moduli G'(gamma, omega), G''(gamma, omega) of the periodic cycle (eq. ``G''integral``).

    Parameters
    ----------
    material : Material
    gamma : real or array
        Strain amplitudes (> 0, finite); str values are read exactly by mp contexts.
    omega : real > 0
        Angular frequency (rad/s): enters only through the viscous term eta*omega of G''.
    ctx, dps : number context (default float64, vectorised) or decimal digits.
    U0 : real, optional
        The elastic strain the sample is prepared in (at t = 0, eps = 0).  The moduli do not depend on it
        (below the threshold every limit cycle is elastic: G' = mu, G'' = eta omega), the mean stress and
        the approach do: ``mean_stress``, ``approach`` of the result (:func:`vep_exact.cycle.periodic_cycle`).
    method : "auto", "direct" or "interpolated"
        "direct": every amplitude by the exact computation.  "interpolated" (float64 only):
        through the verified Chebyshev interpolant in log amplitude of
        :mod:`vep_exact.amplitude_interpolant` (exact values at a few hundred points, each piece
        checked at points it was not fitted to; its error estimate includes the measured
        interpolation error).  "auto": interpolated for float64 sweeps of at least
        ``amplitude_interpolant.AUTO_MIN`` amplitudes of a non-Heaviside yield function, else direct.

    certify : bool
        True: certified enclosures with Arb balls (python-flint, the ``certify`` extra) at ``dps`` digits,
        a :class:`vep_exact.certify.CertifiedModuliResult` (Heaviside, Linear, PowerLaw, Sin2; others
        refused in one line).

    executor : concurrent.futures.Executor, optional
        Runs the sweep in fixed chunks on this executor (processes, threads, a dask ``distributed``
        client's executor); the output is the same, digit for digit, whatever runs it
        (:mod:`vep_exact.parallel`).
    progress : bool, optional
        True: the sweep runs in chunks with a progress bar on standard error (:mod:`vep_exact.progress`,
        needs tqdm; never on standard output).  The default shows none (``vep moduli`` shows one when
        standard error is a terminal and the work takes more than about 2 s).
    chunk : int, optional
        Amplitudes per chunk of the chunked sweep (default ``parallel.CHUNK_MP`` at high precision,
        ``parallel.CHUNK_FLOAT64`` in float64).

    Returns
    -------
    ModuliResult
        ``.storage`` = G' (<= mu), ``.loss`` = G'' (>= eta omega), ``.error_estimate``.

    Examples
    --------
    >>> from vep_exact import Material, Heaviside
    >>> r = moduli(Material(1.0, 0.0, Heaviside(1.0)), [0.5, 2.0])
    >>> [round(float(v), 12) for v in r.storage]
    [1.0, 0.5]
    >>> round(float(r.loss[1]), 12) == round(1 / 3.141592653589793, 12)
    True
    """
    if (ctx is None and dps is None and U0 is None and executor is None and not progress and chunk is None
            and not certify):   # float64 (no digits to check): one amplitude, long Heaviside sweeps
        fast = _scalar.fast_moduli(material, gamma, omega, None, None, method)
        if fast is not None:
            return _fast_result(fast)
    if certify:
        if U0 is not None or executor is not None:
            raise InvalidParameter("certify=True takes neither U0 nor executor")
        from .certify import certified_moduli

        return certified_moduli(material, gamma, omega, _certify_dps(ctx, dps))
    _check_digits(material, ctx, dps)
    if executor is not None or progress or chunk is not None:
        from functools import partial

        from . import parallel

        fn = moduli if U0 is None else partial(moduli, U0=U0)
        return parallel.moduli_sweep(fn, material, gamma, omega, ctx, dps, method, executor, progress, chunk)
    fast = None if U0 is not None or ctx is None else _scalar.fast_moduli(material, gamma, omega, ctx, dps, method)
    if fast is not None:   # one float64 amplitude, long float64 Heaviside sweeps
        return ModuliResult(*fast)
    material = _material(material)
    # mp: computed with guard digits from the conditioning, then rounded once (vep_exact.precision)
    out = as_context(ctx, dps)
    ctx = _precision.working_context(out, material.yield_function, gamma)
    g, shape = _gamma_array(gamma, ctx)
    om = _omega(omega, ctx)
    mu, eta = material.params(ctx)
    yf = material.yield_function
    if method not in ("auto", "direct", "interpolated"):
        raise InvalidParameter(f"method={method!r} must be 'auto', 'direct' or 'interpolated'")
    from . import amplitude_interpolant as _ai

    if method == "interpolated" and (ctx.is_mp or not yf.interpolates_moduli):
        raise InvalidParameter("method='interpolated' needs the float64 context and a built-in yield function "
                               "other than Heaviside (Linear, PowerLaw, Sin2)")
    use_interp = method == "interpolated" or (
        method == "auto" and not ctx.is_mp and yf.interpolates_moduli and len(g) >= _ai.AUTO_MIN)
    # the moduli depend on gamma/U_Y only: evaluated at U_Y ~ 1 (exact powers of two), U_m scaled back
    yu, gu, k = _unit_scale(yf, g, ctx)
    if use_interp:
        g1, g2, (e1, e2), Um, sm = _ai.interpolated_moduli(yu, gu, lambda gg: _chunked_moduli(yu, gg, ctx))
        sm = False   # the interpolant carries no root s_m: no saturation gap
        used = "interpolated"
    else:
        g1, g2, (e1, e2), Um, sm = _chunked_moduli(yu, gu, ctx)
        used = "direct"
    g1, g2, e1, e2, Um = _small_ratio_rows(yu, gu, g1, g2, e1, e2, Um, ctx)
    Um = _scale_back(Um, k, ctx)
    if not ctx.is_mp:  # G' <= mu, G'' >= eta omega: no rounding overshoot (G'/mu = 1 - O(gamma^n) at small gamma)
        g1, g2 = np.minimum(g1, 1.0), np.maximum(g2, 0.0)
    storage = mu * g1
    loss = mu * g2 + eta * om
    scale = float(mu)
    # quadrature estimate + rounding of the closed forms (a few ulp of the values); mp: mpf numbers (an
    # error below 1e-308 at more than 305 digits does not read 0)
    edt = float if not ctx.is_mp else object
    e1 = np.asarray(e1, dtype=edt) * scale + 32 * error_number(ctx, ctx.eps) * magnitude(ctx, storage)
    e2 = np.asarray(e2, dtype=edt) * scale + 32 * error_number(ctx, ctx.eps) * magnitude(ctx, loss)
    if not ctx.is_mp:
        # a subnormal value keeps fewer than 53 bits: at least 4 of its ulps (np.spacing is exact there)
        e1 = np.maximum(e1, 4 * np.spacing(np.abs(np.asarray(storage, dtype=float))))
        e2 = np.maximum(e2, 4 * np.spacing(np.abs(np.asarray(loss, dtype=float))))
    err = np.maximum(e1, e2)
    ms, ap = _prepared(material, g, U0, mu, ctx)
    gap, lgap = _gap(yu, gu, sm, k, ctx)
    extra = (ms, ap, gap, lgap)
    if shape == ():
        result = ModuliResult(g[0], om, storage[0], loss[0], err.reshape(()), Um[0], ctx,
                              e1.reshape(()), e2.reshape(()), used, *(None if v is None else v[0] for v in extra))
    else:
        result = ModuliResult(g.reshape(shape), om, storage.reshape(shape), loss.reshape(shape),
                              err.reshape(shape), Um.reshape(shape), ctx, e1.reshape(shape), e2.reshape(shape), used,
                              *(None if v is None else v.reshape(shape) for v in extra))
    numbers = ("gamma", "omega", "storage", "loss", "U_m") + tuple(
        f for f in ("mean_stress", "saturation_gap", "log_saturation_gap") if getattr(result, f) is not None)
    return _precision.rounded_result(result, out, numbers, _ROUNDING)


def _fast_result(fields):
    """ModuliResult(*fields) without the frozen dataclass's 14 checked attribute writes (one amplitude: a
    measurable part of the call)."""
    r = object.__new__(ModuliResult)
    r.__dict__.update(zip(_RESULT_FIELDS, fields))
    return r


_RESULT_FIELDS = tuple(ModuliResult.__dataclass_fields__)


def _gap(yu, gu, sm, k, ctx):
    """(U_Y - U_m, its log) from the root s_m of eq. (C) (a e^(s_m), log a + s_m: no cancellation), scaled
    back by 2^k; the abrupt family: U_Y - gamma below U_Y, 0 (log -inf) above; None without a root."""
    if sm is False or (sm is None and not yu.abrupt):
        return None, None
    UY, Uy = yu.U_Y_in(ctx), yu.U_y_in(ctx)
    el = np.asarray(gu <= (UY if yu.abrupt else Uy), dtype=bool)
    one = 1 + 0 * gu
    with np.errstate(all="ignore"):
        d_el = UY - ctx.where(el, gu, 0 * gu)
        if yu.abrupt:
            gap = ctx.where(el, d_el, 0 * gu)
            lgap = ctx.where(el, ctx.log(ctx.where(el, d_el, one)), -ctx.inf + 0 * gu)
        else:
            a = UY - Uy
            s_at = ctx.where(el, -1 + 0 * gu, sm)
            gap = ctx.where(el, d_el, ctx.exp(s_at) * a)
            lgap = ctx.where(el, ctx.log(ctx.where(el, d_el, one)), s_at + ctx.log(a + 0 * gu))
    return _scale_back(gap, k, ctx), lgap + k * ctx.ln2


def _prepared(material, g, U0, mu, ctx):
    """(mean stresses, approaches) of the cycles from the prepared state U0, or (None, None) from rest."""
    if U0 is None:
        return None, None
    from .cycle import _prepared_state

    states = [_prepared_state(material, gi, U0, ctx) for gi in g]
    ms = ctx.array([st[0] * mu for st in states])
    return ms, np.array([st[1] for st in states], dtype=object)


#: the most digits the moduli of a gradual yield function (every one but Heaviside) are computed at: their
#: quadratures' Gauss rules grow with the digits (nodes ~ dps, each node and evaluation costing ~ dps^1.6):
#: 8 s for the power law n = 2 at 350 digits on a loaded 2-core machine, 22 s at 400, minutes at 700
MAX_MODULI_DPS = 350


def _check_digits(material, ctx, dps):
    """Refuse up front (one line) more than :data:`MAX_MODULI_DPS` digits for a gradual yield function."""
    c = as_context(ctx, dps)
    yf = _material(material).yield_function
    limit = getattr(yf, "dps_limit", lambda: None)()
    if limit is not None and limit < MAX_MODULI_DPS:
        return   # the family's own, lower limit is refused by it (the general power law's tables)
    if c.is_mp and c.dps > MAX_MODULI_DPS and not yf.abrupt:
        from .families.custom import MAX_CUSTOM_DPS, CustomYield

        if isinstance(yf, CustomYield) and c.dps > MAX_CUSTOM_DPS:
            return   # beyond every computation of a custom formula: refused by it, naming its limit
        raise InvalidParameter(
            f"dps={c.dps} must be <= {MAX_MODULI_DPS} for the moduli of {type(yf).__name__} (every yield function "
            "but Heaviside: the Gauss rules of their quadratures grow with the digits, minutes beyond)")


def _certify_dps(ctx, dps):
    c = as_context(ctx, dps)
    if not c.is_mp:
        raise InvalidParameter("certify=True needs dps (or an mp context): the enclosures are of dps digits")
    return c.dps


#: the error fields of a ModuliResult and the values whose final rounding each carries
_ROUNDING = {"error_estimate": ("storage", "loss"), "storage_error": ("storage",), "loss_error": ("loss",)}


def storage_modulus(material, gamma, omega=1, ctx=None, dps=None):
    """G'(gamma): first-harmonic in-phase modulus (eq. ``G''integral``); see :func:`moduli`.

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y: G' = mu (x - sin x)/(2 pi) with
    x = 4 asin(sqrt(U_Y/gamma)) = pi, so G' = mu/2:

    >>> from vep_exact import Heaviside, Material
    >>> round(float(storage_modulus(Material(1.0, 0.0, Heaviside(1.0)), 2.0)), 14)
    0.5
    """
    return moduli(material, gamma, omega, ctx, dps).storage


def loss_modulus(material, gamma, omega=1, ctx=None, dps=None):
    """G''(gamma, omega): first-harmonic out-of-phase modulus, eta*omega included (eq. ``G''integral``).

    Examples
    --------
    Abrupt yielding: the parallelogram cycle dissipates 4 mu U_Y (gamma - U_Y)
    per cycle, G'' = 4 mu U_Y (gamma - U_Y)/(pi gamma^2) + eta omega:

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> G2 = float(loss_modulus(Material(1.0, 0.5, Heaviside(1.0)), 2.0, omega=2.0))
    >>> abs(G2 - (1 / math.pi + 0.5 * 2.0)) < 1e-14
    True
    """
    return moduli(material, gamma, omega, ctx, dps).loss



def storage_deficit(material, gamma, ctx=None, dps=None):
    """1 - G'/mu without cancellation (G' of eq. ``G''integral``), as numbers of ``ctx``.

    With d eps = dU/(1 - h) on the plastic part of the up-leg, the unit integral
    (2/(pi gamma^2)) int sqrt(gamma^2 - eps^2) d eps minus the G' integral is

        1 - G'/mu = (2/(pi gamma^2)) int_{plastic} sqrt(gamma^2 - eps^2) h(U(eps)) d eps
                  = (2/(pi gamma^2)) int_{s_m}^0 sqrt(D E) r(s) ds,   r = h w/(1 - h),

    a positive integrand (D, E of the G' integrand, r that of G''): accurate however small the deficit.
    Abrupt h: the circular segment (x - sin x)/(2 pi) at x = 4 asin(sqrt((gamma - U_Y)/gamma)).  Where
    G'/mu < 1/2 the deficit is formed as 1 - G'/mu (no cancellation there); elastic cycles: 0.

    >>> from vep_exact import Material, Heaviside
    >>> print(f"{float(storage_deficit(Material(1.0, 0.0, Heaviside(1.0)), 1.0 + 1e-8)):.4e}")   # (16/(3 pi)) 1e-12
    1.6977e-12
    """
    material = _material(material)
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    yu, gu, _ = _unit_scale(material.yield_function, g, ctx)
    if yu.abrupt:
        UY = yu.U_Y_in(ctx)
        pl = np.asarray(gu > UY, dtype=bool)
        q = ctx.where(pl, (gu - UY) / gu, 0 * gu)
        out = ctx.where(pl, x_minus_sin(4 * ctx.asin(ctx.sqrt(q)), ctx) / (2 * ctx.pi), 0 * gu)
    else:
        g1 = _normalised_moduli(yu, gu, ctx)[0]
        out = 1 - g1
        st = _cycle_state(yu, gu, ctx)
        pr = _plastic_rows(st, ctx, 4.0, 0.5)
        if pr is not None:
            sp = st.sp
            gp = st.gamma[pr.idx]
            near = np.asarray(ctx.to_float(g1[pr.idx]), dtype=float) > 0.5

            def f(s_nodes, rows):
                D, E, w = sp.DE(pr.sm[rows][:, None, None], pr.Lpm[rows][:, None, None],
                                pr.Um[rows][:, None, None], s_nodes)
                if hasattr(sp, "r"):
                    r = sp.r(s_nodes, ctx)
                else:  # h w/(1 - h) from h itself: exact where h << 1, the regime of a small deficit
                    with np.errstate(all="ignore"):
                        h = ctx.array(sp.yf.h(sp.U(s_nodes, ctx), ctx))
                        om = 1 - h   # > 0 on the interval; padded nodes of unused panels may sit at U_Y
                        ok = np.asarray(om > 0, dtype=bool)
                        r = ctx.where(ok, h * w / ctx.where(ok, om, 1 + 0 * om), 0 * om)
                if ctx.is_mp:
                    return ctx.sqrt(ctx.where(D > 0, D, 0 * D) * E) * r
                gr = gp[rows][:, None, None]
                with np.errstate(all="ignore"):
                    return ctx.sqrt(ctx.where(D > 0, D, 0 * D) / gr * (E / gr)) * r

            q, _ = ctx.quad(f, pr.sm, pr.Sstar_f, sqrt_lower=True, graded_upper=sp.graded_top,
                            singular_points=sp.singular_points)
            d = 2 * (q / gp) / (ctx.pi * gp) if ctx.is_mp else 2 * q / (math.pi * gp)
            out[pr.idx] = ctx.where(near, d, out[pr.idx])
        out = ctx.where(st.elastic, 0 * gu, out)
    return out[0] if shape == () else out.reshape(shape)

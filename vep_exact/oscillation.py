"""Oscillating shear eps = gamma sin(omega t): the exact periodic cycle and the moduli G', G''.

Paper, section "Oscillating shear" (subsections "Hysteresis cycle and
non-linear response", "Storage and loss moduli: predictions", eq.
``G''integral``).  Derivations (checked by the tests against independent
quadratures of the time signal and against higher precision):

Periodic cycle
    U depends on the strain path only, so the periodic state is a fixed point
    of the half-cycle map.  The up-leg starts at (eps = -gamma, U = -U_m),
    unloads elastically to U = 0 (strain U_m), loads elastically up to U_y and
    plastically up to U_m at eps = +gamma:

        U_m + loading_strain(0, U_m) = 2 gamma.                        (C)

    gamma <= U_y: purely elastic, U_m = gamma.  Heaviside: U_m = U_Y for
    gamma >= U_Y.  Linear (a = U_Y - U_y): with s = log((U_Y - U_m)/a), (C)
    reads expm1(s) + s = -2 (gamma - U_y)/a, i.e. (U_Y - U_m)/a =
    W(exp((U_Y + U_y - 2 gamma)/a)) (Lambert W; s = X - omega(X) with the
    Wright omega function, no underflow).  Other yield functions: safeguarded
    Newton in the same variable s, which stays well conditioned when U_m
    approaches U_Y (s -> -inf) and when it approaches U_y (s -> 0).

Moduli (first harmonic, eq. ``G''integral``)
    G' = (omega/(pi gamma)) int_0^T sigma sin(omega t) dt,
    G'' = (omega/(pi gamma)) int_0^T sigma cos(omega t) dt, with
    sigma = mu U + eta epsdot.  The viscous term adds eta*omega to G'' and 0 to
    G' (the paper prints G'' = eta at low amplitude: it holds for omega = 1 only,
    see docs/errata.md).  Using U(t + T/2) = -U(t) and integrating by parts along
    the up-leg (U is a function of eps there):

        G'    = (2 mu/(pi gamma^2)) int_{-U_m}^{U_m} sqrt(gamma^2 - eps_up(U)^2) dU
        G''_el = -(2 mu/(pi gamma^2)) int_{-U_m}^{U_m} eps_up(U) dU
               = (2 mu/(pi gamma^2)) int_{U_y}^{U_m} U h(U)/(1 - h(U)) dU.

    The elastic part of G' is a circular-segment area: (x - sin x)/(2 pi) mu with
    x = 4 asin(sqrt((U_m + U_y)/(2 gamma))).  The G'' integral has closed forms
    for Linear, PowerLaw n = 1, 2 and Sin2; the plastic part of G' is a
    quadrature in s = log((U_Y - U)/(U_Y - U_y)), split into panels graded
    towards both ends, with a t^2 substitution removing the square-root
    singularity at U = U_m.  Heaviside (U_m = U_Y, no plastic area in dU):

        G' = mu (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)),
        G'' = (4 mu/pi)(U_Y/gamma)(1 - U_Y/gamma) + eta omega     (gamma > U_Y).

    At large amplitude G' ~ (16/(3 pi)) mu (U_Y/gamma)^(3/2) (the paper prints
    4/pi, eq. ``Gsecondhigh``) and G'' ~ (4/pi) mu U_Y/gamma + eta omega.

Accuracy and speed (bench/bench_moduli.py, docs/performance_moduli.md)
    float64 agrees with the mp context at 50 digits to a few 1e-16 relative
    for gamma/U_Y in 1e-6..1e8 (tests; a steep power law's G'' to ~(n + 2) ulp,
    its conditioning); mp at d digits agrees with 2d digits to better than
    10^-(d-3) for d up to 100 (tests), and every result carries an error
    estimate that bounds the observed error (the panel rules converge like
    3^-2n, so the fine rule errs by at most |d| 3^-2(n_f - n_c), d the
    difference of the two rules).  The general power law takes phi and the
    loss integral from the per-(n, precision) Chebyshev representation of
    :mod:`vep_exact.families.power_strain`, so its G'' is a closed form in s_m and its G'
    quadrature evaluates one short series per node.
    Speed (2-core machine, docs/performance_moduli.md): float64, every amplitude
    exactly (method="direct"): Heaviside 1.3e7 amplitudes/s, Linear and n = 2
    1.8e5-3.8e5/s, Sin2 ~9e4/s, non-integer n ~4e4/s; float64 sweeps of >= 2000
    amplitudes (method "auto", the default) go through the verified interpolant
    of :mod:`vep_exact.amplitude_interpolant`: 2.7e5-1.6e6/s for every built-in
    other than Heaviside.  30 digits: 0.5-30 ms per amplitude for Heaviside,
    Linear, n = 2 and Sin2, 35-45 ms for non-integer n (about 50 ms for n as
    small as 0.05) after a first call of ~0.2 s that builds its Chebyshev
    tables at that precision.
    Panels: graded towards both ends of [s_m, 0] (the t^2 substitution at the
    square-root end s_m); towards s = 0 for non-integer n with ratios and rule
    sizes from :func:`_graded_ratios`; split where a power law with n > 2 has
    complex singularities (x^n = 1) near the real axis
    (:func:`_split_for_singularities`).
    CustomYield (and any other yield function) goes through its
    loading_strain in U: accurate while U_Y - U_m >> eps U_Y (its error
    estimate says so), not in deep saturation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import numpy as np

from .context import as_context
from .errors import InvalidParameter, NoConvergence, check_positive

__all__ = [
    "storage_modulus", "loss_modulus", "moduli", "ModuliResult",
    "periodic_cycle", "PeriodicCycle", "cycle_amplitude", "transient_cycles", "moduli_asymptotes",
]


# ----------------------------------------------------------------------------- helpers
def _material(material):
    from .material import Material

    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    return material


def _gamma_array(gamma, ctx):
    if not ctx.is_mp and not isinstance(gamma, (str, bool)):
        try:
            arr = np.asarray(gamma)
        except Exception:  # pragma: no cover
            arr = None
        if arr is not None and arr.dtype.kind in "fiu" and arr.size:
            f = arr.astype(float).ravel()
            if not np.all(np.isfinite(f)):
                bad = f[~np.isfinite(f)][0]
                raise InvalidParameter(f"gamma={bad!r} must be finite")
            if np.any(f <= 0):
                bad = f[f <= 0][0]
                raise InvalidParameter(f"gamma={bad!r} must be > 0 (a strain amplitude)")
            return f, (() if arr.ndim == 0 else arr.shape)
    if isinstance(gamma, str):
        vals = [gamma]
        scalar = True
    else:
        scalar = np.ndim(gamma) == 0
        vals = np.atleast_1d(np.asarray(gamma, dtype=object)).ravel().tolist()
    if not vals:
        raise InvalidParameter("gamma must hold at least one amplitude")
    fl = []
    for v in vals:
        if isinstance(v, bool):
            raise InvalidParameter(f"gamma={v!r} must be a real number")
        try:
            f = float(v)
        except (TypeError, ValueError):
            raise InvalidParameter(f"gamma={v!r} must be a real number") from None
        if not math.isfinite(f):
            raise InvalidParameter(f"gamma={v!r} must be finite")
        if f <= 0:
            raise InvalidParameter(f"gamma={v!r} must be > 0 (a strain amplitude)")
        fl.append(f)
    if ctx.is_mp:
        arr = ctx.array([v if not isinstance(v, (np.floating,)) else float(v) for v in vals])
    else:
        arr = np.asarray(fl, dtype=float)
    shape = () if scalar else np.shape(gamma)
    return arr, shape


def _omega(omega, ctx):
    if isinstance(omega, str):
        check_positive("omega", float(omega) if _isnum(omega) else omega)
    else:
        check_positive("omega", omega)
    return ctx.convert(omega)


def _isnum(text):
    try:
        float(text)
        return True
    except ValueError:
        raise InvalidParameter(f"omega={text!r} must be a number") from None


def _x_minus_sin(x, ctx):
    """x - sin(x) without cancellation (series below x = 1), x >= 0, vectorised."""
    x = ctx.array(x)
    if not ctx.is_mp:
        out = x - np.sin(x)
        small = x < 1
        if np.any(small):
            xs = x[small]
            y = xs * xs
            acc = np.zeros_like(xs)
            for k in range(11, 0, -1):  # sum_{k>=1} (-1)^(k+1) x^(2k+1)/(2k+1)!, 11 terms: 1/25! < 1e-25
                acc = acc * y + ((-1.0) ** (k + 1)) / math.factorial(2 * k + 1)
            out[small] = acc * xs * y
        return out
    small = x < 1
    xs = ctx.where(small, x, 0 * x)
    x2 = xs * xs
    term = xs * x2 / 6
    total = term
    k = 3
    for _ in range(200):
        term = -term * x2 / ((k + 1) * (k + 2))
        total = total + term
        k += 2
        if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.125 * ctx.fabs(total) + (total == 0), dtype=bool)):
            break
    return ctx.where(small, total, x - ctx.sin(ctx.where(small, 1 + 0 * x, x)))


def _seg_angle(p, q, ctx):
    """x = 4 asin(sqrt(p)) with q = 1 - p given separately (no cancellation near p = 1)."""
    return 4 * ctx.atan2(ctx.sqrt(p), ctx.sqrt(q))


def _series_loop(first_term, ratio_fn, ctx, nmax=400):
    """Sum of a power series term_{j+1} = term_j * ratio_fn(j) until relative eps."""
    total = first_term
    term = first_term
    for j in range(nmax):
        term = term * ratio_fn(j)
        total = total + term
        if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.125 * ctx.fabs(total) + (total == 0), dtype=bool)):
            return total
    raise NoConvergence("series did not converge")


@lru_cache(maxsize=8)
def _tan_series_coeffs(nterms):
    """c_n (n >= 2) of g(y) = y tan y + log cos y - y^2/2 = sum c_n y^(2n), exact Fractions."""
    # Bernoulli numbers B_0..B_{2N} (Akiyama-Tanigawa)
    N = 2 * nterms + 2
    B = []
    a = [Fraction(0)] * (N + 1)
    for m in range(N + 1):
        a[m] = Fraction(1, m + 1)
        for j in range(m, 0, -1):
            a[j - 1] = j * (a[j - 1] - a[j])
        B.append(a[0])  # B_1 = +1/2 here, unused
    out = []
    for n in range(1, nterms + 1):
        fact_2n = math.factorial(2 * n)
        c = Fraction(2 ** (2 * n) * (2 ** (2 * n) - 1)) * abs(B[2 * n]) / fact_2n * Fraction(2 * n - 1, 2 * n)
        out.append(c)
    return tuple(out[1:])  # from n = 2


# ----------------------------------------------------------------------------- s-parametrisations
def _c(value, ctx):
    """A constant for array arithmetic: in mp a 0-d object array, so that constant * array stays a
    numpy operation (an mpf on the left would first try, slowly, to convert the array)."""
    if ctx.is_mp:
        return np.array(value, dtype=object)
    return value


def _s(value):
    """The scalar inside a constant made by :func:`_c`."""
    return value[()] if isinstance(value, np.ndarray) else value


class _SParam:
    """A plastic loading branch parametrised by s = log(w/a), w = U_Y - U, a = U_Y - U_y (s in (-inf, 0]).

    Methods take arrays of ``ctx`` (or scalars of ctx.mp through ``M``).
    ``Lp(s)``: plastic loading strain from U_y to U(s);
    ``dLp(sm, s)`` = Lp(sm) - Lp(s) >= 0 for sm <= s, without cancellation;
    ``dLp_ds(s)`` = -w/(1 - h);  ``r(s)`` = h w/(1 - h)  (G'' integrand / U in ds);
    ``G2(sm)``: closed form of int_{U_y}^{U_m} U h/(1-h) dU, or None.
    """

    exact = True  # w is represented without loss as s -> -inf

    def __init__(self, yf, ctx):
        self.yf = yf
        self.ctx = ctx
        self.UY = _c(yf.U_Y_in(ctx), ctx)
        self.Uy = _c(yf.U_y_in(ctx), ctx)
        self.a = _c(yf.U_Y_in(ctx) - yf.U_y_in(ctx), ctx)

    def U(self, s, M):
        return self.Uy - self.a * M.expm1(s)

    def guess(self, c, ctx):
        # small plastic part: Lp ~ U - U_y, so -2 a expm1(s) ~ c
        return ctx.log1p(-ctx.where(c < self.a, c, 0 * c) / (2 * self.a)) + ctx.where(c < self.a, 0 * c, -c / self.a)

    def G2(self, sm, ctx):
        return None

    def DE(self, smm, Lpm, Umm, s):
        """(D, E, w) of the G' integrand sqrt(D E) w: D = Lp(s_m) - Lp(s), E = U_m + U_y + Lp(s), w = a e^s."""
        ctx = self.ctx
        return self.dLp(smm, s, ctx), Umm + self.Uy + self.Lp(s, ctx), self.a * ctx.exp(s)


class _LinearS(_SParam):
    """h = (U - U_y)/(U_Y - U_y): Lp = -a s (also PowerLaw n = 1 with U_y = 0)."""

    def Lp(self, s, M):
        return -self.a * s

    def dLp(self, sm, s, M):
        return self.a * (s - sm)

    def dLp_ds(self, s, M):
        return -self.a + 0 * s

    def r(self, s, M):
        return -self.a * M.expm1(s)

    def guess(self, c, ctx):
        X = 1 - c / self.a
        return X - ctx.wright_omega(X)

    def G2(self, sm, ctx):
        # U_y a f1 + a^2 f2, f1 = expm1(s) - s, f2 = f1 - expm1(s)^2/2 (series for |s| < 1)
        small = ctx.fabs(sm) < 1
        ss = ctx.where(small, sm, 0 * sm)
        # f1 = sum_{k>=2} s^k/k! ; f2 = sum_{k>=3} (2 - 2^(k-1)) s^k/k!
        t = ss * ss / 2
        f1s = t
        f2s = 0 * ss
        pw = 2  # 2^(k-1) at k = 2
        k = 2
        for _ in range(400):
            k += 1
            t = t * ss / k
            pw *= 2
            f1s = f1s + t
            f2s = f2s + (2 - pw) * t
            if np.all(np.asarray(ctx.fabs(t) * pw <= ctx.eps * 0.0625 * (ctx.fabs(f2s) + (f2s == 0)), dtype=bool)) and k > 4:
                break
        em = ctx.expm1(ctx.where(small, 0 * sm - 2, sm))
        sb = ctx.where(small, 0 * sm - 2, sm)
        f1b = em - sb
        f2b = f1b - em * em / 2
        f1 = ctx.where(small, f1s, f1b)
        f2 = ctx.where(small, f2s, f2b)
        return self.Uy * self.a * f1 + self.a * self.a * f2


class _Power2S(_SParam):
    """h = (U/U_Y)^2: Lp = U_Y atanh(x) = (U_Y/2)(log1p(x) - s), x = -expm1(s)."""

    def Lp(self, s, M):
        x = -M.expm1(s)
        return self.UY / 2 * (M.log1p(x) - s)

    def dLp(self, sm, s, M):
        x = -M.expm1(s)
        num = -M.exp(s) * M.expm1(sm - s)  # x_m - x = e^s - e^sm
        return self.UY / 2 * ((s - sm) + M.log1p(num / (1 + x)))

    def dLp_ds(self, s, M):
        return -self.UY / (2 - M.exp(s))

    def r(self, s, M):
        x = -M.expm1(s)
        return self.UY * x * x / (1 + x)

    def guess(self, c, ctx):
        big = c > self.UY
        cs = ctx.where(big, 0 * c, c)
        small_guess = ctx.log1p(-cs / (2 * self.UY))
        cb = ctx.where(big, c, 2 * self.UY + 0 * c)
        big_guess = ctx.log(2 + 0 * c) + 2 * (self.UY - cb) / self.UY
        return ctx.where(big, big_guess, small_guess)

    def G2(self, sm, ctx):
        # (U_Y^2/2) [-log(1 - z) - z], z = x_m^2, 1 - z = e^s (2 - e^s)
        x = -ctx.expm1(sm)
        z = x * x
        small = z < 0.5
        zs = ctx.where(small, z, 0 * z)
        ser = _series_loop(zs * zs / 2, lambda j: zs * (j + 2) / (j + 3), ctx)
        big = -sm - ctx.log1p(x) - z
        return self.UY * self.UY / 2 * ctx.where(small, ser, big)


class _Sin2S(_SParam):
    """h = sin^2(k U), k = pi/(2 U_Y): Lp = tan(k U)/k = cot(k w)/k."""

    def __init__(self, yf, ctx):
        super().__init__(yf, ctx)
        self.k = _c(ctx.pi / (2 * yf.U_Y_in(ctx)), ctx)

    def _cot(self, s, M):
        w = self.UY * M.exp(s)
        U = -self.UY * M.expm1(s)
        if M is self.ctx:
            return self.ctx.where(U <= w, M.tan(self.k * U), 1 / M.tan(self.k * w))
        return M.tan(self.k * U) if U <= w else 1 / M.tan(self.k * w)

    def Lp(self, s, M):
        return self._cot(s, M) / self.k

    def dLp(self, sm, s, M):
        k = self.k
        w = self.UY * M.exp(s)
        wm = self.UY * M.exp(sm)
        dw = -w * M.expm1(sm - s)
        return M.sin(k * dw) / (k * M.sin(k * wm) * M.sin(k * w))

    def dLp_ds(self, s, M):
        w = self.UY * M.exp(s)
        sw = M.sin(self.k * w)
        return -w / (sw * sw)

    def DE(self, smm, Lpm, Umm, s):
        """The G' integrand's factors with one exp, two expm1, one tan and two sin per node."""
        ctx = self.ctx
        k = self.k
        w = self.UY * ctx.exp(s)
        U = -self.UY * ctx.expm1(s)
        near = np.asarray(U <= w, dtype=bool)
        tq = ctx.tan(ctx.where(near, k * U, k * w))
        L = ctx.where(near, tq, 1 / tq) / k  # tan(kU)/k = cot(kw)/k, from the smaller angle
        skw = ctx.sin(k * w)
        swm = ctx.sin(k * (self.UY * ctx.exp(smm)))  # per amplitude
        dw = -w * ctx.expm1(smm - s)
        D = ctx.sin(k * dw) / (k * swm * skw)
        return D, Umm + L, w

    def r(self, s, M):
        w = self.UY * M.exp(s)
        ct = self._cot(s, M)
        return w * ct * ct

    def guess(self, c, ctx):
        big = c > 2 * self.UY
        cs = ctx.where(big, 0 * c, c)
        small_guess = ctx.log1p(-cs / (2 * self.UY) * 0.999)
        cb = ctx.where(big, c, 3 * self.UY + 0 * c)
        big_guess = -ctx.log((cb - self.UY) * self.k * self.k * self.UY)
        return ctx.where(big, big_guess, small_guess)

    def G2(self, sm, ctx):
        k = self.k
        Um = self.U(sm, ctx)
        y = k * Um
        small = y < 0.5
        ys = ctx.where(small, y, 0 * y)
        y2 = ys * ys
        nterms = 30 if not ctx.is_mp else int(ctx.dps * 1.1) + 10
        coeffs = _tan_series_coeffs(nterms)
        total = 0 * ys
        p = y2 * y2
        for c in coeffs:
            cc = (c.numerator / c.denominator) if not ctx.is_mp else ctx.mp.mpf(c.numerator) / c.denominator
            term = cc * p
            total = total + term
            p = p * y2
            if np.all(np.asarray(ctx.fabs(term) <= ctx.eps * 0.0625 * ctx.fabs(total) + (total == 0), dtype=bool)):
                break
        yb = ctx.where(small, 1 + 0 * y, y)
        smb = ctx.where(small, 0 * sm - 1, sm)
        wmb = self.UY * ctx.exp(smb)
        big = yb * self._cot(smb, ctx) + ctx.log(ctx.sin(k * wmb)) - yb * yb / 2
        return ctx.where(small, total, big) / (k * k)


@lru_cache(maxsize=64)
def _power_law_singularities(n):
    """Singularities of phi(x(s)), x = 1 - e^s, off the real s axis: x^n = 1 on the principal branch, i.e.
    x = e^(i theta_k), theta_k = 2 pi k/n <= pi, s_k = log(1 - e^(i theta_k))
    = log(2 sin(theta_k/2)) + i (theta_k - pi)/2 (and conjugates).  For large n the points with small k crowd
    at Im s = -pi/2: all k <= 64, then k growing by 2 % (a finer set than any panel resolves)."""
    kmax = int(math.floor(n / 2))
    if kmax < 1:
        return np.zeros(0, dtype=complex)
    ks = list(range(1, min(kmax, 64) + 1))
    k = 64.0
    while k * 1.02 < kmax:
        k *= 1.02
        ks.append(int(k))
    ks.append(kmax)
    theta = 2 * math.pi * np.unique(np.array(ks, dtype=float)) / n
    theta = theta[theta <= math.pi]
    s_k = np.log(2 * np.sin(theta / 2)) + 1j * (theta - math.pi) / 2
    return s_k


class _PowerNS(_SParam):
    """h = (U/U_Y)^n, any real n: Lp = U_Y f0(s), f0 = phi(x) = int_0^x dt/(1 - t^n) (eq. gamma_(U)).

    phi and the loss integral int_0^U U' h/(1-h) dU' = U_Y^2 f1 come from the per-(n, context)
    Chebyshev representation of :mod:`vep_exact.families.power_strain` (no series per quadrature node);
    G'' is then a closed form in s_m.  Non-integer n: h is not analytic at U = 0 (s = 0), so the
    G' panels are graded geometrically towards s = 0.
    """

    graded_top = 0.0

    def __init__(self, yf, ctx):
        from .families.power_strain import power_strain

        super().__init__(yf, ctx)
        self.n = _c(yf._n(ctx), ctx)
        self.ps = power_strain(yf.n, ctx)
        nf = float(yf.n)
        self.graded_top = nf if nf != round(nf) else 0.0
        self.singular_points = _power_law_singularities(nf)

    def Lp(self, s, M):
        return self.ps.f0(s) * _s(self.UY)

    def DE(self, smm, Lpm, Umm, s):
        f, w, z, v = self.ps.evaluate(0, s)
        L = f * _s(self.UY)
        return Lpm - L, Umm + L, w * _s(self.a)

    def dLp_ds(self, s, M):
        f, w, z, v = self.ps.evaluate(0, s)
        return -(w / v) * _s(self.UY)

    def G2(self, sm, ctx):
        return self.ps.f1(sm) * (_s(self.UY) * _s(self.UY))

    def guess(self, c, ctx):
        big = c > self.UY
        cs = ctx.where(big, 0 * c, c)
        return ctx.where(big, -self.n * c / self.UY, ctx.log1p(-cs / (2 * self.UY)))


class _GenericS(_SParam):
    """Any yield function through its loading_strain (U loses digits where U_Y - U < eps U_Y)."""

    exact = False

    def Lp(self, s, M):
        return self._L(s, M)

    def _L(self, s, M):
        ctx = self.ctx
        U = self.U(s, ctx)
        with np.errstate(all="ignore"):
            return ctx.array(self.yf.loading_strain(ctx.array(self.Uy + 0 * U), U, ctx))

    def dLp(self, sm, s, M):
        return self._L(sm, M) - self._L(s, M)

    def _one_minus_h(self, s):
        ctx = self.ctx
        h = ctx.array(self.yf.h(self.U(s, ctx), ctx))
        om = 1 - h
        ok = np.asarray(om > 0, dtype=bool)
        return h, ctx.where(ok, om, ctx.tiny + 0 * om), ok

    def dLp_ds(self, s, M):
        ctx = self.ctx
        w = self.a * ctx.exp(s)
        h, om, ok = self._one_minus_h(s)
        with np.errstate(all="ignore"):
            return -w / om

    def r(self, s, M):
        ctx = self.ctx
        w = self.a * ctx.exp(s)
        h, om, ok = self._one_minus_h(s)
        with np.errstate(all="ignore"):
            return ctx.where(ok, h * w / om, 0 * w)


def _sparam(yf, ctx):
    from .families import Linear, PowerLaw, Sin2

    if isinstance(yf, Linear):
        return _LinearS(yf, ctx)
    if isinstance(yf, PowerLaw) and float(yf.n) == 1.0:
        return _LinearS(yf, ctx)
    if isinstance(yf, PowerLaw) and float(yf.n) == 2.0:
        return _Power2S(yf, ctx)
    if isinstance(yf, Sin2):
        return _Sin2S(yf, ctx)
    if isinstance(yf, PowerLaw):
        return _PowerNS(yf, ctx)
    return _GenericS(yf, ctx)


def _solve_sm(sp, c, ctx):
    """Root s_m of F(s) = -a expm1(s) + Lp(s) - c (c = 2(gamma - U_y) > 0): eq. (C) in the variable s.

    Safeguarded Newton: the bracket [lo, 0] with F(lo) > 0 > F(0) = -c, bisection
    whenever a Newton step leaves it.
    """
    a = sp.a

    def F(s):
        with np.errstate(all="ignore"):
            return -a * ctx.expm1(s) + sp.Lp(s, ctx) - c

    def dF(s):
        with np.errstate(all="ignore"):
            return -a * ctx.exp(s) + sp.dLp_ds(s, ctx)

    s = ctx.array(sp.guess(c, ctx))
    s = ctx.where(s < 0, s, -c / (4 * a) + 0 * s)
    hi = 0 * s
    lo = ctx.where(s < 0, s, -1 + 0 * s)
    for _ in range(80):
        f = F(lo)
        bad = ~np.asarray(f > 0, dtype=bool)
        if not np.any(bad):
            break
        lo = ctx.where(bad, 2 * lo - 1, lo)
    else:
        raise NoConvergence("could not bracket the cycle amplitude")
    s = ctx.where((s > lo) & (s < hi), s, (lo + hi) / 2)
    tol = 4 * ctx.eps
    quiet = 0
    for it in range(200):
        f = F(s)
        lo = ctx.where(f > 0, s, lo)
        hi = ctx.where(f < 0, s, hi)
        step = f / dF(s)
        sn = s - step
        # a step below the tolerance that rounding puts on an edge of the bracket is convergence, not a
        # reason to bisect (a bisection there restarts from the bracket's midpoint, far from the root)
        tiny = np.asarray(ctx.fabs(step) <= tol * ctx.fabs(s), dtype=bool)
        out = ~np.asarray((sn > lo) & (sn < hi), dtype=bool) | ~np.asarray(np.isfinite(ctx.to_float(sn)), dtype=bool)
        out = out & ~tiny
        sn = ctx.where(out, (lo + hi) / 2, sn)
        ds = ctx.fabs(sn - s)
        s = sn
        conv = np.asarray(ds <= tol * ctx.fabs(s), dtype=bool) | np.asarray(f == 0, dtype=bool)
        width = np.asarray(hi - lo <= 2 * tol * ctx.fabs(s), dtype=bool)
        if np.all(conv | width):
            quiet += 1
            if quiet >= 2:
                return s
    if np.all(np.asarray(ds <= 64 * tol * (1 + ctx.fabs(s)), dtype=bool)):
        return s
    raise NoConvergence("the cycle amplitude U_m did not converge")


# ----------------------------------------------------------------------------- the cycle amplitude
@dataclass(frozen=True)
class _CycleState:
    gamma: object   # amplitudes (array)
    Um: object      # U_m
    sm: object      # log((U_Y - U_m)/a) on the plastic amplitudes (0 elsewhere)
    Lpm: object     # plastic loading strain of the up-leg, 2 gamma - U_m - U_y (0 if elastic)
    elastic: np.ndarray  # bool: gamma <= U_y
    sp: object


def _cycle_state(yf, gamma, ctx):
    from .families import Heaviside

    UY = yf.U_Y_in(ctx)
    Uy = yf.U_y_in(ctx)
    elastic = np.asarray(gamma <= Uy, dtype=bool)
    if isinstance(yf, Heaviside):
        Um = ctx.where(elastic, gamma, UY + 0 * gamma)
        Lpm = ctx.where(elastic, 0 * gamma, 2 * (gamma - UY))
        return _CycleState(gamma, Um, 0 * gamma, Lpm, elastic, None)
    sp = _sparam(yf, ctx)
    c = ctx.where(elastic, 0 * gamma + sp.a, 2 * (gamma - Uy))
    sm = _solve_sm(sp, c, ctx)
    sm = ctx.where(elastic, 0 * gamma, sm)
    if not sp.exact:
        floor = math.log(64 * float(ctx.eps))
        deep = (~elastic) & np.asarray(np.asarray(ctx.to_float(sm), dtype=float) <= floor, dtype=bool)
        if np.any(deep):
            bad = float(np.asarray(ctx.to_float(gamma), dtype=float)[deep][0])
            raise NoConvergence(
                f"gamma={bad!r}: U_m is within 64 ulp of U_Y, deeper in saturation than this precision resolves "
                f"for a {type(sp.yf).__name__} (no closed-form s parametrisation); use more digits (dps) "
                "or a smaller amplitude")
    Um = ctx.where(elastic, gamma, sp.U(sm, ctx))
    Lpm = ctx.where(elastic, 0 * gamma, sp.Lp(sm, ctx))
    return _CycleState(gamma, Um, sm, Lpm, elastic, sp)


def cycle_amplitude(material, gamma, ctx=None, *, dps=None):
    """U_m, the elastic-strain amplitude of the periodic cycle under eps = gamma sin(omega t) (eq. (C)).

    >>> from vep_exact import Material, Linear
    >>> m = Material(1, 0, Linear(1.0, 0.5))
    >>> round(float(cycle_amplitude(m, 0.3)), 15)    # elastic: U_m = gamma
    0.3
    """
    yf = material.yield_function if hasattr(material, "yield_function") else material
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    st = _cycle_state(yf, g, ctx)
    out = st.Um
    return out[0] if shape == () else out.reshape(shape)


# ----------------------------------------------------------------------------- quadrature of G'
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
    return max(3.0, 10.0 ** ((_digits(ctx) + 2) / (2 * N)))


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
            fa = ctx.convert(i) / m if ctx.is_mp else i / m
            fb = ctx.convert(i + 1) / m if ctx.is_mp else (i + 1) / m
            cols_lo.append(lo[:, j] + width[:, j] * fa)
            cols_hi.append(lo[:, j] + width[:, j] * fb)
            cols_sg.append(sg[:, j] & (i == 0))
            cols_lev.append(levels[j])
    return (np.stack(cols_lo, axis=1), np.stack(cols_hi, axis=1), np.stack(cols_sg, axis=1),
            np.asarray(cols_lev, dtype=int).reshape(-1, 2))


def _panels(sm, Sstar, ctx, graded_top=0.0, singular_points=None):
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
        # graded panels are summed with the fine rule only (_level_sums), so a panel costs N evaluations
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

    return _graded_ratio_cache(float(n), None if not ctx.is_mp else ctx.dps, counts(0), counts(1), counts(-1))


def _mp_nodes(ctx, degree):
    from mpmath.calculus.quadrature import GaussLegendre

    key = (ctx.dps, degree)
    cache = _mp_nodes.cache
    if key not in cache:
        nodes = GaussLegendre(ctx.mp).calc_nodes(degree, ctx.mp.prec)
        x = np.array([(n[0] + 1) / 2 for n in nodes], dtype=object)
        w = np.array([n[1] / 2 for n in nodes], dtype=object)
        cache[key] = (x, w)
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

    :func:`_panels` keeps every singularity of the integrand at least half a panel
    width outside its panel; the nearest is the square-root branch point at s_m seen
    from the panel next to the t^2 panel (Bernstein ellipse parameter rho = 3).
    Gauss-Legendre with n nodes then errs by about C n^-1.5 rho^-2n, so the fine rule
    (n_f nodes) errs by at most |d| 3^-2(n_f - n_c) (with the margin (n_f/n_c)^1.5:
    2.8 in mp, 1.8 in float64), never below 4 ulp of q.
    """
    d = np.abs(np.asarray(ctx.to_float(q - q2), dtype=float))
    qa = np.abs(np.asarray(ctx.to_float(q), dtype=float))
    (x_fine, _), (x_coarse, _) = _rules(ctx, level)
    est = d * 3.0 ** (-2 * (len(x_fine) - len(x_coarse)))
    return np.maximum(est, 4 * float(ctx.eps) * qa)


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
        x = ctx.array(x) if ctx.is_mp else x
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
            elif ctx.is_mp:
                per_panel = np.sum(f(s_nodes, rows) * wts[None, None, :], axis=2)
            else:
                per_panel = f(s_nodes, rows) @ wts
            tot[rows] = np.sum(per_panel * W[:, :, 0], axis=1)
        out.append(tot)
    return out if not fine_only else [out[0], None]


def _level_sums(lo, hi, sing, levels, f, ctx):
    """Panel sums of f grouped by the rule level of each panel: (sum, error estimate of the sum).

    ``levels`` has a row (rule level, graded) per panel.  The panels graded towards s = 0 are summed with
    the fine rule only: their ratios
    and rules were chosen (:func:`_graded_ratios`) so that the non-analytic part errs by less than
    10^-(digits+2) of the integral on each of them, and every other singularity is at least 3 (s_m),
    32 (level 1) or rho of :func:`_required_rho` (complex points) half-widths away; their estimate is that
    bound, 10^-(digits+1) of the sum per panel.  The other panels get the two-rule estimate."""
    total = None
    err = 0.0
    digits = _digits(ctx)
    graded_cols = levels[:, 1] == 1
    for lev, graded in np.unique(levels, axis=0):
        cols = (levels[:, 0] == lev) & (levels[:, 1] == graded)
        base, graded = int(lev), bool(graded)
        q, q2 = _panel_sums(lo[:, cols], hi[:, cols], sing[:, cols], f, ctx, base, fine_only=graded)
        total = q if total is None else total + q
        if graded:
            err = err + 10.0 ** -(digits + 1) * int(cols.sum()) * np.abs(np.asarray(ctx.to_float(q), dtype=float))
        else:
            err = err + _rule_error(q, q2, ctx, base)
    if np.any(graded_cols):
        # the graded panels' bound is relative to the whole integral
        err = err + 10.0 ** -(digits + 1) * int(graded_cols.sum()) * np.abs(
            np.asarray(ctx.to_float(total), dtype=float))
    return total, err


def _digits(ctx):
    """Decimal digits the quadratures aim at: 17 in float64, dps + 3 in mp."""
    return 17.0 if not ctx.is_mp else ctx.dps + 3.0


@dataclass(frozen=True)
class _PlasticRows:
    """The plastic amplitudes of a cycle state and their panels on [max(s_m, -S*), 0]."""

    idx: np.ndarray       # rows of the state that are plastic
    sm: object
    Um: object
    Lpm: object
    gf: np.ndarray        # their amplitudes as float64
    Sstar_f: np.ndarray   # truncation depth of each amplitude
    panels: tuple         # (lo, hi, singular, levels) of :func:`_panels`


def _plastic_rows(st, ctx, extra, log_weight):
    """The shared set-up of the two quadratures: S* = digits ln 10 + extra + log_weight log(max(gamma/U_Y, 1))
    (the integrands decay like e^s, times a power of gamma), or None without plastic amplitudes."""
    sp = st.sp
    idx = np.nonzero(~st.elastic)[0]
    if len(idx) == 0:
        return None
    sm = st.sm[idx]
    gf = np.asarray(ctx.to_float(st.gamma[idx]), dtype=float)
    Sstar_f = _digits(ctx) * math.log(10) + extra + log_weight * np.log(np.maximum(gf / float(sp.UY), 1.0))
    panels = _panels(sm, ctx.array(Sstar_f), ctx, getattr(sp, "graded_top", 0.0),
                     getattr(sp, "singular_points", None))
    return _PlasticRows(idx, sm, st.Um[idx], st.Lpm[idx], gf, Sstar_f, panels)


def _gprime_plastic(st, ctx):
    """(2/(pi gamma^2)) int_{U_y}^{U_m} sqrt(gamma^2 - eps_up^2) dU over the plastic amplitudes, and its error."""
    sp = st.sp
    out = ctx.zeros_like(st.gamma)
    err = np.zeros(len(st.gamma))
    pr = _plastic_rows(st, ctx, 4.0, 0.5)
    if pr is None:
        return out, err

    def f(s_nodes, rows):
        D, E, w = sp.DE(pr.sm[rows][:, None, None], pr.Lpm[rows][:, None, None], pr.Um[rows][:, None, None], s_nodes)
        with np.errstate(all="ignore"):
            return ctx.sqrt(ctx.where(D > 0, D, 0 * D) * E) * w

    lo, hi, sing, levels = pr.panels
    q, e_rule = _level_sums(lo, hi, sing, levels, f, ctx)
    g = st.gamma[pr.idx]
    # divide by gamma twice (gamma^2 overflows float64 above 1.3e154)
    out[pr.idx] = 2 * (q / g) / (ctx.pi * g)
    e_quad = e_rule / pr.gf * 2 / (math.pi * pr.gf)
    # tail beyond S*: int sqrt(D E) w ds <= 2 gamma a e^{-S*}
    tail = 2 * 2 * float(sp.a) * np.exp(-pr.Sstar_f) / (math.pi * pr.gf)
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
    err = np.zeros(len(st.gamma))
    pr = _plastic_rows(st, ctx, 6.0, 1.0)
    if pr is None:
        return out, err
    idx, Um, Lpm, Sstar_f = pr.idx, pr.Um, pr.Lpm, pr.Sstar_f
    trunc = np.asarray(pr.sm <= ctx.array(-Sstar_f), dtype=bool)
    lo, hi, sing, levels = pr.panels

    def f(s_nodes, rows):
        with np.errstate(all="ignore"):
            direct = sp.U(s_nodes, ctx) * sp.r(s_nodes, ctx)
            parts = sp.Lp(s_nodes, ctx) * sp.a * ctx.exp(s_nodes)
        return ctx.where(trunc[rows][:, None, None], parts, direct)

    q, e = _level_sums(lo, hi, np.zeros_like(sing), levels, f, ctx)
    byparts = Um * Lpm - (Um * Um - sp.Uy * sp.Uy) / 2 - q
    out[idx] = ctx.where(trunc, byparts, q)
    tail = (Sstar_f + 2) * np.exp(-Sstar_f) * float(sp.a) * float(sp.a) * 4
    err[idx] = e + np.where(trunc, tail, 0.0) + np.where(trunc, 8 * float(ctx.eps) * np.abs(
        np.asarray(ctx.to_float(Um * Lpm), dtype=float)), 0.0)
    return out, err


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
    error_estimate : ndarray of float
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

    def records(self):
        return [{"gamma": g, "storage_modulus": s, "loss_modulus": l, "error_estimate": e, "U_m": u}
                for g, s, l, e, u in zip(np.atleast_1d(self.gamma), np.atleast_1d(self.storage),
                                         np.atleast_1d(self.loss), np.atleast_1d(self.error_estimate),
                                         np.atleast_1d(self.U_m))]


def _heaviside_moduli(yf, g, ctx):
    UY = yf.U_Y_in(ctx)
    el = np.asarray(g <= UY, dtype=bool)
    gp = ctx.where(el, 2 * UY + 0 * g, g)
    r = UY / gp
    q = (gp - UY) / gp
    x = _seg_angle(r, q, ctx)
    g1 = ctx.where(el, 1 + 0 * g, _x_minus_sin(x, ctx) / (2 * ctx.pi))
    g2 = ctx.where(el, 0 * g, 4 * r * q / ctx.pi)
    return g1, g2, np.zeros(len(g))


def _normalised_moduli(yf, g, ctx):
    """(G'/mu, G''_elastic-plastic/mu, error estimate, U_m) for amplitudes g (1-d array of ctx)."""
    from .families import Heaviside

    if isinstance(yf, Heaviside):
        g1, g2, err = _heaviside_moduli(yf, g, ctx)
        UY = yf.U_Y_in(ctx)
        return g1, g2, (err, err), ctx.where(np.asarray(g <= UY, dtype=bool), g, UY + 0 * g), None
    st = _cycle_state(yf, g, ctx)
    sp = st.sp
    el = st.elastic
    gp = ctx.where(el, 2 * sp.UY + 0 * g, g)
    p = (st.Um + sp.Uy) / (2 * gp)
    qv = st.Lpm / (2 * gp)
    x = _seg_angle(p, ctx.where(el, 0.5 + 0 * g, qv), ctx)
    g1_el = _x_minus_sin(x, ctx) / (2 * ctx.pi)
    g1_pl, e1 = _gprime_plastic(st, ctx)
    g1 = ctx.where(el, 1 + 0 * g, g1_el + g1_pl)
    I2 = sp.G2(ctx.where(el, -1 + 0 * g, st.sm), ctx)
    if I2 is None:
        I2, e2 = _gsecond_quad(st, ctx)
    else:
        e2 = np.zeros(len(g))
    g2 = ctx.where(el, 0 * g, 2 * (I2 / gp) / (ctx.pi * gp))
    gpf = np.asarray(ctx.to_float(gp), dtype=float)
    e2 = e2 / gpf * 2 / (math.pi * gpf)
    if isinstance(sp, _PowerNS):
        # G'' ~ U_m^(n+2): the rounding of s_m (a few ulp) moves it by ~(n + 2) times as much, and the
        # representation of f1 has its own bound
        n_f = float(_s(sp.n))
        e2 = e2 + (4 * (n_f + 2) * float(ctx.eps) + sp.ps.rel_error) * np.abs(
            np.asarray(ctx.to_float(g2), dtype=float))
    if not sp.exact:
        # U(s) is held as U_y - a expm1(s): near saturation w = U_Y - U keeps only eps U_Y absolutely
        w = np.asarray(ctx.to_float(sp.a * ctx.exp(st.sm)), dtype=float)
        extra = np.where(el, 0.0, float(ctx.eps) * float(sp.UY) / np.maximum(w, 1e-300)) * 1e-2
        e1 = e1 + extra
        e2 = e2 + extra
    return g1, g2, (e1, e2), st.Um, st.sm


#: float64 sweeps are computed in blocks of this many amplitudes: the quadrature's node arrays
#: (amplitudes x panels x nodes) then stay in cache and memory stays bounded for 10^6 amplitudes
CHUNK = 1024


def _chunked_moduli(yf, g, ctx):
    """:func:`_normalised_moduli` in blocks of :data:`CHUNK` amplitudes (float64; mp in one go).

    Returns (G'/mu, G''_ep/mu, (error of G'/mu, error of G''/mu), U_m, s_m or None)."""
    from .families import Heaviside

    N = len(g)
    if ctx.is_mp or N <= CHUNK or isinstance(yf, Heaviside):  # Heaviside: closed forms, no node arrays
        return _normalised_moduli(yf, g, ctx)
    parts = [_normalised_moduli(yf, g[i:i + CHUNK], ctx) for i in range(0, N, CHUNK)]
    g1 = np.concatenate([p[0] for p in parts])
    g2 = np.concatenate([p[1] for p in parts])
    e1 = np.concatenate([np.broadcast_to(np.asarray(p[2][0], dtype=float), (len(p[0]),)) for p in parts])
    e2 = np.concatenate([np.broadcast_to(np.asarray(p[2][1], dtype=float), (len(p[0]),)) for p in parts])
    Um = np.concatenate([p[3] for p in parts])
    sm = None if parts[0][4] is None else np.concatenate([p[4] for p in parts])
    return g1, g2, (e1, e2), Um, sm


def moduli(material, gamma, omega=1, ctx=None, dps=None, method="auto") -> ModuliResult:
    """Storage and loss moduli G'(gamma, omega), G''(gamma, omega) of the periodic cycle (eq. ``G''integral``).

    Parameters
    ----------
    material : Material
    gamma : real or array
        Strain amplitudes (> 0, finite); str values are read exactly by mp contexts.
    omega : real > 0
        Angular frequency (rad/s): enters only through the viscous term eta*omega of G''.
    ctx, dps : number context (default float64, vectorised) or decimal digits.
    method : "auto", "direct" or "interpolated"
        "direct": every amplitude by the exact computation.  "interpolated" (float64 only):
        through the verified Chebyshev interpolant in log amplitude of
        :mod:`vep_exact.amplitude_interpolant` (exact values at a few hundred points, each piece
        checked at points it was not fitted to; its error estimate includes the measured
        interpolation error).  "auto": interpolated for float64 sweeps of at least
        ``amplitude_interpolant.AUTO_MIN`` amplitudes of a non-Heaviside yield function, else direct.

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
    material = _material(material)
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    om = _omega(omega, ctx)
    mu, eta = material.params(ctx)
    yf = material.yield_function
    if method not in ("auto", "direct", "interpolated"):
        raise InvalidParameter(f"method={method!r} must be 'auto', 'direct' or 'interpolated'")
    from . import amplitude_interpolant as _ai
    from .families import Linear, PowerLaw, Sin2

    builtin = isinstance(yf, (Linear, PowerLaw, Sin2))
    if method == "interpolated" and (ctx.is_mp or not builtin):
        raise InvalidParameter("method='interpolated' needs the float64 context and a built-in yield function "
                               "other than Heaviside (Linear, PowerLaw, Sin2)")
    use_interp = method == "interpolated" or (
        method == "auto" and not ctx.is_mp and builtin and len(g) >= _ai.AUTO_MIN)
    if use_interp:
        g1, g2, (e1, e2), Um, _ = _ai.interpolated_moduli(yf, g, lambda gg: _chunked_moduli(yf, gg, ctx))
        used = "interpolated"
    else:
        g1, g2, (e1, e2), Um, _ = _chunked_moduli(yf, g, ctx)
        used = "direct"
    storage = mu * g1
    loss = mu * g2 + eta * om
    scale = float(mu)
    # quadrature estimate + rounding of the closed forms (a few ulp of the values)
    e1 = np.asarray(e1, dtype=float) * scale + 32 * float(ctx.eps) * np.abs(np.asarray(ctx.to_float(storage), dtype=float))
    e2 = np.asarray(e2, dtype=float) * scale + 32 * float(ctx.eps) * np.abs(np.asarray(ctx.to_float(loss), dtype=float))
    if not ctx.is_mp:
        # a subnormal value keeps fewer than 53 bits: at least 4 of its ulps (np.spacing is exact there)
        e1 = np.maximum(e1, 4 * np.spacing(np.abs(np.asarray(storage, dtype=float))))
        e2 = np.maximum(e2, 4 * np.spacing(np.abs(np.asarray(loss, dtype=float))))
    err = np.maximum(e1, e2)
    if shape == ():
        return ModuliResult(g[0], om, storage[0], loss[0], err.reshape(()), Um[0], ctx,
                            e1.reshape(()), e2.reshape(()), used)
    return ModuliResult(g.reshape(shape), om, storage.reshape(shape), loss.reshape(shape),
                        err.reshape(shape), Um.reshape(shape), ctx, e1.reshape(shape), e2.reshape(shape), used)


def storage_modulus(material, gamma, omega=1, ctx=None, dps=None):
    """G'(gamma): first-harmonic in-phase modulus (eq. ``G''integral``); see :func:`moduli`."""
    return moduli(material, gamma, omega, ctx, dps).storage


def loss_modulus(material, gamma, omega=1, ctx=None, dps=None):
    """G''(gamma, omega): first-harmonic out-of-phase modulus, eta*omega included (eq. ``G''integral``)."""
    return moduli(material, gamma, omega, ctx, dps).loss


# ----------------------------------------------------------------------------- the periodic cycle
@dataclass(frozen=True)
class PeriodicCycle:
    """The exact periodic cycle under eps = gamma sin(omega t).

    Attributes
    ----------
    material, gamma, omega, ctx
    U_m : elastic-strain amplitude (eq. (C))
    path : Path of the up-leg then the down-leg, from t = -T/4 (eps = -gamma, U = -U_m)
    switch_times : times in [-T/4, 3T/4) of every joint (U = 0, U = +-U_y, reversals)
    """

    material: object
    gamma: object
    omega: object
    U_m: object
    path: object
    switch_times: tuple
    switch_strains: tuple
    ctx: object

    @property
    def period(self):
        return 2 * self.ctx.pi / self.omega

    def U_up(self, eps):
        """U on the up-leg at strain(s) eps in [-gamma, gamma] (closed forms)."""
        ctx = self.ctx
        yf = self.material.yield_function
        eps = ctx.array(eps)
        Uy = yf.U_y_in(ctx)
        e1 = -self.gamma + self.U_m + Uy   # end of the elastic part
        el = np.asarray(eps <= e1, dtype=bool) | bool(self.gamma <= Uy)
        Ue = eps + self.gamma - self.U_m
        delta = ctx.where(el, 0 * eps, eps - e1)
        Up = ctx.array(yf.loading(Uy + 0 * eps, delta, ctx))
        return ctx.where(el, Ue, Up)

    def sample(self, t):
        """(t, strain, U, stress) at times t (s): U(t + T/2) = -U(t), period T = 2 pi/omega."""
        ctx = self.ctx
        t = ctx.array(t)
        mu, eta = self.material.params(ctx)
        th = self.omega * t
        eps = self.gamma * ctx.sin(th)
        rate = self.gamma * self.omega * ctx.cos(th)
        # phase reduced to [-pi/2, 3pi/2): up-leg on [-pi/2, pi/2]
        two_pi = 2 * ctx.pi
        ph = th + ctx.pi / 2
        k = np.floor(np.asarray(ctx.to_float(ph / two_pi), dtype=float))
        ph = ph - ctx.array(k) * two_pi if ctx.is_mp else ph - k * two_pi
        up = np.asarray(ph <= ctx.pi, dtype=bool)
        U = ctx.where(up, self.U_up(ctx.where(up, eps, -eps)), -self.U_up(ctx.where(up, eps, -eps)))
        stress = mu * U + eta * rate
        return t, eps, U, stress

    def records(self, points=64):
        ctx = self.ctx
        T = self.period
        t = ctx.array([T * k / points for k in range(points)]) if ctx.is_mp else np.arange(points) * float(T) / points
        t, e, U, s = self.sample(t)
        return [{"t": a, "strain": b, "U": c, "stress": d} for a, b, c, d in zip(t, e, U, s)]


def periodic_cycle(material, gamma, omega=1, ctx=None, dps=None) -> PeriodicCycle:
    """The exact periodic cycle of eps = gamma sin(omega t) (fixed point of the half-cycle map, eq. (C)).

    >>> from vep_exact import Material, Heaviside
    >>> c = periodic_cycle(Material(1, 0, Heaviside(1.0)), 2.0)
    >>> float(c.U_m), [round(float(e), 12) for e in c.switch_strains]
    (1.0, [-1.0, 0.0, 2.0, 1.0, 0.0])
    """
    from .stitch import strain_history

    material = _material(material)
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    if shape != ():
        raise InvalidParameter("periodic_cycle takes one amplitude gamma")
    om = _omega(omega, ctx)
    g = g[0]
    Um = cycle_amplitude(material, g, ctx)
    path = strain_history(material.yield_function, [-g, g, -g], U0=-Um, ctx=ctx)
    times, strains = [], []
    for seg in path.segments[1:]:
        e = seg.eps0
        # the joint lies on the leg of the previous segment's direction: asin maps [-g, g] to [-T/4, T/4]
        base = ctx.asin(ctx.where(e / g > 1, 1 + 0 * e, ctx.where(e / g < -1, -1 + 0 * e, e / g)))
        strains.append(e)
        times.append(base / om if seg.direction > 0 else (ctx.pi - base) / om)
    return PeriodicCycle(material, g, om, Um, path, tuple(times), tuple(strains), ctx)


def transient_cycles(material, gamma, n_half_cycles=20, ctx=None, *, dps=None):
    """|U| at successive turning points of eps = gamma sin(omega t) started from rest (eps = U = 0).

    The first value is U at eps = +gamma after the first quarter period.  The
    half-cycle map u -> loading(0, 2 gamma - u) contracts at the fixed point
    with factor -(1 - h(U_m)): successive deviations u_k - U_m alternate in sign
    and shrink geometrically with ratio 1 - h(U_m) (exactly 0 for Heaviside, so
    the cycle is reached after the first reversal; never exactly for U_y = 0
    yield functions with h(U_m) < 1).

    Returns (amplitudes, contraction factor -(1 - h(U_m))).
    """
    from .stitch import strain_history, turning_states

    material = _material(material)
    ctx = as_context(ctx, dps)
    g, shape = _gamma_array(gamma, ctx)
    g = g[0]
    n = int(n_half_cycles)
    if n < 1:
        raise InvalidParameter(f"n_half_cycles={n_half_cycles!r} must be >= 1")
    pts = [0 * g] + [g if k % 2 == 0 else -g for k in range(n)]
    path = strain_history(material.yield_function, pts, U0=0, ctx=ctx)
    amps = [abs(u) for u in turning_states(path)[1:]]
    Um = cycle_amplitude(material, g, ctx)
    h = material.yield_function.h(Um, ctx)
    return amps, -(1 - ctx.array(h)[()])


# ----------------------------------------------------------------------------- asymptotes
@lru_cache(maxsize=1)
def _small_amplitude_symbolic():
    """sympy: B_n = int_0^1 t^(n+2)/sqrt(1-t^2) dt and the first-order small-amplitude coefficients."""
    import sympy as sp_

    n_, c0_, t_ = sp_.symbols("n c0 t", positive=True)
    Bn = sp_.simplify(sp_.integrate(t_ ** (n_ + 2) / sp_.sqrt(1 - t_ ** 2), (t_, 0, 1)))
    return n_, c0_, Bn, 2 * c0_ * Bn / (sp_.pi * (n_ + 1)), 2 * c0_ / (sp_.pi * (n_ + 2))


def moduli_asymptotes(yield_function, dps=30):
    """Small- and large-amplitude expansions of G'/mu and G''/mu (paper eqs. G-low-amplitude, Gsecondhigh).

    Derived here (tests compare them with the exact moduli):

    Small amplitude, yield functions with U_y = 0 and h ~ c0 |U|^n at U -> 0
    (power law: c0 = U_Y^-n; Sin2: c0 = (pi/(2 U_Y))^2, n = 2).  To first
    order in h, U_m = gamma - c0 gamma^(n+1)/(2(n+1)) and

        G'/mu  = 1 - (2 c0 B_n/(pi (n+1))) gamma^n,  B_n = int_0^1 t^(n+2)/sqrt(1-t^2) dt
                                                       = sqrt(pi) Gamma((n+3)/2)/(2 Gamma(n/2+2)),
        G''/mu = (2 c0/(pi (n+2))) gamma^n            (+ eta omega/mu).

    (U_y > 0: the cycle is exactly elastic for gamma <= U_y, G' = mu, G'' = eta omega.)

    Large amplitude (gamma >> U_Y), every yield function:

        G'/mu  ~ A (U_Y/gamma)^(3/2),
        A = U_Y^(-3/2) [ (16/(3 pi)) ((U_Y + U_y)/2)^(3/2)
                         + (2 sqrt 2/pi) int_{U_y}^{U_Y} sqrt(U_Y + U_y + Lp(U)) dU ],
        G''/mu ~ (4/pi)(U_Y/gamma) + B (U_Y/gamma)^2,
        B = -(2/pi) U_Y^-2 [ U_Y (U_Y + U_y) + (U_Y^2 - U_y^2)/2 + int_{U_y}^{U_Y} Lp(U) dU ]

    (Lp: plastic loading strain from U_y).  Heaviside: A = 16/(3 pi) ~ 1.698, where
    the paper prints 4/pi ~ 1.273 (docs/errata.md), and B = -4/pi.  For Sin2
    int Lp dU diverges (Lp ~ 1/(k^2 (U_Y - U))): B carries a log(gamma) term and
    is returned as None.

    Returns
    -------
    dict with ``small`` (None or dict(n, storage, loss): G'/mu ~ 1 - storage gamma^n,
    G''/mu ~ loss gamma^n), ``large`` (dict(A, B)), ``symbolic`` (sympy expressions
    of the small-amplitude coefficients in n and c0).
    """
    import mpmath
    import sympy as sp_

    from .families import Heaviside, Linear, PowerLaw, Sin2

    yf = yield_function.yield_function if hasattr(yield_function, "yield_function") else yield_function
    n_, c0_, Bn, storage_sym, loss_sym = _small_amplitude_symbolic()
    small = None
    if isinstance(yf, PowerLaw) or (isinstance(yf, Linear) and float(yf.U_y) == 0) or isinstance(yf, Sin2):
        if isinstance(yf, PowerLaw):
            n, c0 = sp_.Rational(str(yf.n)) if isinstance(yf.n, str) else sp_.nsimplify(yf.n), \
                1 / sp_.nsimplify(yf.U_Y) ** sp_.nsimplify(yf.n)
        elif isinstance(yf, Linear):
            n, c0 = sp_.Integer(1), 1 / sp_.nsimplify(yf.U_Y)
        else:
            n, c0 = sp_.Integer(2), (sp_.pi / (2 * sp_.nsimplify(yf.U_Y))) ** 2
        small = {"n": float(n),
                 "storage": float(storage_sym.subs({n_: n, c0_: c0}).evalf(20)),
                 "loss": float(loss_sym.subs({n_: n, c0_: c0}).evalf(20))}
    m = mpmath.MPContext()
    m.dps = int(dps)
    ctx = as_context(dps=int(dps))
    UY = m.mpf(yf.U_Y_in(ctx))
    Uy = m.mpf(yf.U_y_in(ctx))

    spz = _sparam(yf, ctx)
    a = m.mpf(np.asarray(spz.a, dtype=object)[()])

    def Lp_s(s):  # plastic strain at U = U_y - a expm1(s), accurate as s -> -inf
        v = spz.Lp(ctx.array([s]), ctx)[0]
        return m.mpf(v)

    if isinstance(yf, Heaviside):
        A = m.mpf(16) / (3 * m.pi)
        B = -4 / m.pi
    else:
        cuts = [-m.inf, -40, -10, -3, -1, 0]
        I = m.quad(lambda s: m.sqrt(UY + Uy + Lp_s(s)) * a * m.exp(s), cuts)
        A = (16 / (3 * m.pi) * ((UY + Uy) / 2) ** m.mpf(1.5) + 2 * m.sqrt(2) / m.pi * I) / UY ** m.mpf(1.5)
        if isinstance(yf, Sin2):
            B = None
        else:
            J = m.quad(lambda s: Lp_s(s) * a * m.exp(s), cuts)
            B = -2 / m.pi * (UY * (UY + Uy) + (UY ** 2 - Uy ** 2) / 2 + J) / UY ** 2
    return {"small": small, "large": {"A": float(A), "B": None if B is None else float(B)},
            "symbolic": {"B_n": Bn, "storage": storage_sym, "loss": loss_sym}}

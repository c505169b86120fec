"""Exact LAOS waveforms sampled as a rheometer would, for checking other tools.

An oscillation scene ``eps = gamma sin(omega t)`` (paper, section "Oscillating
shear") has, after transients, a periodic stress sigma(t) = mu U(t) + eta
d(eps)/dt (eq. ``eq:stresselasticviscous``) whose cycle the library computes
exactly (:func:`vep_exact.cycle.periodic_cycle`).  :func:`waveform`
samples it at ``points_per_cycle`` (N, even) equally spaced times per period over
``cycles`` (K, default 2) periods on the half-step grid t_j = (j + 1/2) T / N,
j = 0 .. N K - 1, T = 2 pi / omega (the periodic state from t = 0 on: no
start-up transient).  No sample then falls on a zero crossing of the strain
(t = m T/2), where the sign of a rounded gamma sin(omega t) is noise: cycle
trimmers of MITlaos-type tools (Ewoldt et al.), which cut the signal at the
sign changes of the strain, find exactly N samples per period and analyse
K - 1 whole cycles; an even N keeps the count even for their FFT.  It attaches the exact
first-harmonic moduli, higher harmonics and Chebyshev coefficients (from
:mod:`vep_exact.laos`), so that a LAOS analysis tool (FFT, Chebyshev, SPP)
run on the samples can be checked against exact numbers.  The LAOS measures
G'_M, G'_L, eta'_M, eta'_L, S, T are given twice: their exact limits (closed
forms of :func:`vep_exact.laos.laos_measures`, all harmonics) and the values of
the truncated sums over the odd harmonics n <= ``n_harmonics`` (what an analysis
with that many harmonics computes; for kinked stresses the two differ by up to
100 % and can differ in sign).

Output formats
--------------
``csv``
    ``# key=value`` comment lines (material, gamma, omega, exact G', G''),
    then the header ``t,strain,stress`` and one row per sample.
``laos`` (RepTate, application LAOS)
    As read by RepTate's ``TXTColumnFile``: line 1 holds the file parameters
    ``omega=...;gamma=...;`` (plus the material, as further ``key=value;``
    items), then ``#`` comment lines, then the column-name line
    ``time gamma sigma`` (RepTate's LAOS column names), then tab-separated
    rows time (s), strain (-), stress (Pa).  (Format from RepTate's
    documentation and ``FileType.TXTColumnFile``: first line parameters,
    optional header/comment lines, optional column-name line, numeric rows.)

Numbers are written with ``repr`` in float64 (round-trip exact) and with all
digits of the context in mp.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidParameter
from .formatting import format_value

__all__ = ["Waveform", "waveform", "waveforms", "fft_harmonics", "read_laos", "read_waveform_csv"]


@dataclass(frozen=True)
class Waveform:
    """A sampled periodic LAOS signal with its exact analysis.

    Attributes
    ----------
    material : Material
    gamma, omega : numbers of ``ctx``
        Strain amplitude and pulsation (rad/s).
    points_per_cycle, cycles : int
    t, strain, U, stress : arrays of ``ctx`` numbers
        Sample times (s), strain gamma sin(omega t), elastic strain, stress (Pa).
    storage, loss : numbers
        Exact first-harmonic moduli G', G'' (Pa).
    harmonics : dict
        Exact odd harmonics of the stress (:func:`vep_exact.laos.harmonics`, Gauss-Legendre
        on the smooth pieces of the cycle; numbers of ``ctx``): ``k`` (orders),
        ``Gp_k``, ``Gpp_k`` (sigma = gamma sum_k [G'_k sin(k omega t) + G''_k cos(k omega t)]),
        and ``intensity`` = |G*_k| / |G*_1|.  Empty with ``analysis=False``.
    chebyshev : dict
        Chebyshev coefficients ``e_k`` (Pa) and ``v_k`` (Pa s) of the elastic and viscous
        stresses (Ewoldt, Hosoi & McKinley 2008: sigma'(x) = gamma sum e_k T_k(x),
        x = strain/gamma; sigma''(y) = gamma omega sum v_k T_k(y), y = rate/(gamma omega)),
        and the exact LAOS measures ``G_M``, ``G_L``, ``eta_M``, ``eta_L``, ``S``, ``T``
        (:func:`vep_exact.laos.laos_measures`), their limits over all harmonics.
    truncated : dict
        The same measures ``G_M``, ``G_L``, ``eta_M``, ``eta_L``, ``S``, ``T`` as the truncated sums over
        the odd harmonics k <= ``n_max`` (also a key), what an nmax-harmonic LAOS analysis computes.
    ctx : context

    Examples
    --------
    Abrupt yielding at gamma = 2 U_Y, 8 samples per cycle on the half-step grid t_j = (j + 1/2) T/8:
    at t = 7T/16 the strain 2 sin(7 pi/8) lies on the down-leg from (2, U_Y), so U = 1 - (2 - 2 sin(pi/8)):

    >>> import math
    >>> from vep_exact import Heaviside, Material
    >>> w = waveform(Material(1.0, 0.0, Heaviside(1.0)), 2.0, points_per_cycle=8)
    >>> isinstance(w, Waveform), bool(abs(w.stress[3] - (2 * math.sin(math.pi / 8) - 1)) < 1e-15)
    (True, True)
    >>> print(w.laos_text().splitlines()[0])
    omega=1.0;gamma=2.0;mu=1.0;eta=0.0;U_Y=1.0;yield=heaviside;
    """

    material: object
    gamma: object
    omega: object
    points_per_cycle: int
    cycles: int
    t: np.ndarray
    strain: np.ndarray
    U: np.ndarray
    stress: np.ndarray
    storage: object
    loss: object
    harmonics: dict = field(default_factory=dict)
    chebyshev: dict = field(default_factory=dict)
    ctx: object = None
    truncated: dict = field(default_factory=dict)
    #: with a prepared state: ``U0``, ``mean_stress`` (Pa) and ``approach`` of the cycle
    prepared: dict = field(default_factory=dict)

    # ---------------------------------------------------------------- output
    def _fmt(self, x):
        return format_value(x, self.ctx)

    def metadata(self):
        """Scene and exact first-harmonic values as an ordered dict of strings/numbers."""
        m = self.material
        yf = m.yield_function
        d = {"model": "vep_exact elastic-plastic-viscous", "yield": yf.kind, "mu": m.mu, "eta": m.eta,
             "U_Y": yf.U_Y}
        d.update({k: v for k, v in yf.parameter_values().items() if k != "U_Y"})
        d.update({"gamma": self.gamma, "omega": self.omega, "points_per_cycle": self.points_per_cycle,
                  "cycles": self.cycles, "sampling": SAMPLING})
        d.update(self.prepared)
        if self.storage is not None:
            d.update({"Gp_exact": self.storage, "Gpp_exact": self.loss})
        return d

    def records(self):
        """One record per sample: t, strain, stress (and U)."""
        return [{"t": a, "strain": b, "stress": c, "U": d} for a, b, c, d in zip(self.t, self.strain, self.stress, self.U)]

    def csv_text(self):
        """The samples as CSV text (see the module docstring)."""
        lines = [f"# {k}={self._fmt(v)}" for k, v in self.metadata().items()]
        lines += self._harmonic_comments()
        lines.append("t,strain,stress")
        lines += self._rows(",")
        return "\n".join(lines) + "\n"

    def laos_text(self):
        """The samples in RepTate's ``.laos`` format (see the module docstring)."""
        meta = self.metadata()
        params = [f"omega={self._fmt(meta['omega'])}", f"gamma={self._fmt(meta['gamma'])}"]
        for k in ("mu", "eta", "U_Y", "U_y", "n"):
            if k in meta:
                params.append(f"{k}={self._fmt(meta[k])}")
        params.append(f"yield={meta['yield']}")
        lines = [";".join(params) + ";"]
        lines.append(f"# exact periodic cycle of the {meta['model']} model, yield function {meta['yield']}")
        if "formula" in meta:
            lines.append(f"# custom yield function h(U) = {meta['formula']}")
        lines.append(f"# sampling: {SAMPLING}, N = {self.points_per_cycle} samples per period, "
                     f"{self.cycles} periods (no sample on a strain zero crossing)")
        if self.prepared:
            p = self.prepared
            lines.append(f"# prepared state: U0={self._fmt(p['U0'])} at t = 0, mean stress {self._fmt(p['mean_stress'])} Pa, "
                         f"cycle reached {p['approach']}")
        if self.storage is not None:
            lines.append(f"# exact first harmonic: G'={self._fmt(self.storage)} Pa, G''={self._fmt(self.loss)} Pa")
        lines += self._harmonic_comments()
        lines.append("# units: time (s), strain (-), stress (Pa)")
        lines.append("time\tgamma\tsigma")
        lines += self._rows("\t")
        return "\n".join(lines) + "\n"""

    def _rows(self, sep):
        """The data lines time, strain, stress (float64: repr of each number, round-trip exact)."""
        if self.ctx is None or not self.ctx.is_mp:
            cols = [np.asarray(v, dtype=float).tolist() for v in (self.t, self.strain, self.stress)]
            return [f"{a!r}{sep}{b!r}{sep}{c!r}" for a, b, c in zip(*cols)]
        return [f"{self._fmt(a)}{sep}{self._fmt(b)}{sep}{self._fmt(c)}" for a, b, c in zip(self.t, self.strain, self.stress)]

    def _harmonic_comments(self):
        h = self.harmonics
        if not h or "k" not in h:
            return []
        out = []
        c = self.chebyshev
        for i, k in enumerate(h["k"]):
            line = (f"# harmonic {int(k)}: G'_{int(k)}={self._fmt(h['Gp_k'][i])} Pa "
                    f"G''_{int(k)}={self._fmt(h['Gpp_k'][i])} Pa")
            if c and "e_k" in c:
                line += f" e_{int(k)}={self._fmt(c['e_k'][i])} Pa v_{int(k)}={self._fmt(c['v_k'][i])} Pa.s"
            out.append(line)
        names = {"G_M": ("G'_M", " Pa"), "G_L": ("G'_L", " Pa"), "eta_M": ("eta'_M", " Pa.s"),
                 "eta_L": ("eta'_L", " Pa.s"), "S": ("S", ""), "T": ("T", "")}
        meas = [f"{label}={self._fmt(c[k])}{unit}" for k, (label, unit) in names.items() if c and k in c]
        if meas:
            out.append("# LAOS measures, exact limits (all harmonics): " + " ".join(meas))
        tr = self.truncated
        if tr and "n_max" in tr:
            n = int(tr["n_max"])
            meas = [f"{label}[n<={n}]={self._fmt(tr[k])}{unit}" for k, (label, unit) in names.items() if k in tr]
            out.append(f"# LAOS measures from the odd harmonics n = 1, 3, ..., {n} (truncated sums, as an analysis "
                       f"with highest harmonic {n} computes them): " + " ".join(meas))
        return out

    def write(self, dest, format="csv"):
        """Write to a path or a text stream in ``format`` ("csv" or "laos")."""
        if format == "csv":
            text = self.csv_text()
        elif format == "laos":
            text = self.laos_text()
        else:
            raise InvalidParameter(f"format={format!r} must be 'csv' or 'laos'")
        if hasattr(dest, "write"):
            dest.write(text)
        else:
            with open(os.fspath(dest), "w", encoding="utf-8") as fh:
                fh.write(text)


def _check_int(name, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        try:
            iv = int(value)
        except (TypeError, ValueError):
            raise InvalidParameter(f"{name}={value!r} must be an integer") from None
        if iv != value:
            raise InvalidParameter(f"{name}={value!r} must be an integer")
        value = iv
    value = int(value)
    if not lo <= value <= hi:
        raise InvalidParameter(f"{name}={value} must be between {lo} and {hi}")
    return value


#: the sampling grid of :func:`waveform`, as written in the file headers
SAMPLING = "t_j = (j + 1/2) T/N, j = 0 .. N K - 1, T = 2 pi/omega"


def waveform(material, gamma, omega=1, points_per_cycle=1024, cycles=2, *, n_harmonics=15, analysis=True,
             ctx=None, dps=None, U0=None):
    """Sample the periodic LAOS signal of a material (paper, section "Oscillating shear").

    Parameters
    ----------
    material : Material
    gamma : real > 0
        Strain amplitude (dimensionless).
    omega : real > 0
        Pulsation (rad/s).
    points_per_cycle : even int, 4 .. 10**6
        Samples per period T = 2 pi/omega, N (default 1024), on the half-step grid t_j = (j + 1/2) T/N:
        never on a zero crossing of the strain.  An N-point FFT of the samples differs from the exact
        first harmonic by the aliased harmonics N - 1, N + 1, ...: about 1e-8 relative at N = 1024 for
        the smooth families at moderate amplitudes, 1e-6 .. 1e-5 for Heaviside (stress kinks).
    cycles : int, 1 .. 10**4
        Number of periods sampled, K (default 2: a MITlaos-type trimmer, which cuts the signal at the
        sign changes of the strain, then analyses K - 1 whole cycles).
    n_harmonics : int
        Highest odd harmonic order reported (exact, from :mod:`vep_exact.laos`).
    analysis : bool
        Compute the exact moduli and harmonics (default).  False gives the samples
        only (``storage``, ``loss`` None): much faster for a custom yield function,
        whose moduli need quadratures.
    ctx, dps : context or digits
        Number context (default float64).
    U0 : real, optional
        The elastic strain the sample was prepared in (t = 0, eps = 0; default rest): below the threshold
        the periodic signal is an elastic cycle around a mean stress that depends on it
        (:func:`vep_exact.cycle.periodic_cycle`); the header states U0, the mean stress and the approach.

    Returns
    -------
    Waveform

    Examples
    --------
    >>> import math
    >>> import numpy as np
    >>> from vep_exact import Heaviside, Material
    >>> w = waveform(Material(1.0, 0.0, Heaviside(1.0)), 2.0, points_per_cycle=8)
    >>> float(w.storage), bool(abs(w.loss - 1 / math.pi) < 1e-15)        # mu/2 and 4 mu U_Y (gamma - U_Y)/(pi gamma^2)
    (0.5, True)
    >>> len(w.t), np.round(w.stress[:2], 12).tolist()        # two cycles; saturated at t = T/16, 3T/16
    (16, [1.0, 1.0])
    >>> bool(abs(w.stress[2] - (2 * math.sin(5 * math.pi / 8) - 1)) < 1e-15)   # down-leg at t = 5T/16
    True
    """
    from .context import as_context
    from .errors import check_positive
    from .cycle import periodic_cycle

    ctx = as_context(ctx, dps)
    check_positive("gamma", gamma)
    check_positive("omega", omega)
    N = _check_int("points_per_cycle", points_per_cycle, 4, 10**6)
    if N % 2:
        raise InvalidParameter(f"points_per_cycle={N} must be even (FFT-based LAOS tools drop a sample of an odd "
                               "count, and an odd N puts the half-step grid on the zero crossing t = T/2)")
    K = _check_int("cycles", cycles, 1, 10**4)
    if N * K > 10**7:
        raise InvalidParameter(f"points_per_cycle * cycles = {N * K} must be <= 1e7")
    nh = _check_int("n_harmonics", n_harmonics, 1, 999)
    cyc = periodic_cycle(material, gamma, omega, ctx=ctx, U0=U0)
    g = ctx.convert(gamma)
    w = ctx.convert(omega)
    T = 2 * ctx.pi / w
    # the half-step grid (2 j + 1) T/(2 N), formed at the context's precision
    j = ctx.array(list(range(N * K)))
    t = (2 * j + 1) * T / (2 * N) if ctx.is_mp else (2 * np.arange(N * K) + 1) * (float(T) / (2 * N))
    out = cyc.sample(t)
    ts, strain, U, stress = out
    if analysis:
        harm, cheb, storage, loss, trunc = _exact_analysis(material, gamma, omega, nh, ctx, cyc)
    else:
        harm, cheb, storage, loss, trunc = {}, {}, None, None, {}
    prepared = {} if U0 is None else {"U0": cyc.U0, "mean_stress": cyc.mean_stress, "approach": cyc.approach}
    return Waveform(material, g, w, N, K, ts, strain, U, stress, storage, loss, harm, cheb, ctx, trunc, prepared)


def _exact_analysis(material, gamma, omega, nh, ctx, cyc):
    """Exact harmonics, Chebyshev coefficients and moduli from vep_exact.laos / cycle_moduli."""
    from .cycle_moduli import moduli

    res = moduli(material, gamma, omega, ctx=ctx)
    storage = _scalar(res.storage)
    loss = _scalar(res.loss)
    harm, cheb, trunc = _laos_analysis(cyc, nh)
    return harm, cheb, storage, loss, trunc


def _scalar(x):
    a = np.asarray(x, dtype=object) if not isinstance(x, np.ndarray) else x
    if isinstance(a, np.ndarray):
        return a.reshape(-1)[0] if a.size == 1 else a
    return x


def _laos_analysis(cyc, nh):
    """Harmonics, Chebyshev coefficients and the LAOS measures from :func:`vep_exact.laos.harmonics` (the
    truncated sums) and :func:`vep_exact.laos.laos_measures` (exact closed forms), numbers of the cycle's context."""
    from .laos import harmonics, laos_measures

    ctx = cyc.ctx
    h = harmonics(cyc, nmax=nh)
    Gs, Gl = h.storage, h.loss
    mag = ctx.sqrt(Gs * Gs + Gl * Gl) if ctx.is_mp else np.hypot(Gs, Gl)
    harm = {"k": np.asarray(h.n), "Gp_k": Gs, "Gpp_k": Gl,
            "intensity": mag / mag[0] if mag[0] > 0 else 0 * mag}
    cheb = {"k": np.asarray(h.n), "e_k": h.e, "v_k": h.v}
    cheb.update(laos_measures(cyc))
    trunc = {"n_max": int(h.n[-1]), "G_M": h.G_M, "G_L": h.G_L, "eta_M": h.eta_M, "eta_L": h.eta_L,
             "S": h.S, "T": h.T}
    return harm, cheb, trunc


# ---------------------------------------------------------------------------- checking tools
def _waveform_one(gamma, material, omega, points_per_cycle, cycles, kwargs):
    return waveform(material, gamma, omega, points_per_cycle, cycles, **kwargs)


def waveforms(material, gammas, omega=1, points_per_cycle=1024, cycles=2, *, executor=None, progress=None,
              **kwargs):
    """[:func:`waveform` (material, gamma, omega, points_per_cycle, cycles, ``**kwargs``) for gamma in gammas], in
    order, one task per amplitude on ``executor`` (:func:`vep_exact.parallel.sweep`: the same digits whatever
    runs them); ``kwargs``: n_harmonics, analysis, ctx, dps, U0.

    Examples
    --------
    >>> from vep_exact import Linear, Material
    >>> m = Material(1.0, 0.5, Linear(1.0, 0.3))
    >>> ws = waveforms(m, [0.5, 2.0], points_per_cycle=16, cycles=1, analysis=False)
    >>> [list(w.stress) == list(waveform(m, g, 1, 16, 1, analysis=False).stress) for w, g in zip(ws, (0.5, 2.0))]
    [True, True]
    """
    from .parallel import sweep

    return sweep(_waveform_one, gammas, material, omega, points_per_cycle, cycles, kwargs, executor=executor,
                 progress=progress, desc="waveforms", unit="waveform")


def fft_harmonics(t, stress, omega, gamma, n_max=15):
    """Odd harmonics of sampled stress by a plain numpy FFT (what a LAOS tool does).

    The samples must cover an integer number of periods at equal spacing.
    Returns (k, Gp_k, Gpp_k) with sigma ~ gamma sum_k [G'_k sin(k w t) + G''_k cos(k w t)],
    k = 1, 3, ..., n_max.

    Examples
    --------
    A pure sine stress 3 sin(t) + 2 cos(t) under gamma = 1: G'_1 = 3, G''_1 = 2:

    >>> import numpy as np
    >>> t = np.arange(64) * 2 * np.pi / 64
    >>> k, Gp, Gpp = fft_harmonics(t, 3 * np.sin(t) + 2 * np.cos(t), 1.0, 1.0, n_max=3)
    >>> k.tolist(), np.round(Gp, 12).tolist(), np.round(Gpp, 12).tolist()
    ([1, 3], [3.0, 0.0], [2.0, 0.0])
    """
    from .errors import check_positive

    try:
        t = np.asarray(t, dtype=float)
        s = np.asarray(stress, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter("t and stress must be arrays of real numbers") from None
    if t.ndim != 1 or s.shape != t.shape:
        raise InvalidParameter(f"t and stress must be 1-d arrays of equal length (shapes {t.shape}, {s.shape})")
    if t.size < 4:
        raise InvalidParameter(f"fft_harmonics needs at least 4 samples, got {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(s))):
        raise InvalidParameter("t and stress must be finite")
    check_positive("omega", omega)
    check_positive("gamma", gamma)
    n_max = int(n_max)
    if n_max < 1:
        raise InvalidParameter(f"n_max={n_max} must be >= 1")
    dt = np.diff(t)
    if not np.all(dt > 0) or np.max(np.abs(dt - dt[0])) > 1e-9 * abs(dt[0]) * t.size:
        raise InvalidParameter("t must be equally spaced and increasing")
    M = s.size
    period = 2 * math.pi / float(omega)
    span = (t[-1] - t[0] + (t[1] - t[0])) / period
    ncyc = int(round(span))
    if ncyc < 1 or abs(span - ncyc) > 1e-6:
        raise InvalidParameter(f"the samples must cover a whole number of periods (they cover {span:.6g})")
    c = np.fft.rfft(s) * 2.0 / M
    # phase of the first sample time
    ks = np.arange(1, n_max + 1, 2)
    idx = ks * ncyc
    if idx[-1] >= c.size:
        raise InvalidParameter(f"n_max={n_max} is above the Nyquist order of {M} samples over {ncyc} cycles")
    ph = np.exp(1j * ks * float(omega) * t[0])
    ck = c[idx] / ph
    # sigma = a cos + b sin with c = a - i b
    return ks, -ck.imag / float(gamma), ck.real / float(gamma)


def _read_text_lines(path):
    """(path as str, its lines) of a UTF-8 text file, or InvalidParameter naming the file."""
    p = os.fspath(path)
    try:
        with open(p, encoding="utf-8") as fh:
            return p, fh.read().splitlines()
    except OSError as exc:
        raise InvalidParameter(f"{p}: cannot be read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise InvalidParameter(f"{p}: not a UTF-8 text file") from None


#: parameters of a ``.laos`` header line that are numbers: omega, gamma, mu, U_Y, n must be finite and
#: > 0, eta and U_y finite and >= 0 (the values a waveform is written with)
_LAOS_NUMERIC = {"omega": False, "gamma": False, "mu": False, "U_Y": False, "n": False, "eta": True, "U_y": True}


def _laos_parameter(p, key, text):
    """The value of a numeric parameter of the header line of a ``.laos`` file, checked (line 1)."""
    from .errors import finite_float

    x = finite_float(text.strip(), f"{p}: line 1: {key}={text.strip()!r}")
    if x < 0 or (x == 0 and not _LAOS_NUMERIC[key]):
        raise InvalidParameter(f"{p}: line 1: {key}={text.strip()} must be {'>= 0' if _LAOS_NUMERIC[key] else '> 0'}")
    return x


def _data_row(p, no, ln, fields, need, names):
    """``need`` finite numbers of one data line, or InvalidParameter naming the file and the line."""
    try:
        vals = [float(x) for x in fields]
    except ValueError:
        raise InvalidParameter(f"{p}: line {no}: {ln!r} is not numeric") from None
    if len(vals) < need:
        raise InvalidParameter(f"{p}: line {no}: {len(vals)} fields, need {need} ({names})")
    if not all(math.isfinite(v) for v in vals[:need]):
        raise InvalidParameter(f"{p}: line {no}: {ln.strip()!r} must hold finite numbers")
    return vals


def read_laos(path):
    """Read a ``.laos`` file (RepTate format): (parameters dict, time, strain, stress) float arrays.

    The numeric parameters of the header line (omega, gamma, mu, eta, U_Y, U_y, n) must be finite numbers
    in their range, every data line three finite numbers, and the file must hold at least one data line.

    Examples
    --------
    >>> import numpy as np
    >>> import os
    >>> import tempfile
    >>> from vep_exact import Heaviside, Material
    >>> w = waveform(Material(1.0, 0.0, Heaviside(1.0)), 2.0, points_per_cycle=8)
    >>> path = os.path.join(tempfile.mkdtemp(), "w.laos")
    >>> w.write(path, format="laos")
    >>> params, t, strain, stress = read_laos(path)
    >>> params["gamma"], params["yield"], bool(np.array_equal(stress, w.stress))
    (2.0, 'heaviside', True)
    """
    p, lines = _read_text_lines(path)
    if not lines:
        raise InvalidParameter(f"{p}: empty file")
    params = {}
    for item in lines[0].split(";"):
        if "=" in item:
            k, v = item.split("=", 1)
            k = k.strip()
            if k in _LAOS_NUMERIC:
                params[k] = _laos_parameter(p, k, v)
                continue
            try:
                params[k] = float(v)
            except ValueError:
                params[k] = v.strip()
    rows = []
    for no, ln in enumerate(lines[1:], start=2):
        f = ln.split()
        if not f or ln.lstrip().startswith("#"):
            continue
        if f[:3] == ["time", "gamma", "sigma"]:
            continue
        rows.append(_data_row(p, no, ln, f[:3], 3, "time, strain, stress")[:3])
    if not rows:
        raise InvalidParameter(f"{p}: no data lines (time, strain, stress)")
    a = np.array(rows, dtype=float).reshape(-1, 3)
    return params, a[:, 0], a[:, 1], a[:, 2]


def read_waveform_csv(path):
    """Read a waveform CSV written by :meth:`Waveform.write`: (metadata dict, t, strain, stress).

    Examples
    --------
    >>> import numpy as np
    >>> import os
    >>> import tempfile
    >>> from vep_exact import Heaviside, Material
    >>> w = waveform(Material(1.0, 0.0, Heaviside(1.0)), 2.0, points_per_cycle=8)
    >>> path = os.path.join(tempfile.mkdtemp(), "w.csv")
    >>> w.write(path)
    >>> meta, t, strain, stress = read_waveform_csv(path)
    >>> meta["yield"], meta["Gp_exact"], bool(np.array_equal(stress, w.stress))
    ('heaviside', '0.5', True)
    """
    p, lines = _read_text_lines(path)
    meta, rows = {}, []
    for no, ln in enumerate(lines, start=1):
        if ln.startswith("#"):
            body = ln[1:].strip()
            if "=" in body and not body.startswith("harmonic"):
                k, v = body.split("=", 1)
                meta[k] = v
            continue
        if ln.startswith("t,"):
            continue
        if ln.strip():
            f = ln.split(",")
            if len(f) != 3:
                raise InvalidParameter(f"{p}: line {no}: {len(f)} fields, need 3 (t, strain, stress)")
            rows.append(_data_row(p, no, ln, f, 3, "t, strain, stress"))
    if not rows:
        raise InvalidParameter(f"{p}: no data lines (t, strain, stress)")
    a = np.array(rows, dtype=float).reshape(-1, 3)
    return meta, a[:, 0], a[:, 1], a[:, 2]

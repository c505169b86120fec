"""The Couette cell under an imposed rotation of the inner cylinder: a numerical (not exact) path.

Geometry and conventions
    Inner cylinder of radius R1 rotating at the rate Omega(t) (rad/s), outer
    cylinder R2 > R1 fixed, height H; the material's angular velocity is
    omega(r, t), omega(R1) = Omega, omega(R2) = 0.  The signed scalar strain rate
    of the model at radius r is epsdot(r, t) = -r d(omega)/dr (> 0 when the inner
    cylinder turns forwards, equal to r |d omega/dr| then), so that

        Omega(t) = int_{R1}^{R2} epsdot(r, t) / r dr,     theta(t) = int_0^t Omega dt'.

    The torque Gamma(t) on the inner cylinder (> 0 forwards) balances the shear
    stress at every radius: sigma(r, t) = Gamma(t) / (2 pi H r^2) (signed like
    epsdot).  The apparent stress a rheometer reports at the inner wall is
    sigma(R1) = Gamma / (2 pi H R1^2).

The model at each radius (paper, eqs. ``eq:stresselasticviscous``, ``eq-evol-u-smooth``)
    sigma = mu U + eta epsdot,    dU/dt = epsdot (1 - h(U) H(U epsdot)),  H(0) = 1,

    with the same exact, non-smoothed switches as :mod:`vep_exact.reference`:
    elastic (|U| < U_y), unloading (U epsdot < 0), plastic (loading, |U| >= U_y),
    saturated (loading a clipped h at |U| = U_Y: dU/dt = 0), with events at
    |U| = U_y outwards, U = 0 while unloading, epsdot changing sign and
    |U| = U_Y (clipped h), the state set to the exact threshold at a U-event.

The torque under an imposed rotation (eta > 0)
    epsdot = (sigma - mu U) / eta put in the Omega integral gives
    eta Omega = Gamma int dr / (2 pi H r^3) - mu int U / r dr, hence

        Gamma(t) = [eta Omega(t) + mu int_{R1}^{R2} U(r, t) / r dr] / K,
        K = int_{R1}^{R2} dr / (2 pi H r^3) = (R1^-2 - R2^-2) / (4 pi H).

    For eta = 0 Omega no longer fixes Gamma (the viscous term carries the
    constraint): that case is refused.  So the problem is an ODE system for U
    at radial nodes, coupled through Gamma alone.

Numerical method (``method="ode"``)
    * Radial nodes equally spaced in rho = ln(r/R1) (the torque integral is
      int U d rho), both walls included; ``nodes`` = 2^k + 1 so that doubling
      the intervals keeps every node.
    * The field is smooth in r except at kinks left by the plastic switches
      (the moving yield and unloading fronts, and the radii where a front
      stopped).  Every node carries the sequence of right-hand-side branches
      it went through (reset at saturation, which erases the memory); adjacent
      nodes with the same sequence lie on one smooth run, and a kink lies
      between runs.  The quadrature in rho is split at the kinks and uses on
      each run local interpolants of ``order`` nodes of the run only
      (:class:`~vep_exact.couette_radial.KinkedQuadrature`); the kink is where
      the one-sided interpolants of the two runs meet.  No order is lost at a
      kink: the error is O(h^order) with h the node spacing, and a doubling of
      the nodes shows it.  The yield front r_c(t) is the outer end of the
      flowing region (plastic or saturated nodes) next to the inner cylinder,
      located the same way.
    * Time: scipy ``solve_ivp`` with DOP853 (explicit, order 8, dense output of
      order 7), steps of at most lambda/10 (lambda = eta/mu; and 1/(10 omega) for
      an oscillation), since the dense output carries the state to every event.  The system is not stiff on the time scales the histories set
      (its rates are mu/eta times 1 - h, and the coupling through Gamma is of
      rank one), so an explicit high-order method reaches rtol = 1e-12 with
      few steps, and needs no Jacobian of the N-dimensional system (LSODA or
      Radau would build it by N finite differences of the non-local right-hand
      side).  The angle theta is integrated along so that the step-size control
      follows Omega(t) even where every node is saturated.  The integration
      restarts at every event of any node (one terminal event function, the
      maximum of the nodes' event functions, plus one per node that switched
      just before; the dense output is also sampled inside each step for double
      crossings) and at the breakpoints of a piecewise-constant Omega.

Convergence in the number of radial nodes (measured; docs/couette_rotation.md has the table, from
``python3 -c "from vep_exact.couette_rotation import convergence_table; print(convergence_table(levels=6))"``)
    max over 12 output times of |Gamma_N - Gamma_2N| / max|Gamma_2N|: start-up (Heaviside with the
    front in the gap, Linear, PowerLaw) and PowerLaw steps reach 3e-10 .. 1e-11 at 33 -> 65 nodes;
    Heaviside steps that reverse Omega (reverse flow from the inner wall) 4e-11 at 65 -> 129.
    Limitation: reverse yielding that sweeps through the radius where an earlier front stopped (an
    oscillation of the Heaviside h) converges slowly, 6.2e-5, 1.2e-7, 1.3e-8, 3.2e-9 at 33 -> 65
    -> 129 -> 257 -> 513 for Omega = 0.5 cos t (1e-8 only from 257 nodes on): a thin band of radii
    with its own history holds one or two nodes as the front reaches it, its interpolant is of low
    order (spikes of Gamma of order h^2 at the crossing), and the torque jumps by the
    discretisation error when such a run is born.

Imposed rotations supported: :func:`constant_rotation` (start-up), :func:`step_rotation`
(piecewise constant) and :func:`oscillating_rotation` (Omega0 cos(omega t), theta =
(Omega0/omega) sin(omega t)); the material starts at rest (U = 0) at t = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .context import FLOAT64
from .couette_radial import KinkedQuadrature
from .errors import InvalidParameter, NoConvergence, check_positive, check_real
from .material import Material
from .reference.checks import check_times, check_tol
from .reference.events import MAX_STALLED_RESTARTS, after_event, classify, event_value, events_of

__all__ = ["RotationHistory", "constant_rotation", "step_rotation", "oscillating_rotation",
           "CouetteRotationResult", "couette_rotation", "node_convergence", "convergence_table", "check_cell"]

_CODES = {"elastic": 0, "unloading": 1, "plastic": 2, "saturated": 3}
_NAMES = {v: k for k, v in _CODES.items()}
_TINY = 1e-300


# ----------------------------------------------------------------------------- inputs
def check_cell(cell):
    """(R1, R2, H) as floats from any object with those attributes; R2 > R1 > 0, H > 0.

    >>> from collections import namedtuple
    >>> check_cell(namedtuple("Cell", "R1 R2 H")(1.0, 1.5, 2.0))
    (1.0, 1.5, 2.0)
    """
    try:
        R1, R2, H = cell.R1, cell.R2, cell.H
    except AttributeError:
        raise InvalidParameter(f"cell={cell!r} must have the attributes R1, R2, H (radii and height, m)") from None
    R1 = check_positive("R1", R1)
    R2 = check_real("R2", R2)
    H = check_positive("H", H)
    if not R2 > R1:
        raise InvalidParameter(f"R2={R2!r} must be > R1={R1!r} (outer radius beyond the inner one)")
    return R1, R2, H


@dataclass(frozen=True)
class RotationHistory:
    """An imposed rotation rate Omega(t) of the inner cylinder (rad/s) of a supported kind.

    ``kind`` is "constant", "steps" or "oscillation"; build it with :func:`constant_rotation`,
    :func:`step_rotation` or :func:`oscillating_rotation`.

    >>> r = oscillating_rotation(2.0, 0.5)
    >>> r.kind, r.rate(0.0), round(r.angle(math.pi), 12)     # theta = (Omega0/omega) sin(omega t)
    ('oscillation', 2.0, 4.0)
    """

    kind: str
    amplitude: float = 0.0
    omega: float = 0.0
    starts: tuple = ()
    rates: tuple = ()

    def rate(self, t):
        """Omega(t), right-continuous at the steps."""
        if self.kind == "constant":
            return self.amplitude
        if self.kind == "oscillation":
            return self.amplitude * math.cos(self.omega * t)
        k = int(np.searchsorted(self.starts, t, side="right")) - 1
        return self.rates[k] if k >= 0 else 0.0

    def angle(self, t):
        """theta(t) = int_0^t Omega dt'."""
        if self.kind == "constant":
            return self.amplitude * t
        if self.kind == "oscillation":
            return self.amplitude / self.omega * math.sin(self.omega * t)
        th = 0.0
        for k, (a, w) in enumerate(zip(self.starts, self.rates)):
            b = self.starts[k + 1] if k + 1 < len(self.starts) else math.inf
            if t > a:
                th += w * (min(t, b) - a)
        return th

    def breakpoints(self, t0, t1):
        """Times in (t0, t1) where Omega jumps."""
        return [s for s in self.starts if t0 < s < t1]

    def scale(self):
        """Largest |Omega|."""
        return max([abs(self.amplitude)] + [abs(w) for w in self.rates])


def constant_rotation(Omega):
    """Omega(t) = Omega for t >= 0 (start-up from rest).

    >>> constant_rotation(0.3).rate(5.0)
    0.3
    """
    return RotationHistory("constant", check_real("Omega", Omega))


def step_rotation(starts, rates):
    """Piecewise-constant Omega(t) = rates[k] on [starts[k], starts[k+1]); starts[0] = 0.

    >>> r = step_rotation([0.0, 2.0], [1.0, -1.0])
    >>> r.rate(1.0), r.rate(2.0), r.angle(3.0)
    (1.0, -1.0, 1.0)
    """
    s = check_times("starts", starts, min_len=1)
    if s[0] != 0:
        raise InvalidParameter(f"starts[0]={float(s[0])!r} must be 0 (the rotation starts at t = 0)")
    w = [check_real(f"rates[{k}]", v) for k, v in enumerate(np.atleast_1d(rates))] \
        if not isinstance(rates, str) else None
    if w is None or len(w) != len(s):
        raise InvalidParameter(f"rates must hold one rate per start ({len(s)})")
    return RotationHistory("steps", starts=tuple(float(x) for x in s), rates=tuple(w))


def oscillating_rotation(Omega0, omega):
    """Omega(t) = Omega0 cos(omega t), so that theta(t) = (Omega0/omega) sin(omega t).

    >>> oscillating_rotation(1.0, 2.0).omega
    2.0
    """
    a = check_real("Omega0", Omega0)
    w = check_positive("omega", omega)
    return RotationHistory("oscillation", a, w)


def _rotation(rotation):
    if isinstance(rotation, RotationHistory):
        return rotation
    if isinstance(rotation, (int, float, np.floating, np.integer)) and not isinstance(rotation, bool):
        return constant_rotation(rotation)
    raise InvalidParameter(
        f"rotation={rotation!r} is not a supported imposed rotation: give a number (constant rate), "
        "constant_rotation(Omega), step_rotation(starts, rates) or oscillating_rotation(Omega0, omega)")


# ----------------------------------------------------------------------------- the discretised problem
class _Problem:
    """Radial nodes, the torque of the U field, and the vectorised right-hand side and events."""

    def __init__(self, material, cell, rotation, nodes, order):
        self.R1, self.R2, self.H = cell
        yf = material.yield_function
        self.yf = yf
        self.mu, self.eta = float(material.mu), float(material.eta)
        self.Uy, self.UY = float(yf.U_y_in(FLOAT64)), float(yf.U_Y_in(FLOAT64))
        self.clipped = bool(yf.clipped)
        self.rot = rotation
        self.n = nodes
        self.L = math.log1p((self.R2 - self.R1) / self.R1)        # ln(R2/R1), without cancellation
        self.h = self.L / (nodes - 1)
        self.rho = np.arange(nodes) * self.h
        self.r = self.R1 * np.exp(self.rho)
        self.r[-1] = self.R2
        self.s = 1.0 / (2 * math.pi * self.H * self.r ** 2)         # sigma_i = Gamma s_i
        # K = (R1^-2 - R2^-2)/(4 pi H) = -expm1(-2L)/(4 pi H R1^2)
        self.K = -math.expm1(-2 * self.L) / (4 * math.pi * self.H * self.R1 ** 2)
        self.quad = KinkedQuadrature(nodes, order)
        self.Omega = rotation.rate
        # steps of at most a tenth of lambda = eta/mu (and of 1/omega): the dense output, which carries the
        # state to every event, is then as accurate as the step ends
        lam = self.eta / self.mu
        self.max_step = 0.1 * (min(lam, 1 / rotation.omega) if rotation.kind == "oscillation" else lam)
        self.set_runs([(0, nodes - 1)])

    def set_runs(self, runs):
        self.runs = runs
        self.fixed = self.quad.fixed_weights(runs)

    def integral(self, U):
        """(int U / r dr, kink locations in rho)."""
        v, kinks = self.quad.integrate(U, self.runs, self.fixed)
        return v * self.h, [k * self.h for k in kinks]

    def segment(self, ta, tb):
        """Omega on the piece of history [ta, tb]: a step's own value up to its end (not the next one's)."""
        if self.rot.kind == "steps":
            w = self.rot.rate(0.5 * (ta + tb))
            self.Omega = lambda t: w
        else:
            self.Omega = self.rot.rate
        return self.Omega

    def torque(self, t, U):
        I, _ = self.integral(U)
        return (self.eta * self.Omega(t) + self.mu * I) / self.K

    def rates(self, t, U):
        G = self.torque(t, U)
        return (G * self.s - self.mu * U) / self.eta, G

    def h_of(self, U):
        v = np.asarray(self.yf.h(U, FLOAT64), dtype=float)
        if not np.all(np.isfinite(v)):
            raise NoConvergence("h(U) is not finite at some node")
        return v

    def dU(self, modes, t, U):
        ed, _ = self.rates(t, U)
        out = ed.copy()
        pl = modes == 2
        if np.any(pl):
            out[pl] = ed[pl] * (1 - self.h_of(U[pl]))
        out[modes == 3] = 0.0
        return out, ed

    def event_values(self, modes, signs, t, U, ed=None):
        """Per node: the largest of its branch's event functions (each fires from < 0 to >= 0)."""
        if ed is None:
            ed, _ = self.rates(t, U)
        g = np.full(self.n, -np.inf)
        el = modes == 0
        g[el] = np.abs(U[el]) - self.Uy
        un = modes == 1
        load = signs[un] * ed[un]
        g[un] = np.maximum(-signs[un] * U[un], np.where(load == 0, _TINY, load))
        fl = modes >= 2
        unl = -signs[fl] * ed[fl]
        g[fl] = np.where(unl == 0, -_TINY, unl)
        if self.clipped:
            pl = modes == 2
            g[pl] = np.maximum(g[pl], signs[pl] * U[pl] - self.UY)
        return g

    def fired(self, i, mode, sign, t, U):
        """Name of the event of node i (the largest of its branch's event functions)."""
        ed, _ = self.rates(t, U)
        specs = events_of(_NAMES[mode], sign, self.clipped)
        vals = [event_value(nm, sign, U[i], ed[i], self.Uy, self.UY, _TINY) for nm, _k in specs]
        return specs[int(np.argmax(vals))][0]


def _branch_class(mode, sign):
    """The right-hand side a branch uses: elastic and unloading share dU/dt = epsdot."""
    return ("free", 0) if mode <= 1 else (("plastic", sign) if mode == 2 else ("saturated", sign))


def _runs(signatures):
    runs, a = [], 0
    for i in range(1, len(signatures) + 1):
        if i == len(signatures) or signatures[i] != signatures[a]:
            runs.append((a, i - 1))
            a = i
    return runs


# ----------------------------------------------------------------------------- the integration
def _integrate(prob, t_out, rtol, atol_U, max_restarts):
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    n = prob.n
    t_end = float(t_out[-1])
    modes = np.zeros(n, dtype=int)
    signs = np.zeros(n, dtype=int)
    sig = [[] for _ in range(n)]
    y = np.zeros(n + 1)            # U at the nodes, then theta
    atol = np.concatenate([np.full(n, atol_U), [rtol * max(prob.rot.scale() * max(t_end, 1e-300), 1e-300)]])
    noise = 4 * atol_U
    pieces, n_events, nfev = [], 0, [0]

    episode = {1: 0, -1: 0, "count": 0}

    def set_branch(i, mode, sign):
        was_saturated = modes[i] == 3 and sig[i] and sig[i][-1][0] == "saturated"
        modes[i], signs[i] = _CODES[mode] if isinstance(mode, str) else mode, sign
        c = _branch_class(modes[i], signs[i])
        if c[0] == "saturated" and prob.clipped:
            # U = +-U_Y exactly: the history is erased, up to the saturation episode (the span of time in
            # which some node is saturated with this sign): nodes that saturated in different episodes
            # left them at different sweeps of the front
            if not was_saturated:
                others = (modes == 3) & (signs == signs[i])
                others[i] = False
                if not np.any(others):
                    episode["count"] += 1
                    episode[int(signs[i])] = episode["count"]
            sig[i] = [c + (episode[int(signs[i])],)]
        elif not sig[i] or sig[i][-1] != c:
            sig[i].append(c)

    def classify_all(t):
        ed, _ = prob.rates(t, y[:n])
        for i in range(n):
            rs = 1 if ed[i] > 0 else (-1 if ed[i] < 0 else 0)
            m, s = classify(y[i], rs, prob.Uy, prob.UY, prob.clipped)
            set_branch(i, m, s)
        prob.set_runs(_runs(sig))

    def apply_event(i, t, U):
        name = prob.fired(i, modes[i], signs[i], t, U[:n])
        U_new, m, s = after_event(name, _NAMES[modes[i]], signs[i], U[i], prob.Uy, prob.UY, prob.clipped)
        U[i] = U_new
        set_branch(i, m, s)

    breaks = [0.0] + prob.rot.breakpoints(0.0, t_end) + [t_end]
    stalled = 0
    for ta, tb in zip(breaks[:-1], breaks[1:]):
        Om = prob.segment(ta, tb)
        classify_all(ta)
        fresh = []
        while ta < tb:
            # U-thresholds within the integration noise fire at once (simultaneous events)
            g0 = prob.event_values(modes, signs, ta, y[:n])
            near = [i for i in np.nonzero((g0 >= -noise) & (g0 < 0) & (modes != 3))[0]
                    if prob.fired(i, modes[i], signs[i], ta, y[:n]) in ("yield+", "yield-", "zero", "saturation")]
            if near:
                for i in near:
                    apply_event(i, ta, y)
                prob.set_runs(_runs(sig))
                n_events += len(near)
                stalled += 1
                if stalled > MAX_STALLED_RESTARTS:
                    raise NoConvergence(f"couette rotation: {stalled} events without progress near t={ta!r}")
                continue
            fresh = [i for i in fresh if g0[i] >= -noise] + [int(i) for i in np.nonzero(g0 >= 0)[0]]
            fresh = sorted(set(fresh))
            mask = np.ones(n, dtype=bool)
            mask[fresh] = False
            m_now, s_now = modes.copy(), signs.copy()

            def fun(t, yy):
                nfev[0] += 1
                d, _ = prob.dU(m_now, t, yy[:n])
                return np.concatenate([d, [prob.Omega(t)]])

            def G(t, yy):
                g = prob.event_values(m_now, s_now, t, yy[:n])
                return float(np.max(g[mask])) if np.any(mask) else -1.0

            def make_single(i):
                def gi(t, yy):
                    return float(prob.event_values(m_now, s_now, t, yy[:n])[i])
                gi.terminal, gi.direction = True, 1
                return gi

            G.terminal, G.direction = True, 1
            evs = [G] + [make_single(i) for i in fresh]
            sol = solve_ivp(fun, (ta, tb), y, method="DOP853", rtol=rtol, atol=atol, events=evs, max_step=prob.max_step,
                            dense_output=True)
            if sol.status < 0:
                raise NoConvergence(f"solve_ivp failed at t={sol.t[-1]!r}: {sol.message}")
            t1 = float(sol.t[-1])
            fired_fun = None
            if sol.status == 1:
                for j, te in enumerate(sol.t_events):
                    if len(te) and te[-1] == sol.t[-1]:
                        fired_fun = j
                        break
            # a double crossing inside one step: sample the dense output between the step ends
            ts = np.asarray(sol.t)
            if len(ts) >= 2:
                fr = np.arange(1, 5) / 5.0
                pts = np.sort(np.concatenate([(ts[:-1, None] + np.diff(ts)[:, None] * fr).ravel(), ts[1:-1]]))
                pts = pts[pts < t1 - 1e-12 * (t1 - ta)]
                for j, ev in enumerate(evs):
                    gv = np.array([ev(tp, sol.sol(tp)) for tp in pts]) if len(pts) else np.array([])
                    prev = np.concatenate([[ev(ta, y)], gv])
                    hit = np.nonzero((prev[:-1] < 0) & (prev[1:] >= 0))[0]
                    if hit.size:
                        k = hit[0]
                        a_ = ta if k == 0 else pts[k - 1]
                        root = brentq(lambda tt: ev(tt, sol.sol(tt)), a_, pts[k], xtol=4e-16 * max(1.0, pts[k]))
                        while ev(root, sol.sol(root)) < 0 and root < pts[k]:
                            root = np.nextafter(root, pts[k])
                        if root < t1:
                            t1, fired_fun = float(root), j
            if t1 > ta:
                pieces.append((ta, t1, sol.sol, list(prob.runs), m_now, s_now, Om))
            y = np.array(sol.sol(t1), dtype=float) if t1 < sol.t[-1] else np.array(sol.y[:, -1], dtype=float)
            if fired_fun is None:
                ta = t1
                break
            g1 = prob.event_values(m_now, s_now, t1, y[:n])
            if fired_fun == 0:
                gm = np.where(mask, g1, -np.inf)
                i = int(np.argmax(gm))
            else:
                i = fresh[fired_fun - 1]
            apply_event(i, t1, y)
            prob.set_runs(_runs(sig))
            n_events += 1
            if n_events > max_restarts:
                raise NoConvergence(f"couette rotation: more than {max_restarts} events (use fewer nodes)")
            stalled = stalled + 1 if t1 - ta <= 1e-13 * max(abs(ta), 1.0) else 0
            if stalled > MAX_STALLED_RESTARTS:
                raise NoConvergence(f"couette rotation: {stalled} events without progress near t={ta!r}")
            fresh = [i]
            ta = t1
    return pieces, n_events, nfev[0]


# ----------------------------------------------------------------------------- the result
@dataclass(frozen=True)
class CouetteRotationResult:
    """The Couette cell under an imposed rotation, integrated numerically (``method = "ode"``).

    Attributes
    ----------
    t : output times (s)
    torque : Gamma(t) on the inner cylinder (N m)
    inner_wall_stress : Gamma / (2 pi H R1^2), the apparent stress of a rheometer (Pa)
    rotation_rate, angle : the imposed Omega(t) (rad/s) and theta(t) (rad)
    radii : the radial nodes (m), R1 and R2 included
    U : elastic strain at the nodes, shape (len(t), nodes)
    flowing_radius : r_c(t), outer end of the flowing (plastic or saturated) region at the inner
        cylinder; R1 where the material there does not flow
    method, integrator, rtol, atol, nodes, order : how it was computed (numerical, not exact)
    events, nfev : branch switches located and right-hand-side evaluations

    Examples
    --------
    >>> from collections import namedtuple
    >>> from vep_exact import Heaviside, Material
    >>> cell = namedtuple("Cell", "R1 R2 H")(1.0, 1.2, 1.0)
    >>> res = couette_rotation(Material(1.0, 1.0, Heaviside(1.0)), cell, 0.5, [1.0, 4.0], nodes=9)
    >>> res.method, res.U.shape, bool(res.flowing_radius[-1] > 1.0)
    ('ode', (2, 9), True)
    """

    t: np.ndarray
    torque: np.ndarray
    inner_wall_stress: np.ndarray
    rotation_rate: np.ndarray
    angle: np.ndarray
    radii: np.ndarray
    U: np.ndarray
    flowing_radius: np.ndarray
    method: str
    integrator: str
    rtol: float
    atol: float
    nodes: int
    order: int
    events: int
    nfev: int
    _prob: object = field(repr=False, default=None)
    _pieces: tuple = field(repr=False, default=())
    _starts: np.ndarray = field(repr=False, default=None)

    def torque_at(self, t):
        """Gamma at any time(s) in the integrated span, from the dense output."""
        G, _U, _rc = _evaluate(self._prob, self._pieces, np.atleast_1d(np.asarray(t, dtype=float)), self._starts)
        return G if np.ndim(t) else float(G[0])

    def records(self):
        return [{"time": a, "torque": b, "inner_wall_stress": c, "rotation_rate": d, "angle": e,
                 "flowing_radius": f}
                for a, b, c, d, e, f in zip(self.t, self.torque, self.inner_wall_stress, self.rotation_rate,
                                            self.angle, self.flowing_radius)]


def _evaluate(prob, pieces, t, starts=None):
    if starts is None:
        starts = np.array([p[0] for p in pieces])
    lo, hi = pieces[0][0], pieces[-1][1]
    if np.any(t < lo - 1e-12 * max(hi, 1.0)) or np.any(t > hi * (1 + 1e-12) + 1e-300):
        raise InvalidParameter(f"t must lie in the integrated span [{lo!r}, {hi!r}]")
    idx = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(pieces) - 1)
    G = np.empty(len(t))
    U = np.empty((len(t), prob.n))
    rc = np.empty(len(t))
    for k in np.unique(idx):
        ta, tb, dense, runs, modes, _signs, Om = pieces[k]
        prob.set_runs(runs)
        for j in np.nonzero(idx == k)[0]:
            Uj = np.asarray(dense(min(max(t[j], ta), tb)), dtype=float)[:prob.n]
            I, kinks = prob.integral(Uj)
            G[j] = (prob.eta * Om(t[j]) + prob.mu * I) / prob.K
            U[j] = Uj
            rc[j] = _flowing_radius(prob, runs, modes, kinks)
    return G, U, rc


def _flowing_radius(prob, runs, modes, kinks):
    if modes[0] < 2:
        return prob.R1
    for k, (a, _b) in enumerate(runs):
        if modes[a] < 2:
            return float(prob.R1 * math.exp(kinks[k - 1]))
    return prob.R2


def couette_rotation(material, cell, rotation, times, *, nodes=33, order=8, rtol=1e-12, atol=None,
                     max_events=200_000):
    """The Couette cell from rest under an imposed rotation Omega(t) of the inner cylinder (numerical).

    Integrates the radial ODE system of the module docstring: U at ``nodes`` radii, the torque
    Gamma(t) = [eta Omega + mu int U/r dr] / int dr/(2 pi H r^3) at every instant (paper, eqs.
    ``eq:stresselasticviscous`` and ``eq-evol-u-smooth`` at each radius), events at every switch.

    Parameters
    ----------
    material : Material with eta > 0
    cell : any object with attributes R1, R2, H (m), R2 > R1 > 0, H > 0
    rotation : a number (constant rate, rad/s) or a :class:`RotationHistory`
    times : increasing output times >= 0 (s); the integration starts at t = 0
    nodes : radial nodes, 2^k + 1 recommended (doubling the intervals keeps the nodes)
    order : nodes of each local interpolant of the radial quadrature
    rtol, atol : tolerances of DOP853 (atol on U; default rtol * U_Y)

    Returns
    -------
    CouetteRotationResult

    Examples
    --------
    A narrow gap at constant Omega is the homogeneous start-up at the rate Omega / ln(R2/R1):

    >>> from collections import namedtuple
    >>> from vep_exact import Material, PowerLaw
    >>> from vep_exact.shear import startup
    >>> m = Material(1.0, 0.5, PowerLaw(1.0, 2))
    >>> cell = namedtuple("Cell", "R1 R2 H")(1.0, 1.0 + 1e-6, 1.0)
    >>> res = couette_rotation(m, cell, 1e-6, [1.0], nodes=5)
    >>> _, stress = startup(m, 1e-6 / math.log1p(1e-6), [1.0])
    >>> bool(abs(res.inner_wall_stress[0] / stress[0] - 1) < 5e-6)
    True
    """
    if not isinstance(material, Material):
        raise InvalidParameter(f"material={material!r} must be a Material")
    if float(material.eta) == 0:
        raise InvalidParameter("eta=0: under an imposed rotation the torque follows from "
                               "Gamma = [eta Omega + mu int U/r dr] / int dr/(2 pi H r^3), which needs eta > 0")
    geo = check_cell(cell)
    rot = _rotation(rotation)
    t_out = check_times("times", times, min_len=1)
    if t_out[-1] <= 0:
        raise InvalidParameter("times must reach beyond t = 0")
    if isinstance(nodes, bool) or not isinstance(nodes, (int, np.integer)) or not 3 <= nodes <= 4097:
        raise InvalidParameter(f"nodes={nodes!r} must be an integer in [3, 4097]")
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or not 2 <= order <= 12:
        raise InvalidParameter(f"order={order!r} must be an integer in [2, 12]")
    rtol, atol = check_tol(rtol, atol)
    prob = _Problem(material, geo, rot, int(nodes), int(order))
    atol_U = atol if atol is not None else rtol * prob.UY
    pieces, n_ev, nfev = _integrate(prob, t_out, rtol, atol_U, max_events)
    G, U, rc = _evaluate(prob, pieces, t_out)
    rate = np.array([rot.rate(x) for x in t_out])
    angle = np.array([rot.angle(x) for x in t_out])
    return CouetteRotationResult(t_out, G, G / (2 * math.pi * prob.H * prob.R1 ** 2), rate, angle, prob.r.copy(), U,
                                 rc, "ode", "DOP853", rtol, atol_U, int(nodes), int(order), n_ev, nfev,
                                 prob, tuple(pieces), np.array([p[0] for p in pieces]))


def node_convergence(material, cell, rotation, times, nodes=17, levels=3, **kw):
    """Self-consistency in the radial nodes: [(nodes, max_t |Gamma_n - Gamma_2n| / max_t |Gamma_2n|), ...].

    ``nodes`` - 1 intervals are doubled ``levels`` times (so the coarse nodes stay nodes).

    >>> from collections import namedtuple
    >>> from vep_exact import Material, PowerLaw
    >>> cell = namedtuple("Cell", "R1 R2 H")(1.0, 1.5, 1.0)
    >>> rows = node_convergence(Material(1.0, 1.0, PowerLaw(1.0, 2)), cell, 0.5, [1.0, 3.0], nodes=17, levels=2)
    >>> [n for n, _ in rows], bool(rows[0][1] < 1e-8)
    ([17], True)
    """
    out, prev = [], None
    n = int(nodes)
    for _ in range(levels):
        G = couette_rotation(material, cell, rotation, times, nodes=n, **kw).torque
        if prev is not None:
            out.append((prev[0], float(np.max(np.abs(prev[1] - G)) / np.max(np.abs(G)))))
        prev = (n, G)
        n = 2 * (n - 1) + 1
    return out


def convergence_table(nodes=9, levels=4, cases=None):
    """The measured table of docs/couette_rotation.md: relative change of Gamma(t) when the nodes double.

    R2/R1 = 1.5, H = 1, mu = eta = U_Y = 1, from rest; 12 output times over [0.5, 4 pi]; ``cases``: the
    indices of the rows to compute (default all six: ~80 s at ``levels=4``, ~3 min at ``levels=6``, the table
    of the docs).

    >>> lines = convergence_table(nodes=17, levels=2, cases=[3]).splitlines()
    >>> lines[0], lines[2].split("|")[1].strip(), float(lines[2].split("|")[2]) < 1e-8
    ('| case | 17 -> 33 |', 'PowerLaw n = 2, Omega = 0.5', True)
    """
    from collections import namedtuple

    from .families import Heaviside, Linear, PowerLaw

    cell = namedtuple("Cell", "R1 R2 H")(1.0, 1.5, 1.0)
    times = np.linspace(0.5, 4 * math.pi, 12)
    steps = step_rotation([0.0, 3.0, 6.0], [0.1, 0.02, -0.1])
    all_cases = [("Heaviside, Omega = 0.1", Heaviside(1.0), 0.1),
                 ("Heaviside, Omega = 0.1, 0.02, -0.1 (steps at t = 3, 6)", Heaviside(1.0), steps),
                 ("Linear U_y = 0.5, Omega = 0.5", Linear(1.0, 0.5), 0.5),
                 ("PowerLaw n = 2, Omega = 0.5", PowerLaw(1.0, 2), 0.5),
                 ("PowerLaw n = 2, Omega = 0.1, 0.02, -0.1 (steps)", PowerLaw(1.0, 2), steps),
                 ("Heaviside, Omega = 0.5 cos t", Heaviside(1.0), oscillating_rotation(0.5, 1.0))]
    ns = [(nodes - 1) * 2 ** k + 1 for k in range(levels)]
    lines = ["| case | " + " | ".join(f"{a} -> {b}" for a, b in zip(ns[:-1], ns[1:])) + " |",
             "|---" * levels + "|"]
    for name, yf, rot in (all_cases if cases is None else [all_cases[k] for k in cases]):
        rows = node_convergence(Material(1.0, 1.0, yf), cell, rot, times, nodes=nodes, levels=levels)
        lines.append(f"| {name} | " + " | ".join(f"{d:.1e}" for _n, d in rows) + " |")
    return "\n".join(lines)

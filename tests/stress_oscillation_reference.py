"""An independent 22-digit reference for the stress oscillation: mpmath's Taylor-series ODE solver in U.

Not the library's route (which integrates log(U_Y - |U|) by Gauss collocation): here the state
y = (U, eps, int eps sin(w t), int eps cos(w t)) obeys, in each regime,

    lambda U' = (s - U)(1 - h(U)) (loading at |U| >= U_y),  lambda U' = s - U (otherwise),
    lambda eps' = s - U,   (int eps sin)' = eps sin(w t),   (int eps cos)' = eps cos(w t),

with s = s0 sin(w t) (paper, eqs. ``eq:stresselasticviscous``, ``eq-evol-u-smooth``), each regime
solved by :func:`mpmath.odefun` from its start, regime ends found by mpmath's findroot on the
Taylor solution, bracketed on a grid.  A plastic piece of a power law of non-integer n starting
at U = 0 (h not analytic there) is solved in sigma with t = t0 + sigma**2, where the solution is
analytic for n = 3/2.  The periodic state is the root of U(T/2; u) + u by the secant method.
Run as a script, it writes tests/data/stress_oscillation_reference.json.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import mpmath

DPS = 22
FAMILIES = {
    "linear": ("Linear", ("1", "0.5")),
    "power1": ("PowerLaw", ("1", "1")),
    "power2": ("PowerLaw", ("1", "2")),
    "power1.5": ("PowerLaw", ("1", "1.5")),
    "sin2": ("Sin2", ("1",)),
}
SIGMAS = ("0.5", "1.2", "3", "10")
OMEGAS = ("0.1", "1", "10")


def h_function(name, mp):
    """h(u) on the loading branch u >= 0 and U_y, in the plain variable u."""
    if name == "linear":
        return (lambda u: (u - mp.mpf("0.5")) / mp.mpf("0.5")), mp.mpf("0.5")
    if name == "sin2":
        return (lambda u: mp.sin(mp.pi * u / 2) ** 2), mp.zero
    n = mp.mpf(name[5:])
    return (lambda u: abs(u) ** n), mp.zero


class Half:
    """The half period [0, T/2] from U(0) = u0, with mu = eta = 1 (lambda = 1), U_Y = 1."""

    def __init__(self, name, s0, w, u0, mp):
        self.mp, self.name = mp, name
        self.h, self.Uy = h_function(name, mp)
        self.s0, self.w = s0, w
        self.T2 = mp.pi / w
        self.run(u0)

    def s(self, t):
        return self.s0 * self.mp.sin(self.w * t)

    def run(self, u0):
        mp = self.mp
        t, y = mp.zero, [u0, mp.zero, mp.zero, mp.zero]
        self.pieces = []
        for _ in range(20):
            if not t < self.T2:
                break
            r = self.s(t) - y[0]
            if abs(r) < mp.mpf(10) ** (-DPS + 5):
                r = self.w * mp.cos(self.w * t)
            d = 1 if r > 0 else -1
            plastic = d * y[0] >= 0 and d * y[0] >= self.Uy
            sol, tau = self.piece(t, y, d, plastic)
            te = self.find_end(sol, tau, t, d, plastic)
            self.pieces.append((t, te, sol, tau))
            yt = sol(tau(te))
            if not plastic:
                # snap an exact event value
                if abs(yt[0]) < mp.mpf(10) ** (-DPS + 8):
                    yt[0] = mp.zero
                elif abs(abs(yt[0]) - self.Uy) < mp.mpf(10) ** (-DPS + 8) and self.Uy > 0:
                    yt[0] = self.Uy * (1 if yt[0] > 0 else -1)
            t, y = te, list(yt)
        self.end = y

    def piece(self, t0, y0, d, plastic):
        mp, lam = self.mp, 1
        h, s0, w = self.h, self.s0, self.w
        sub = plastic and self.name == "power1.5" and y0[0] == 0

        def F(t, y):
            r = (s0 * mp.sin(w * t) - y[0]) / lam
            dU = r * (1 - h(d * y[0])) if plastic else r
            return [dU, r, y[1] * mp.sin(w * t), y[1] * mp.cos(w * t)]

        if sub:   # t = t0 + x^2: the solution is analytic in x at the start
            def G(x, y):
                return [2 * x * v for v in F(t0 + x * x, y)]
            sol = mp.odefun(G, 0, list(y0))
            return sol, (lambda t: mp.sqrt(t - t0))
        sol = mp.odefun(F, t0, list(y0))
        return sol, (lambda t: t)

    def find_end(self, sol, tau, t0, d, plastic):
        mp = self.mp

        def gs(t):
            U = sol(tau(t))[0]
            out = [d * (self.s(t) - U)]                  # the rate reverses
            if not plastic:
                out.append(U)                            # U crosses 0
                if self.Uy > 0:
                    out.append(abs(U) - self.Uy)        # |U| reaches U_y
            return out

        n = 256
        span = self.T2 - t0
        g0 = gs(t0 + span * mp.mpf(10) ** -20)
        prev_t = t0
        for k in range(1, n + 1):
            tk = t0 + span * k / n
            gk = gs(tk)
            for j, (a, b) in enumerate(zip(g0, gk)):
                if (a > 0) != (b > 0) or b == 0:
                    f = lambda x, j=j: gs(x)[j]   # noqa: E731
                    return mp.findroot(f, (prev_t, tk), solver="anderson")
            prev_t, g0 = tk, gk
        return self.T2


def periodic(name, s0, w, mp, guess):
    """Secant iteration on F(u) = U(T/2; u) + u from the guess; returns (u0, Half)."""
    def F(u):
        hf = Half(name, s0, w, u, mp)
        return hf.end[0] + u, hf

    # the guess is close (float64): F is linear to ~1e-30 over the secant step, one step suffices
    u1 = mp.mpf(guess)
    u2 = u1 + mp.mpf(10) ** -9
    f1, _ = F(u1)
    f2, _ = F(u2)
    u2 = u2 - f2 * (u2 - u1) / (f2 - f1)
    f2, hf = F(u2)
    assert abs(f2) < mp.mpf(10) ** (-DPS + 4), f2
    return u2, hf


def reference_values(name, s0, w, guess):
    """U0, J', J'', the strain offset and U at a few times of the periodic cycle, as strings."""
    mp = mpmath.mp
    mp.dps = DPS
    s0, w = mp.mpf(s0), mp.mpf(w)
    u0, hf = periodic(name, s0, w, mp, guess)
    T2 = hf.T2
    _, eT2, Is, Ic = hf.end
    c = eT2 / 2
    Is_c = Is - c * 2 / w
    T = 2 * T2
    J1 = 4 * Is_c / (s0 * T)
    J2 = -4 * Ic / (s0 * T)
    times = [T2 * k / 8 for k in range(1, 8)]
    samples = []
    for t in times:
        for (a, b, sol, tau) in hf.pieces:
            if a <= t < b:
                y = sol(tau(t))
                samples.append([mp.nstr(t, DPS), mp.nstr(y[0], DPS), mp.nstr((s0 * mp.sin(w * t) - y[0]), DPS),
                                mp.nstr(y[1] - c, DPS)])
                break
    return {"U0": mp.nstr(u0, DPS), "J1": mp.nstr(J1, DPS), "J2": mp.nstr(J2, DPS),
            "strain_offset": mp.nstr(c, DPS), "samples": samples}


def main(out=None, order="forward"):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from vep_exact import Linear, Material, PowerLaw, Sin2
    from vep_exact.stress_history import stress_oscillation
    classes = {"Linear": Linear, "PowerLaw": PowerLaw, "Sin2": Sin2}
    data = {}
    path = Path(out or Path(__file__).with_name("data") / "stress_oscillation_reference.json")
    items = list(FAMILIES.items())
    for name, (cls, args) in (items if order == "forward" else items[::-1]):
        for s0 in SIGMAS:
            for w in OMEGAS:
                guess = stress_oscillation(Material(1.0, 1.0, classes[cls](*args)), float(s0), float(w)).U0
                data[f"{name} {s0} {w}"] = reference_values(name, s0, w, guess)
                print(name, s0, w, data[f"{name} {s0} {w}"]["J1"], flush=True)
                path.write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:])

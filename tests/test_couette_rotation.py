"""The Couette cell under an imposed rotation (numerical path), held against independent routes.

* self-consistency: doubling the radial nodes changes Gamma(t) by <= 1e-8 relative (8e-8 for the
  oscillation of the abrupt yield function, which converges slowly);
* narrow gap (R2/R1 = 1 + delta): the homogeneous exact start-up (vep_exact.shear.startup at the
  rate Omega / ln(R2/R1)) and the exact periodic cycle (vep_exact.cycle.periodic_cycle at the strain
  amplitude Omega0 / (omega ln(R2/R1))), within tolerances set by delta;
* fed its own torque, the torque-controlled problem gives back the imposed rotation: per radius
  with the scipy reference (vep_exact.reference), and for the abrupt yield function in closed form
  in r (a scalar ODE for the elastic field, an exact split integral at the yield front);
* bad input: one InvalidParameter.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
import pytest
import scipy  # noqa: F401 (a test dependency: fail, never skip)
from scipy.integrate import solve_ivp

from vep_exact import Heaviside, Linear, Material, PowerLaw
from vep_exact.couette_rotation import (constant_rotation, couette_rotation, node_convergence, oscillating_rotation,
                                        step_rotation)
from vep_exact.cycle import periodic_cycle
from vep_exact.errors import InvalidParameter
from vep_exact.reference import stress_history_reference
from vep_exact.shear import startup

Cell = namedtuple("Cell", "R1 R2 H")
WIDE = Cell(1.0, 1.5, 1.0)


# ----------------------------------------------------------------------------- (a) convergence in the nodes
@pytest.mark.parametrize("yf, rotation, times, nodes", [
    (Heaviside(1.0), 0.1, np.linspace(0.5, 12.0, 12), 17),                                    # front in the gap
    (Heaviside(1.0), step_rotation([0.0, 3.0, 6.0], [0.1, 0.02, -0.1]), np.linspace(0.5, 9.0, 12), 17),
    (Heaviside(1.0), step_rotation([0.0, 3.0, 6.0], [0.1, 0.02, -0.1]), np.linspace(0.5, 4 * math.pi, 12), 65),
    (PowerLaw(1.0, 2), 0.5, np.linspace(0.5, 6.0, 12), 17),
    (Linear(1.0, 0.5), 0.5, np.linspace(0.5, 6.0, 12), 33),
], ids=["heaviside-startup", "heaviside-steps", "heaviside-steps-reverse-flow", "power-startup",
       "linear-startup"])
def test_doubling_the_nodes_changes_the_torque_by_at_most_1e_8(yf, rotation, times, nodes):
    rows = node_convergence(Material(1.0, 1.0, yf), WIDE, rotation, times, nodes=nodes, levels=2)
    assert rows[0][0] == nodes
    assert rows[0][1] <= 1e-8, rows


def test_the_oscillation_converges_in_the_nodes_at_the_measured_rate():
    """Omega = 0.5 cos t, Heaviside: reverse yielding through radii that flowed forwards leaves thin bands of
    their own history (one or two nodes), so the convergence is slow (over [0.5, 4 pi]: 6.2e-5, 1.2e-7, 1.3e-8 at
    33 -> 65 -> 129 -> 257).  Held over the first period (the first reverse sweep through the radius where the
    forward front stopped, t ~ 3.9): 3.2e-7 at 33 -> 65, 3.9e-8 at 65 -> 129."""
    rows = node_convergence(Material(1.0, 1.0, Heaviside(1.0)), WIDE, oscillating_rotation(0.5, 1.0),
                            np.linspace(0.5, 2 * math.pi, 12), nodes=65, levels=2)
    assert rows[0][1] <= 8e-8, rows


def test_the_result_says_it_is_numerical():
    res = couette_rotation(Material(1.0, 1.0, Heaviside(1.0)), WIDE, 0.1, [2.0], nodes=9)
    assert (res.method, res.integrator, res.nodes, res.order) == ("ode", "DOP853", 9, 8)
    assert res.rtol == 1e-12 and res.atol == 1e-12
    assert res.radii[0] == 1.0 and res.radii[-1] == 1.5 and len(res.radii) == 9


# ----------------------------------------------------------------------------- (b) the narrow gap
@pytest.mark.parametrize("delta", [1e-4, 1e-6])
@pytest.mark.parametrize("yf", [PowerLaw(1.0, 2), Heaviside(1.0), Linear(1.0, 0.5)], ids=["power", "heaviside", "linear"])
def test_narrow_gap_start_up_is_the_homogeneous_start_up(yf, delta):
    """sigma(r) = Gamma/(2 pi H r^2) varies by 2 delta across the gap, so U(r) does by O(delta); the stress at
    R*, where int dr/(2 pi H r^3) = ln(R2/R1)/(2 pi H R*^2), is eta Omega/ln(R2/R1) + mu <U> exactly, and <U>
    differs from the homogeneous U by O(delta^2) (the O(delta) parts cancel about R*)."""
    m = Material(1.0, 0.5, yf)
    cell = Cell(1.0, 1.0 + delta, 1.0)
    L = math.log1p(delta)
    rate = 0.8                                     # homogeneous strain rate: Omega = rate ln(R2/R1)
    t = np.linspace(0.1, 3.0, 12)
    res = couette_rotation(m, cell, rate * L, t, nodes=5)
    U_h, s_h = startup(m, rate, t)
    K = (1 / cell.R1 ** 2 - 1 / cell.R2 ** 2) / (4 * math.pi * cell.H)
    sigma_star = res.torque * K / L
    assert np.max(np.abs(sigma_star / s_h - 1)) <= delta ** 2 + 1e-10
    assert np.max(np.abs(res.inner_wall_stress / s_h - 1)) <= 1.1 * delta      # sigma(R1) = sigma(R*) (1 + ~delta)
    assert np.max(np.abs(res.U - U_h[:, None])) <= delta


@pytest.mark.parametrize("delta", [1e-4, 1e-6])
def test_narrow_gap_oscillation_is_the_homogeneous_periodic_cycle(delta):
    """Omega = Omega0 cos t in a narrow gap is eps = gamma sin t with gamma = Omega0/ln(R2/R1); from rest, the
    abrupt yield function is on its periodic cycle after the first reversal (periodic_cycle, approach "exact"),
    so the second cycle is compared.  The radii saturate at times spread by O(delta): tolerance delta."""
    m = Material(1.0, 0.5, Heaviside(1.0))
    cell = Cell(1.0, 1.0 + delta, 1.0)
    L = math.log1p(delta)
    gamma = 2.0
    t = np.linspace(2 * math.pi, 4 * math.pi, 25)
    res = couette_rotation(m, cell, oscillating_rotation(gamma * L, 1.0), t, nodes=5)
    cyc = periodic_cycle(m, gamma, 1.0)
    assert cyc.approach == "exact"
    _t, eps, U, stress = cyc.sample(t)
    K = (1 / cell.R1 ** 2 - 1 / cell.R2 ** 2) / (4 * math.pi * cell.H)
    assert np.max(np.abs(res.torque * K / L - stress)) <= delta * np.max(np.abs(stress))
    assert np.max(np.abs(res.U - U[:, None])) <= 2 * delta
    assert np.allclose(res.angle / L, eps, rtol=0, atol=1e-12)          # theta = (Omega0/omega) sin(omega t)


# ----------------------------------------------------------------------------- (c) fed its own torque
def test_abrupt_start_up_fed_its_own_torque_gives_back_the_rotation():
    """Heaviside from rest under a non-decreasing torque: every radius is elastic, U = s(r) A(t) with
    eta dA/dt = Gamma(t) - mu A, until s A = U_Y, then saturated (U = U_Y) for good.  So
    eta Omega = Gamma K - mu [U_Y ln(r_c/R1) + (A/(4 pi H)) (r_c^-2 - R2^-2)], r_c^2 = A/(2 pi H U_Y)."""
    mu, eta, UY = 1.0, 1.0, 1.0
    m = Material(mu, eta, Heaviside(UY))
    R1, R2, H = WIDE
    Omega = 0.1
    t = np.linspace(0.25, 12.0, 24)
    res = couette_rotation(m, WIDE, Omega, t, nodes=33)
    fine = np.linspace(0.0, 12.0, 400)
    G_fine = res.torque_at(fine)
    assert np.all(np.diff(G_fine) >= -1e-12 * G_fine[-1])          # the premise: the torque never decreases
    sol = solve_ivp(lambda tt, A: [(res.torque_at(tt) - mu * A[0]) / eta], (0.0, 12.0), [0.0], method="DOP853",
                    rtol=1e-12, atol=1e-14, t_eval=t)
    A = sol.y[0]
    c = 1 / (2 * math.pi * H)
    rc = np.clip(np.sqrt(c * A / UY), R1, R2)
    K = (R1 ** -2 - R2 ** -2) * c / 2
    inner = mu * (UY * np.log(rc / R1) + c * A / 2 * (rc ** -2 - R2 ** -2))
    Omega_back = (res.torque * K - inner) / eta
    # Omega is the difference of Gamma K / eta and the elastic term, each ~20 times Omega here: the bound is
    # set on their scale (33 nodes: converged to ~1e-11)
    scale = np.max(res.torque) * K / eta
    assert np.max(np.abs(Omega_back - Omega)) <= 1e-9 * scale
    assert np.max(np.abs(Omega_back - Omega)[t < 1.2]) <= 1e-12 * scale    # before the yield front: no kink
    assert np.max(np.abs(res.flowing_radius - rc)) <= 1e-9
    assert 1.05 < rc[-1] < 1.4                                     # the front stays inside the gap


@pytest.mark.parametrize("yf, rotation, t_end, nodes", [
    (Heaviside(1.0), oscillating_rotation(0.5, 1.0), 2 * math.pi, 9),
    (PowerLaw(1.0, 2), step_rotation([0.0, 3.0, 6.0], [0.1, 0.02, -0.1]), 9.0, 5),
    (Linear(1.0, 0.5), 0.5, 4.0, 5),
], ids=["heaviside-oscillation", "power-steps", "linear-startup"])
def test_every_radius_follows_its_own_stress_history(yf, rotation, t_end, nodes):
    """At each node, the stress-controlled scipy reference under sigma = Gamma(t)/(2 pi H r^2) (the computed
    torque) gives back the node's U(t) and the strain rate (sigma - mu U)/eta behind Omega."""
    m = Material(1.0, 1.0, yf)
    t = np.linspace(0.0, t_end, 17)[1:]
    res = couette_rotation(m, WIDE, rotation, t, nodes=nodes)
    steps = rotation.starts[1:] if getattr(rotation, "kind", None) == "steps" else ()
    breaks = [0.0] + [s for s in steps if s < t_end] + [t_end]   # the reference restarts at the steps
    for i in (0, nodes // 2, nodes - 1):
        s_i = 1 / (2 * math.pi * WIDE.H * res.radii[i] ** 2)
        ref = stress_history_reference(m, breaks, lambda tt: res.torque_at(tt) * s_i, t_eval=t, rtol=1e-11)
        assert np.max(np.abs(ref.U - res.U[:, i])) <= 2e-8, i


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, match", [
    (dict(material=Material(1.0, 0.0, Heaviside(1.0))), "eta=0: .*needs eta > 0"),
    (dict(rotation=lambda t: 1.0), "not a supported imposed rotation"),
    (dict(rotation="1.0"), "not a supported imposed rotation"),
    (dict(cell=Cell(1.0, 1.0, 1.0)), "R2=1.0 must be > R1=1.0"),
    (dict(cell=Cell(0.0, 1.0, 1.0)), "R1=0.0 must be > 0"),
    (dict(cell=Cell(1.0, 2.0, -1.0)), "H=-1.0 must be > 0"),
    (dict(cell=(1.0, 2.0, 1.0)), "must have the attributes R1, R2, H"),
    (dict(nodes=2), "nodes=2 must be an integer"),
    (dict(times=[0.0]), "times must reach beyond t = 0"),
])
def test_bad_input_is_one_clear_error(kwargs, match):
    args = dict(material=Material(1.0, 1.0, Heaviside(1.0)), cell=WIDE, rotation=0.1, times=[1.0])
    args.update(kwargs)
    with pytest.raises(InvalidParameter, match=match):
        couette_rotation(args["material"], args["cell"], args["rotation"], args["times"],
                         **({"nodes": args["nodes"]} if "nodes" in args else {}))


def test_bad_rotation_histories():
    with pytest.raises(InvalidParameter, match="starts\\[0\\]=1.0 must be 0"):
        step_rotation([1.0, 2.0], [1.0, 2.0])
    with pytest.raises(InvalidParameter, match="one rate per start"):
        step_rotation([0.0, 2.0], [1.0])
    with pytest.raises(InvalidParameter, match="omega=0.0 must be > 0"):
        oscillating_rotation(1.0, 0.0)
    with pytest.raises(InvalidParameter, match="Omega=nan must be finite"):
        constant_rotation(float("nan"))

"""Each difference between the printed paper and this library, shown by a test (see docs/errata.md).

Every test computes the library's value, an independent value (mpmath quadrature of the defining
integral, or a limit), and the printed form, and checks that the first two agree and the printed one
does not (or, for items that agree, that all three agree).
"""

import math

import mpmath
import numpy as np
import pytest

from vep_exact import Heaviside, Linear, Material, PowerLaw, Sin2, leg, mp
from vep_exact.cycle_moduli import moduli

M = mpmath.MPContext()
M.dps = 40


def _heaviside_fourier(gamma, UY=1, mu=1):
    """G', G''_el of the Heaviside periodic cycle by mpmath quadrature of the first-harmonic integrals.

    Up-leg (theta from -pi/2 to pi/2, eps = gamma sin theta): U = eps + gamma - U_Y until U reaches U_Y,
    then U = U_Y (elementary, independent of the library).  Both legs contribute equally.
    """
    g, UY = M.mpf(gamma), M.mpf(UY)
    if g <= UY:
        return M.mpf(mu), M.zero
    th1 = M.asin(2 * UY / g - 1)
    U = lambda th: g * M.sin(th) + g - UY if th < th1 else UY  # noqa: E731
    Gp = 2 / (M.pi * g) * M.quad(lambda th: U(th) * M.sin(th), [-M.pi / 2, th1, M.pi / 2])
    Gpp = 2 / (M.pi * g) * M.quad(lambda th: U(th) * M.cos(th), [-M.pi / 2, th1, M.pi / 2])
    return mu * Gp, mu * Gpp


def test_low_amplitude_loss_modulus_is_eta_omega():
    """eq. G-low-amplitude prints G'' = eta; the first harmonic of sigma = mu eps + eta epsdot gives eta*omega."""
    mu, eta, omega, gamma = 1.7e3, 30.0, 2.5, 0.01
    m = Material(mu, eta, Heaviside(0.045))
    r = moduli(m, gamma, omega)
    # independent: first harmonic of the purely elastic-viscous signal
    sig = lambda t: mu * gamma * M.sin(omega * t) + eta * gamma * omega * M.cos(omega * t)  # noqa: E731
    T = 2 * M.pi / omega
    Gpp = omega / (M.pi * gamma) * M.quad(lambda t: sig(t) * M.cos(omega * t), [0, T / 2, T])
    assert float(r.loss) == pytest.approx(float(Gpp), rel=1e-13)
    assert float(r.loss) == pytest.approx(eta * omega, rel=1e-13)
    assert abs(float(r.loss) - eta) > 40  # the printed value (30) is off by eta (omega - 1)


def test_large_amplitude_storage_coefficient_is_16_over_3pi():
    """eq. Gsecondhigh prints G' ~ (4/pi) mu (U_Y/gamma)^(3/2); the cycle gives 16/(3 pi)."""
    for gamma in [1e3, 1e5]:
        Gp_ref, Gpp_ref = _heaviside_fourier(gamma)
        r = moduli(Material(1.0, 0.0, Heaviside(1.0)), gamma)
        assert float(r.storage) == pytest.approx(float(Gp_ref), rel=1e-12)
        assert float(r.loss) == pytest.approx(float(Gpp_ref), rel=1e-12)
        coeff = float(Gp_ref) * gamma ** 1.5
        assert coeff == pytest.approx(16 / (3 * math.pi), rel=2 / gamma)
        assert abs(coeff - 4 / math.pi) > 0.4
        # the printed G'' asymptote agrees to leading order: 4/pi * U_Y/gamma
        assert float(Gpp_ref) * gamma == pytest.approx(4 / math.pi, rel=2 / gamma)


def test_heaviside_closed_form_against_fourier():
    """G' = mu (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)); G''_el = 4 mu r (1 - r)/pi (r = U_Y/gamma)."""
    for gamma in [1.0001, 1.3, 2.0, 7.0]:
        Gp_ref, Gpp_ref = _heaviside_fourier(gamma)
        x = 4 * M.asin(M.sqrt(1 / M.mpf(gamma)))
        r = 1 / M.mpf(gamma)
        assert abs((x - M.sin(x)) / (2 * M.pi) - Gp_ref) < M.mpf(10) ** -30
        assert abs(4 * r * (1 - r) / M.pi - Gpp_ref) < M.mpf(10) ** -30


def test_n_zero_row_is_only_a_limit():
    """Table I row (U/U_Y)^0 -> U = 0: h = 1 violates h(0) = 0; U(eps) -> 0 only as n -> 0."""
    vals = [float(PowerLaw(1.0, n).loading(0.0, 1.0)) for n in (0.5, 0.1, 0.02)]
    assert vals[0] > vals[1] > vals[2] > 0
    assert vals == pytest.approx([0.4876, 0.2065, 0.0676], abs=5e-4)


def test_hardening_modulus_carries_mu():
    """Printed K = 1/h - 1; K = d sigma/d eps_P along a loading branch is mu (1/h - 1)."""
    mu = 7.0
    m = Material(mu, 0.0, PowerLaw(1.0, 2))
    U0 = 0.5
    # finite differences along the loading leg: sigma = mu U, eps_P = eps - U
    e0 = float(m.yield_function.loading_strain(0.0, U0))
    de = 1e-6
    U1 = float(leg(m, 0.0, e0 + de))
    Um = float(leg(m, 0.0, e0 - de))
    K_fd = mu * (U1 - Um) / ((2 * de) - (U1 - Um))
    assert float(m.hardening_modulus(U0)) == pytest.approx(K_fd, rel=1e-6)
    assert abs(K_fd - (1 / 0.25 - 1)) > 10


def test_appendix_divergence_rate():
    """Appendix: 1/(1 - h) diverges as 1/((U_Y - U) h'), not as (U_Y - U) h'."""
    yf = Linear(1.0, 0.4)
    hp = 1 / 0.6
    for w in [1e-3, 1e-6]:
        val = 1 / (1 - float(yf.h(1 - w)))
        assert val == pytest.approx(1 / (w * hp), rel=1e-9)


def test_sin2_as_printed_saturates_at_pi_over_2():
    """Table I row sin^2(U/U_Y): h(U_Y) = sin^2(1) = 0.708, saturation at (pi/2) U_Y; arctan response holds."""
    assert math.sin(1.0) ** 2 == pytest.approx(0.708, abs=1e-3)
    a = 1.0
    p = Sin2.from_paper(a)
    assert p.U_Y == pytest.approx(math.pi / 2)
    u = float(p.loading(0.0, 1e8))
    assert u == pytest.approx(math.pi / 2, rel=1e-7) and u > 1.5


def test_creep_yield_time_and_effective_viscosity():
    """Creep, Heaviside: U reaches U_Y at the finite time t_Y = -lambda log(1 - mu U_Y/sigma); eta_eff as printed."""
    from vep_exact.creep import creep

    mu, eta, UY = 2.0, 3.0, 0.5
    lam = eta / mu
    for s in (1.1, 1.3, 1.5):
        sigma = s * mu * UY
        res = creep(Material(mu, eta, Heaviside(UY)), sigma, [0.0, 10.0])
        tY = -lam * math.log1p(-mu * UY / sigma)
        assert float(res.yield_time) == pytest.approx(tY, rel=1e-14)
        assert float(res.effective_viscosity) == pytest.approx(eta / (1 - mu * UY / sigma), rel=1e-14)
    # an independent route for t_Y: mpmath odefun of dU/dt = (sigma - mu U)/eta until U = U_Y
    sigma = 1.3 * mu * UY
    f = M.odefun(lambda t, U: (sigma - mu * U) / eta, 0, M.zero)
    tY_ode = M.findroot(lambda t: f(t) - UY, 1.0)
    assert float(tY_ode) == pytest.approx(-lam * math.log1p(-mu * UY / sigma), rel=1e-14)


@pytest.mark.parametrize("yf, coeff", [
    (PowerLaw(1.0, 1), 1.841690), (PowerLaw(1.0, 2), 1.756504), (Linear(1.0, 0.5), 1.735044),
])
def test_large_amplitude_exponent_robust_coefficient_not(yf, coeff):
    """'asymptotic dependencies in gamma^-3/2 and gamma^-1 ... robust': the exponents are, the G' coefficient is not.

    Coefficients derived separately (2 sqrt 2/pi) A_1/2 with A_p = 1/(p+1) + int_0^1 (1+F)^p dU (see docs/errata.md).
    """
    g = 1e4
    r = moduli(Material(1.0, 0.0, yf), [g, 10 * g])
    c = np.asarray(r.storage, dtype=float) * np.array([g, 10 * g]) ** 1.5
    assert c[1] == pytest.approx(coeff, rel=1e-5)
    assert abs(c[1] - 16 / (3 * math.pi)) > 0.03
    gpp = np.asarray(r.loss, dtype=float) * np.array([g, 10 * g])
    assert gpp[1] == pytest.approx(4 / math.pi, rel=1e-4)

"""The Couette cell: the model between a rotating inner cylinder and a fixed outer one.

Geometry and conventions.  Inner radius R1 (rotating at the angular velocity Omega, angle theta),
outer radius R2 (fixed), height H (SI units).  The torque Gamma sets the shear stress at every
radius (balance of torques on a cylinder of radius r),

    sigma(r) = Gamma q(r),   q(r) = 1/(2 pi H r^2),

so every radius is a *stress-controlled* material point of the homogeneous model (paper, section
"Creep under constant applied stress"; the paper's discussion of heterogeneous flows: each volume
element follows its own trajectory of the phase diagram).  The local scalar strain rate is the
engineering shear rate epsdot(r) = |r d(omega)/dr| (omega(r) the angular velocity of the layer at
r): it is the model's scalar strain rate, which the guide ("Scalar strain and tensor component")
identifies with the engineering strain gamma = 2 epsilon_12, twice the tensor component
epsilon_12 = (r/2) d(omega)/dr of the cylindrical strain-rate tensor.  With the outer wall fixed,

    Omega = int_{R1}^{R2} epsdot(r)/r dr = (1/2) int_{q2}^{q1} epsdot(q)/q dq,
    theta = int_{R1}^{R2} eps(r)/r dr    = (1/2) int_{q2}^{q1} eps(q)/q dq,

(dr/r = -dq/(2q)), with q1 = q(R1), q2 = q(R2) and eps(r, t) the local strain from t = 0.

Rheometer conversions (:meth:`CouetteCell.stress_constant`, :meth:`CouetteCell.strain_constant`):
an instrument reports the apparent stress K_sigma Gamma, strain K_gamma theta and rate
K_gamma Omega, with two conventions:

* ``"inner"``: the stress at the inner wall, K_sigma = 1/(2 pi H R1^2), and the shear rate a
  Newtonian liquid has there, K_gamma = 2 R2^2/(R2^2 - R1^2) (the classic wide-gap Margules
  conversion, exact for a Newtonian liquid at R1);
* ``"representative"``: the representative values of DIN 53019-1 / ISO 3219, the mean of the wall
  stresses, K_sigma = (1/R1^2 + 1/R2^2)/(4 pi H) = (1 + delta^2)/(2 delta^2)/(2 pi H R1^2), and the
  Newtonian rate at the radius of that stress, K_gamma = (R1^2 + R2^2)/(R2^2 - R1^2) =
  (1 + delta^2)/(delta^2 - 1), delta = R2/R1.  The midpoint rule in q shows that it equals the
  homogeneous response at the representative stress up to O((delta - 1)^2), the inner-wall
  convention only up to O(delta - 1) unless the material is Newtonian.

Steady flow (exact, :func:`steady_flow`).  The steady rate under a stress is that of the flow curve
sigma = mu U_Y + eta rate above the yield stress sigma_Y = mu U_Y, 0 below
(:func:`vep_exact.shear.flow_curve`, :func:`vep_exact.creep.long_time_rate`): under a constant
stress U tends to U_Y above yield for every yield function, abrupt or smooth, so the steady cell is
the same for all of them.  The material flows inside the radius r_c = min(R2, sqrt(|Gamma|/(2 pi H
sigma_Y))) (R1 when nothing flows), and with a = max(sigma(R2), sigma_Y), b = sigma(R1), y = b/a - 1,

    Omega = (1/(2 eta)) int_a^b (1 - sigma_Y/s) ds = (1/(2 eta)) [a (y - log1p(y)) + (a - sigma_Y) log1p(y)],

both terms non-negative (no cancellation near the yield stress or in a narrow gap).

Transient and oscillating torques: :mod:`vep_exact.couette_creep` (torque steps, histories, recovery)
and :mod:`vep_exact.couette_oscillation` (oscillating torque, apparent moduli).
"""

from __future__ import annotations

import math  # noqa: F401 - the namespace of the examples
from dataclasses import dataclass

import numpy as np

from .context import as_context
from .creep import _check_material
from .errors import InvalidParameter, check_positive, check_real

__all__ = ["CouetteCell", "SteadyFlowResult", "steady_flow", "velocity_profile", "CONVENTIONS"]

#: the rheometer conventions of :meth:`CouetteCell.stress_constant` / :meth:`CouetteCell.strain_constant`
CONVENTIONS = ("inner", "representative")


def _check_convention(convention):
    if convention not in CONVENTIONS:
        raise InvalidParameter(f"convention={convention!r} must be one of {', '.join(CONVENTIONS)}")
    return convention


# ----------------------------------------------------------------------------- geometry
@dataclass(frozen=True)
class CouetteCell:
    """A Couette cell: inner radius R1 (rotating), outer radius R2 (fixed), height H, all in m.

    Numbers may be str (read exactly by an mp context).  R2 > R1 > 0 and H > 0, finite.

    Examples
    --------
    >>> cell = CouetteCell(0.01, 0.02, 0.05)
    >>> round(float(cell.inner_stress(1e-3)), 6)          # Gamma/(2 pi H R1^2)
    31.830989
    >>> round(float(cell.strain_constant("inner")), 12)   # 2 R2^2/(R2^2 - R1^2)
    2.666666666667
    >>> CouetteCell(0.02, 0.01, 0.05)
    Traceback (most recent call last):
    ...
    vep_exact.errors.InvalidParameter: R2=0.01 must be > R1=0.02
    """

    R1: object
    R2: object
    H: object

    def __post_init__(self):
        r1 = check_positive("R1", self.R1)
        r2 = check_positive("R2", self.R2)
        check_positive("H", self.H)
        if not r2 > r1:
            raise InvalidParameter(f"R2={self.R2!r} must be > R1={self.R1!r}")

    # -- the numbers of a context
    def _nums(self, ctx):
        return ctx.convert(self.R1), ctx.convert(self.R2), ctx.convert(self.H)

    def q_bounds(self, ctx=None):
        """(q2, q1, q1 - q2) with q = 1/(2 pi H r^2), the width formed without cancellation.

        >>> q2, q1, w = CouetteCell(1.0, 2.0, 1.0).q_bounds()
        >>> round(float(q1 / q2), 12), round(float(w / q1), 12)
        (4.0, 0.75)
        """
        ctx = as_context(ctx)
        R1, R2, H = self._nums(ctx)
        q1 = 1 / (2 * ctx.pi * H * R1 * R1)
        width = q1 * ((R2 - R1) * (R2 + R1)) / (R2 * R2)
        return q1 - width, q1, width

    def stress(self, torque, r, ctx=None):
        """sigma(r) = Gamma/(2 pi H r^2) (Pa) at the radii ``r`` (m).

        >>> float(CouetteCell(1.0, 2.0, 1.0).stress(2 * math.pi, 2.0))
        0.25
        """
        ctx = as_context(ctx)
        r = ctx.array(r) if np.ndim(r) else ctx.convert(r)
        return ctx.convert(torque) / (2 * ctx.pi * ctx.convert(self.H) * r * r)

    def radius_of_stress(self, torque, sigma, ctx=None):
        """The radius where |sigma(r)| = sigma: sqrt(|Gamma|/(2 pi H sigma)) (m), not clamped to the gap.

        >>> float(CouetteCell(1.0, 2.0, 1.0).radius_of_stress(8 * math.pi, 1.0))
        2.0
        """
        ctx = as_context(ctx)
        return ctx.sqrt(abs(ctx.convert(torque)) / (2 * ctx.pi * ctx.convert(self.H) * ctx.convert(sigma)))

    def inner_stress(self, torque, ctx=None):
        """The stress at the inner wall, Gamma/(2 pi H R1^2) (Pa).

        >>> float(CouetteCell(1.0, 2.0, 1.0).inner_stress(2 * math.pi))
        1.0
        """
        ctx = as_context(ctx)
        return ctx.convert(torque) * self.q_bounds(ctx)[1]

    def stress_constant(self, convention="inner", ctx=None):
        """K_sigma (1/m^3): apparent stress = K_sigma Gamma (module docstring for the conventions).

        ``"inner"``: 1/(2 pi H R1^2); ``"representative"`` (DIN 53019-1, ISO 3219): (1/R1^2 + 1/R2^2)/(4 pi H).

        >>> c = CouetteCell(1.0, 2.0, 1.0)
        >>> round(float(c.stress_constant("representative") / c.stress_constant("inner")), 12)   # (1 + 1/4)/2
        0.625
        """
        ctx = as_context(ctx)
        q2, q1, _ = self.q_bounds(ctx)
        return q1 if _check_convention(convention) == "inner" else (q1 + q2) / 2

    def strain_constant(self, convention="inner", ctx=None):
        """K_gamma (dimensionless): apparent strain = K_gamma theta, apparent rate = K_gamma Omega.

        ``"inner"``: 2 R2^2/(R2^2 - R1^2), the Newtonian shear rate at R1 per unit Omega (Margules);
        ``"representative"`` (DIN 53019-1, ISO 3219): (R1^2 + R2^2)/(R2^2 - R1^2), the Newtonian rate at the
        radius of the representative stress.  Narrow gap: both tend to R1/(R2 - R1).

        >>> round(float(CouetteCell(1.0, 2.0, 1.0).strain_constant("representative")), 12)   # 5/3
        1.666666666667
        """
        ctx = as_context(ctx)
        R1, R2, _ = self._nums(ctx)
        d = (R2 - R1) * (R2 + R1)
        if _check_convention(convention) == "inner":
            return 2 * R2 * R2 / d
        return (R1 * R1 + R2 * R2) / d

    def apparent(self, torque, angle_or_rate, convention="inner", ctx=None):
        """(apparent stress, apparent strain or rate) as an instrument reports them: K_sigma Gamma, K_gamma theta.

        >>> s, g = CouetteCell(1.0, 2.0, 1.0).apparent(2 * math.pi, 0.75)
        >>> float(s), float(g)                               # inner wall: 1 Pa; 2*4/3 * 0.75
        (1.0, 2.0)
        """
        ctx = as_context(ctx)
        return (self.stress_constant(convention, ctx) * ctx.convert(torque),
                self.strain_constant(convention, ctx) * (ctx.array(angle_or_rate) if np.ndim(angle_or_rate)
                                                         else ctx.convert(angle_or_rate)))


def _check_cell(cell):
    if not isinstance(cell, CouetteCell):
        raise InvalidParameter(f"cell={cell!r} must be a CouetteCell")


def _check_torques(torques, ctx):
    arr = np.atleast_1d(np.asarray(torques, dtype=object))
    for x in arr.reshape(-1):
        check_real("torque", x)
    if arr.size == 0:
        raise InvalidParameter("torques is empty")
    return arr.reshape(-1)


def _phi(ctx, y):
    """y - log1p(y) for y >= 0, without cancellation (its series sum_{k>=2} (-y)^k/k below 1/8)."""
    if y < ctx.convert("0.125"):
        tiny = ctx.convert(10) ** (-(ctx.dps + 3)) if ctx.is_mp else 1e-18
        p, k, total = y * y, 2, 0 * y
        while True:
            term = p / k
            total = total + term
            if abs(term) <= tiny * abs(total):
                return total
            p, k = -p * y, k + 1
    return y - ctx.log1p(y)


def _steady_omega(ctx, a, b, sY, eta):
    """(1/(2 eta)) int_a^b (1 - sY/s) ds for sY <= a <= b, as a phi(y) + (a - sY) log1p(y)."""
    if not b > a:
        return 0 * a
    y = (b - a) / a
    return (a * _phi(ctx, y) + (a - sY) * ctx.log1p(y)) / (2 * eta)


@dataclass(frozen=True)
class SteadyFlowResult:
    """Steady flow of the cell under each torque (arrays of one entry a torque).

    ``torque`` (N m), ``rotation_rate`` Omega (rad/s), ``flowing_radius`` r_c (m; R1 when nothing flows, R2
    when all the gap flows), ``inner_stress`` (Pa), ``apparent_stress`` (Pa) and ``apparent_rate`` (1/s) of
    the rheometer convention ``convention``.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> r = steady_flow(Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0), [math.pi, 4 * math.pi])
    >>> [round(float(x), 12) for x in r.flowing_radius]        # sqrt(Gamma/(2 pi H mu U_Y)), at most R2
    [1.0, 1.414213562373]
    >>> float(r.records()[0]["rotation_rate"])                  # below the yield stress everywhere
    0.0
    """

    torque: np.ndarray
    rotation_rate: np.ndarray
    flowing_radius: np.ndarray
    inner_stress: np.ndarray
    apparent_stress: np.ndarray
    apparent_rate: np.ndarray
    convention: str = "inner"

    def records(self):
        return [{"torque": g, "rotation_rate": w, "flowing_radius": r, "inner_stress": s,
                 "apparent_stress": a, "apparent_rate": b}
                for g, w, r, s, a, b in zip(self.torque, self.rotation_rate, self.flowing_radius,
                                            self.inner_stress, self.apparent_stress, self.apparent_rate)]


def _steady_one(material, cell, G, ctx):
    mu, eta = material.params(ctx)
    sY = mu * material.yield_function.U_Y_in(ctx)
    R1, R2, _ = cell._nums(ctx)
    q2, q1, width = cell.q_bounds(ctx)
    d = 1 if G > 0 else -1
    A = abs(G)
    b = A * q1
    if not b > sY:
        return 0 * A, R1
    if eta == 0:
        raise InvalidParameter(f"torque={float(G):.6g} puts the inner wall above the yield stress with eta = 0: "
                               "the steady rotation rate is unbounded; give eta > 0")
    if A * q2 >= sY:
        a, rc = A * q2, R2
    else:
        a, rc = sY, cell.radius_of_stress(A, sY, ctx)
    if a == A * q2:
        y = width / q2                               # b/a - 1 = (R2/R1)^2 - 1, no cancellation
        om = (a * _phi(ctx, y) + (a - sY) * ctx.log1p(y)) / (2 * eta)
    else:
        om = _steady_omega(ctx, a, b, sY, eta)
    return d * om, min(rc, R2)


def steady_flow(material, cell, torques, convention="inner", ctx=None, dps=None) -> SteadyFlowResult:
    """The cell's steady flow curve: rotation rate Omega and flowing radius r_c under each torque.

    Local rate from the flow curve sigma = mu U_Y + eta rate (paper, "Contributions to total stress";
    :func:`vep_exact.shear.flow_curve`), the same for every yield function (module docstring), integrated
    in closed form.  With eta = 0 a torque above the yield stress at R1 is refused.

    Examples
    --------
    A Newtonian check: far above yield Omega -> Gamma (1/R1^2 - 1/R2^2)/(4 pi H eta) minus the yield part:

    >>> from vep_exact import Heaviside, Material
    >>> m, cell = Material(1.0, 2.0, Heaviside(0.5)), CouetteCell(1.0, 1.5, 1.0)
    >>> G = 40.0
    >>> s1, s2, sY = G / (2 * math.pi), G / (2 * math.pi * 2.25), 0.5
    >>> exact = ((s1 - s2) - sY * math.log(s1 / s2)) / (2 * 2.0)
    >>> abs(float(steady_flow(m, cell, [G]).rotation_rate[0]) / exact - 1) < 1e-14
    True
    """
    _check_material(material)
    _check_cell(cell)
    ctx = as_context(ctx, dps)
    _check_convention(convention)
    Gs = [ctx.convert(g) for g in _check_torques(torques, ctx)]
    oms, rcs = zip(*[_steady_one(material, cell, G, ctx) for G in Gs])
    arr = lambda v: ctx.array(list(v))                          # noqa: E731
    Kg, Ks = cell.strain_constant(convention, ctx), cell.stress_constant(convention, ctx)
    q1 = cell.q_bounds(ctx)[1]
    G = arr(Gs)
    return SteadyFlowResult(G, arr(oms), arr(rcs), G * q1, G * Ks, arr(oms) * Kg, convention)


def velocity_profile(material, cell, torque, radii, ctx=None, dps=None):
    """Steady angular velocity omega(r) (rad/s) and local shear rate epsdot(r) (1/s) at the radii in [R1, R2].

    omega(r) = int_r^{R2} epsdot/r' dr' (outer wall at rest), epsdot = (|sigma(r)| - mu U_Y)/eta where
    positive, 0 outside the flowing radius (the linear velocity is r omega(r)).  Signs follow the torque.

    Examples
    --------
    >>> from vep_exact import Heaviside, Material
    >>> m, cell = Material(1.0, 1.0, Heaviside(1.0)), CouetteCell(1.0, 2.0, 1.0)
    >>> w, rate = velocity_profile(m, cell, 4 * math.pi, [1.0, 1.5, 2.0])   # r_c = sqrt(2)
    >>> float(rate[0]), float(rate[2]), float(w[2])                        # 2 - 1 at R1; at rest outside r_c
    (1.0, 0.0, 0.0)
    >>> abs(float(w[0]) - float(steady_flow(m, cell, [4 * math.pi]).rotation_rate[0])) < 1e-15
    True
    """
    _check_material(material)
    _check_cell(cell)
    ctx = as_context(ctx, dps)
    G = ctx.convert(_check_torques([torque], ctx)[0])
    r = ctx.array(np.atleast_1d(np.asarray(radii, dtype=object)))
    R1, R2, _ = cell._nums(ctx)
    for x in r:
        if not R1 <= x <= R2:
            raise InvalidParameter(f"radius {float(x)!r} must be in [R1, R2] = [{float(R1)!r}, {float(R2)!r}]")
    mu, eta = material.params(ctx)
    sY = mu * material.yield_function.U_Y_in(ctx)
    d = 1 if G > 0 else -1
    A = abs(G)
    q2 = cell.q_bounds(ctx)[0]
    s2 = A * q2
    w, rate = ctx.zeros_like(r), ctx.zeros_like(r)
    for i, x in enumerate(r):
        s = A / (2 * ctx.pi * ctx.convert(cell.H) * x * x)
        if s > sY:
            if eta == 0:
                raise InvalidParameter("a stress above the yield stress with eta = 0 flows at an unbounded rate")
            rate[i] = d * (s - sY) / eta
            w[i] = d * _steady_omega(ctx, max(s2, sY), s, sY, eta)
    return w, rate

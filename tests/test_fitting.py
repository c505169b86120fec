"""The recipe, the asymptotic coefficient and the least-squares fit of amplitude sweeps.

Independent routes used here:
* the Heaviside moduli in closed form (G' = mu (x - sin x)/(2 pi), x = 4 asin(sqrt(U_Y/gamma)),
  G'' = 4 mu r (1 - r)/pi + eta omega), themselves checked against a direct quadrature of the
  periodic cycle (test_heaviside_closed_form_against_quadrature);
* scipy.special for the power-law n = 1 coefficient (an incomplete gamma function);
* the library's own moduli (vep_exact.cycle_moduli) for the other yield functions, which the
  fit must invert.
"""

import math

import numpy as np
import pytest

from vep_exact.errors import InvalidParameter
from vep_exact.fitting import (HEAVISIDE_COEFFICIENT, PRINTED_COEFFICIENT, asymptotic_coefficient,
                               compare_yield_functions, fit_sweep, model_moduli, recipe)
from vep_exact.sweepio import Sweep
from vep_exact.families import Heaviside, Linear, PowerLaw, Sin2


def heaviside_closed_form(material, x):
    """Stand-in model (tests only): Heaviside moduli in closed form, mu = 1, eta = 0."""
    yf = material.yield_function
    assert yf.kind == "heaviside"
    UY = yf.U_Y
    x = np.asarray(x, dtype=float)
    r = np.minimum(UY / x, 1.0)
    a = 4 * np.arcsin(np.sqrt(r))
    gp = np.where(x > UY, (a - np.sin(a)) / (2 * np.pi), 1.0)
    gpp = np.where(x > UY, 4 * r * (1 - r) / np.pi, 0.0)
    return gp, gpp




# ----------------------------------------------------------------------------- the stand-in itself
def test_heaviside_closed_form_against_quadrature():
    from scipy.integrate import quad

    mu, eta, UY, om = 2.0, 0.3, 0.1, 1.7
    for g in (0.05, 0.15, 0.3, 1.0, 10.0):
        def U(th):  # periodic Heaviside cycle by hand: elastic from the turning point, clipped at -U_Y
            th = th % (2 * math.pi)
            sgn = 1.0
            if not (math.pi / 2 <= th <= 3 * math.pi / 2):
                th, sgn = (th + math.pi) % (2 * math.pi), -1.0
            eps = g * math.sin(th)
            u = eps if g <= UY else max(UY - (g - eps), -UY)
            return sgn * u

        def sig(th):
            return mu * U(th) + eta * g * om * math.cos(th)

        pts = [math.pi / 2, 3 * math.pi / 2]
        if g > UY:
            a = math.asin(1 - 2 * UY / g)
            pts += [math.pi - a, 2 * math.pi - a]
        Gp = quad(lambda t: sig(t) * math.sin(t), 0, 2 * math.pi, points=pts, limit=200, epsabs=1e-12, epsrel=1e-11)[0] / (math.pi * g)
        Gpp = quad(lambda t: sig(t) * math.cos(t), 0, 2 * math.pi, points=pts, limit=200, epsabs=1e-12, epsrel=1e-11)[0] / (math.pi * g)
        cp, cpp = heaviside_closed_form(type("M", (), {"yield_function": Heaviside(UY)})(), g)
        assert Gp == pytest.approx(mu * float(cp), rel=1e-9, abs=1e-12)
        assert Gpp == pytest.approx(mu * float(cpp) + eta * om, rel=1e-9)


# ----------------------------------------------------------------------------- asymptotic coefficient
def test_heaviside_coefficient_is_16_over_3pi_not_printed_4_over_pi():
    """Errata: eq. eq:Gsecondhigh prints G' ~ mu (4/pi)(U_Y/gamma)^(3/2); the closed form gives 16/(3 pi)."""
    UY = 1.0
    for g, tol in ((1e4, 1e-3), (1e6, 1e-5)):
        gp, _ = heaviside_closed_form(type("M", (), {"yield_function": Heaviside(UY)})(), g)
        ratio = float(gp) / (UY / g) ** 1.5
        assert ratio == pytest.approx(16 / (3 * math.pi), rel=tol)
        assert abs(ratio / PRINTED_COEFFICIENT - 1) > 0.3  # the printed value is 26 % off
    # the general formula, evaluated by quadrature through the yield-function object
    assert asymptotic_coefficient(Heaviside(0.37)) == pytest.approx(HEAVISIDE_COEFFICIENT, rel=1e-10)
    print(f"C(heaviside) = {HEAVISIDE_COEFFICIENT:.6f}, printed 4/pi = {PRINTED_COEFFICIENT:.6f}")


def test_power_n1_coefficient_against_incomplete_gamma():
    # F(x) = -log(1 - x) for h = U/U_Y: J = int_0^1 sqrt(1 - log(1-x)) dx = e Gamma(3/2, 1)
    from scipy.special import gamma, gammaincc

    J = math.e * gamma(1.5) * gammaincc(1.5, 1.0)
    expected = math.sqrt(2) / math.pi * (4 / 3 + 2 * J)
    assert asymptotic_coefficient("power", n=1) == pytest.approx(expected, rel=1e-10)
    assert asymptotic_coefficient(PowerLaw(0.3, 1)) == pytest.approx(expected, rel=1e-10)
    # linear with U_y = 0 is the same yield function as power n = 1
    assert asymptotic_coefficient("linear", U_y_ratio=0.0) == pytest.approx(expected, rel=1e-10)


def test_coefficient_limits():
    # linear with U_y -> U_Y tends to Heaviside; power with n -> inf tends to Heaviside
    assert asymptotic_coefficient("linear", U_y_ratio=0.999) == pytest.approx(HEAVISIDE_COEFFICIENT, rel=2e-3)
    assert asymptotic_coefficient("power", n=2000) == pytest.approx(HEAVISIDE_COEFFICIENT, rel=2e-3)
    with pytest.raises(InvalidParameter, match="U_y_ratio"):
        asymptotic_coefficient("linear", U_y_ratio=1.0)
    with pytest.raises(InvalidParameter, match="must be one of"):
        asymptotic_coefficient("bingham")


@pytest.mark.parametrize("yf", [Heaviside(1.0), Linear(1.0, 0.5), PowerLaw(1.0, 2), PowerLaw(1.0, 3.5), Sin2(1.0)],
                         ids=lambda y: f"{y.kind}")
def test_coefficient_against_library_moduli(yf):
    """C from the quadrature formula vs G' (gamma/U_Y)^(3/2)/mu of the exact cycle at large gamma.

    The approach to the limit is in powers of (U_Y/gamma)^(1/2); a Richardson step on
    gamma = 1e4, 4e4 removes the leading correction."""
    from vep_exact.material import Material
    from vep_exact.cycle_moduli import moduli

    C = asymptotic_coefficient(yf)
    g = np.array([1e4, 4e4])
    gp = np.asarray(moduli(Material(1.0, 0.0, yf), g).storage, dtype=float)
    r = gp * g ** 1.5
    rich = (2 * r[1] - r[0])  # error ~ gamma^(-1/2): halves when gamma quadruples
    print(f"{yf.kind}: C = {C:.6f}, G' g^1.5 at 1e4, 4e4: {r}, extrapolated {rich:.6f}")
    assert rich == pytest.approx(C, rel=2e-3)


# ----------------------------------------------------------------------------- the recipe
GAMMA = np.geomspace(1e-3, 100.0, 50)  # in units of U_Y below


def _sweep(yf_kind, mu, eta, UY, omega=1.0, model=None, gamma=None, **shape):
    g = UY * (GAMMA if gamma is None else gamma)
    gp, gpp = model_moduli(yf_kind, mu, eta, UY, g, omega, model=model, **shape)
    return g, gp, gpp


def test_recipe_heaviside_closed_form():
    mu, eta, UY = 1.7e3, 30.0, 0.045
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form)
    rec = recipe(g, gp, gpp)
    err = {k: rec.params()[k] / v - 1 for k, v in (("mu", mu), ("eta", eta), ("U_Y", UY))}
    print("heaviside recipe relative errors:", err)
    assert max(abs(e) for e in err.values()) < 0.10
    assert rec.crossing == pytest.approx(rec.U_Y * HEAVISIDE_COEFFICIENT ** (2 / 3))
    # reading U_Y directly at the crossing (the paper's wording) would overestimate it by C^(2/3) - 1 = 42 %
    assert rec.crossing / UY - 1 > 0.40
    # with the printed coefficient the same reading would be off by (16/(3pi) / (4/pi))^(2/3) - 1 = 12 %
    UY_printed = rec.crossing / PRINTED_COEFFICIENT ** (2 / 3)
    assert abs(UY_printed / UY - 1) > 0.10
    # the viscosity is G''/omega, not G'' (eq. eq:G-low-amplitude prints G'' = eta)
    g2, gp2, gpp2 = _sweep("heaviside", mu, eta, UY, omega=2 * math.pi, model=heaviside_closed_form)
    rec2 = recipe(g2, gp2, gpp2, omega=2 * math.pi)
    assert rec2.eta == pytest.approx(eta, rel=1e-12)
    assert recipe(Sweep(g2, gp2, gpp2, np.full_like(g2, 2 * math.pi))).eta == pytest.approx(eta, rel=1e-12)


@pytest.mark.parametrize("kind,shape", [("heaviside", {}), ("linear", {"U_y": 0.5}), ("linear", {"U_y": 0.0}),
                                        ("linear", {"U_y": 0.75}), ("power", {"n": 2.0}), ("power", {"n": 1.0}),
                                        ("power", {"n": 0.5}), ("power", {"n": 3.5}), ("sin2", {})], ids=str)
def test_recipe_every_yield_function(kind, shape):
    mu, eta, UY = 100.0, 15.0, 0.2
    sh = {k: (v * UY if k == "U_y" else v) for k, v in shape.items()}
    g, gp, gpp = _sweep(kind, mu, eta, UY, **sh)
    kw = {"U_y_ratio": shape["U_y"]} if kind == "linear" else dict(shape)
    rec = recipe(g, gp, gpp, yield_function=kind, **kw)
    err = {k: rec.params()[k] / v - 1 for k, v in (("mu", mu), ("eta", eta), ("U_Y", UY))}
    print(f"{kind} {shape} recipe relative errors:", {k: f"{v:+.2%}" for k, v in err.items()},
          f"large-amplitude slope {rec.slope:.3f}")
    assert max(abs(e) for e in err.values()) < 0.10
    assert abs(rec.slope + 1.5) < 0.1 and not rec.notes


def test_recipe_flags_a_wrong_power_law():
    g = np.geomspace(1e-3, 10, 40)
    gp = 100.0 / (1 + (g / 0.05) ** 2)  # slope -2 at large amplitude: not this model
    rec = recipe(g, gp, np.full_like(g, 5.0))
    assert rec.slope == pytest.approx(-2.0, abs=0.05) and "slope" in rec.notes[-1]


def test_recipe_eta_from_min_and_bad_inputs():
    mu, eta, UY = 10.0, 1.0, 0.1
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form)
    gpp = gpp.copy()
    gpp[:2] *= 3  # two noisy low-amplitude points (the paper's Fig. 5 case)
    assert recipe(g, gp, gpp, eta_from="min").eta == pytest.approx(eta, rel=1e-12)
    assert recipe(g, gp, gpp, eta_from="low").eta > 1.5 * eta
    with pytest.raises(InvalidParameter, match="eta_from"):
        recipe(g, gp, gpp, eta_from="median")
    with pytest.raises(InvalidParameter, match="large-amplitude regime"):
        recipe(g[:10], gp[:10], gpp[:10])
    with pytest.raises(InvalidParameter, match="at least"):
        recipe(g[:3], gp[:3], gpp[:3])
    with pytest.raises(InvalidParameter, match="must be one of"):
        recipe(g, gp, gpp, yield_function="bingham")


# ----------------------------------------------------------------------------- the fit
def _noisy(g, gp, gpp, level, seed):
    rng = np.random.default_rng(seed)
    return gp * np.exp(level * rng.standard_normal(g.size)), gpp * np.exp(level * rng.standard_normal(g.size))


def _within(fit, truth, nsigma=3.0):
    out = {}
    for k, v in truth.items():
        s = fit.stderr[k]
        assert math.isfinite(s) and s > 0, (k, s)
        out[k] = (fit.params[k] - v) / s
    print(f"{fit.yield_kind}: (fit - truth)/sigma =", {k: f"{v:+.2f}" for k, v in out.items()},
          " rel. sigma =", {k: f"{fit.stderr[k] / fit.params[k]:.2%}" for k in truth})
    assert all(abs(z) < nsigma for z in out.values()), out
    return out


@pytest.mark.parametrize("level,seed", [(0.01, 1), (0.03, 2), (0.05, 3)])
def test_fit_heaviside_closed_form_within_3_sigma(level, seed):
    mu, eta, UY = 1.7e3, 30.0, 0.045
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form)
    gpn, gppn = _noisy(g, gp, gpp, level, seed)
    fit = fit_sweep(g, gpn, gppn, model=heaviside_closed_form)
    assert fit.success
    _within(fit, {"mu": mu, "eta": eta, "U_Y": UY})
    # the residual scale estimates the noise level
    assert np.std(fit.residuals) == pytest.approx(level, rel=0.3)
    assert fit.Gp_fit.shape == g.shape and fit.residuals.shape == (2, g.size)


def test_reported_uncertainties_are_calibrated():
    """Over 40 noise seeds, (fit - truth)/sigma behaves like a standard normal variable."""
    mu, eta, UY = 100.0, 15.0, 0.2
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form, gamma=np.geomspace(1e-2, 30, 30))
    z = []
    for seed in range(40):
        gpn, gppn = _noisy(g, gp, gpp, 0.03, 100 + seed)
        fit = fit_sweep(g, gpn, gppn, model=heaviside_closed_form)
        z.append([(fit.params[k] - v) / fit.stderr[k] for k, v in (("mu", mu), ("eta", eta), ("U_Y", UY))])
    z = np.array(z)
    inside = np.mean(np.abs(z) < 2, axis=0)
    print("fraction within 2 sigma (mu, eta, U_Y):", inside, " std of z:", z.std(axis=0))
    assert np.all(inside >= 0.85)  # 95 % expected; 40 draws
    assert np.all((z.std(axis=0) > 0.6) & (z.std(axis=0) < 1.5))


def test_fit_with_a_frequency_column():
    """Points at several pulsations: G'' = G''_plastic(gamma) + eta omega per point."""
    mu, eta, UY = 100.0, 15.0, 0.2
    g = UY * np.geomspace(1e-2, 30, 40)
    om = np.where(np.arange(40) % 2 == 0, 1.0, 2 * math.pi)
    gp, gpp = model_moduli("heaviside", mu, eta, UY, g, om, model=heaviside_closed_form)
    gpn, gppn = _noisy(g, gp, gpp, 0.02, 31)
    fit = fit_sweep(Sweep(g, gpn, gppn, om), model=heaviside_closed_form)
    _within(fit, {"mu": mu, "eta": eta, "U_Y": UY})
    assert np.array_equal(fit.omega, om)


def test_fit_fixed_parameters_weights_and_relative_residuals():
    mu, eta, UY = 100.0, 15.0, 0.2
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form)
    gpn, gppn = _noisy(g, gp, gpp, 0.02, 7)
    fit = fit_sweep(g, gpn, gppn, model=heaviside_closed_form, fix={"eta": 15.0})
    assert fit.free == ("mu", "U_Y") and fit.params["eta"] == 15.0 and fit.stderr["eta"] == 0.0
    _within(fit, {"mu": mu, "U_Y": UY})
    fit_r = fit_sweep(g, gpn, gppn, model=heaviside_closed_form, residuals="relative",
                      weights=np.ones(g.size))
    _within(fit_r, {"mu": mu, "eta": eta, "U_Y": UY})
    # zero weight on G'' removes its information about eta: eta's uncertainty blows up or is unidentifiable
    w = np.vstack([np.ones(g.size), np.ones(g.size)])
    w[1, :] = 0.0
    fit_w = fit_sweep(g, gpn, gppn, model=heaviside_closed_form, weights=w)
    assert not math.isfinite(fit_w.stderr["eta"]) or fit_w.stderr["eta"] > 100 * fit.stderr["mu"]


def test_fit_of_a_sweep_that_stops_early_needs_U_Y():
    mu, eta, UY = 100.0, 15.0, 0.2
    g = UY * np.geomspace(1e-2, 1.5, 30)  # hardly beyond the yield: no power-law tail for the recipe
    gp, gpp = model_moduli("heaviside", mu, eta, UY, g, 1.0, model=heaviside_closed_form)
    with pytest.raises(InvalidParameter, match="give a starting value"):
        fit_sweep(g, gp, gpp, model=heaviside_closed_form)
    fit = fit_sweep(g, gp, gpp, model=heaviside_closed_form, start={"U_Y": 0.15})
    assert fit.params["U_Y"] == pytest.approx(UY, rel=1e-8) and "recipe not applicable" in fit.start.notes[0]


def test_fit_survives_model_failures_away_from_the_start():
    """A model that cannot be evaluated at a trial point or a Jacobian step (NoConvergence) does not abort
    the fit: the step is rejected or taken the other way."""
    from vep_exact.errors import NoConvergence

    calls = {"n": 0}

    def flaky(material, x):
        calls["n"] += 1
        if calls["n"] in (2, 4, 7):  # never the start (call 1)
            raise NoConvergence("flaky model")
        return heaviside_closed_form(material, x)

    mu, eta, UY = 100.0, 15.0, 0.2
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form)
    fit = fit_sweep(g, gp, gpp, model=flaky, start={"U_Y": 0.3})
    assert calls["n"] > 7
    assert fit.params["U_Y"] == pytest.approx(UY, rel=1e-6) and fit.params["mu"] == pytest.approx(mu, rel=1e-6)

    def broken(material, x):
        raise NoConvergence("always")

    with pytest.raises(NoConvergence, match="always"):
        fit_sweep(g, gp, gpp, model=broken)


def test_fit_bad_inputs():
    g, gp, gpp = _sweep("heaviside", 1.0, 0.1, 0.1, model=heaviside_closed_form)
    m = heaviside_closed_form
    with pytest.raises(InvalidParameter, match="cannot fix 'n'"):
        fit_sweep(g, gp, gpp, model=m, fix={"n": 2})
    with pytest.raises(InvalidParameter, match="not a number"):
        fit_sweep(g, gp, gpp, model=m, fix={"eta": "abc"})
    with pytest.raises(InvalidParameter, match="weights have shape"):
        fit_sweep(g, gp, gpp, model=m, weights=np.ones(3))
    with pytest.raises(InvalidParameter, match="residuals"):
        fit_sweep(g, gp, gpp, model=m, residuals="abs")
    with pytest.raises(InvalidParameter, match="must be one of"):
        fit_sweep(g, gp, gpp, yield_function="bingham")
    with pytest.raises(InvalidParameter, match="both fixed and free"):
        fit_sweep(g, gp, gpp, model=m, fix={"mu": 1}, free=["mu"])


@pytest.mark.parametrize("kind,truth,level,seed", [
    ("heaviside", {}, 0.03, 11),
    ("power", {"n": 2.0}, 0.02, 12),
    ("linear", {"U_y": 0.1}, 0.01, 13),
    ("sin2", {}, 0.05, 14),
], ids=lambda v: str(v) if not isinstance(v, dict) else "")
def test_fit_library_model_within_3_sigma(kind, truth, level, seed):
    mu, eta, UY = 100.0, 15.0, 0.2
    g = UY * np.geomspace(1e-2, 30, 30)
    gp, gpp = model_moduli(kind, mu, eta, UY, g, 1.0, **truth)
    gpn, gppn = _noisy(g, gp, gpp, level, seed)
    fit = fit_sweep(g, gpn, gppn, yield_function=kind, **({"n": 1.5} if kind == "power" else {}))
    assert fit.success
    _within(fit, dict({"mu": mu, "eta": eta, "U_Y": UY}, **truth))


def test_model_comparison_prefers_the_true_yield_function():
    mu, eta, UY = 100.0, 15.0, 0.2
    g = UY * np.geomspace(1e-2, 30, 30)
    gp, gpp = model_moduli("heaviside", mu, eta, UY, g, 1.0)
    gpn, gppn = _noisy(g, gp, gpp, 0.02, 5)
    # power with n fixed to 2 (the paper's smooth choice); with n free the power law nests Heaviside as n -> inf
    table = compare_yield_functions(g, gpn, gppn, kinds=("heaviside", "power", "sin2"), fix={"power": {"n": 2.0}})
    print([(r["kind"], round(r["aic"], 1), round(r["akaike_weight"], 3)) for r in table])
    assert table[0]["kind"] == "heaviside"
    assert table[0]["delta_aic"] == 0.0 and table[1]["delta_aic"] > 10
    assert table[0]["rss"] < min(r["rss"] for r in table[1:])
    free_n = compare_yield_functions(g, gpn, gppn, kinds=("heaviside", "power"))
    pw = [r for r in free_n if r["kind"] == "power"][0]
    print("power with n free on Heaviside data: n =", pw["n"], "delta AIC =", pw["delta_aic"])
    assert pw["n"] > 8  # drifts towards the abrupt limit


def test_plot_writes_a_file(tmp_path):
    import matplotlib  # noqa: F401 (a test dependency: fail, never skip)
    g, gp, gpp = _sweep("heaviside", 1.0, 0.1, 0.1, model=heaviside_closed_form)
    fit = fit_sweep(g, gp, gpp, model=heaviside_closed_form)
    out = tmp_path / "fit.png"
    fit.plot(out)
    assert out.stat().st_size > 1000


# ----------------------------------------------------------------------------- the command line
def _write(tmp_path, g, gp, gpp, unit="abs", name="s.csv"):
    from vep_exact.sweepio import write_sweep

    p = tmp_path / name
    write_sweep(p, Sweep(g, gp, gpp), strain_unit=unit)
    return p


def test_cli_fit_recipe_json_and_errors(tmp_path, capsys):
    import json

    from vep_exact.cli import main

    mu, eta, UY = 100.0, 15.0, 0.2
    g, gp, gpp = _sweep("heaviside", mu, eta, UY, model=heaviside_closed_form)
    p = _write(tmp_path, g, gp, gpp, unit="percent")
    assert main(["fit", str(p), "--recipe-only", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["mu"] == pytest.approx(mu) and doc["U_Y"] == pytest.approx(UY, rel=0.05)
    # percent read as absolute by force: U_Y comes out 100 times larger
    assert main(["fit", str(p), "--recipe-only", "--json", "--strain-unit", "abs"]) == 0
    assert json.loads(capsys.readouterr().out)["U_Y"] == pytest.approx(100 * UY, rel=0.05)
    bad = tmp_path / "bad.csv"
    bad.write_text("strain,G',G''\n0.1,1,1\n0.2,x,1\n")
    for argv in (["fit", str(bad)], ["fit", str(tmp_path / "missing.csv")], ["fit", str(p), "--fix", "mu"],
                 ["fit", str(p), "--fix", "mu=abc"], ["fit", str(p), "--fix", "q=1"], ["fit", str(p), "--omega", "-1"],
                 ["fit", str(p), "--yield", "bingham"], ["fit", str(p), "--columns", "strain=0,Gp=1"]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("vep: error:") and err.count("\n") == 1, err
    assert main(["fit", str(bad)]) == 2
    assert "line 3" in capsys.readouterr().err


def test_cli_fit_library(tmp_path, capsys):
    import json

    from vep_exact.cli import main

    mu, eta, UY = 100.0, 15.0, 0.2
    g = UY * np.geomspace(1e-2, 30, 30)
    gp, gpp = model_moduli("power", mu, eta, UY, g, 1.0, n=2.0)
    gpn, gppn = _noisy(g, gp, gpp, 0.02, 21)
    p = _write(tmp_path, g, gpn, gppn)
    assert main(["fit", str(p), "--yield", "power", "--fix", "n=2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    for k, v in (("mu", mu), ("eta", eta), ("U_Y", UY)):
        assert abs(doc["params"][k] - v) < 3 * doc["stderr"][k], (k, doc)
    assert doc["free"] == ["mu", "eta", "U_Y"] and doc["params"]["n"] == 2.0
    cur = doc["curves"]
    assert len(cur) == g.size and cur[0]["gamma"] == pytest.approx(g[0], rel=1e-15)
    assert abs(math.log(cur[-1]["Gp_fit"] / cur[-1]["Gp"]) - cur[-1]["residual_Gp"]) < 1e-12
    assert main(["fit", str(p), "--yield", "power", "--fix", "n=2"]) == 0
    assert "U_Y" in capsys.readouterr().out
    out = tmp_path / "p.png"
    assert main(["fit", str(p), "--yield", "sin2", "--plot", str(out)]) == 0
    assert out.stat().st_size > 1000


# ----------------------------------------------------------------------------- properties
from hypothesis import given, strategies as st  # noqa: E402


@given(st.floats(1e-2, 1e6), st.floats(1e-3, 1.0), st.floats(1e-4, 0.5), st.floats(0.1, 100.0))
def test_noise_free_fit_recovers_the_parameters(mu, eta_rel, UY, omega):
    """Heaviside closed form, no noise: the fit returns the truth (any scale of mu, U_Y, omega)."""
    eta = eta_rel * mu / omega
    g = UY * np.geomspace(1e-2, 30, 25)
    gp, gpp = model_moduli("heaviside", mu, eta, UY, g, omega, model=heaviside_closed_form)
    fit = fit_sweep(g, gp, gpp, omega=omega, model=heaviside_closed_form)
    for k, v in (("mu", mu), ("eta", eta), ("U_Y", UY)):
        assert fit.params[k] == pytest.approx(v, rel=1e-6), (k, fit.params, fit.start.params())


@given(st.floats(1e-3, 1e3), st.floats(1e-3, 1e3))
def test_recipe_is_scale_equivariant(c, a):
    """Moduli times c -> mu, eta times c; amplitudes times a -> U_Y times a."""
    g, gp, gpp = _sweep("heaviside", 10.0, 1.0, 0.1, model=heaviside_closed_form)
    r0 = recipe(g, gp, gpp)
    r1 = recipe(a * g, c * gp, c * gpp)
    assert r1.mu == pytest.approx(c * r0.mu, rel=1e-12)
    assert r1.eta == pytest.approx(c * r0.eta, rel=1e-12)
    assert r1.U_Y == pytest.approx(a * r0.U_Y, rel=1e-12)

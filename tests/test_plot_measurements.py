"""The overlay plot of data sets of every protocol: what is drawn is the data and the models' values."""

import numpy as np
import pytest

import matplotlib  # noqa: F401  (the plots need it: a missing matplotlib fails here, not skipped)

from vep_exact import Heaviside, Material
from vep_exact.creep import creep
from vep_exact.errors import InvalidParameter
from vep_exact.fitting.plot_measurements import observed, plot_measurements
from vep_exact.measurement import Measurement
from vep_exact.shear import flow_curve, startup

MAT = Material(100.0, 2.0, Heaviside(0.1))


def _creep_set():
    t = np.linspace(0, 0.2, 15)
    cols = {"time": [], "strain": [], "stress": []}
    for s in (12.0, 15.0):
        cols["time"] += list(t)
        cols["strain"] += list(creep(MAT, s, t).strain)
        cols["stress"] += [s] * len(t)
    return Measurement("creep", cols, source="creep.csv")


def _model(m):
    if m.protocol == "creep":
        out = np.empty(len(m))
        for s in np.unique(m["stress"]):
            idx = m["stress"] == s
            out[idx] = creep(MAT, s, m["time"][idx]).strain
        return out
    if m.protocol == "flow":
        return flow_curve(MAT, m["rate"])
    if m.protocol == "startup":
        return startup(MAT, m["rate"][0], m["time"])[1]
    raise AssertionError(m.protocol)


def test_each_panel_draws_the_data_and_the_model_per_test():
    c = _creep_set()
    r = np.geomspace(0.1, 10, 7)
    f = Measurement("flow", {"rate": r, "stress": flow_curve(MAT, r)})
    t = np.linspace(0, 0.01, 9)
    s = Measurement("startup", {"time": t, "stress": startup(MAT, 5.0, t)[1], "rate": np.full(9, 5.0)})
    fig = plot_measurements([c, f, s], [_model], labels=["exact"])
    assert len([a for a in fig.axes if a.get_visible()]) == 3
    lines = fig.axes[0].get_lines()
    # two creep tests: two marker series and two model lines, the data exactly the columns
    assert len(lines) == 4
    data = np.concatenate([ln.get_ydata() for ln in lines if ln.get_linestyle() == "None"])
    np.testing.assert_array_equal(np.sort(data), np.sort(c["strain"]))
    model = np.concatenate([ln.get_ydata() for ln in lines if ln.get_linestyle() == "-"])
    np.testing.assert_allclose(np.sort(model), np.sort(c["strain"]), rtol=0, atol=1e-15)
    assert fig.axes[1].get_xscale() == "log" and fig.axes[1].get_yscale() == "log"


def test_sweep_panel_draws_both_moduli_for_each_candidate():
    from vep_exact.fitting import model_moduli

    g = 0.1 * np.geomspace(0.1, 30, 12)
    gp, gpp = model_moduli("heaviside", 100.0, 2.0, 0.1, g)
    m = Measurement("sweep", {"gamma": g, "Gp": gp, "Gpp": gpp})
    models = [lambda m_: model_moduli("heaviside", 100.0, 2.0, 0.1, m_["gamma"]),
              lambda m_: model_moduli("power", 100.0, 2.0, 0.1, m_["gamma"], n=2)]
    fig = plot_measurements(m, models, labels=["heaviside", "power"])
    labels = [ln.get_label() for ln in fig.axes[0].get_lines()]
    assert labels.count("heaviside") == 1 and labels.count("power") == 1
    assert len(fig.axes[0].get_lines()) == 2 + 2 * 2


def test_observed_columns_and_bad_input():
    x, ys, names = observed(_creep_set())
    assert names == ("strain",) and len(x) == 30
    with pytest.raises(InvalidParameter, match="non-empty list"):
        plot_measurements([])
    with pytest.raises(InvalidParameter, match="2 labels for 1 models"):
        plot_measurements(_creep_set(), [_model], labels=["a", "b"])


def test_writes_the_file(tmp_path):
    out = tmp_path / "fit.png"
    plot_measurements(_creep_set(), [_model], path=str(out))
    assert out.stat().st_size > 1000

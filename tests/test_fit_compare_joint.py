"""Model comparison on a joint fit of several protocols: the family that made the data ranks first."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from fit_data import creep_data, recovery_data, sweep  # noqa: E402
from vep_exact.errors import InvalidParameter  # noqa: E402
from vep_exact.fitting import compare_models  # noqa: E402
from vep_exact.fitting.compare import JointData, fit_joint_candidate, joint_subset  # noqa: E402


def test_the_true_family_ranks_first_by_aic_bic_and_cross_validation():
    data = JointData([creep_data("linear"), sweep("linear"), recovery_data("linear")])
    c = compare_models(data, ["heaviside", "linear"], fit=fit_joint_candidate, subset=joint_subset, folds=3)
    assert [r["name"] for r in c.records] == ["linear", "heaviside"]
    assert c.best("aic") == c.best("bic") == c.best("cv") == "linear"
    best = c.records[0]
    assert best["U_y"] == pytest.approx(0.03, rel=1e-8) and best["mu"] == pytest.approx(100.0, rel=1e-8)
    # the held-out score of the loser, recomputed here from its own folds' fits
    assert c.records[1]["cv_rss"] > 1e6 * c.records[0]["cv_rss"]


def test_rows_of_the_folds_and_recovery_sets_kept_whole():
    cr, rec = creep_data("heaviside"), recovery_data("heaviside")
    data = JointData([cr, rec])
    assert len(data) == len(cr)          # recovery rows are not fold points
    sub = joint_subset(data, [0, 5, 7])
    got = {m.protocol: m for m in sub.measurements}
    np.testing.assert_array_equal(got["creep"]["time"], cr["time"][[0, 5, 7]])
    assert len(got["recovery"]) == len(rec)


def test_a_formula_candidate_is_refused_on_joint_data():
    with pytest.raises(InvalidParameter, match="user formula"):
        fit_joint_candidate("Min(1, U**2)", JointData([creep_data("heaviside")]))

"""deasim's trajectories against an independent reference: SciPy's DOP853 (rtol 1e-12)
of the model as docs/model.md states it (reference_model.py, written from the
documentation, not from the Rust sources)."""

import numpy as np
import pytest

import deasim
from reference_model import reference

TIGHT = dict(rtol=1e-12, atol=1e-14)

CASES = {
    "dead load (the paper's baseline)": dict(),
    "released, λp = 1.2": dict(preload="released", prestretch=1.2),
    "damped, ζ = 0.05": dict(damping_ratio=0.05),
    "released and damped, PDMS-SC2, square": dict(
        preload="released", prestretch=1.4, damping_ratio=0.02, material="PDMS-SC2", waveform="square"
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_trajectory_matches_scipy_dop853(name):
    settings = CASES[name]
    r = deasim.simulate(duration=0.5, output_step=1e-4, **TIGHT, **settings)
    assert r.status == "ok"
    t, lam, dlam = reference(duration=0.5, t_eval=r.t, **settings)
    np.testing.assert_array_equal(t, r.t)
    assert np.max(np.abs(r.lam - lam)) < 1e-6
    scale = np.max(np.abs(dlam))
    assert np.max(np.abs(r.dlam_dt - dlam)) < 1e-6 * max(scale, 1.0)


def test_unit_strings_and_si_numbers_are_the_same_case():
    a = deasim.simulate(length="40mm", thickness="1mm", voltage="10kV", frequency="10Hz", duration="0.1s")
    b = deasim.simulate(length=0.04, thickness=1e-3, voltage=1e4, frequency=10, duration=0.1)
    np.testing.assert_array_equal(a.lam, b.lam)
    assert a.indicators == b.indicators

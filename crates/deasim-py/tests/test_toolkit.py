"""The CLI's analyses beyond one run, from Python: the same engine, the same files."""

import csv
import io
import math

import numpy as np
import pytest

import deasim


def test_envelope_writes_the_cli_files_and_gives_their_columns(cli, tmp_path):
    kw = dict(material="PDMS-SC2", preload="released", prestretch_range=(1.2, 3), points=7,
              voltage_range=(0, "20kV"), breakdown_field="60MV/m", rupture_stretch=4)
    env = deasim.envelope(**kw, out=tmp_path / "py")
    cli("envelope", "--material", "PDMS-SC2", "--preload", "released", "--prestretch-range", "1.2..3",
        "--points", "7", "--voltage-range", "0..20kV", "--breakdown-field", "60MV/m",
        "--rupture-stretch", "4", "--out", tmp_path / "cli")
    for name in ("envelope.csv", "envelope.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    rows = list(csv.DictReader(io.StringIO((tmp_path / "cli" / "envelope.csv").read_text())))
    assert list(env.columns()) == list(rows[0])
    for name, values in env.columns().items():
        assert values.dtype == np.float64 and not values.flags.writeable
        want = [float(r[name]) if r[name] else math.nan for r in rows]
        assert np.array_equal(values, want, equal_nan=True), name
    # Without out= nothing is written and the record is the same but for nothing.
    again = deasim.envelope(**kw)
    assert again.record == env.record
    assert again.to_pandas().dtypes.eq(np.float64).all()


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(points=1), "points = 1 is out of range"),
        (dict(points=2.5), "points: cannot use 2.5"),
        (dict(prestretch_range=(2, 1)), "TO must be larger than FROM"),
        (dict(prestretch_range="1..4"), r"expected \(from, to\)"),
        (dict(voltage_range=(-1, "10kV")), "starts at 0 V or above"),
        (dict(voltage_range=(0, "10mm")), "'mm' is a length"),
        (dict(breakdown_field="1kV"), "breakdown_field"),
    ],
)
def test_envelope_refuses_bad_input_by_name(kw, match):
    with pytest.raises(deasim.DeasimError, match=match):
        deasim.envelope(**kw)


def test_every_array_handed_out_is_read_only():
    results = [
        deasim.regime(duration=0.3),
        deasim.statics(curve=True, curve_points=20),
        deasim.frequency_response(start="140Hz", stop="160Hz", points=3, periods=5),
    ]
    seen = 0

    def walk(d):
        nonlocal seen
        for v in d.values():
            if isinstance(v, np.ndarray):
                assert not v.flags.writeable
                seen += 1
            elif isinstance(v, dict):
                walk(v)

    for r in results:
        walk(r)
    assert seen >= 3 + 4 + 5


def test_critical_amplitude_writes_the_cli_file(cli, examples, tmp_path):
    nh = examples / "nh.toml"
    kw = dict(material=nh, prestretch=1, voltage="20kV", duration=0.3, scan_points=6)
    got = deasim.critical_amplitude(**kw, out=tmp_path / "py")
    cli("simulate", "--material", nh, "--prestretch", "1", "--voltage", "20kV", "--duration", "0.3",
        "--critical-amplitude", "--scan-points", "6", "--out", tmp_path / "cli")
    a = (tmp_path / "py" / "critical_amplitude.json").read_bytes()
    assert a == (tmp_path / "cli" / "critical_amplitude.json").read_bytes()
    assert got["critical_amplitude_v"] is not None
    assert got["survives_v"] < got["critical_amplitude_v"] <= got["pulls_in_v"]
    # A 10 Hz sine is slow against the ring: between the step's (energy method) and the
    # static pull-in voltages, two independent computations.
    assert got["dynamic_pull_in_voltage_v"] < got["critical_amplitude_v"] < got["static_pull_in_voltage_v"]
    assert got == deasim.critical_amplitude(**kw)
    with pytest.raises(deasim.DeasimError, match="scan"):
        deasim.critical_amplitude(scan_points=0)


PROBLEM = {
    "name": "small",
    "baseline": {"duration": "0.3s"},
    "optimize": {
        "objectives": ["max steady_amplitude", "min overshoot_percent"],
        "constraints": ["lambda_min >= 0.25"],
        "population": 8,
        "generations": 3,
        "seed": 3,
    },
    "vary": {"prestretch": {"min": 1.2, "max": 2.0}, "voltage": {"min": "1kV", "max": "8kV"}},
}


def test_optimize_writes_the_cli_folder_and_gives_its_front(cli, tmp_path):
    pd = pytest.importorskip("pandas")
    import json

    seen = []
    got = deasim.optimize(PROBLEM, out=tmp_path / "py", threads=2, progress=lambda d, t: seen.append((d, t)))
    (tmp_path / "small.toml").write_text(
        'name = "small"\n[baseline]\nduration = "0.3s"\n[optimize]\n'
        'objectives = ["max steady_amplitude", "min overshoot_percent"]\n'
        'constraints = ["lambda_min >= 0.25"]\npopulation = 8\ngenerations = 3\nseed = 3\n'
        '[vary]\nprestretch = { min = 1.2, max = 2.0 }\nvoltage = { min = "1kV", max = "8kV" }\n'
    )
    cli("optimize", tmp_path / "small.toml", "--out", tmp_path / "cli", "--quiet", "--threads", "1")
    for name in ("evaluations.csv", "pareto.csv", "cases.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert got.problem == json.loads((tmp_path / "cli" / "optimize.json").read_text())
    assert len(got.evaluations) == 24 and 1 <= len(got.pareto) <= 24
    assert got.pareto["steady_amplitude"].dtype.kind == "f"
    assert seen and seen[-1] == (24, 24)
    # Without out= the same front, and no folder left behind.
    again = deasim.optimize(PROBLEM)
    assert again.folder is None and again.pareto_csv == got.pareto_csv
    with pytest.raises(deasim.DeasimError, match="the problem varies voltage"):
        deasim.optimize(PROBLEM, voltage="5kV")
    with pytest.raises(deasim.DeasimError, match="problem: cannot use"):
        deasim.optimize(42)


def test_bifurcation_and_regime_map_write_the_cli_files(cli, tmp_path):
    pd = pytest.importorskip("pandas")
    got = deasim.bifurcation("voltage", "2kV", "8kV", 4, periods=8, duration=0.5, damping_ratio=0.05,
                             out=tmp_path / "py-b")
    cli("bifurcation", "--vary", "voltage", "--from", "2kV", "--to", "8kV", "--points", "4", "--periods", "8",
        "--duration", "0.5", "--damping-ratio", "0.05", "--out", tmp_path / "cli-b")
    for name in ("bifurcation.csv", "bifurcation_points.csv", "bifurcation.json"):
        assert (tmp_path / "py-b" / name).read_bytes() == (tmp_path / "cli-b" / name).read_bytes(), name
    assert got.files["bifurcation_points.csv"] == (tmp_path / "cli-b" / "bifurcation_points.csv").read_bytes()
    assert len(got.to_pandas()) == 4 and sum(c["points"] for c in got.record["regimes"]) == 4

    grid = deasim.regime_map("voltage", ("2kV", "8kV"), 2, "frequency", (5, 20), 2, duration=0.5,
                             out=tmp_path / "py-m")
    cli("regime-map", "--x", "voltage", "--x-from", "2kV", "--x-to", "8kV", "--x-points", "2",
        "--y", "frequency", "--y-from", "5", "--y-to", "20", "--y-points", "2", "--duration", "0.5",
        "--out", tmp_path / "cli-m")
    for name in ("regime_map.csv", "regime_map.json"):
        assert (tmp_path / "py-m" / name).read_bytes() == (tmp_path / "cli-m" / name).read_bytes(), name
    assert len(grid.to_pandas()) == 4
    with pytest.raises(deasim.DeasimError, match="sweeps it"):
        deasim.bifurcation("voltage", "2kV", "8kV", 4, voltage="5kV")
    with pytest.raises(deasim.DeasimError, match="no period"):
        deasim.bifurcation("voltage", "2kV", "8kV", 4, waveform="dc")


def test_a_swept_key_refuses_its_whole_film_twin():
    with pytest.raises(deasim.DeasimError, match="the problem varies voltage"):
        deasim.optimize(PROBLEM, film_voltage="5kV")
    with pytest.raises(deasim.DeasimError, match="remove film_voltage"):
        deasim.bifurcation("voltage", "2kV", "8kV", 2, film_voltage="1kV")
    with pytest.raises(deasim.DeasimError, match="remove film_voltage"):
        deasim.regime_map("voltage", ("2kV", "8kV"), 2, "frequency", (5, 20), 2, film_voltage="1kV")


def test_frames_are_typed_whatever_the_data():
    # The frames of optimize, acceptability and the regime sweeps are typed as a
    # study's: ids and ranks int64, every other number float64 even when the values
    # happen to be whole (a 0/1 probability, a voltage in whole volts), text
    # categorical, free text str.
    pd = pytest.importorskip("pandas")
    st = deasim.run_study({"name": "v", "baseline": {"duration": "0.05s"}, "vary": {"mode": "oat", "voltage": ["4kV", "8kV"]}})
    acc = st.acceptability(200)
    assert acc.table["p_first"].dtype == np.float64 and acc.table["case_id"].dtype == np.int64
    assert isinstance(acc.table["value"].dtype, pd.CategoricalDtype)
    ranks = acc.ranks
    assert ranks["rank"].dtype == np.int64 and ranks["acceptability"].dtype == np.float64
    sweep = deasim.bifurcation("voltage", "1kV", "2kV", 2, periods=8, duration=0.3)
    points = sweep.to_pandas()
    assert points["voltage_v"].dtype == np.float64
    assert isinstance(points["regime"].dtype, pd.CategoricalDtype)
    assert points["note"].dtype == object and all(isinstance(v, str) for v in points["note"])
    opt = deasim.optimize(PROBLEM, threads=2)
    ev = opt.evaluations
    assert ev["violation"].dtype == np.float64 and ev["feasible"].dtype == bool
    assert ev["generation"].dtype == np.int64 and isinstance(ev["status"].dtype, pd.CategoricalDtype)

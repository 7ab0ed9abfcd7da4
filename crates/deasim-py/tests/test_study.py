"""run_study: the CLI's study engine, in memory or into the CLI's result folder."""

import csv
import io
import json
import math

import numpy as np
import pytest

import deasim

SMALL = {
    "name": "small",
    "baseline": {"duration": "0.2s"},
    "vary": {"mode": "oat", "voltage": ["2kV", "6kV", "10kV"], "frequency": ["5Hz", "20Hz"]},
}
SMALL_TOML = """name = "small"
[baseline]
duration = "0.2s"
[vary]
mode = "oat"
voltage = ["2kV", "6kV", "10kV"]
frequency = ["5Hz", "20Hz"]
"""


def journal_set(folder):
    return sorted((folder / "journal.jsonl").read_text().splitlines())


def test_in_memory_equals_the_cli_cases_csv(cli, tmp_path):
    st = deasim.run_study("paper", duration="0.2s")
    cli("study", "paper", "--duration", "0.2s", "--quiet", "--out", tmp_path / "cli")
    assert st.cases_csv() == (tmp_path / "cli" / "cases.csv").read_bytes()
    assert len(st) == len(st.cases) == 151
    assert st.name == "paper (dead-load) with duration=0.2s"


def test_out_writes_the_cli_folder(cli, tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL_TOML)
    st = deasim.run_study(path, out=tmp_path / "py", threads=2)
    cli("study", path, "--quiet", "--out", tmp_path / "cli")
    for name in ("study.json", "cases.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    # A complete journal is rewritten in case order: the same bytes.
    assert journal_set(tmp_path / "py") == journal_set(tmp_path / "cli")
    assert (tmp_path / "py" / "journal.jsonl").read_bytes() == (tmp_path / "cli" / "journal.jsonl").read_bytes()
    assert st.folder == str(tmp_path / "py")
    assert (tmp_path / "py" / "manifest.json").is_file()
    # The CLI reads the Python folder as its own.
    cli("rank", tmp_path / "py" / "cases.csv", "--out", tmp_path / "rank")


def test_a_dict_is_the_study_file_it_stands_for(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL_TOML)
    assert deasim.run_study(SMALL).cases_csv() == deasim.run_study(path).cases_csv()


def test_settings_on_top_of_the_baseline_and_a_varied_key_refused():
    st = deasim.run_study(SMALL, material="PDMS-SC2")
    assert {c["material"] for c in st.cases} == {"PDMS-SC2"}
    assert st.name == "small with material=PDMS-SC2"
    with pytest.raises(deasim.DeasimError, match="varies voltage"):
        deasim.run_study(SMALL, voltage="5kV")


def test_rank_equals_the_cli_ranking(cli, tmp_path):
    st = deasim.run_study(SMALL, out=tmp_path / "py")
    rows = st.rank(weights={"As": 2}, directions={"Mp": "max"})
    cli("rank", tmp_path / "py" / "cases.csv", "--weights", "As=2", "--directions", "Mp=max", "--out", tmp_path / "r")
    with open(tmp_path / "r" / "ranking.csv", newline="") as f:
        expected = list(csv.DictReader(f))
    assert len(rows) == len(expected)
    for got, want in zip(rows, expected):
        assert list(got) == list(want)
        for k, v in want.items():
            assert str(got[k]) == v if isinstance(got[k], str) else got[k] == (int(v) if k in ("rank", "case_id") else float(v))
    full = st.ranking(weights={"As": 2}, directions={"Mp": "max"}, out=tmp_path / "py-rank")
    assert full["ranking"] == rows
    for name in ("ranking.csv", "radar.csv", "comprehensive.csv", "parameter_influence.csv"):
        assert (tmp_path / "py-rank" / name).read_bytes() == (tmp_path / "r" / name).read_bytes(), name
    with pytest.raises(deasim.DeasimError, match="weight"):
        st.rank(weights={"As": -1})


def test_to_pandas_has_the_cases_csv_columns():
    pd = pytest.importorskip("pandas")
    st = deasim.run_study(SMALL)
    df = st.to_pandas()
    header = st.cases_csv().decode().splitlines()[0].split(",")
    assert list(df.columns) == header
    assert len(df) == 5
    back = pd.read_csv(io.BytesIO(st.cases_csv()))
    assert (back["steady_amplitude"] == df["steady_amplitude"]).all()


@pytest.mark.parametrize(
    "study",
    [
        SMALL,
        # Every case fails (an RK4 step far beyond the ring's): result columns all empty.
        {
            "baseline": {"duration": "0.2s", "solver": "rk4", "dt": "5ms", "output_step": "5ms"},
            "vary": {"mode": "oat", "prestretch": [1.2, 1.4]},
        },
    ],
)
def test_to_pandas_is_typed_by_the_file_format_whatever_the_data(study):
    pd = pytest.importorskip("pandas")
    st = deasim.run_study(study)
    if "solver" in study["baseline"]:
        assert {c["status"] for c in st.cases} == {"unstable"}
    df = st.to_pandas()
    names, text = deasim._core.case_columns()
    back = pd.read_csv(io.BytesIO(st.cases_csv()), keep_default_na=False, dtype=str)
    for name in names:
        col = df[name]
        if name == "case_id":
            assert col.dtype == np.int64
        elif name == "reason":
            assert col.dtype == object and list(col) == list(back[name])
        elif name in text:
            assert isinstance(col.dtype, pd.CategoricalDtype), name
            assert list(col.astype(str)) == list(back[name]), name
        else:
            assert col.dtype == np.float64, name
            want = [float(v) if v else math.nan for v in back[name]]
            assert np.array_equal(col.to_numpy(), want, equal_nan=True), name
    assert {"status", "material", "regime", "value"} <= set(text)
    assert not {"steady_amplitude", "stroke_m", "voltage_v"} & set(text)


def test_an_empty_study_frame_has_the_columns():
    pytest.importorskip("pandas")
    st = deasim.run_study(SMALL)
    empty = deasim.Study.__new__(deasim.Study)
    empty._core, empty._cases = st._core, []
    df = empty.to_pandas()
    assert list(df.columns) == deasim._core.case_columns()[0] and len(df) == 0
    assert df["steady_amplitude"].dtype == np.float64


def test_interrupted_then_resumed_is_the_uninterrupted_run(tmp_path):
    whole = deasim.run_study("paper", duration="0.1s")

    def stop_after_some(done, total):
        if done >= 20:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        deasim.run_study("paper", duration="0.1s", out=tmp_path / "r", threads=2, progress=stop_after_some)
    saved = len((tmp_path / "r" / "journal.jsonl").read_text().splitlines())
    assert 20 <= saved < 151
    assert not (tmp_path / "r" / "manifest.json").exists()
    with pytest.raises(deasim.DeasimError, match="resume"):
        deasim.run_study("paper", duration="0.1s", out=tmp_path / "r")
    seen = []
    st = deasim.run_study("paper", duration="0.1s", out=tmp_path / "r", resume=True, progress=lambda d, t: seen.append(d))
    assert st.cases_csv() == whole.cases_csv() == (tmp_path / "r" / "cases.csv").read_bytes()
    assert seen and seen[0] >= saved and seen[-1] == 151


def test_resume_of_another_study_is_refused(tmp_path):
    deasim.run_study(SMALL, out=tmp_path / "r")
    with pytest.raises(deasim.DeasimError, match="study.json differs"):
        deasim.run_study(SMALL, out=tmp_path / "r", resume=True, material="PDMS-SC2")


def test_read_study_reads_a_folder(tmp_path):
    st = deasim.run_study(SMALL, out=tmp_path / "r")
    again = deasim.read_study(tmp_path / "r")
    assert again.cases == st.cases and again.name == "small"


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: deasim.run_study("no-such-file.toml"), "no-such-file.toml"),
        (lambda: deasim.run_study({"name": "x", "vary": {"mode": "oat", "voltag": ["1kV"]}}), "voltag"),
        (lambda: deasim.run_study(SMALL, resume=True), "needs out="),
        (lambda: deasim.run_study(SMALL, threads=10_000), "threads"),
        (lambda: deasim.run_study(SMALL, max_cases=2), "at most 2 cases"),
        (lambda: deasim.run_study(42), "expected \"paper\""),
    ],
)
def test_bad_studies_raise_deasim_error(call, match):
    with pytest.raises(deasim.DeasimError, match=match):
        call()


def test_the_example_study_file_runs(examples):
    st = deasim.run_study(examples / "voltage_frequency.toml", duration="0.1s")
    assert len(st) > 0 and all(c["status"] == "ok" for c in st.cases)


def test_python_users_read_python_advice(tmp_path):
    deasim.run_study(SMALL, out=tmp_path / "r")
    with pytest.raises(deasim.DeasimError) as e:
        deasim.run_study(SMALL, out=tmp_path / "r")
    assert "resume=True" in str(e.value) and "force=True" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(deasim.DeasimError, match=r"max_cases= raises the limit"):
        deasim.run_study("paper", max_cases=1)
    with pytest.raises(deasim.DeasimError, match="a keyword may set only keys the study does not vary"):
        deasim.run_study(SMALL, voltage="3kV")


def test_dict_errors_name_the_dict_and_the_key_not_a_line():
    with pytest.raises(deasim.DeasimError) as e:
        deasim.run_study({"baseline": {"durration": "1s"}, "vary": {"mode": "oat", "voltage": ["1kV"]}})
    assert str(e.value).startswith("study dict: baseline: unknown key 'durration' (did you mean 'duration'?)")
    with pytest.raises(deasim.DeasimError) as e:
        deasim.run_study({"vary": {"mode": "oat", "film_voltag": ["1kV"]}})
    assert str(e.value).startswith("study dict: vary: unknown key 'film_voltag' (did you mean 'film_voltage'?)"), e.value
    assert "line" not in str(e.value)
    with pytest.raises(deasim.DeasimError, match=r"^material dict: "):
        deasim.simulate(material={"model": "ogden", "density": "960", "relative_permittivity": 4.7, "mu": [1e4], "alpha": [2]})


def test_a_dict_study_without_a_name_is_study_and_numpy_arrays_are_lists():
    np = pytest.importorskip("numpy")
    st = deasim.run_study({"vary": {"mode": "oat", "voltage": np.linspace(1e3, 5e3, 3)}}, duration=0.05)
    plain = deasim.run_study({"vary": {"mode": "oat", "voltage": [1000.0, 3000.0, 5000.0]}}, duration=0.05)
    assert st.name == "study with duration=0.05"
    assert st.cases_csv() == plain.cases_csv()


@pytest.mark.parametrize("threads", [-1, "2", 1.5, True])
def test_bad_thread_counts_are_deasim_errors(threads):
    with pytest.raises(deasim.DeasimError, match="threads"):
        deasim.run_study(SMALL, threads=threads)
    with pytest.raises(deasim.DeasimError, match="threads"):
        deasim.simulate_many([{"duration": 0.01}], threads=threads)


SOBOL = {
    "name": "sobol",
    "baseline": {"duration": "0.05s"},
    "vary": {
        "mode": "sobol",
        "samples": 8,
        "seed": 2,
        "voltage": {"min": "1kV", "max": "8kV"},
        "prestretch": {"min": 1.2, "max": 2.0},
        "material": ["VHB4910", "PDMS-SC2"],
    },
}
SOBOL_TOML = """name = "sobol"
[baseline]
duration = "0.05s"
[vary]
mode = "sobol"
samples = 8
seed = 2
voltage = { min = "1kV", max = "8kV" }
prestretch = { min = 1.2, max = 2.0 }
material = ["VHB4910", "PDMS-SC2"]
"""


def test_sensitivity_is_the_cli_sensitivity_csv(cli, tmp_path):
    import math
    import pickle

    path = tmp_path / "sobol.toml"
    path.write_text(SOBOL_TOML)
    cli("study", path, "--quiet", "--out", tmp_path / "cli")
    expected = (tmp_path / "cli" / "sensitivity.csv").read_text()
    want = list(csv.DictReader(io.StringIO(expected)))
    # In memory, from a dict; into a folder; read back; unpickled: the same rows.
    mem = deasim.run_study(SOBOL)
    folder = deasim.run_study(SOBOL, out=tmp_path / "py")
    assert (tmp_path / "py" / "sensitivity.csv").read_text() == expected
    for st in (mem, folder, deasim.read_study(tmp_path / "cli"), pickle.loads(pickle.dumps(mem))):
        rows = st.sensitivity()
        assert len(rows) == len(want) == 8 * 3
        for got, w in zip(rows, want):
            assert got["indicator"] == w["indicator"] and got["parameter"] == w["parameter"]
            for k in ("S1", "ST", "S1_conf", "ST_conf"):
                if w[k] == "":
                    assert math.isnan(got[k])
                else:
                    assert got[k] == float(w[k])
            assert got["samples"] == 8
    # Another kind of study has none.
    assert deasim.run_study(SMALL).sensitivity() is None


def test_acceptability_writes_the_cli_files(cli, tmp_path):
    pytest.importorskip("pandas")
    st = deasim.run_study(SMALL, out=tmp_path / "s")
    got = st.acceptability(2000, seed=7, weight_bounds={"As": (0.1, None)}, indicator_noise=0.02,
                           out=tmp_path / "py")
    cli("rank", tmp_path / "s" / "cases.csv", "--weight-samples", "2000", "--seed", "7",
        "--weight-bounds", "As=0.1..", "--indicator-noise", "0.02", "--out", tmp_path / "cli")
    for name in ("acceptability.csv", "rank_acceptability.csv", "acceptability.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
        assert got.files[name] == (tmp_path / "cli" / name).read_bytes(), name
    table = got.table
    # One row per case in the global ranking and one within its parameter's group; in
    # each ranking the probabilities of ranking first sum to 1.
    assert len(table) == 2 * len(st.cases)
    rankings = [table[table.scope == "global"]] + [g for _, g in table[table.scope == "parameter"].groupby("group")]
    for g in rankings:
        assert abs(g["p_first"].sum() - 1) < 1e-9
    assert got.info["samples"] == 2000
    with pytest.raises(deasim.DeasimError, match="weight_samples"):
        st.acceptability(0)

"""simulate, simulate_many and the static quantities: the CLI's numbers, in numpy."""

import csv
import io
import json
import math
import os
import threading
import time

import numpy as np
import pytest

import deasim


def test_arrays_are_float64_read_only_and_aligned():
    r = deasim.simulate(duration=0.05, output_step=1e-4)
    for a in (r.t, r.lam, r.dlam_dt, r.voltage, *r.spectrum):
        assert a.dtype == np.float64 and not a.flags.writeable
    assert len(r.t) == len(r.lam) == len(r.dlam_dt) == len(r.voltage) == 501
    assert r.lam1 is None and r.lam2 is None
    assert r.t[0] == 0.0 and math.isclose(r.t[-1], 0.05)
    assert r.lam[0] == 1 / 1.6**2
    f, amp = r.spectrum
    assert len(f) == len(amp) and f[0] == 0.0
    with pytest.raises(ValueError):
        r.lam[0] = 1.0


def test_indicators_equal_the_cli_json(cli_json, tmp_path):
    args = dict(prestretch=1.2, preload="released", duration=0.3, output_step=2e-4)
    r = deasim.simulate(**args)
    flags = [x for k, v in args.items() for x in (f"--{k.replace('_', '-')}", v)]
    expected = cli_json("simulate", *flags, "--out", tmp_path)
    # The version and the case are part of the record; everything is equal, bit for bit.
    assert r.indicators == expected


def test_save_writes_the_cli_files_byte_for_byte(cli, tmp_path):
    r = deasim.simulate(voltage="5kV", duration=0.2)
    r.save(tmp_path / "py")
    cli("simulate", "--voltage", "5kV", "--duration", "0.2", "--out", tmp_path / "cli")
    for name in ("trajectory.csv", "spectrum.csv", "indicators.json", "manifest.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    with pytest.raises(deasim.DeasimError, match="force"):
        r.save(tmp_path / "py")
    r.save(tmp_path / "py", force=True)


SOFT = {"model": "ogden", "density": 1000, "relative_permittivity": 4.7, "mu": [2.0e4], "alpha": [2.0]}


def test_status_of_a_failed_run():
    # A soft single-term film (no strain stiffening) under a high DC voltage pulls in.
    r = deasim.simulate(material=SOFT, prestretch=1, waveform="dc", voltage="30kV", duration=0.2)
    assert r.status == "collapsed"
    assert r.reason and "after t =" in r.reason and "pull-in" in r.reason
    assert r.indicators["status"] == r.status
    assert r.t[-1] < 0.2


def test_biaxial_runs_have_in_plane_stretches():
    r = deasim.simulate(prestretch=1.6, prestretch_y=1.2, duration=0.02)
    assert r.lam1 is not None and r.lam2 is not None and len(r.lam1) == len(r.t)
    assert r.lam1[0] == pytest.approx(1.6) and r.lam2[0] == pytest.approx(1.2)


def test_a_run_through_a_resistance_has_the_electrode_voltage(tmp_path):
    r = deasim.simulate(waveform="dc", voltage="100V", source_resistance="1MOhm", duration=0.01, output_step=1e-5)
    tau = r.indicators["circuit"]["time_constant_s"]
    assert tau == pytest.approx(8.7231e-4, rel=1e-4)
    # A small step charges the film as an RC circuit.
    np.testing.assert_allclose(r.electrode_voltage, 100 * (1 - np.exp(-r.t / tau)), atol=1e-3)
    assert r.current[0] == pytest.approx(2 * 100 / 1e6)
    assert not r.electrode_voltage.flags.writeable
    ideal = deasim.simulate(duration=0.01)
    assert ideal.electrode_voltage is None and "circuit" not in ideal.indicators


def test_material_as_name_file_or_dict_is_the_same_film(tmp_path):
    spec = deasim.material("VHB4910")
    toml = """name = "my-vhb"
model = "ogden"
density = 960.0
relative_permittivity = 4.7
vacuum_permittivity = 8.85e-12
mu = [3.0e4, -1.5e4]
alpha = [5.3, -3.8]
"""
    path = tmp_path / "my-vhb.toml"
    path.write_text(toml)
    as_dict = {
        "name": "my-vhb",
        "model": "ogden",
        "density": 960.0,
        "relative_permittivity": 4.7,
        "vacuum_permittivity": 8.85e-12,
        "mu": [3.0e4, -1.5e4],
        "alpha": [5.3, -3.8],
    }
    runs = [deasim.simulate(material=m, duration=0.05) for m in ("VHB4910", path, as_dict)]
    for r in runs[1:]:
        np.testing.assert_array_equal(r.lam, runs[0].lam)
    assert runs[1].case["material"]["name"] == "my-vhb" == runs[2].case["material"]["name"]
    assert spec["name"] == "VHB4910"


def test_simulate_many_is_bitwise_simulate_one_by_one():
    cases = [dict(voltage=v, frequency=f, duration=0.1) for v in ("2kV", "6kV", "10kV") for f in (5, 20)]
    one_by_one = [deasim.simulate(**c) for c in cases]
    for threads in (1, 2, None):
        many = deasim.simulate_many(cases, threads=threads)
        assert len(many) == len(cases)
        for a, b in zip(many, one_by_one):
            np.testing.assert_array_equal(a.lam, b.lam)
            np.testing.assert_array_equal(a.dlam_dt, b.dlam_dt)
            assert a.indicators == b.indicators


def test_simulate_many_names_the_bad_case():
    with pytest.raises(deasim.DeasimError, match=r"^case 1: voltage"):
        deasim.simulate_many([dict(voltage="1kV"), dict(voltage="1kX")])


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_take_about_the_time_of_one():
    """simulate releases the GIL: two Python threads on two cores take about the time of
    one (a generous 1.4x bound; the best of five tries, each made only when two Rust
    threads do run in parallel: the machine may be busy)."""
    case = dict(duration=20.0, rtol=1e-12, atol=1e-14, output_step=1e-3)  # about 0.13 s

    def one():
        t = time.perf_counter()
        deasim.simulate(**case)
        return time.perf_counter() - t

    def two():
        threads = [threading.Thread(target=deasim.simulate, kwargs=case) for _ in range(2)]
        t = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        return time.perf_counter() - t

    def rust_two():
        t = time.perf_counter()
        deasim.simulate_many([case, case], threads=2)
        return time.perf_counter() - t

    ratios = []
    for _ in range(5):
        single = min(one(), one())
        # What two cores give right now, without Python in the way: Rust's own two
        # threads. A busy machine (another build) has no second core to give.
        rust = min(rust_two(), rust_two())
        if rust / single > 1.4:
            continue
        # Two Python threads: within 1.4x one run, or within 10 % of Rust's own two
        # threads measured just before (the load of a shared machine moves both).
        ratios.append(min(two() / single, 1.4 * two() / (1.1 * rust)))
        if ratios[-1] <= 1.4:
            break
    if not ratios:
        pytest.skip("no free second core: two Rust threads take more than 1.4x one run")
    assert min(ratios) <= 1.4, f"two threads took {ratios} x the time of one"


def test_python_runs_while_simulate_computes():
    """The GIL is released during simulate: a pure-Python loop on the main thread keeps
    running while another thread simulates (with the GIL held it would stop dead for the
    whole run). Independent of the machine's load: both rates are measured together."""
    case = dict(duration=20.0, rtol=1e-12, atol=1e-14, output_step=1e-3)
    t = time.perf_counter()
    alone = 0
    while time.perf_counter() - t < 0.1:
        alone += 1
    rate = alone / 0.1
    finished = threading.Event()
    worker = threading.Thread(target=lambda: (deasim.simulate(**case), finished.set()))
    ticks = 0
    worker.start()
    t = time.perf_counter()
    while not finished.is_set():
        ticks += 1
    elapsed = time.perf_counter() - t
    worker.join()
    assert elapsed > 0.02
    assert ticks > 0.2 * rate * elapsed, (ticks, rate, elapsed)


def test_prestress_and_its_inverse(cli_json):
    s = deasim.prestress("VHB4910", 1.6)
    assert s == cli_json("prestress", "--material", "VHB4910", "--prestretch", "1.6")["prestress_pa"]
    assert deasim.prestretch_for_stress("VHB4910", s) == pytest.approx(1.6, rel=1e-12)
    assert deasim.prestretch_for_stress("VHB4910", "558.32kPa") == deasim.prestretch_for_stress("VHB4910", 558.32e3)


def test_a_stretch_dependent_permittivity_moves_the_pull_in():
    nh = {"model": "neo-hookean", "shear_modulus": 2e4, "density": 1000, "relative_permittivity": 4.7}
    plain = deasim.statics(material=nh, prestretch=1)
    beta = deasim.statics(material={**nh, "permittivity_exponent": 0.4}, prestretch=1)
    # λc³ = (1 − β)/(4 − β) for a neo-Hookean film without pre-stretch.
    assert plain["critical_lambda"] == pytest.approx(0.25 ** (1 / 3), rel=1e-6)
    assert beta["critical_lambda"] == pytest.approx((0.6 / 3.6) ** (1 / 3), rel=1e-6)
    assert beta["dynamic_pull_in_voltage_v"] > plain["dynamic_pull_in_voltage_v"]
    # As a case key it overrides the material's.
    same = deasim.statics(material=nh, prestretch=1, permittivity_exponent=0.4)
    assert same["critical_voltage_v"] == beta["critical_voltage_v"]


def test_statics_equals_the_cli_json(cli_json):
    got = deasim.statics(material="PDMS-SC2", prestretch=1.2, thickness="0.5mm", curve=True)
    curve = got.pop("curve")
    assert got == cli_json("statics", "--material", "PDMS-SC2", "--prestretch", "1.2", "--thickness", "0.5mm")
    assert curve["lam"][0] == pytest.approx(got["rest_lambda"])
    assert curve["stable"].dtype == np.bool_
    assert len(curve["lam"]) == len(curve["voltage_v"]) == 2000


def test_materials_equal_the_cli_json(cli_json):
    assert deasim.materials() == cli_json("materials")


def test_case_keys_list_every_key():
    names = [k["name"] for k in deasim.case_keys()]
    assert {"material", "prestretch", "length", "thickness", "voltage", "frequency", "duration"} <= set(names)
    assert all(k["unit"] and k["meaning"] for k in deasim.case_keys())


@pytest.mark.parametrize(
    "settings, flags",
    [
        (dict(voltage="10kX"), ["--voltage", "10kX"]),
        (dict(prestretch=-1), ["--prestretch", "-1"]),
        (dict(material="VHB4911"), ["--material", "VHB4911"]),
        (dict(waveform="sinus"), ["--waveform", "sinus"]),
        (dict(thickness="0mm"), ["--thickness", "0mm"]),
    ],
)
def test_bad_input_raises_the_cli_message(cli, settings, flags, tmp_path):
    with pytest.raises(deasim.DeasimError) as e:
        deasim.simulate(**settings)
    code, _, err = cli("simulate", *flags, "--out", tmp_path, check=False)
    assert code == 2
    assert err.strip() == f"error: {e.value}"
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize(
    "settings, match",
    [
        (dict(lenght="40mm"), "did you mean 'length'"),
        (dict(voltage=True), "not a bool"),
        (dict(voltage=object()), "found object"),
        (dict(voltage=[1, 2]), "found list"),
        (dict(voltage=float("nan")), "finite"),
        (dict(voltage=1e300), "voltage"),
        (dict(material={"name": "x"}), "missing field `model`"),
    ],
)
def test_bad_python_values_are_refused_by_name(settings, match):
    with pytest.raises(deasim.DeasimError, match=match):
        deasim.simulate(duration=0.01, **settings)


def test_numpy_scalars_and_paths_are_accepted(tmp_path):
    a = deasim.simulate(voltage=np.float64(5e3), frequency=np.int64(10), duration=0.05)
    b = deasim.simulate(voltage=5e3, frequency=10, duration=0.05)
    np.testing.assert_array_equal(a.lam, b.lam)


def test_config_file_then_keywords(tmp_path):
    cfg = tmp_path / "case.toml"
    cfg.write_text('voltage = "5kV"\nduration = "0.05s"\n')
    r = deasim.simulate(config=cfg, frequency=20)
    assert r.case["voltage_v"] == 5000.0 and r.case["frequency_hz"] == 20.0


def test_plausibility_warnings_are_python_warnings():
    with pytest.warns(deasim.DeasimWarning, match="length"):
        deasim.simulate(length=40, duration=0.01)


def test_plausibility_warnings_name_the_key_given(cli, tmp_path):
    # A whole-film key is warned about as that key, with its own value and
    # suggestion, as `deasim simulate` prints it (not as the half it sets).
    with pytest.warns(deasim.DeasimWarning) as caught:
        deasim.simulate(film_thickness=50, duration=0.01)
    text = [str(w.message) for w in caught]
    assert any(t.startswith("film_thickness = 50 m") and "50um" in t for t in text), text
    _, _, err = cli("simulate", "--film-thickness", "50", "--duration", "0.01s", "--out", tmp_path / "c")
    assert any(t in err for t in text), (text, err)
    with pytest.warns(deasim.DeasimWarning) as caught:
        deasim.simulate_many([{"film_length": 60, "duration": 0.01}])
    assert any(str(w.message).startswith("film_length = 60 m") for w in caught)


def test_statics_refuses_a_curve_it_cannot_draw():
    with pytest.raises(deasim.DeasimError, match="curve_points"):
        deasim.statics(curve_points=3)


def test_frequency_response_equals_the_cli_files(cli, tmp_path):
    fr = deasim.frequency_response(start="140Hz", stop="160Hz", points=5, periods=20, out=tmp_path / "py")
    cli("frequency-response", "--from", "140Hz", "--to", "160Hz", "--points", "5", "--periods", "20", "--out", tmp_path / "cli")
    a, b = (tmp_path / "py" / "frequency_response.csv"), (tmp_path / "cli" / "frequency_response.csv")
    assert a.read_bytes() == b.read_bytes()
    got = json.loads((tmp_path / "py" / "frequency_response.json").read_text())
    want = json.loads((tmp_path / "cli" / "frequency_response.json").read_text())
    assert got.pop("file") != want.pop("file") and got == want
    rows = list(csv.DictReader(io.StringIO(b.read_text())))
    assert [float(r["up_amplitude"]) for r in rows] == list(fr["up_amplitude"])
    assert fr["up_status"] == [r["up_status"] for r in rows]
    in_memory = deasim.frequency_response(start="140Hz", stop="160Hz", points=5, periods=20)
    assert "file" not in in_memory and in_memory["up_peak"] == fr["up_peak"]
    with pytest.raises(deasim.DeasimError, match="sweeps the drive frequency"):
        deasim.frequency_response(frequency="10Hz")
    with pytest.raises(deasim.DeasimError, match="periodic drive"):
        deasim.frequency_response(waveform="dc")


def test_results_pickle_and_a_pickled_result_saves_the_same_bytes(tmp_path):
    import pickle

    r = deasim.simulate(voltage="5kV", duration=0.1)
    copy = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(copy.lam, r.lam)
    assert copy.indicators == r.indicators and copy.status == r.status and not copy.lam.flags.writeable
    r.save(tmp_path / "a")
    copy.save(tmp_path / "b")
    for name in ("trajectory.csv", "spectrum.csv", "indicators.json"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    st = deasim.run_study({"name": "p", "vary": {"mode": "oat", "voltage": ["1kV", "2kV"]}}, duration=0.05)
    st2 = pickle.loads(pickle.dumps(st))
    assert st2.cases == st.cases and st2.cases_csv() == st.cases_csv() and st2.name == st.name


CHAOTIC = dict(length="40mm", thickness="0.2mm", voltage="10kV", frequency="30Hz", material="PDMS-SC2", prestretch=1.2)


def test_a_chaotic_run_says_so_and_gives_its_attractor():
    sim = deasim.simulate(**CHAOTIC)
    assert sim.regime == "chaotic"
    assert sim.lyapunov_exponent > 10.0
    assert any("chaotic" in w for w in sim.warnings)
    t, lam, rate = sim.strobes
    # One sample per drive period (30 Hz over 5 s), read-only like every array.
    assert len(t) == len(lam) == len(rate) == 150
    assert np.allclose(np.diff(t), 1 / 30)
    assert not lam.flags.writeable
    a = sim.indicators["regime_analysis"]["attractor"]
    assert a["steady_amplitude"]["min"] < sim.indicators["steady_amplitude"] <= a["steady_amplitude"]["max"] * (1 + 1e-9)
    # The regime alone is the run's.
    r = deasim.regime(**CHAOTIC)
    assert r["regime"] == "chaotic"
    assert r["largest_lyapunov_exponent_per_s"] == sim.lyapunov_exponent
    assert np.array_equal(r["strobe_lam"], lam)


def test_a_damped_run_is_periodic_and_off_means_no_analysis():
    sim = deasim.simulate(damping_ratio=0.05)
    assert sim.regime == "periodic"
    assert sim.indicators["regime_analysis"]["period_multiple"] == 1
    off = deasim.simulate(damping_ratio=0.05, lyapunov="off")
    assert off.regime is None and off.strobes is None
    assert np.array_equal(off.lam, sim.lam)
    with pytest.raises(deasim.DeasimError, match="estimate, precise, off"):
        deasim.simulate(lyapunov="maybe")


def test_whole_film_keywords_give_the_one_eighth_models_run_to_the_bit():
    film = deasim.simulate(film_voltage="20kV", film_thickness="2mm", film_length="80mm", duration="0.1s")
    half = deasim.simulate(voltage="10kV", thickness="1mm", length="40mm", duration="0.1s")
    assert np.array_equal(film.lam, half.lam) and np.array_equal(film.t, half.t)
    assert film.case["film_voltage_v"] == 20e3 and film.case["voltage_v"] == 10e3
    assert film.case["film_thickness_m"] == 2e-3 and film.case["film_length_m"] == 0.08
    with pytest.raises(deasim.DeasimError) as e:
        deasim.simulate(film_voltage="20kV", voltage="10kV")
    assert "film_voltage" in str(e.value) and "'voltage'" in str(e.value)
    # A keyword overrides a case file's value in either spelling.
    over = deasim.simulate(config=os.path.join(os.path.dirname(__file__), "..", "..", "..", "examples", "case.toml"), film_voltage="8kV", duration="0.05s")
    assert over.case["voltage_v"] == 4e3


def test_a_run_reports_the_whole_film_in_si_units():
    # A 2 mm film with 5 kV across it: no one-eighth convention in sight.
    r = deasim.simulate(film_thickness="2mm", film_voltage="5kV", duration="1s")
    p = r.physical
    assert p.convention == "whole film"
    assert p.film_thickness_m == pytest.approx(2e-3 / 1.6**2)
    assert p.side_length_m == pytest.approx(0.08 * 1.6)
    # Parallel-plate capacitor of the pre-stretched film.
    m = r.indicators["case"]["material"]
    eps = m["relative_permittivity"] * m["vacuum_permittivity"]
    area, thick = (0.08 * 1.6) ** 2, 2e-3 / 1.6**2
    assert p.capacitance_f == pytest.approx(eps * area / thick, rel=1e-12)
    # The current of a sine drive is about C·ω·V (the film barely moves at 5 kV).
    assert p.current_peak_a == pytest.approx(p.capacitance_f * 2 * math.pi * 10 * 5e3, rel=0.02)
    assert 0 < p.stroke_m < 1e-3 and p.blocked_force_n > 0
    assert p.as_dict() == r.indicators["physical"]


def test_a_load_on_the_edges_is_a_keyword_and_its_numbers_check_by_hand():
    r = deasim.simulate(load_mass="5g", load_stiffness="1kN/m", duration="0.3s")
    p = r.physical
    f = math.sqrt(p.effective_stiffness_n_per_m / p.effective_mass_kg) / (2 * math.pi)
    assert f == pytest.approx(r.indicators["natural_frequency_hz"], rel=1e-12)
    assert p.load_work_per_period_j > 0 and 0 < p.efficiency < 1
    assert r.case["load_mass_kg"] == 0.005 and r.case["load_stiffness_n_per_m"] == 1000.0
    free = deasim.simulate(duration="0.3s").physical
    # A mass and a spring on the edges slow the film's ring.
    assert p.effective_mass_kg == pytest.approx(free.effective_mass_kg + 0.005, rel=1e-12)
    assert r.indicators["natural_frequency_hz"] < deasim.simulate(duration="0.3s").indicators["natural_frequency_hz"]
    with pytest.raises(deasim.DeasimError) as e:
        deasim.simulate(load_mass="1g", prestretch_y=2.0)
    assert "equi-biaxial" in str(e.value)


@pytest.mark.parametrize(
    "settings",
    [
        dict(duration=0.05),
        dict(duration=0.05, source_resistance="1MOhm", lyapunov="off"),
        dict(duration=0.05, waveform="square"),
        dict(duration=0.05, prestretch_y=2.0),
    ],
)
def test_columns_are_the_trajectory_file_and_survive_a_pickle(settings, tmp_path):
    import pickle

    pd = pytest.importorskip("pandas")
    r = deasim.simulate(**settings)
    r.save(tmp_path / "run")
    with open(tmp_path / "run" / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    cols = r.columns()
    assert list(cols) == rows[0]
    got = np.column_stack(list(cols.values()))
    assert np.array_equal(got, np.array(rows[1:], dtype=float))
    frame = r.to_pandas()
    assert list(frame.columns) == rows[0] and len(frame) == len(r.t)
    again = pickle.loads(pickle.dumps(r))
    assert list(again.columns()) == rows[0]
    physical = {"edge_displacement_m", "capacitance_f", "charge_c"}
    assert physical <= set(cols) or "prestretch_y" in settings

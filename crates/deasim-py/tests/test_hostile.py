"""Hostile input from Python: no interpreter crash, Ctrl-C inside one long call,
every message naming its argument. Crashes are tried in a child interpreter, so a
segfault fails the test instead of ending the test run."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import deasim


def _child(code, timeout=60, env=None):
    """Runs `code` in a fresh interpreter; returns (exit code, stdout, stderr)."""
    p = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=None if env is None else {**os.environ, **env},
    )
    return p.returncode, p.stdout, p.stderr


@pytest.mark.parametrize(
    "build",
    [
        "d = {'model': 'neo-hookean'}; d['self'] = d; deasim.material(d)",
        "l = []; l.append(l); deasim.run_study({'name': 'x', 'vary': {'mode': 'oat', 'voltage': l}})",
        "d = x = {}\nfor _ in range(10000): x['a'] = {}; x = x['a']\ndeasim.material(d)",
    ],
    ids=["cyclic-dict", "cyclic-list", "deep-10000"],
)
def test_a_cyclic_or_deep_input_is_an_error_not_a_crash(build):
    code = f"""
    import deasim
    try:
{textwrap.indent(build, ' ' * 8)}
    except deasim.DeasimError as e:
        print("refused:", e)
    """
    rc, out, err = _child(code)
    assert rc == 0, (rc, err)
    assert "refused:" in out and "nests more than" in out, out


def test_a_deep_input_in_a_thread_with_a_small_stack_is_an_error():
    rc, out, err = _child(
        """
        import threading, deasim
        threading.stack_size(512 * 1024)
        def go():
            d = x = {}
            for _ in range(1000):
                x['a'] = {}; x = x['a']
            try:
                deasim.material(d)
            except deasim.DeasimError as e:
                print("refused:", e)
        t = threading.Thread(target=go); t.start(); t.join()
        """
    )
    assert rc == 0 and "refused:" in out, (rc, out, err)


@pytest.mark.parametrize("call", ["simulate", "regime"])
def test_ctrl_c_stops_one_long_call_within_seconds(call):
    p = subprocess.Popen(
        [
            sys.executable,
            "-c",
            textwrap.dedent(
                f"""
                import sys, time, deasim
                print("start", flush=True)
                t = time.monotonic()
                try:
                    deasim.{call}(thickness="2um", duration="2s")
                    print("finished", flush=True)
                except KeyboardInterrupt:
                    print("interrupted after", time.monotonic() - t, flush=True)
                    sys.exit(130)
                """
            ),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert p.stdout.readline().strip() == "start"
    time.sleep(2.0)
    assert p.poll() is None, "the call ended before the signal"
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 130, (out, err)
    assert time.monotonic() - sent < 3.0
    assert "interrupted" in out


def test_a_call_after_an_interrupted_one_runs():
    rc, out, err = _child(
        """
        import os, signal, threading, deasim
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            deasim.simulate(thickness="2um", duration="2s")
        except KeyboardInterrupt:
            print("interrupted")
        s = deasim.simulate(duration="0.05s")
        print("then", s.status)
        """
    )
    assert rc == 0, err
    assert "interrupted" in out and "then ok" in out, out


def test_one_key_spelt_two_ways_is_refused():
    for settings in [{"output_step": "1ms", "output-step": "2ms"}, {"length": "40mm", "LENGTH": "20mm"}]:
        with pytest.raises(deasim.DeasimError, match="spelt two ways"):
            deasim.simulate(duration="0.05s", **settings)


def test_messages_name_the_argument_and_the_fix():
    with pytest.raises(TypeError, match=r"keywords, e\.g\. simulate\(\*\*"):
        deasim.simulate({"length": 0.04})
    with pytest.raises(deasim.DeasimError, match="voltage.*too large"):
        deasim.simulate(voltage=10**400)
    with pytest.raises(deasim.DeasimError, match="voltage.*breakdown"):
        deasim.simulate(voltage="1GV")
    with pytest.raises(deasim.DeasimError, match="duration.*max_steps"):
        deasim.simulate(thickness="1um", duration="60s")


def test_a_vary_value_the_model_refuses_is_refused_before_any_case():
    for values in (["1mm", "0"], ["1kV", "1000V"]):
        key = "thickness" if values[0] == "1mm" else "voltage"
        with pytest.raises(deasim.DeasimError, match=key):
            deasim.run_study({"name": "x", "baseline": {"duration": "0.05s"}, "vary": {"mode": "oat", key: values}})


def test_a_long_run_holds_its_arrays_once():
    rc, out, err = _child(
        """
        import os, deasim
        def rss():
            return int(open("/proc/self/statm").read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
        before = rss()
        s = deasim.simulate(duration="200s", output_step="0.1ms", lyapunov="off")
        held = rss() - before
        arrays = sum(a.nbytes for a in (s.t, s.lam, s.dlam_dt, s.voltage, *s.spectrum))
        print(held, arrays)
        """,
        timeout=300,
        # Large blocks always from mmap, so that what is freed leaves the process
        # (glibc otherwise raises its threshold and keeps freed blocks in the heap).
        env={"MALLOC_MMAP_THRESHOLD_": "131072"},
    )
    assert rc == 0, err
    held, arrays = map(int, out.split())
    assert arrays > 60e6
    # Held once (the numpy arrays own the buffers), not twice (a copy beside them).
    assert held < 1.4 * arrays, (held, arrays)


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: deasim.statics(curve_points=-1), "curve_points"),
        (lambda: deasim.frequency_response(points=3.0), "points"),
        (lambda: deasim.frequency_response(periods="5"), "periods"),
        (lambda: deasim.fit(uniaxial=([1, 2], [0, 1]), density="960"), "density"),
        (lambda: deasim.fit(uniaxial=([1, 2], [0, 1]), density=True), "density"),
        (lambda: deasim.fit(uniaxial=([1, 2], [0, 1]), model=5), "model"),
        (lambda: deasim.run_study("paper", max_cases=-1), "max_cases"),
        (lambda: deasim.run_study("paper", client="tcp://127.0.0.1:8786"), "client"),
        (lambda: deasim.run_study("paper", progress="x"), "progress"),
        (lambda: deasim.simulate_many([{}], threads=10**30), "threads"),
        (lambda: deasim.simulate(lyapunov=False), '"off"'),
        (lambda: deasim.statics(curve=-1), "curve"),
        (lambda: deasim.run_study("paper", resume="no"), "resume"),
        (lambda: deasim.simulate_many(5), "cases"),
        (lambda: deasim.simulate_many({"duration": "1s"}), "cases"),
    ],
)
def test_every_message_names_its_argument(call, needle):
    with pytest.raises(deasim.DeasimError) as e:
        call()
    assert needle in str(e.value), str(e.value)


def test_a_rate_per_second_is_a_frequency():
    a = deasim.simulate(duration="0.05s", damping_coefficient="5/s")
    b = deasim.simulate(duration="0.05s", damping_coefficient=5.0)
    assert a.indicators == b.indicators


def test_a_dict_value_of_the_wrong_type_names_its_key():
    bad = {"model": "neo-hookean", "shear_modulus": 2e4, "density": "960", "relative_permittivity": 4.7}
    with pytest.raises(deasim.DeasimError, match=r"density: invalid type"):
        deasim.material(bad)
    branch = dict(bad, density=960, maxwell=[{"model": "neo-hookean", "shear_modulus": 4e4, "relaxation_time": "1"}])
    with pytest.raises(deasim.DeasimError, match=r"maxwell\[0\]\.relaxation_time"):
        deasim.material(branch)


@pytest.mark.parametrize("with_folder", [False, True])
def test_a_study_that_could_not_fit_in_memory_is_refused_before_it_starts(tmp_path, with_folder):
    # 32 cases of 2e7 output points each, 8 threads x 4 lanes at once: about 51 GB.
    study = {
        "baseline": {"duration": "1999s", "lyapunov": "off"},
        "vary": {"mode": "oat", "voltage": [f"{i}kV" for i in range(1, 33)]},
    }
    out = tmp_path / "b" if with_folder else None
    started = time.monotonic()
    with pytest.raises(deasim.DeasimError) as e:
        deasim.run_study(study, out=out, threads=8)
    assert "GB" in str(e.value) and "threads" in str(e.value), str(e.value)
    assert time.monotonic() - started < 10
    assert not (tmp_path / "b").exists()


def test_a_long_run_is_announced_before_it_starts():
    # A film ringing near a MHz: minutes of integration. The note comes first; Ctrl-C
    # (here: the test's SIGINT after the note) stops the run.
    code = textwrap.dedent(
        """
        import signal, threading, os, warnings, deasim
        def on_warning(message, category, *a, **k):
            print("WARNED", category.__name__, message, flush=True)
            threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        warnings.showwarning = on_warning
        try:
            deasim.simulate(load_stiffness=1e12)
        except KeyboardInterrupt:
            print("STOPPED", flush=True)
        """
    )
    started = time.monotonic()
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert "WARNED DeasimWarning this run needs about" in out.stdout, out.stdout + out.stderr
    assert "STOPPED" in out.stdout, out.stdout + out.stderr
    assert time.monotonic() - started < 60

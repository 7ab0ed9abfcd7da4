"""run_study(client=...): chunks of cases on Dask workers, the local result to the bit."""

import pytest

import deasim

distributed = pytest.importorskip("dask.distributed")

STUDY = {
    "name": "dask",
    "baseline": {"duration": "0.1s"},
    "vary": {"mode": "factorial", "voltage": ["2kV", "10kV"], "frequency": ["5Hz", "20Hz"], "prestretch": [1.2, 1.6]},
}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_equals_local(client):
    local = deasim.run_study(STUDY)
    for chunk_size in (None, 1, 3):
        remote = deasim.run_study(STUDY, client=client, chunk_size=chunk_size)
        assert remote.cases_csv() == local.cases_csv()
        assert remote.cases == local.cases


def test_dask_into_a_folder_equals_the_cli_folder(client, cli, tmp_path):
    import json

    path = tmp_path / "s.toml"
    path.write_text(
        'name = "dask"\n[baseline]\nduration = "0.1s"\n[vary]\nmode = "factorial"\n'
        'voltage = ["2kV", "10kV"]\nfrequency = ["5Hz", "20Hz"]\nprestretch = [1.2, 1.6]\n'
    )
    seen = []
    deasim.run_study(path, out=tmp_path / "py", client=client, progress=lambda d, t: seen.append((d, t)))
    cli("study", path, "--quiet", "--out", tmp_path / "cli")
    for name in ("study.json", "cases.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    lines = lambda d: sorted((d / "journal.jsonl").read_text().splitlines())
    assert lines(tmp_path / "py") == lines(tmp_path / "cli")
    assert seen[-1] == (8, 8)
    # Resuming a complete folder over Dask runs nothing and changes nothing.
    before = (tmp_path / "py" / "cases.csv").read_bytes()
    deasim.run_study(path, out=tmp_path / "py", client=client, resume=True)
    assert (tmp_path / "py" / "cases.csv").read_bytes() == before


def test_a_worker_that_plans_another_study_refuses(client):
    from deasim import _core, _dask

    planned = _core.PlannedStudy.new(STUDY, {})
    with pytest.raises(deasim.DeasimError, match="differently"):
        client.submit(_dask.run_chunk, planned.spec, "0" * 64, [0], pure=False).result()


def test_records_from_elsewhere_are_checked(tmp_path):
    from deasim import _core

    planned = _core.PlannedStudy.new(STUDY, {})
    other = _core.PlannedStudy.new(STUDY, {"material": "PDMS-SC2"})
    lines = other.run_cases([0])
    with pytest.raises(deasim.DeasimError, match="material"):
        planned.result(lines + planned.run_cases(list(range(1, 8))))
    with pytest.raises(deasim.DeasimError, match="missing"):
        planned.result(planned.run_cases([0, 1]))
    folder = planned.open_folder(tmp_path / "f")
    with pytest.raises(deasim.DeasimError, match="refused"):
        folder.append(lines)
    folder.append(planned.run_cases([0, 1]))
    assert folder.todo() == list(range(2, 8))
    with pytest.raises(deasim.DeasimError, match="twice"):
        folder.append(planned.run_cases([1]))


def test_results_of_users_own_dask_tasks_come_back(client):
    """A Simulation returned by a user's own Dask task is pickled back to the client."""
    futures = client.map(lambda v: deasim.simulate(voltage=v, duration=0.05), ["2kV", "4kV"])
    remote = client.gather(futures)
    local = [deasim.simulate(voltage=v, duration=0.05) for v in ("2kV", "4kV")]
    for a, b in zip(remote, local):
        assert a.indicators == b.indicators
        assert (a.lam == b.lam).all()


def test_an_interrupted_dask_run_says_what_it_kept_and_resumes(client, tmp_path):
    local = deasim.run_study(STUDY)

    def interrupt(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt, match=r"cases saved in .*resume=True"):
        deasim.run_study(STUDY, out=tmp_path / "r", client=client, chunk_size=1, progress=interrupt)
    st = deasim.run_study(STUDY, out=tmp_path / "r", client=client, resume=True)
    assert st.cases_csv() == local.cases_csv()
    with pytest.raises(KeyboardInterrupt, match="nothing is kept without out="):
        deasim.run_study(STUDY, client=client, progress=interrupt)

"""The Python examples (examples/python/) run with --quick and write their figures."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python"

CASES = [
    ("fig2_prestretch_pair.py", ["matplotlib"], ["fig2_released", "fig2_dead-load"]),
    ("voltage_sweep_pandas.py", ["matplotlib", "pandas"], ["voltage_sweep"]),
    ("dask_sweep.py", ["matplotlib", "pandas", "dask.distributed"], ["dask_sweep"]),
]


@pytest.mark.parametrize("script,needs,figures", CASES, ids=[c[0] for c in CASES])
def test_example_runs_quick(script, needs, figures, tmp_path):
    for module in needs:
        pytest.importorskip(module)
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / script), "--quick", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, f"{script} exited {p.returncode}:\n{p.stdout}\n{p.stderr}"
    for name in figures:
        for ext in ("png", "svg"):
            f = tmp_path / f"{name}.{ext}"
            assert f.is_file() and f.stat().st_size > 0, f"{script} did not write {f.name}"


def test_the_tutorial_notebook_runs(tmp_path):
    """examples/python/tutorial.ipynb, every cell executed (in a fresh kernel, in a
    scratch folder): it cannot go stale."""
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("ipykernel")
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    nb = nbformat.read(EXAMPLES / "tutorial.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=300, resources={"metadata": {"path": str(tmp_path)}}).execute()
    printed = "".join(
        o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.get("name") == "stdout"
    )
    assert "status ok" in printed and "fitted shear modulus 50000.0 Pa" in printed, printed
    assert (tmp_path / "tutorial_stroke.png").stat().st_size > 0

"""The Runge-Kutta-Nystrom tableaux (deasim::numerics::solver::nystrom): exact order conditions and
the generated Rust table.

Runs crates/deasim/tests/data/nystrom/verify.py (standard library only, exact
fractions): DPRKN6 and DPRKN8 satisfy their order conditions exactly and DPRKN12 to
within 1e-45, each pair fails some condition of one order higher, and the committed
crates/deasim/src/numerics/solver/nystrom/tableaux.rs is exactly what the generator writes from
the verified exact numbers.
"""

import importlib.util
import pathlib

REPO = pathlib.Path(__file__).resolve().parents[3]
DATA = REPO / "crates" / "deasim" / "tests" / "data" / "nystrom"


def _verify_module():
    spec = importlib.util.spec_from_file_location("nystrom_verify", DATA / "verify.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


V = _verify_module()


def test_every_order_condition_holds_and_one_order_more_fails():
    lines = []
    ok = V.verify(lines)
    report = "\n".join(lines)
    assert ok, report
    for name in ("DPRKN6", "DPRKN8", "DPRKN12"):
        assert f"{name}: all checks pass" in report, report
    assert "conditions must hold exactly" in report


def test_dprkn12_residuals_are_tiny_but_not_zero():
    tab = V.Tableau(V.T.DPRKN12)
    trees = V.sn_trees(12)
    res = V.residuals(tab, tab.bp, "v", trees[5])
    assert max(abs(r) for r in res) <= V.DPRKN12_TOLERANCE
    assert any(r != 0 for r in res)


def test_the_rust_table_is_what_the_generator_writes():
    assert V.roundtrip_ok()
    committed = V.RUST_FILE.read_text()
    assert committed == V.rust_table(), (
        "crates/deasim/src/numerics/solver/nystrom/tableaux.rs differs from the verified exact "
        "tableaux: run python3 crates/deasim/tests/data/nystrom/verify.py --write"
    )

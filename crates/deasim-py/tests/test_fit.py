"""deasim.fit: the CLI's fit, with arrays or files, and a material simulate takes."""

import json
import pathlib

import numpy as np
import pytest

import deasim

TRELOAR = pathlib.Path(__file__).resolve().parents[2] / "deasim" / "tests" / "data" / "treloar"


def load(name):
    return np.loadtxt(TRELOAR / name, delimiter=",", skiprows=1)


def test_arrays_and_files_give_the_cli_record(cli, tmp_path):
    files = dict(uniaxial=TRELOAR / "uniaxial.csv", equibiaxial=TRELOAR / "equibiaxial.csv", pure_shear=TRELOAR / "pure_shear.csv")
    by_file = deasim.fit(**files, model="ogden:3")
    by_array = deasim.fit(
        uniaxial=load("uniaxial.csv"), equibiaxial=load("equibiaxial.csv").T, pure_shear=tuple(load("pure_shear.csv").T), model="ogden:3"
    )
    for r in (by_file, by_array):
        r.pop("written")
    a, b = by_file.pop("model_stress"), by_array.pop("model_stress")
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    assert by_file == by_array
    _, out, _ = cli("fit", "--uniaxial", files["uniaxial"], "--equibiaxial", files["equibiaxial"], "--pure-shear", files["pure_shear"], "--model", "ogden:3", "--json")
    cli_record = json.loads(out)
    assert by_file == cli_record
    assert by_file["shear_modulus_pa"] == pytest.approx(410.0e3, rel=1e-3)


def test_the_fitted_material_simulates_from_its_dict_and_its_file(tmp_path):
    r = deasim.fit(uniaxial=TRELOAR / "uniaxial.csv", equibiaxial=TRELOAR / "equibiaxial.csv", model="yeoh",
                   density=1000, relative_permittivity=3.0, out=tmp_path / "rubber.toml")
    assert [pathlib.Path(p).name for p in r["written"]] == ["rubber.toml", "rubber.fit.json", "rubber.fit.csv", "rubber.fit_curve.csv"]
    a = deasim.simulate(material=r["material_file"], duration=0.05, thickness="0.2mm")
    b = deasim.simulate(material=tmp_path / "rubber.toml", duration=0.05, thickness="0.2mm")
    np.testing.assert_array_equal(a.lam, b.lam)
    assert r["material"]["name"] == "rubber"
    with pytest.raises(deasim.DeasimError, match="force=True"):
        deasim.fit(uniaxial=TRELOAR / "uniaxial.csv", model="yeoh", density=1000, relative_permittivity=3.0, out=tmp_path / "rubber.toml")


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(uniaxial=([1.1, 1.3, 1.2], [1e3, 2e3, 3e3])), "point 3"),
        (dict(uniaxial=np.zeros((3, 3))), "shape"),
        (dict(), "at least one curve"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", model="ogden:9"), "1 to 4 terms"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", weights={"biaxial": 1}), "a mode is"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", weights={"uniaxial": -1}), "weight"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", weights={"equibiaxial": 1}), "no data of this mode"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", weights={"uniaxial": 1, "Uniaxial": 2}), "weighted once"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", weights={"uniaxial": True}), "a weight is"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", density=1000), "relative_permittivity too"),
        (dict(uniaxial=TRELOAR / "uniaxial.csv", out="x.toml"), "density"),
    ],
)
def test_bad_fits_raise_deasim_error(kwargs, match):
    with pytest.raises(deasim.DeasimError, match=match):
        deasim.fit(**kwargs)


def test_fit_warnings_are_deasim_warnings():
    with pytest.warns(deasim.DeasimWarning) as caught:
        r = deasim.fit(uniaxial=TRELOAR / "uniaxial.csv", model="yeoh")
    said = [str(w.message) for w in caught]
    assert any("no equibiaxial data" in m for m in said) and any("one-mode fit" in m for m in said)
    assert isinstance(r["model_stress"]["uniaxial"], np.ndarray)
    with pytest.raises(deasim.DeasimError, match="one length"):
        deasim.fit(uniaxial=([1.1, 1.2], [1e3]))

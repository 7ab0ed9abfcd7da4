"""A voltage sweep as a deasim study, into pandas, and the same sweep with simulate_many.

The study (a dict standing for a study TOML file) varies V0 from 1 to 10 kV around the
paper's baseline (VHB4910, λp = 1.6, L0 = 40 mm, H0 = 1 mm, 10 Hz sine, dead load).
``Study.to_pandas()`` gives cases.csv as a DataFrame; the script prints a compact table
and plots As and λmin against V0. It then runs the same cases with
``deasim.simulate_many`` at the study's tolerances (STUDY_RTOL = 1e-10,
STUDY_ATOL = 1e-12: a study case does not use simulate's default rtol 1e-11) and checks
that the steady amplitudes are bit for bit the study's.

    python examples/python/voltage_sweep_pandas.py [--out DIR] [--quick]

writes DIR/voltage_sweep.png and .svg (DIR default out/python-examples).
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import deasim  # noqa: E402

STUDY_TOL = dict(rtol=1e-10, atol=1e-12)  # what every study case runs with unless its baseline says otherwise


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/python-examples"))
    ap.add_argument("--quick", action="store_true", help="4 voltages, 0.2 s instead of 10, 1 s")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    kv = np.linspace(1, 10, 4 if args.quick else 10)
    duration = "0.2s" if args.quick else "1s"

    study = {
        "name": "voltage sweep",
        "baseline": {"duration": duration},
        "vary": {"mode": "oat", "voltage": [f"{v:g}kV" for v in kv]},
    }
    st = deasim.run_study(study)
    df = st.to_pandas()
    table = df[["voltage_v", "steady_amplitude", "lambda_max", "lambda_min", "dominant_frequency_hz"]].copy()
    table.insert(0, "V0 (kV)", table.pop("voltage_v") / 1e3)
    table.columns = ["V0 (kV)", "As", "λmax", "λmin", "f_dom (Hz)"]
    print(f"{st!r}")
    print(table.to_string(index=False, float_format=lambda x: f"{x:.6g}"))

    # The same cases one by one (in parallel), at the study's tolerances.
    runs = deasim.simulate_many([dict(voltage=v * 1e3, duration=duration, **STUDY_TOL) for v in kv])
    for key in ("steady_amplitude", "lambda_max", "lambda_min", "dominant_frequency_hz"):
        ours = np.array([r.indicators[key] for r in runs])
        same = np.array_equal(ours, df[key].to_numpy())
        print(f"simulate_many (rtol 1e-10, atol 1e-12) {key} bit for bit the study's: {same}")
        assert same, np.abs(ours - df[key].to_numpy()).max()
    ours = np.array([r.indicators["steady_amplitude"] for r in runs])
    loose = deasim.simulate_many([dict(voltage=v * 1e3, duration=duration) for v in kv])
    dev = max(abs(r.indicators["steady_amplitude"] / a - 1) for r, a in zip(loose, ours))
    print(f"at simulate's default rtol 1e-11 As differs by up to {dev:.1e} (relative)")

    plt.rcParams.update({"font.size": 9})
    fig, ax = plt.subplots(figsize=(3.5, 2.6), constrained_layout=True)
    ax.plot(table["V0 (kV)"], table["As"], "o-", color="tab:blue", ms=4)
    ax.set(xlabel="V0 (kV)", ylabel="steady amplitude As (–)")
    ax.yaxis.label.set_color("tab:blue")
    right = ax.twinx()
    right.plot(table["V0 (kV)"], table["λmin"], "s--", color="tab:red", ms=3)
    right.set_ylabel("λmin (–)", color="tab:red")
    ax.set_title("Voltage sweep, VHB4910, λp = 1.6, dead load", fontsize=9)
    for ext in ("png", "svg"):
        fig.savefig(args.out / f"voltage_sweep.{ext}", dpi=200)
    print(f"wrote {args.out / 'voltage_sweep.png'}")


if __name__ == "__main__":
    main()

"""A factorial deasim study on a Dask cluster, bit for bit the local run.

V0 × f × λp (3 × 3 × 2 = 18 cases, dead load) runs once locally and once on a
``dask.distributed.LocalCluster`` of two single-threaded worker processes through
``deasim.run_study(study, client=client)``; the two cases.csv are compared byte for
byte, and As against V0 is plotted for each f and λp.

    python examples/python/dask_sweep.py [--out DIR] [--quick]

writes DIR/dask_sweep.png and .svg (DIR default out/python-examples).

On a SLURM cluster, only the cluster changes (pip install dask-jobqueue; every worker
needs deasim installed in its Python):

    from dask_jobqueue import SLURMCluster
    cluster = SLURMCluster(cores=1, processes=1, memory="2GB", walltime="01:00:00")
    cluster.scale(jobs=20)                    # 20 single-core worker jobs
    client = Client(cluster)
    st = deasim.run_study("paper", client=client, out="out/paper-slurm")
"""

import argparse
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import deasim  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/python-examples"))
    ap.add_argument("--quick", action="store_true", help="0.1 s runs instead of 1 s")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    study = {
        "name": "dask factorial",
        "baseline": {"duration": "0.1s" if args.quick else "1s"},
        "vary": {
            "mode": "factorial",
            "voltage": ["2kV", "6kV", "10kV"],
            "frequency": ["5Hz", "10Hz", "20Hz"],
            "prestretch": [1.2, 1.6],
        },
    }
    t0 = time.perf_counter()
    local = deasim.run_study(study, threads=2)
    t_local = time.perf_counter() - t0

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        t0 = time.perf_counter()
        remote = deasim.run_study(study, client=client, chunk_size=3)  # 6 tasks of 3 cases
        t_dask = time.perf_counter() - t0
    print(f"local: {local!r} in {t_local:.2f} s")
    print(f"dask:  {remote!r} in {t_dask:.2f} s (2 workers, chunks of 3 cases)")
    same = remote.cases_csv() == local.cases_csv()
    print(f"cases.csv identical byte for byte: {same}")
    assert same

    df = remote.to_pandas()
    df["V0 (kV)"] = df["voltage_v"] / 1e3
    print(df.pivot_table(index=["prestretch", "frequency_hz"], columns="V0 (kV)", values="steady_amplitude")
          .to_string(float_format=lambda x: f"{x:.4g}"))

    plt.rcParams.update({"font.size": 9})
    fig, axes = plt.subplots(1, 2, figsize=(7.1, 2.8), sharey=True, constrained_layout=True)
    for ax, (lp, group) in zip(axes, df.groupby("prestretch")):
        for f, g in group.groupby("frequency_hz"):
            ax.plot(g["V0 (kV)"], g["steady_amplitude"], "o-", ms=4, label=f"f = {f:g} Hz")
        ax.set(xlabel="V0 (kV)", title=f"λp = {lp:g}, dead load")
    axes[0].legend(loc="upper left")  # the same colours in both panels
    axes[0].set_ylabel("steady amplitude As (–)")
    for ext in ("png", "svg"):
        fig.savefig(args.out / f"dask_sweep.{ext}", dpi=200)
    print(f"wrote {args.out / 'dask_sweep.png'}")


if __name__ == "__main__":
    main()

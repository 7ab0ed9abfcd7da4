"""Fig. 2 of the paper with deasim and matplotlib: the pre-stretch pair λp = 1.0 vs 1.2.

Baseline of the paper: VHB4910, L0 = 40 mm, H0 = 1 mm, V0 = 10 kV sine at f = 10 Hz,
5 s, with the study tolerances (rtol 1e-10, atol 1e-12) that ``deasim reproduce`` uses
for its ``fig2`` group. The paper's figure is drawn for both preload modes, one file each:

* ``released`` (the film let go at t = 0): the behaviour the paper's Fig. 2 shows, a
  large "pear-shaped" swing with harmonics at λp = 1.2;
* ``dead-load`` (deasim's default, the paper's equations): the pre-stretch is held by
  constant forces, so λp = 1.2 gives only a small forced oscillation.

Panels: (a) 5 s response, (b) phase portrait, (c) first 0.2 s, (d) spectrum,
(e) λmax, λmin, As, (f) the five indicators as a table.

    python examples/python/fig2_prestretch_pair.py [--out DIR] [--preload released] [--quick]

writes DIR/fig2_<preload>.png and .svg (DIR default out/python-examples).
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

import deasim  # noqa: E402

PAIR = (1.0, 1.2)
COLORS = {1.0: "tab:blue", 1.2: "tab:orange"}
STUDY_TOL = dict(rtol=1e-10, atol=1e-12)  # STUDY_RTOL / STUDY_ATOL of deasim's studies


def figure(preload, duration):
    runs = {lp: deasim.simulate(prestretch=lp, preload=preload, duration=duration, **STUDY_TOL) for lp in PAIR}
    plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "legend.fontsize": 8})
    fig, ax = plt.subplots(3, 2, figsize=(7.1, 8.2), constrained_layout=True)
    (a, b), (c, d), (e, f) = ax
    # The larger swing first, so that the smaller one is drawn on top of it.
    order = sorted(PAIR, key=lambda lp: -runs[lp].indicators["steady_amplitude"])
    for z, lp in enumerate(order):
        r = runs[lp]
        kw = dict(color=COLORS[lp], lw=0.7, zorder=2 + z, label=f"λp = {lp:.1f}")
        a.plot(r.t, r.lam, **kw)
        b.plot(r.lam, r.dlam_dt, **kw)
        early = r.t <= 0.2
        c.plot(r.t[early], r.lam[early], **kw)
        freq, amp = r.spectrum
        d.semilogy(freq[1:], amp[1:], **kw)
    a.set(xlabel="t (s)", ylabel="λ", title=f"(a) time response, {duration:g} s")
    b.set(xlabel="λ", ylabel="dλ/dt (1/s)", title="(b) phase portrait")
    c.set(xlabel="t (s)", ylabel="λ", title="(c) first 0.2 s")
    d.set(xlabel="frequency (Hz)", ylabel="amplitude of λ − mean", title="(d) spectrum", xlim=(0, 1000))
    small, large = (runs[lp] for lp in order[::-1])
    if small.indicators["steady_amplitude"] < 0.05 * large.indicators["steady_amplitude"]:
        # The small swing is a dot beside the large one: zoom on it, inside the large orbit.
        ins = b.inset_axes([0.5, 0.63, 0.28, 0.21])
        ins.plot(small.lam, small.dlam_dt, color=COLORS[order[1]], lw=0.7)
        ins.tick_params(labelsize=7)
        b.set_title(f"(b) phase portrait (inset: λp = {order[1]:.1f} enlarged)")

    names = [("lambda_max", "λmax"), ("lambda_min", "λmin"), ("steady_amplitude", "As")]
    width = 0.38
    for i, lp in enumerate(PAIR):
        vals = [runs[lp].indicators[k] for k, _ in names]
        bars = e.bar([j + (i - 0.5) * width for j in range(3)], vals, width, color=COLORS[lp], label=f"λp = {lp:.1f}")
        e.bar_label(bars, fmt="%.3f", fontsize=7, padding=1)
    e.set_xticks(range(3), [n for _, n in names])
    e.set(ylabel="stretch (–)", title="(e) stretch indicators")
    e.set_ylim(0, 1.2 * max(b.get_height() for b in e.patches))

    def cell(v, fmt):
        return "–" if v is None else fmt % v

    rows = [
        ("As", "steady_amplitude", "%.4f"),
        ("Mp (%)", "overshoot_percent", "%.3g"),
        ("Ts (s)", "settling_time", "%.3f"),
        ("λmax", "lambda_max", "%.4f"),
        ("λmin", "lambda_min", "%.4f"),
        ("dominant f (Hz)", "dominant_frequency_hz", "%.1f"),
    ]
    text = [[cell(runs[lp].indicators[k], fmt) for lp in PAIR] for _, k, fmt in rows]
    f.axis("off")
    table = f.table(cellText=text, rowLabels=[n for n, _, _ in rows], colLabels=[f"λp = {lp:.1f}" for lp in PAIR],
                    loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(0.8, 1.4)
    f.set_title("(f) indicators (Ts –: not settled)")
    lines = [Line2D([], [], color=COLORS[lp], lw=2, label=f"λp = {lp:.1f}") for lp in PAIR]
    fig.legend(handles=lines, loc="outside lower center", ncols=2)  # one legend for every panel
    fig.suptitle(f"Fig. 2 pair, {preload} film: VHB4910, L0 = 40 mm, H0 = 1 mm, V0 = 10 kV sine, f = 10 Hz")
    return fig, runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/python-examples"))
    ap.add_argument("--preload", choices=["released", "dead-load", "both"], default="both")
    ap.add_argument("--quick", action="store_true", help="0.5 s instead of 5 s")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    modes = ["released", "dead-load"] if args.preload == "both" else [args.preload]
    for preload in modes:
        fig, runs = figure(preload, 0.5 if args.quick else 5.0)
        for ext in ("png", "svg"):
            fig.savefig(args.out / f"fig2_{preload}.{ext}", dpi=200)
        plt.close(fig)
        summary = ", ".join(f"λp={lp}: As={r.indicators['steady_amplitude']:.4g}" for lp, r in runs.items())
        print(f"{preload}: {summary} -> {args.out / f'fig2_{preload}.png'}")


if __name__ == "__main__":
    main()

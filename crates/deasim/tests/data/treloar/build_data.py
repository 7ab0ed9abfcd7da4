"""Builds uniaxial.csv, equibiaxial.csv, pure_shear.csv from sources.py and
prints the comparison between sources (quoted in README.md).

Run: python build_data.py   (numpy only)

Chosen sets (see README.md for why):
  uniaxial    : felupe kgf/cm^2 table (A), x 98066.5 Pa per kgf/cm^2
  equibiaxial : felupe kgf/cm^2 table (A), x 98066.5
  pure shear  : Chongran-Zhao MPa table (B) divided by 0.0981 (the factor
                that source used; it recovers round kgf/cm^2 values to 1e-4),
                then x 98066.5, so all three modes share one conversion.
The unstressed point (1, 0) is left out: a relative error there is undefined.
"""
import os
import numpy as np
import sources as S

HERE = os.path.dirname(os.path.abspath(__file__))
KG = S.KGF_PER_CM2_IN_PA
MPA = 1e6


def arr(t):
    a = np.array(t, dtype=float)
    return a[:, 0], a[:, 1]


def nonzero(lam, p):
    k = p > 0
    return lam[k], p[k]


def chosen():
    ut = nonzero(*arr(S.FELUPE_UT_KG))
    et = nonzero(*arr(S.FELUPE_ET_KG))
    lam_ps, p_ps = arr(S.ZHAO_PS_MPA)
    kg_ps = np.round(p_ps / 0.0981, 2)
    # the recovered kgf/cm^2 values must reproduce the source to its 4 decimals
    assert np.all(np.abs(kg_ps * 0.0981 - p_ps) <= 0.5e-4 + 1e-12), kg_ps * 0.0981 - p_ps
    return {
        "uniaxial": (ut[0], ut[1] * KG, ut[1]),
        "equibiaxial": (et[0], et[1] * KG, et[1]),
        "pure_shear": (lam_ps, kg_ps * KG, kg_ps),
    }


def write_csvs(data):
    for name, (lam, p_pa, _) in data.items():
        with open(os.path.join(HERE, f"{name}.csv"), "w") as f:
            f.write("stretch,nominal_stress_pa\n")
            for l, p in zip(lam, p_pa):
                f.write(f"{l:.4g},{p:.6g}\n")


def index_table(title, a, b, na, nb):
    """Side-by-side comparison of two tables with the same number of points."""
    (la, pa), (lb, pb) = a, b
    print(f"\n{title}\n")
    print(f"| # | λ {na} | λ {nb} | Δλ | P {na} (MPa) | P {nb} (MPa) | ΔP/P |")
    print("|---|---|---|---|---|---|---|")
    for i, (x, y, p, q) in enumerate(zip(la, lb, pa, pb)):
        print(f"| {i+1} | {x:.4g} | {y:.4g} | {y-x:+.3f} | {p:.4f} | {q:.4f} | {(q-p)/p:+.1%} |")


def interp_table(title, ref, other, nref, nother):
    """Other source's curve interpolated (linear in λ) at the reference stretches."""
    (lr, pr), (lo, po) = ref, other
    k = (lr >= lo.min()) & (lr <= lo.max())
    d = np.interp(lr[k], lo, po) / pr[k] - 1
    print(f"\n{title}: {nother} interpolated at {nref}'s stretches "
          f"({k.sum()} points in range): ΔP/P min {d.min():+.1%}, max {d.max():+.1%}, "
          f"RMS {np.sqrt(np.mean(d**2)):.1%}")


def compare():
    felupe_ut = nonzero(*arr(S.FELUPE_UT_KG)); felupe_ut = (felupe_ut[0], felupe_ut[1] * KG / MPA)
    felupe_et = nonzero(*arr(S.FELUPE_ET_KG)); felupe_et = (felupe_et[0], felupe_et[1] * KG / MPA)
    zhao_ut, zhao_et, zhao_ps = arr(S.ZHAO_UT_MPA), arr(S.ZHAO_ET_MPA), arr(S.ZHAO_PS_MPA)
    sim_ut, sim_et, sim_ps = arr(S.SIMCOON_UT_MPA), arr(S.SIMCOON_ET_MPA), arr(S.SIMCOON_PS_MPA)
    hjl_ut = arr(S.HYPERELASTICSJL_UT_MPA)
    rhk = arr(S.RHK12_UT_KG); rhk = (rhk[0], rhk[1] * KG / MPA)

    # A vs B uniaxial: same stretches; stresses differ only by 0.0981 vs 0.0980665
    d = zhao_ut[1] / felupe_ut[1] - 1
    print(f"UT felupe(A) vs Zhao(B): same λ: {np.array_equal(felupe_ut[0], zhao_ut[0])}; "
          f"ΔP/P from {d.min():+.3%} to {d.max():+.3%} (0.0981/0.0980665-1 = {0.0981/0.0980665-1:+.3%})")
    index_table("UT: felupe (A, converted) vs simcoon (C)", felupe_ut, sim_ut, "A", "C")
    index_table("ET: felupe (A, converted) vs Zhao (B)", felupe_et, zhao_et, "A", "B")
    index_table("ET: felupe (A, converted) vs simcoon (C)", felupe_et, sim_et, "A", "C")
    index_table("PS: Zhao (B) vs simcoon (C)", zhao_ps, sim_ps, "B", "C")
    interp_table("UT", felupe_ut, hjl_ut, "A", "Hyperelastics.jl (D)")
    interp_table("UT", felupe_ut, rhk, "A", "rhk12 (E)")
    interp_table("UT", felupe_ut, sim_ut, "A", "simcoon (C)")
    interp_table("ET", felupe_et, zhao_et, "A", "Zhao (B)")
    interp_table("ET", felupe_et, sim_et, "A", "simcoon (C)")
    interp_table("PS", zhao_ps, sim_ps, "B", "simcoon (C)")


if __name__ == "__main__":
    data = chosen()
    write_csvs(data)
    for k, (lam, p, kg) in data.items():
        print(f"{k}: {len(lam)} points, λ {lam.min()}..{lam.max()}, P up to {p.max()/1e6:.4f} MPa")
    compare()

"""Independent reference for `deasim fit`: hyperelastic laws on Treloar's 1944 data.

numpy + scipy only. Run from anywhere:

    python reference_fits.py > reference_fits.md

It (a) computes each law's nominal (first Piola-Kirchhoff) stress in uniaxial
tension (UT), equibiaxial tension (ET) and pure shear (PS) from closed-form
incompressible formulas, checked against a numerical derivative of W along each
path; (b) evaluates published fits on the data; (c) fits each law itself; and
prints the tables saved as reference_fits.md.

Conventions (the same as deasim's, crates/deasim/src/physics/material/{invariant,ogden}.rs):
  neo-Hookean    W = mu/2 (I1-3)                                  mu0 = mu
  Mooney-Rivlin  W = C10 (I1-3) + C01 (I2-3)                      mu0 = 2(C10+C01)
  Yeoh           W = C10 (I1-3) + C20 (I1-3)^2 + C30 (I1-3)^3     mu0 = 2 C10
  Gent           W = -(mu Jlim/2) ln(1 - (I1-3)/Jlim)             mu0 = mu
  Ogden          W = sum_i mu_i/alpha_i (l1^a_i + l2^a_i + l3^a_i - 3)
                                                                   mu0 = sum mu_i a_i / 2
  I1 = l1^2+l2^2+l3^2, I2 = l1^-2+l2^-2+l3^-2, l1 l2 l3 = 1. Stresses in Pa.

Kinematics: UT l = (L, L^-1/2, L^-1/2); ET l = (L, L, L^-2); PS l = (L, 1, 1/L).
Nominal stress in direction 1 with sigma3 = 0 (p = l3 dW/dl3):
  P1 = (l1 dW/dl1 - l3 dW/dl3) / l1.
For W(I1, I2): l_i dW/dl_i = 2 W1 l_i^2 - 2 W2 l_i^-2; for Ogden: sum mu_i l_i^a_i.

Error measures, per mode m with n_m points:
  relative residual r = P_model/P_data - 1;  rel RMS_m = sqrt(mean r^2)
  absolute residual e = P_model - P_data;     abs RMS_m = sqrt(mean e^2)
  R^2_m = 1 - sum e^2 / sum (P_data - mean P_data)^2
  overall rel RMS = sqrt((MS_UT + MS_ET + MS_PS)/3)   (modes weighted equally;
                    this is what the fits minimise)
  pooled rel RMS  = sqrt(mean of r^2 over all 53 points)  (points weighted equally)
  overall abs RMS = sqrt(mean of e^2 over all points)
"""
import os
import sys

import numpy as np
from scipy.optimize import least_squares

HERE = os.path.dirname(os.path.abspath(__file__))
MODES = ("UT", "ET", "PS")
FILES = {"UT": "uniaxial.csv", "ET": "equibiaxial.csv", "PS": "pure_shear.csv"}


def load():
    data = {}
    for m, f in FILES.items():
        a = np.loadtxt(os.path.join(HERE, f), delimiter=",", skiprows=1)
        data[m] = (a[:, 0], a[:, 1])
    return data


def stretches(mode, lam):
    lam = np.asarray(lam, dtype=float)
    if mode == "UT":
        return lam, lam**-0.5, lam**-0.5
    if mode == "ET":
        return lam, lam, lam**-2.0
    if mode == "PS":
        return lam, np.ones_like(lam), 1.0 / lam
    raise ValueError(mode)


# ---------------------------------------------------------------- laws
class Invariant:
    """W(I1, I2) laws. dW returns (W1, W2) = (dW/dI1, dW/dI2)."""

    def __init__(self, name, pnames, W, dW, mu0):
        self.name, self.pnames, self._W, self._dW, self._mu0 = name, pnames, W, dW, mu0

    def energy(self, p, l1, l2, l3):
        return self._W(p, l1**2 + l2**2 + l3**2, l1**-2 + l2**-2 + l3**-2)

    def stress(self, p, mode, lam):
        l1, l2, l3 = stretches(mode, lam)
        I1 = l1**2 + l2**2 + l3**2
        I2 = l1**-2 + l2**-2 + l3**-2
        W1, W2 = self._dW(p, I1, I2)
        t1 = 2 * W1 * l1**2 - 2 * W2 * l1**-2
        t3 = 2 * W1 * l3**2 - 2 * W2 * l3**-2
        return (t1 - t3) / l1

    def mu0(self, p):
        return self._mu0(p)


def _gent_W(p, I1, I2):
    mu, J = p
    x = 1 - (I1 - 3) / J
    return np.where(x > 0, -mu * J / 2 * np.log(np.where(x > 0, x, 1.0)), np.nan)


def _gent_dW(p, I1, I2):
    mu, J = p
    x = 1 - (I1 - 3) / J
    return np.where(x > 0, mu / 2 / np.where(x > 0, x, 1.0), np.nan), 0 * I1


NEO = Invariant("neo-Hookean", ["mu"],
                lambda p, I1, I2: p[0] / 2 * (I1 - 3),
                lambda p, I1, I2: (p[0] / 2 + 0 * I1, 0 * I1),
                lambda p: p[0])
MR = Invariant("Mooney-Rivlin", ["C10", "C01"],
               lambda p, I1, I2: p[0] * (I1 - 3) + p[1] * (I2 - 3),
               lambda p, I1, I2: (p[0] + 0 * I1, p[1] + 0 * I1),
               lambda p: 2 * (p[0] + p[1]))
YEOH = Invariant("Yeoh", ["C10", "C20", "C30"],
                 lambda p, I1, I2: p[0] * (I1 - 3) + p[1] * (I1 - 3) ** 2 + p[2] * (I1 - 3) ** 3,
                 lambda p, I1, I2: (p[0] + 2 * p[1] * (I1 - 3) + 3 * p[2] * (I1 - 3) ** 2, 0 * I1),
                 lambda p: 2 * p[0])
GENT = Invariant("Gent", ["mu", "J_lim"], _gent_W, _gent_dW, lambda p: p[0])


class Ogden:
    """p = [mu_1..mu_N, alpha_1..alpha_N], deasim's convention W = sum mu/alpha (...)."""

    def __init__(self, n):
        self.n = n
        self.name = f"Ogden N={n}"
        self.pnames = [f"mu{i+1}" for i in range(n)] + [f"alpha{i+1}" for i in range(n)]

    def split(self, p):
        p = np.asarray(p, dtype=float)
        return p[: self.n], p[self.n:]

    def energy(self, p, l1, l2, l3):
        mu, al = self.split(p)
        return sum(m / a * (l1**a + l2**a + l3**a - 3) for m, a in zip(mu, al))

    def stress(self, p, mode, lam):
        l1, l2, l3 = stretches(mode, lam)
        mu, al = self.split(p)
        return sum(m * (l1**a - l3**a) for m, a in zip(mu, al)) / l1

    def mu0(self, p):
        mu, al = self.split(p)
        return float(np.sum(mu * al) / 2)

    def stable_terms(self, p):
        mu, al = self.split(p)
        return bool(np.all(mu * al > 0))


# ------------------------------------------------- check closed forms vs W
def path_stress_from_W(law, p, mode, lam, h=1e-6):
    """Nominal stress from the work done along the path: UT and PS: dW/dL; ET: (1/2) dW/dL."""
    Wp = law.energy(p, *stretches(mode, lam * (1 + h)))
    Wm = law.energy(p, *stretches(mode, lam * (1 - h)))
    d = (Wp - Wm) / (2 * h * lam)
    return d / 2 if mode == "ET" else d


def self_check():
    lam = np.linspace(1.05, 4.4, 12)
    cases = [(NEO, [4e5]), (MR, [1.8e5, 1.5e4]), (YEOH, [1.9e5, -1.5e3, 40.0]),
             (GENT, [4e5, 90.0]), (Ogden(3), [6.3e5, 1.2e3, -1e4, 1.3, 5.0, -2.0])]
    worst = 0.0
    for law, p in cases:
        for m in MODES:
            a = law.stress(p, m, lam)
            b = path_stress_from_W(law, p, m, lam)
            worst = max(worst, float(np.max(np.abs(a - b) / np.abs(a))))
    assert worst < 1e-6, worst
    return worst


# ------------------------------------------------------------ measures
def measures(law, p, data):
    out = {}
    all_r, all_e = [], []
    for m in MODES:
        lam, P = data[m]
        Pm = law.stress(p, m, lam)
        r = Pm / P - 1
        e = Pm - P
        out[m] = dict(rel=np.sqrt(np.mean(r**2)), abs=np.sqrt(np.mean(e**2)),
                      R2=1 - np.sum(e**2) / np.sum((P - P.mean()) ** 2))
        all_r.append(r)
        all_e.append(e)
    out["overall"] = np.sqrt(np.mean([out[m]["rel"] ** 2 for m in MODES]))
    out["pooled"] = np.sqrt(np.mean(np.concatenate(all_r) ** 2))
    out["abs"] = np.sqrt(np.mean(np.concatenate(all_e) ** 2))
    return out


def residuals(law, p, data):
    res = []
    for m in MODES:
        lam, P = data[m]
        r = law.stress(p, m, lam) / P - 1
        res.append(r / np.sqrt(len(P)))
    r = np.concatenate(res) / np.sqrt(3.0)
    return np.where(np.isfinite(r), r, 1e3)


# ------------------------------------------------------------- fitting
def fit_invariant(law, x0s, to_p, data):
    best = None
    for x0 in x0s:
        s = least_squares(lambda x: residuals(law, to_p(x), data), x0, method="lm",
                          xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=20000)
        if best is None or s.cost < best.cost:
            best = s
    return to_p(best.x)


def fit_ogden(n, data, starts, rng):
    law = Ogden(n)
    results = []
    for _ in range(starts):
        al = rng.uniform(-8, 8, n)
        al = np.where(np.abs(al) < 0.3, 0.3 * np.sign(al + 1e-12), al)
        mu = 2 * 4.2e5 / n / al * rng.uniform(0.2, 1.5, n)  # each term ~ a share of mu0
        x0 = np.concatenate([mu / 1e5, al])
        try:
            s = least_squares(lambda x: residuals(law, np.concatenate([x[:n] * 1e5, x[n:]]), data),
                              x0, method="trf", bounds=([-np.inf] * n + [-30] * n, [np.inf] * n + [30] * n),
                              xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=4000)
        except (ValueError, FloatingPointError):
            continue
        p = np.concatenate([s.x[:n] * 1e5, s.x[n:]])
        if np.all(np.isfinite(p)) and np.all(np.abs(p[n:]) > 1e-6):
            results.append((2 * s.cost, p))
    results.sort(key=lambda t: t[0])
    best = results[0][1]
    stable = [p for c, p in results if law.stable_terms(p)]
    return law, best, (stable[0] if stable else None), len(results)


# ----------------------------------------------------------- printing
def fmt(v):
    return f"{v:.6g}"


def params_str(law, p):
    return ", ".join(f"{k} = {fmt(v)}" + ("" if k.startswith("alpha") or k == "J_lim" else " Pa")
                     for k, v in zip(law.pnames, p))


def sort_ogden(law, p):
    if isinstance(law, Ogden):
        mu, al = law.split(p)
        k = np.argsort(-np.abs(mu * al))
        return np.concatenate([mu[k], al[k]])
    return np.asarray(p, dtype=float)


def main():
    np.seterr(all="ignore")
    data = load()
    worst = self_check()
    rng = np.random.default_rng(20260515)
    KG = 98066.5

    published = [
        ("P1", "Ogden 1972 as commonly quoted in MPa (0.63, 0.0012, -0.01; 1.3, 5.0, -2.0), "
               "read in W = Σ μᵢ/αᵢ(…) (Ogden's and deasim's convention)",
         Ogden(3), [0.63e6, 0.0012e6, -0.01e6, 1.3, 5.0, -2.0]),
        ("P2", "the same quoted numbers read in W = Σ 2μᵢ/αᵢ²(…) (i.e. μᵢ' = 2μᵢ/αᵢ in deasim's convention)",
         Ogden(3), [2 * 0.63e6 / 1.3, 2 * 0.0012e6 / 5.0, 2 * -0.01e6 / -2.0, 1.3, 5.0, -2.0]),
        ("P3", "Ogden 1972 in its original kgf/cm² (6.3, 0.012, -0.1) × 98066.5 Pa, W = Σ μᵢ/αᵢ(…)",
         Ogden(3), [6.3 * KG, 0.012 * KG, -0.1 * KG, 1.3, 5.0, -2.0]),
        ("P4", "Chongran-Zhao/Hyperelastic-fitting Ogden_vs_GS.m, 3-term Ogden (MPa, P = Σ μᵢ(λ^(αᵢ-1) - …), "
               "i.e. deasim's convention; absolute least squares on that repo's own Treloar table)",
         Ogden(3), [4.05965e5, -1.879932e3, 1.822613, 1.819059, -2.595254, 8.189521]),
        ("P5", "same file, 2-term Ogden",
         Ogden(2), [-1.512367e6, 6.220023e3, -4.865593e-1, 4.336023]),
    ]

    # fits
    Jmin = max(float(np.max(stretches(m, data[m][0])[0] ** 2 + stretches(m, data[m][0])[1] ** 2
                            + stretches(m, data[m][0])[2] ** 2 - 3)) for m in MODES)
    fits = []
    fits.append(("F-NH", NEO, fit_invariant(NEO, [[4.0]], lambda x: np.array([x[0] * 1e5]), data)))
    fits.append(("F-MR", MR, fit_invariant(MR, [[2.0, 0.1], [1.0, 1.0]], lambda x: np.array(x) * 1e5, data)))
    fits.append(("F-Yeoh", YEOH, fit_invariant(YEOH, [[2.0, -0.01, 0.0001], [1.5, 0.0, 0.0]],
                                               lambda x: np.array([x[0] * 1e5, x[1] * 1e3, x[2] * 1e1]), data)))
    fits.append(("F-Gent", GENT, fit_invariant(GENT, [[4.0, np.log(30.0)], [3.0, np.log(5.0)], [4.0, np.log(300.0)]],
                                               lambda x: np.array([x[0] * 1e5, Jmin + np.exp(x[1])]), data)))
    ogden_notes = []
    for n, starts in ((1, 40), (2, 200), (3, 400)):
        law, best, stable, ok = fit_ogden(n, data, starts, rng)
        fits.append((f"F-Ogden{n}", law, sort_ogden(law, best)))
        note = f"Ogden N={n}: {ok}/{starts} starts converged"
        if not law.stable_terms(best):
            if stable is not None:
                fits.append((f"F-Ogden{n}-s", law, sort_ogden(law, stable)))
                note += "; best fit has a term with μᵢαᵢ ≤ 0, so the best fit with every μᵢαᵢ > 0 is also listed (-s)"
            else:
                note += "; no start gave every μᵢαᵢ > 0"
        ogden_notes.append(note)

    # ----- output
    print("# Reference fits on Treloar (1944)\n")
    print("Generated by `reference_fits.py` (numpy/scipy) from `uniaxial.csv`, `equibiaxial.csv`, "
          "`pure_shear.csv` "
          f"({len(data['UT'][0])} + {len(data['ET'][0])} + {len(data['PS'][0])} points). "
          "Stresses are nominal (first Piola–Kirchhoff), Pa. Conventions and error measures: "
          "see the docstring of `reference_fits.py`; relative error is P_model/P_data − 1. "
          "The F-rows minimise the overall relative RMS (each mode weighted equally), "
          "so that is the column deasim's fit must match or beat.\n")
    print(f"Closed-form stresses agree with dW/dλ along each path to {worst:.1e} (relative).\n")

    rows = [(t, law, p) for t, _, law, p in published] + fits
    print("## Errors\n")
    print("| fit | law | rel RMS UT | rel RMS ET | rel RMS PS | **overall rel RMS** | pooled rel RMS "
          "| abs RMS UT (kPa) | abs RMS ET (kPa) | abs RMS PS (kPa) | abs RMS all (kPa) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    M = {}
    for tag, law, p in rows:
        q = measures(law, p, data)
        M[tag] = q
        print(f"| {tag} | {law.name} | {q['UT']['rel']:.4f} | {q['ET']['rel']:.4f} | {q['PS']['rel']:.4f} "
              f"| **{q['overall']:.4f}** | {q['pooled']:.4f} | {q['UT']['abs']/1e3:.2f} | {q['ET']['abs']/1e3:.2f} "
              f"| {q['PS']['abs']/1e3:.2f} | {q['abs']/1e3:.2f} |")

    print("\n## R², small-strain shear modulus, Ogden term stability\n")
    print("| fit | law | R² UT | R² ET | R² PS | μ₀ (kPa) | every μᵢαᵢ > 0 |")
    print("|---|---|---|---|---|---|---|")
    for tag, law, p in rows:
        q = M[tag]
        st = ("yes" if law.stable_terms(p) else "**no**") if isinstance(law, Ogden) else "n/a"
        print(f"| {tag} | {law.name} | {q['UT']['R2']:.5f} | {q['ET']['R2']:.5f} | {q['PS']['R2']:.5f} "
              f"| {law.mu0(p)/1e3:.2f} | {st} |")

    print("\n## Parameters (deasim's parameterisation)\n")
    for tag, desc, law, p in published:
        print(f"- **{tag}** — {desc}: {params_str(law, p)}")
    for tag, law, p in fits:
        print(f"- **{tag}** — fitted here: {params_str(law, p)}")
    print(f"\nGent: J_lim is kept above max(I₁ − 3) on the data = {Jmin:.4f} (uniaxial, λ = 7.6).")
    print("Ogden starts: αᵢ uniform in [−8, 8], μᵢ sharing μ₀ ≈ 420 kPa; αᵢ bounded to [−30, 30]; "
          "seed 20260515. " + "; ".join(ogden_notes) + ".")
    print("Ogden fits are not unique: other starts reach nearly the same error with different parameters; "
          "compare errors, not parameters.")


if __name__ == "__main__":
    sys.exit(main())

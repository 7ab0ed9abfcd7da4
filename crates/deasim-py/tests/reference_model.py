"""Independent reference model of deasim's 1-DOF equi-biaxial DEA (pure numpy + scipy).

Written from the documentation only (docs/model.md, docs/physics-beyond-the-paper.md,
README.md), not from the Rust sources. Numeric facts copied from the sources:

* Material presets (crates/deasim/src/physics/material/mod.rs, Table A2 of the paper):
    VHB4910 : rho = 960 kg/m^3,  eps_r = 4.7, eps0 = 8.85e-12 F/m,
              Ogden mu = (3.0e4, -1.5e4) Pa, alpha = (5.3, -3.8)
    PDMS-SC1: rho = 1020 kg/m^3, eps_r = 2.7, eps0 = 8.85e-12 F/m,
              Ogden mu = (2.5e4, -1.0e4) Pa, alpha = (6.0, -4.0)
    PDMS-SC2: rho = 1000 kg/m^3, eps_r = 2.7, eps0 = 8.854e-12 F/m,
              Ogden mu = (1.8e4, -0.45e4) Pa, alpha = (5.0, -3.5)
  (epsilon = eps0 * eps_r, each material with its own eps0.)

* Waveforms w(t) (crates/deasim/src/physics/drive.rs), phase p = f*t:
    sine     : sin(2 pi p)                       smooth
    square   : +1 if frac(p) < 1/2 else -1       jumps at p = k/2 (w(0) = +1)
    triangle : (2/pi) asin(sin 2 pi p)           kinks at p = 1/4 + k/2
    sawtooth : 2 (p - floor(p + 1/2))            jumps at p = 1/2 + k
    dc       : 1 for t >= 0
  The nominal field is E(t) = V0 w(t) / H0 (V0 = one-eighth-model voltage).

Model (docs/model.md), lam = thickness stretch, A = H0^2/L0^2, B = 6/(rho L0^2):

    lam'' = (3/2) lam'^2 / (lam (1 + 2 A lam^3))
            - B lam^3/(1 + 2 A lam^3) * [W'(lam) + eps E^2/lam^3 + q lam^(-3/2)]
            - c lam'                                   (viscous damping)

    W'(lam) = sum mu_i (lam^(a_i - 1) - lam^(-(a_i + 2)/2))
    q = s(lam_p) = sum mu_i (lam_p^(a_i - 1) - lam_p^(-2 a_i - 1))   (dead-load), 0 (released)
    y(0) = (lam_p^-2, 0)

Damping: c = damping_coefficient if given (> 0), else c = 2 zeta omega_n, with omega_n the
linearised natural frequency at zero field about the equilibrium lam_e (lam_p^-2 under dead
load, 1 when released):
    omega_n^2 = B lam_e^3/(1 + 2 A lam_e^3) * (W''(lam_e) - (3/2) q lam_e^(-5/2)).
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

MATERIALS = {
    "VHB4910": dict(rho=960.0, eps_r=4.7, eps0=8.85e-12, mu=(3.0e4, -1.5e4), alpha=(5.3, -3.8)),
    "PDMS-SC1": dict(rho=1020.0, eps_r=2.7, eps0=8.85e-12, mu=(2.5e4, -1.0e4), alpha=(6.0, -4.0)),
    "PDMS-SC2": dict(rho=1000.0, eps_r=2.7, eps0=8.854e-12, mu=(1.8e4, -0.45e4), alpha=(5.0, -3.5)),
}

_ALIASES = {"VHB4910": "VHB4910", "VHB": "VHB4910", "PDMSSC1": "PDMS-SC1", "PDMS1": "PDMS-SC1",
            "PDMSSC2": "PDMS-SC2", "PDMS2": "PDMS-SC2"}


def material(name):
    key = "".join(c for c in str(name).upper() if c.isalnum())
    if key not in _ALIASES:
        raise ValueError(f"unknown material {name!r}")
    return MATERIALS[_ALIASES[key]]


# --- Ogden law on the equi-biaxial thickness path -------------------------------------------

def W(lam, mu, alpha):
    return sum(m / a * (2.0 * lam ** (-a / 2.0) + lam ** a - 3.0) for m, a in zip(mu, alpha))


def dW(lam, mu, alpha):
    return sum(m * (lam ** (a - 1.0) - lam ** (-(a + 2.0) / 2.0)) for m, a in zip(mu, alpha))


def d2W(lam, mu, alpha):
    return sum(m * ((a - 1.0) * lam ** (a - 2.0) + (a + 2.0) / 2.0 * lam ** (-(a + 4.0) / 2.0))
               for m, a in zip(mu, alpha))


def prestress(lam_p, mu, alpha):
    """Equi-biaxial nominal pre-stress s(lam_p), Pa."""
    return sum(m * (lam_p ** (a - 1.0) - lam_p ** (-2.0 * a - 1.0)) for m, a in zip(mu, alpha))


# --- waveforms --------------------------------------------------------------------------------

def _breakpoints(waveform, f, t0, t1):
    """Times in (t0, t1) where w(t) is not smooth."""
    if waveform in ("sine", "dc"):
        return []
    offset, spacing = {"square": (0.0, 0.5), "triangle": (0.25, 0.5), "sawtooth": (0.5, 1.0)}[waveform]
    k = math.floor((f * t0 - offset) / spacing) + 1
    out = []
    while True:
        b = (offset + k * spacing) / f
        if b >= t1:
            break
        if b > t0:
            out.append(b)
        k += 1
    return out


def _shape_on_piece(waveform, f, t, tmid):
    """w(t) using the smooth formula of the piece that contains tmid."""
    p = f * t
    if waveform == "sine":
        return math.sin(2.0 * math.pi * p)
    if waveform == "dc":
        return 1.0
    pm = f * tmid
    if waveform == "square":
        return 1.0 if (pm - math.floor(pm)) < 0.5 else -1.0
    if waveform == "triangle":
        # On the piece containing tmid the triangle is linear: continue that line.
        m = math.floor(2.0 * pm + 0.5)           # piece index (kinks at p = 1/4 + k/2)
        sign = 1.0 if m % 2 == 0 else -1.0
        return sign * (4.0 * p - 2.0 * m)
    if waveform == "sawtooth":
        m = math.floor(pm + 0.5)
        return 2.0 * (p - m)
    raise ValueError(f"unknown waveform {waveform!r}")


def shape(waveform, f, t):
    """Plain waveform value w(t) (value after the jump at a discontinuity)."""
    p = f * t
    if waveform == "sine":
        return math.sin(2.0 * math.pi * p)
    if waveform == "dc":
        return 1.0
    if waveform == "square":
        return 1.0 if (p - math.floor(p)) < 0.5 else -1.0
    if waveform == "triangle":
        return 2.0 / math.pi * math.asin(math.sin(2.0 * math.pi * p))
    if waveform == "sawtooth":
        return 2.0 * (p - math.floor(p + 0.5))
    raise ValueError(f"unknown waveform {waveform!r}")


# --- model ------------------------------------------------------------------------------------

def parameters(material_name="VHB4910", prestretch=1.6, preload="dead-load", length=0.04,
               thickness=1e-3, damping_ratio=0.0, damping_coefficient=0.0):
    mat = material(material_name)
    mu, alpha = mat["mu"], mat["alpha"]
    eps = mat["eps0"] * mat["eps_r"]
    A = thickness ** 2 / length ** 2
    B = 6.0 / (mat["rho"] * length ** 2)
    s = prestress(prestretch, mu, alpha)
    if preload == "dead-load":
        q, lam_e = s, prestretch ** -2
    elif preload == "released":
        q, lam_e = 0.0, 1.0
    else:
        raise ValueError(f"unknown preload {preload!r}")
    omega_n = math.sqrt(B * lam_e ** 3 / (1.0 + 2.0 * A * lam_e ** 3)
                        * (d2W(lam_e, mu, alpha) - 1.5 * q * lam_e ** -2.5))
    if damping_coefficient and damping_ratio:
        raise ValueError("give damping_ratio or damping_coefficient, not both")
    c = damping_coefficient if damping_coefficient else 2.0 * damping_ratio * omega_n
    return dict(mu=mu, alpha=alpha, eps=eps, A=A, B=B, q=q, s=s, rho=mat["rho"],
                lam0=prestretch ** -2, lam_e=lam_e, omega_n=omega_n, c=c)


def acceleration(lam, dlam, E, P):
    g = 1.0 + 2.0 * P["A"] * lam ** 3
    bracket = dW(lam, P["mu"], P["alpha"]) + P["eps"] * E * E / lam ** 3 + P["q"] * lam ** -1.5
    return 1.5 * dlam * dlam / (lam * g) - P["B"] * lam ** 3 / g * bracket - P["c"] * dlam


def reference(material="VHB4910", prestretch=1.6, preload="dead-load", length=0.04, thickness=1e-3,
              voltage=1e4, frequency=10.0, waveform="sine", duration=0.5, damping_ratio=0.0,
              damping_coefficient=0.0, t_eval=None, rtol=1e-12, atol=1e-14):
    """Returns (t, lam, dlam_dt) from scipy.integrate.solve_ivp DOP853 of the 1-DOF model.

    Non-smooth waveforms are integrated piecewise between their breakpoints, each piece with
    the smooth formula of that piece (so the integrator never steps across a jump or kink).
    """
    waveform = waveform.lower()
    P = parameters(material, prestretch, preload, length, thickness, damping_ratio,
                   damping_coefficient)
    V0, H0, f = float(voltage), float(thickness), float(frequency)
    if t_eval is None:
        n = int(round(duration / 1e-4))
        t_eval = np.arange(n + 1) * 1e-4
    t_eval = np.asarray(t_eval, dtype=float)

    edges = [0.0] + _breakpoints(waveform, f, 0.0, duration) + [float(duration)]
    y = np.array([P["lam0"], 0.0])
    lam_out = np.full(t_eval.shape, np.nan)
    dlam_out = np.full(t_eval.shape, np.nan)
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        tmid = 0.5 * (a + b)

        def rhs(t, yy, tmid=tmid):
            E = V0 * _shape_on_piece(waveform, f, t, tmid) / H0
            return [yy[1], acceleration(yy[0], yy[1], E, P)]

        last = i == len(edges) - 2
        mask = (t_eval >= a) & ((t_eval <= b) if last else (t_eval < b))
        # explicit small first step: scipy's first-step guess can overshoot to lam < 0
        h0 = min(b - a, 1e-3 / max(P["omega_n"], 1.0))
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True, first_step=h0)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        if mask.any():
            yy = sol.sol(t_eval[mask])
            lam_out[mask], dlam_out[mask] = yy[0], yy[1]
        y = sol.y[:, -1]
    return t_eval, lam_out, dlam_out


def energy(lam, dlam, E, P, length=0.04, thickness=1e-3):
    """T + U of the one-eighth model (J), for checks at constant field."""
    H0, L0 = thickness, length
    M = P["rho"] * H0 * L0 ** 4 * (1.0 + 2.0 * P["A"] * lam ** 3) / (6.0 * lam ** 3)
    U = H0 * L0 ** 2 * (W(lam, P["mu"], P["alpha"]) - P["eps"] * E ** 2 / (2.0 * lam ** 2)
                        - 2.0 * P["q"] * (lam ** -0.5 - 1.0))
    return 0.5 * M * dlam ** 2 + U


if __name__ == "__main__":
    P = parameters()
    print("s(1.6) VHB4910 = %.2f kPa, f_n = %.2f Hz" % (P["s"] / 1e3, P["omega_n"] / (2 * math.pi)))
    t, lam, dl = reference(duration=0.05)
    print(lam[-1], dl[-1])

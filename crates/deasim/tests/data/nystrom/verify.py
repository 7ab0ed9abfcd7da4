"""Exact verification of the Runge-Kutta-Nystrom tableaux in tableaux.py, and the
generator of the Rust coefficient table.

    python3 verify.py            # report the checks (exits 1 if one fails)
    python3 verify.py --write    # also rewrite crates/deasim/src/numerics/solver/nystrom/tableaux.rs
    python3 verify.py --check    # exit 1 if that file differs from what would be written

Standard library only: every check is exact arithmetic on fractions.Fraction (DPRKN6: on
x + y sqrt(8581), tableaux.Q).

Order conditions (Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., Sec. II.14). For
q'' = f(q) the Taylor series of the exact and of the numerical solution run over
special Nystrom trees (SN-trees) u: a fat root; fat vertices have any number of sons,
all meagre; a meagre vertex has no son or exactly one, fat. rho(u) counts all vertices.
The elementary weight of u at stage i is

    Phi_i(u) = prod over the meagre sons m of the root of
               c_i                        (m a leaf),
               sum_j a_ij Phi_j(u')       (m carrying the fat subtree u'),

and the exact solution's weight is th^(rho(u)-1) e(u) with e(leaf) = 1 per meagre leaf
and e = e(u') / (rho(u') (rho(u') + 1)) per meagre vertex over u' (the double integral
that a_ij stands for). A method has order p when

    sum_i bp_i Phi_i(u) = e(u) / rho(u)                    for rho(u) <= p      (velocity)
    sum_i b_i  Phi_i(u) = e(u) / (rho(u) (rho(u) + 1))     for rho(u) <= p - 1  (position)

A non-autonomous f(t, q) needs no more: t is the component with t'' = 0, which every
stage integrates exactly (its stage value is t0 + c_i h). The trees are generated here,
not typed in.
"""

import argparse
import math
import pathlib
import sys
from fractions import Fraction as F

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import tableaux as T  # noqa: E402

RUST_FILE = HERE.parents[2] / "src" / "numerics" / "solver" / "nystrom" / "tableaux.rs"

# DPRKN12's published coefficients are rationals close to (not equal to) the roots of
# the order conditions: residuals up to ~1e-53 are in the table itself.
DPRKN12_TOLERANCE = F(1, 10**45)


# --- SN-trees --------------------------------------------------------------------------

LEAF = ("m",)  # a meagre leaf


def meagre(u):
    """A meagre vertex carrying the fat tree u."""
    return ("m", u)


def fat(sons):
    """A fat vertex with the given meagre sons (order-independent)."""
    return ("f", tuple(sorted(sons, key=repr)))


def order(tree):
    if tree[0] == "m":
        return 1 if len(tree) == 1 else 1 + order(tree[1])
    return 1 + sum(order(s) for s in tree[1])


def sn_trees(max_order):
    """{n: list of the distinct fat-rooted SN-trees with n vertices}, n = 1..max_order."""
    fats = {1: [fat([])]}
    meagres = {1: [LEAF]}  # meagre subtrees by size
    for n in range(2, max_order + 1):
        meagres[n] = [meagre(u) for u in fats[n - 1]]
        # Multisets of meagre trees of total size n - 1, from a fixed order of all of
        # them (each multiset once: indices non-decreasing).
        pool = [(k, m) for k in range(1, n) for m in meagres[k]]
        found = []

        def extend(start, remaining, chosen):
            if remaining == 0:
                found.append(fat(chosen))
                return
            for idx in range(start, len(pool)):
                k, m = pool[idx]
                if k <= remaining:
                    extend(idx, remaining - k, chosen + [m])

        extend(0, n - 1, [])
        assert len(set(found)) == len(found)
        fats[n] = found
    return fats


def exact_weight(tree, memo={}):
    """e(tree): the exact solution's weight is th^(rho-1) e (fat) or th^rho e (meagre)."""
    if tree in memo:
        return memo[tree]
    if tree[0] == "m":
        if len(tree) == 1:
            e = F(1)
        else:
            r = order(tree[1])
            e = exact_weight(tree[1]) / (r * (r + 1))
    else:
        e = F(1)
        for s in tree[1]:
            e *= exact_weight(s)
    memo[tree] = e
    return e


# --- tableaux ----------------------------------------------------------------------------


def zero_like(v):
    return T.Q(0) if isinstance(v, T.Q) else F(0)


def is_zero(v):
    return v.is_zero() if isinstance(v, T.Q) else v == 0


def magnitude(v):
    """|v| as a float (a Q by its correctly rounded double)."""
    return abs(float(v))


class Tableau:
    def __init__(self, spec):
        self.spec = spec
        self.name = spec["name"]
        self.s = spec["stages"]
        self.p = spec["order"]
        self.phat = spec["embedded_order"]
        self.c = spec["c"]
        z = zero_like(self.c[1])
        self.zero = z
        self.a = [[spec["a"].get((i + 1, j + 1), z) for j in range(self.s)] for i in range(self.s)]
        self.b, self.bp = spec["b"], spec["bp"]
        self.bhat, self.bphat = spec["bhat"], spec["bphat"]
        self.memo = {}

    def with_a(self, replaced):
        spec = dict(self.spec)
        a = dict(spec["a"])
        a.update(replaced)
        spec["a"] = a
        return Tableau(spec)

    def psi(self, m):
        """Stage weights of a meagre subtree."""
        if len(m) == 1:
            return list(self.c)
        phi = self.phi(m[1])
        return [sum((self.a[i][j] * phi[j] for j in range(i)), self.zero) for i in range(self.s)]

    def phi(self, u):
        if u not in self.memo:
            w = [F(1)] * self.s
            for m in u[1]:
                ps = self.psi(m)
                w = [w[i] * ps[i] for i in range(self.s)]
            self.memo[u] = w
        return self.memo[u]


def dot(weights, phi, zero):
    return sum((weights[i] * phi[i] for i in range(len(phi))), zero)


def residuals(tab, weights, kind, trees):
    """Residuals of the velocity ('v') or position ('q') conditions of the given trees."""
    out = []
    for u in trees:
        r = order(u)
        e = exact_weight(u)
        target = e / r if kind == "v" else e / (r * (r + 1))
        out.append(dot(weights, tab.phi(u), tab.zero) - target)
    return out


def summary(res, tol):
    """(number of conditions, largest |residual|, number exactly 0, number above tol)."""
    largest = max((magnitude(x) for x in res), default=0.0)
    exact = sum(1 for x in res if is_zero(x))
    failing = sum(1 for x in res if not passes(x, tol))
    return len(res), largest, exact, failing


def passes(x, tol):
    if tol == 0:
        return is_zero(x)
    if isinstance(x, T.Q):
        lo, hi = x.bounds(256)
        return max(abs(lo), abs(hi)) <= tol
    return abs(x) <= tol


def tolerance(tab):
    return DPRKN12_TOLERANCE if tab.name == "DPRKN12" else F(0)


def check_pair(tab, weights_q, weights_v, p, trees, tol, lines, label):
    """Checks the conditions of orders 1..p+1 for one pair of weights; returns
    (all of 1..p hold, some condition of order p+1 fails)."""
    ok = True
    lines.append(f"  {label} weights, order conditions (velocity: rho = k; position: rho = k - 1):")
    fails_next = False
    for k in range(1, p + 2):
        rv = residuals(tab, weights_v, "v", trees[k])
        rq = residuals(tab, weights_q, "q", trees[k - 1]) if k > 1 else []
        nv, lv, ev, fv = summary(rv, tol)
        nq, lq, eq, fq = summary(rq, tol)
        tag = "" if k <= p else "   <- order p+1: must fail"
        lines.append(
            f"    order {k:2}: {nv:4} velocity + {nq:4} position conditions, "
            f"largest residual {max(lv, lq):.3e}, exactly zero {ev + eq}/{nv + nq}, "
            f"failing {fv + fq}{tag}"
        )
        if k <= p:
            ok = ok and fv + fq == 0
        else:
            fails_next = fv + fq > 0
    return ok, fails_next


def check_row_sums(tab, tol, lines):
    worst = 0.0
    bad = []
    for i in range(tab.s):
        r = sum(tab.a[i], tab.zero) - tab.c[i] * tab.c[i] / 2
        worst = max(worst, magnitude(r))
        if not passes(r, tol):
            bad.append(i + 1)
    lines.append(
        f"  row sums sum_j a_ij = c_i^2/2: {tab.s} rows, largest residual {worst:.3e}"
        + (f", FAILING in rows {bad}" if bad else "")
    )
    return not bad


def fsal(tab):
    """Whether the last stage is f(t0 + h, q1): c_s = 1, a_s = b, b_s = 0."""
    last = tab.s - 1
    return (
        tab.c[last] == 1
        and all(tab.a[last][j] == tab.b[j] for j in range(tab.s))
        and is_zero(tab.b[last])
    )


def check_dense(tab, trees, lines):
    """DPRKN6's continuous extension: b_i(th), bp_i(th) polynomials in th. Conditions as
    polynomial identities in th: sum_i b_i(th) Phi_i(u) = e th^(rho-1) / (rho (rho+1)) and
    sum_i bp_i(th) Phi_i(u) = e th^(rho-1) / rho. Returns (position order, velocity order)."""
    db, dbp = tab.spec["dense_b"], tab.spec["dense_bp"]
    deg = len(db[0])
    # At th = 1 the extension must reproduce the step's own weights.
    ends = all(sum(db[i], tab.zero) == tab.b[i] and sum(dbp[i], tab.zero) == tab.bp[i] for i in range(tab.s))
    orders = {}
    for kind, coef in (("q", db), ("v", dbp)):
        reached = 0
        for n in range(1, max(trees) + 1):
            good = True
            for u in trees[n]:
                phi = tab.phi(u)
                e = exact_weight(u)
                target = e / n if kind == "v" else e / (n * (n + 1))
                for k in range(max(deg, n)):
                    lhs = sum((coef[i][k] * phi[i] for i in range(tab.s)), tab.zero) if k < deg else tab.zero
                    rhs = target if k == n - 1 else 0
                    if not is_zero(lhs - rhs):
                        good = False
            if not good:
                break
            reached = n
        orders[kind] = reached
    # Local error O(h^(k+1)) in q needs the position trees rho <= k - 1; in v, rho <= k.
    q_order, v_order = orders["q"] + 1, orders["v"]
    # v(th) is the time derivative of q(th): d/dth (th^2 b_i(th)) = th bp_i(th), i.e. the
    # th^k coefficient of bp_i is (k + 2) times that of b_i.
    derivative = all(dbp[i][k] == (k + 2) * db[i][k] for i in range(tab.s) for k in range(deg))
    lines.append(
        f"  dense output (degree {deg + 1} in th): b_i(1) = b_i and bp_i(1) = bp_i: {ends}; "
        f"v(th) = dq/dt exactly: {derivative}; position order {q_order} (position conditions "
        f"up to rho = {orders['q']} hold identically in th, rho = {orders['q'] + 1} fails: local "
        f"error O(h^{q_order + 1})), velocity order {v_order} (rho = {v_order + 1} fails: "
        f"local error O(h^{v_order + 1}))"
    )
    return ends and derivative, q_order, v_order


def verify(lines, max_tree=None):
    """Runs every check; returns True when all pass. Appends the report to lines."""
    all_ok = True
    top = max_tree or 13
    trees = sn_trees(top)
    trees[0] = []
    counts = ", ".join(f"{n}: {len(trees[n])}" for n in range(1, top + 1))
    lines.append(f"SN-trees generated per order (rho = number of vertices): {counts}")
    for spec in (T.DPRKN6, T.DPRKN8, T.DPRKN12):
        tab = Tableau(spec)
        tol = tolerance(tab)
        lines.append("")
        lines.append(
            f"{tab.name}: {tab.s} stages, order {tab.p}, embedded order {tab.phat}; "
            + ("conditions must hold exactly" if tol == 0 else f"residuals accepted up to {float(tol):.0e}")
        )
        ok = check_row_sums(tab, tol, lines)
        lines.append(f"  FSAL (last stage = f(t0 + h, q1)): {fsal(tab)}")
        main_ok, main_teeth = check_pair(tab, tab.b, tab.bp, tab.p, trees, tol, lines, "main (b, bp)")
        emb_ok, emb_teeth = check_pair(tab, tab.bhat, tab.bphat, tab.phat, trees, tol, lines, "embedded (bhat, bphat)")
        ok = ok and main_ok and emb_ok and main_teeth and emb_teeth
        lines.append(
            f"  => order {tab.p} {'holds' if main_ok else 'FAILS'}, order {tab.p + 1} "
            f"{'fails (as it must)' if main_teeth else 'HOLDS (check has no teeth)'}; embedded order "
            f"{tab.phat} {'holds' if emb_ok else 'FAILS'}, {tab.phat + 1} "
            f"{'fails' if emb_teeth else 'HOLDS'}"
        )
        if "dense_b" in spec:
            ends, qo, vo = check_dense(tab, {n: trees[n] for n in range(1, tab.p + 2)}, lines)
            ok = ok and ends and qo == 6 and vo == 5
        if tab.name == "DPRKN6":
            wrong = dict(spec)
            wrong["c"] = list(spec["c"][:-1]) + [F(0)]
            bad = Tableau(wrong)
            r = residuals(bad, bad.bp, "v", trees[2])
            lines.append(
                f"  variant with c_6 = 0 (a public copy): velocity condition sum bp_i c_i = 1/2 "
                f"off by {magnitude(r[0]):.3e} -> rejected (the FSAL stage sits at t0 + h)"
            )
            ok = ok and not passes(r[0], 0)
        if tab.name == "DPRKN12":
            bad = tab.with_a(T.DPRKN12_CROUSE_A)
            rows = sorted({i for i, _ in T.DPRKN12_CROUSE_A})
            worst = max(magnitude(sum(bad.a[i - 1], bad.zero) - bad.c[i - 1] ** 2 / 2) for i in rows)
            rv = residuals(bad, bad.bp, "v", trees[3] + trees[4])
            lines.append(
                f"  variant with the {len(T.DPRKN12_CROUSE_A)} entries of DPRKN12_CROUSE_A: row sums of "
                f"rows {rows} off by up to {worst:.3e}, velocity conditions of order 3-4 off by up to "
                f"{max(magnitude(x) for x in rv):.3e} -> rejected"
            )
            ok = ok and worst > 1e-3
        all_ok = all_ok and ok
        lines.append(f"  {tab.name}: {'all checks pass' if ok else 'CHECKS FAIL'}")
    return all_ok


# --- the Rust table -------------------------------------------------------------------------


def lit(v):
    """The correctly rounded double of v, written with 17 significant digits."""
    x = float(v)
    if x == 0.0:
        return "0.0"
    m, e = f"{x:.16e}".split("e")
    return f"{m}e{int(e)}"


def rust_array(vals):
    return "[" + ", ".join(lit(v) for v in vals) + "]"


def rust_table():
    out = [
        "//! The coefficients of DPRKN6, DPRKN8 and DPRKN12: each the correctly rounded f64 of",
        "//! the exact value in `crates/deasim/tests/data/nystrom/tableaux.py`, written with 17",
        "//! significant digits.",
        "//!",
        "//! GENERATED by `crates/deasim/tests/data/nystrom/verify.py --write`, which first checks",
        "//! the order conditions exactly; do not edit (the Python test",
        "//! `test_nystrom_tableaux.py` fails when this file differs from the generator's).",
        "",
        "// 17 significant digits round-trip every f64; most values need fewer.",
        "#![allow(clippy::excessive_precision, clippy::unreadable_literal)]",
        "",
        "use super::Tableau;",
        "",
    ]
    for spec in (T.DPRKN6, T.DPRKN8, T.DPRKN12):
        tab = Tableau(spec)
        s = tab.s
        e = [tab.b[i] - tab.bhat[i] for i in range(s)]
        ep = [tab.bp[i] - tab.bphat[i] for i in range(s)]
        out.append(f"/// {tab.name}: order {tab.p}, embedded order {tab.phat}, {s} stages.")
        out.append(f"pub(super) const {tab.name}: Tableau<{s}> = Tableau {{")
        out.append(f"    order: {tab.p},")
        out.append(f"    embedded_order: {tab.phat},")
        out.append(f"    fsal: {'true' if fsal(tab) else 'false'},")
        out.append(f"    c: {rust_array(tab.c)},")
        out.append("    a: [")
        for i in range(s):
            out.append(f"        {rust_array(tab.a[i])},")
        out.append("    ],")
        out.append(f"    b: {rust_array(tab.b)},")
        out.append(f"    bp: {rust_array(tab.bp)},")
        out.append(f"    e: {rust_array(e)},")
        out.append(f"    ep: {rust_array(ep)},")
        out.append("};")
        out.append("")
        if "dense_b" in spec:
            deg = len(spec["dense_b"][0])
            for nm, key in (("B", "dense_b"), ("BP", "dense_bp")):
                out.append(
                    f"/// {tab.name}'s continuous extension: row i holds the coefficients of θ⁰…θ⁴ of "
                    + ("bᵢ(θ)." if nm == "B" else "b′ᵢ(θ).")
                )
                out.append(f"pub(super) const {tab.name}_DENSE_{nm}: [[f64; {deg}]; {s}] = [")
                for row in spec[key]:
                    out.append(f"    {rust_array(row)},")
                out.append("];")
                out.append("")
    return "\n".join(out)


def roundtrip_ok():
    """Every literal parses back to the double it stands for."""
    for spec in (T.DPRKN6, T.DPRKN8, T.DPRKN12):
        for v in list(spec["c"]) + list(spec["b"]) + list(spec["a"].values()):
            if float(lit(v)) != float(v):
                return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", action="store_true", help="rewrite the Rust table")
    ap.add_argument("--check", action="store_true", help="fail if the Rust table differs")
    args = ap.parse_args()
    lines = []
    ok = verify(lines) and roundtrip_ok()
    print("\n".join(lines))
    text = rust_table()
    if args.write:
        if not ok:
            print("not writing the Rust table: a check failed", file=sys.stderr)
            return 1
        RUST_FILE.parent.mkdir(parents=True, exist_ok=True)
        RUST_FILE.write_text(text)
        print(f"wrote {RUST_FILE}")
    if args.check:
        same = RUST_FILE.exists() and RUST_FILE.read_text() == text
        print(f"{RUST_FILE} {'matches' if same else 'DIFFERS FROM'} the generator")
        ok = ok and same
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

//! SMAA ([`deasim::design::acceptability`]) against references that do not use it: the
//! Dirichlet(1, …, 1) law of uniform simplex points (Beta(1, 4) marginals, their
//! covariance, a Kolmogorov–Smirnov test), acceptabilities equal to simplex volumes
//! computed in closed form, and the bookkeeping identities of the indices.

use approx::assert_abs_diff_eq;
use deasim::design::acceptability::{
    smaa, Scope, Smaa, SmaaSettings, WeightSampler, MIN_ACCEPTANCE,
};
use deasim::design::ranking::{rank, DesignSettings, Row, AXES};

fn row(id: usize, group: &str, v: [f64; AXES]) -> Row {
    Row {
        id,
        group: group.into(),
        label: format!("v{id}"),
        ok: true,
        values: v.map(Some),
    }
}

fn settings(samples: usize, seed: u64) -> SmaaSettings {
    SmaaSettings {
        samples,
        seed,
        ..Default::default()
    }
}

/// `N` binomial standard errors of a share p estimated from n draws (at least 1e-12).
fn tol(p: f64, n: usize, k: f64) -> f64 {
    (k * (p * (1.0 - p) / n as f64).sqrt()).max(1e-12)
}

fn draws(bounds: &[[f64; 2]; AXES], seed: u64, n: usize) -> Vec<[f64; AXES]> {
    let mut s = WeightSampler::new(bounds, seed).unwrap();
    (0..n).map(|_| s.draw().unwrap()).collect()
}

#[test]
fn simplex_draws_are_dirichlet_one() {
    let n = 40_000;
    let w = draws(&[[0.0, 1.0]; AXES], 7, n);
    for x in &w {
        assert!(x.iter().all(|v| (0.0..=1.0).contains(v)));
        assert_abs_diff_eq!(x.iter().sum::<f64>(), 1.0, epsilon = 1e-12);
    }
    for j in 0..AXES {
        let m: f64 = w.iter().map(|x| x[j]).sum::<f64>() / n as f64;
        let v: f64 = w.iter().map(|x| (x[j] - m).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Beta(1, 4): mean 1/5, variance αβ/((α+β)²(α+β+1)) = 4/150.
        // Standard errors: √(var/n) ≈ 8e-4 for the mean; the variance's, from the
        // fourth central moment, is about 2.4e-4 at this n.
        assert_abs_diff_eq!(m, 0.2, epsilon = 4e-3);
        assert_abs_diff_eq!(v, 4.0 / 150.0, epsilon = 1.2e-3);
        // Kolmogorov–Smirnov against F(x) = 1 − (1 − x)⁴; 1.95/√n is the α = 0.001
        // critical value.
        let mut xs: Vec<f64> = w.iter().map(|x| x[j]).collect();
        xs.sort_by(f64::total_cmp);
        let d = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = 1.0 - (1.0 - x).powi(4);
                (f - i as f64 / n as f64)
                    .abs()
                    .max(((i + 1) as f64 / n as f64 - f).abs())
            })
            .fold(0.0, f64::max);
        assert!(d < 1.95 / (n as f64).sqrt(), "axis {j}: KS D = {d}");
    }
    // Dirichlet(1⁵) covariance: −αᵢαⱼ/(α₀²(α₀+1)) = −1/150.
    let m: Vec<f64> = (0..AXES)
        .map(|j| w.iter().map(|x| x[j]).sum::<f64>() / n as f64)
        .collect();
    let c01 = w.iter().map(|x| (x[0] - m[0]) * (x[1] - m[1])).sum::<f64>() / (n - 1) as f64;
    assert_abs_diff_eq!(c01, -1.0 / 150.0, epsilon = 8e-4);
}

/// Two rows whose normalised indicators differ by d = r₁ − r₂ (each ±1 or 0: with
/// two rows, min–max normalisation gives the better row 1 and the worse 0, equal
/// values 1 both).
fn pair(a: [f64; AXES], b: [f64; AXES]) -> Vec<Row> {
    vec![row(1, "p", a), row(2, "p", b)]
}

fn first(s: &Smaa, id: usize) -> f64 {
    s.groups[0]
        .rows
        .iter()
        .find(|r| r.id == id)
        .unwrap()
        .first_rank()
}

#[test]
fn acceptability_is_the_simplex_volume_where_a_row_wins() {
    let n = 100_000;
    let design = DesignSettings::default();
    // Better As (larger is better) only: row 1 wins for every w with w_As > 0.
    let one_axis = pair([2.0, 1.0, 1.0, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0, 1.0]);
    let s = smaa(&one_axis, &design, &settings(n, 1)).unwrap();
    assert_eq!(first(&s, 1), 1.0);
    assert_eq!(first(&s, 2), 0.0);
    // Row 1 better on As, row 2 better (smaller) on Mp: w·d = w_As − w_Mp; by the
    // symmetry of the simplex the volume where it is > 0 is 1/2.
    let opposite = pair([2.0, 2.0, 1.0, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0, 1.0]);
    let s = smaa(&opposite, &design, &settings(n, 2)).unwrap();
    assert_abs_diff_eq!(first(&s, 1), 0.5, epsilon = tol(0.5, n, 4.0));
    // Row 1 better on As only, row 2 better on the other four: w·d = 2 w_As − 1,
    // so row 1 wins where w_As > 1/2: P = (1 − 1/2)⁴ = 1/16 (Beta(1, 4) tail).
    let one_against_four = pair([2.0, 1.0, 1.0, 1.0, 1.0], [1.0, 0.0, 0.0, 2.0, 0.0]);
    let s = smaa(&one_against_four, &design, &settings(n, 3)).unwrap();
    assert_abs_diff_eq!(first(&s, 1), 1.0 / 16.0, epsilon = tol(1.0 / 16.0, n, 4.0));
    assert_abs_diff_eq!(first(&s, 2), 15.0 / 16.0, epsilon = tol(1.0 / 16.0, n, 4.0));
    // Its central weights: E[w | w_As > 1/2]; w_As given that is uniform-tail
    // Beta(1, 4) with mean 1/2 + (1/2)/5 = 0.6.
    let cw = s.groups[0].rows[0].central_weights.unwrap();
    assert_abs_diff_eq!(cw[0], 0.6, epsilon = 5e-3);
    assert_abs_diff_eq!(cw.iter().sum::<f64>(), 1.0, epsilon = 1e-12);
    // Without noise there are no confidence factors.
    assert!(s.groups[0].rows.iter().all(|r| r.confidence.is_none()));
}

#[test]
fn a_dominated_row_is_never_first() {
    let design = DesignSettings::default();
    let rows = vec![
        row(1, "p", [2.0, 1.0, 1.0, 1.2, 0.8]),
        row(2, "p", [1.5, 2.0, 2.0, 1.1, 0.9]), // worse than 1 on every axis
        row(3, "p", [1.0, 0.5, 3.0, 1.3, 0.95]),
    ];
    let s = smaa(&rows, &design, &settings(20_000, 4)).unwrap();
    let dominated = &s.groups[0].rows[1];
    assert_eq!(dominated.id, 2);
    assert_eq!(dominated.first_rank(), 0.0);
    assert!(dominated.central_weights.is_none());
    // Row 1 beats it in every draw, so it is never above row 1: never first, and
    // last whenever row 3 beats it.
    assert!(dominated.mean_rank >= 2.0);
}

/// Row 1 wins where w_As > 1/2 (see above): the probability under bounds follows
/// from the Beta(1, 4) law of the unbounded spacing s_As.
#[test]
fn lower_bounds_are_exact_and_upper_bounds_reject() {
    let n = 100_000;
    let design = DesignSettings::default();
    let rows = pair([2.0, 1.0, 1.0, 1.0, 1.0], [1.0, 0.0, 0.0, 2.0, 0.0]);
    let run = |spec: &str, seed: u64| {
        let mut st = settings(n, seed);
        st.set_bounds(spec).unwrap();
        smaa(&rows, &design, &st).unwrap()
    };
    // w_As ≥ 0.5: always first, no draw rejected.
    let s = run("As=0.5..", 5);
    assert_eq!(first(&s, 1), 1.0);
    assert_eq!(s.attempts, n as u64);
    // w = lo + 0.8 s with lo_As = 0.2: w_As > 1/2 ⇔ s_As > 0.375, P = 0.625⁴.
    let s = run("As=0.2..1", 6);
    let p = 0.625f64.powi(4);
    assert_abs_diff_eq!(first(&s, 1), p, epsilon = tol(p, n, 4.0));
    assert_eq!(s.attempts, n as u64);
    // lo_Mp = 0.2: w_As = 0.8 s_As > 1/2 ⇔ s_As > 0.625, P = 0.375⁴.
    let s = run("Mp=0.2..", 7);
    let p = 0.375f64.powi(4);
    assert_abs_diff_eq!(first(&s, 1), p, epsilon = tol(p, n, 4.0));
    // w_As ≤ 0.4: never first.
    let s = run("As=..0.4", 8);
    assert_eq!(first(&s, 1), 0.0);
    assert!(s.attempts > n as u64);
    // w_As ≤ 0.6: P(1/2 < w_As ≤ 0.6) / P(w_As ≤ 0.6) = (0.5⁴ − 0.4⁴)/(1 − 0.4⁴).
    let s = run("As=0..0.6", 9);
    let p = (0.5f64.powi(4) - 0.4f64.powi(4)) / (1.0 - 0.4f64.powi(4));
    assert_abs_diff_eq!(first(&s, 1), p, epsilon = tol(p, n, 4.0));
}

#[test]
fn draws_honour_their_bounds() {
    let mut st = SmaaSettings::default();
    st.set_bounds("As=0.1..0.5,Mp=0.05..0.3").unwrap();
    st.set_bounds("Ts=..0.25").unwrap();
    let w = draws(&st.bounds, 11, 20_000);
    for x in &w {
        assert_abs_diff_eq!(x.iter().sum::<f64>(), 1.0, epsilon = 1e-12);
        for (j, [lo, hi]) in st.bounds.iter().enumerate() {
            assert!(
                *lo <= x[j] && x[j] <= *hi,
                "w[{j}] = {} not in [{lo}, {hi}]",
                x[j]
            );
        }
    }
    // The bounds bind: some draws come close to them.
    assert!(w.iter().any(|x| x[0] > 0.45) && w.iter().any(|x| x[0] < 0.12));
}

#[test]
fn same_seed_same_bits_other_seed_other_numbers() {
    let design = DesignSettings::default();
    let rows = vec![
        row(1, "a", [2.0, 1.0, 1.0, 1.2, 0.8]),
        row(2, "a", [1.5, 0.5, 2.0, 1.1, 0.9]),
        row(3, "a", [1.0, 0.2, 3.0, 1.3, 0.95]),
        row(4, "b", [1.8, 0.9, 1.5, 1.25, 0.85]),
        row(5, "b", [1.2, 0.1, 0.5, 1.15, 0.7]),
    ];
    let bits = |s: &Smaa| -> Vec<u64> {
        s.groups
            .iter()
            .chain(std::iter::once(&s.global))
            .flat_map(|g| g.rows.iter())
            .flat_map(|r| {
                r.rank_acceptability
                    .iter()
                    .copied()
                    .chain(r.central_weights.into_iter().flatten())
                    .chain(r.confidence)
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    for noise in [None, Some(0.1)] {
        let mut st = settings(5_000, 42);
        st.indicator_noise = noise;
        let a = smaa(&rows, &design, &st).unwrap();
        let b = smaa(&rows, &design, &st).unwrap();
        assert_eq!(bits(&a), bits(&b));
        st.seed = 43;
        let c = smaa(&rows, &design, &st).unwrap();
        assert_ne!(bits(&a), bits(&c));
    }
    // The weights of one seed do not depend on the noise being on.
    let mut quiet = WeightSampler::new(&[[0.0, 1.0]; AXES], 42).unwrap();
    let w: Vec<[f64; AXES]> = (0..10).map(|_| quiet.draw().unwrap()).collect();
    assert_eq!(w, draws(&[[0.0, 1.0]; AXES], 42, 10));
}

#[test]
fn zero_noise_is_no_noise_and_indices_add_up() {
    let design = DesignSettings::default();
    let rows = vec![
        row(1, "a", [2.0, 1.0, 1.0, 1.2, 0.8]),
        row(2, "a", [1.5, 0.5, 2.0, 1.1, 0.9]),
        row(3, "a", [1.0, 0.2, 3.0, 1.3, 0.95]),
        row(4, "b", [1.8, 0.9, 1.5, 1.25, 0.85]),
        row(5, "b", [1.2, 0.1, 0.5, 1.15, 0.7]),
        Row {
            ok: false,
            values: [None; AXES],
            ..row(6, "b", [0.0; AXES])
        },
    ];
    let exact = smaa(&rows, &design, &settings(4_000, 3)).unwrap();
    let mut st = settings(4_000, 3);
    st.indicator_noise = Some(0.0);
    let zero = smaa(&rows, &design, &st).unwrap();
    for (e, z) in exact
        .groups
        .iter()
        .chain([&exact.global])
        .zip(zero.groups.iter().chain([&zero.global]))
    {
        for (a, b) in e.rows.iter().zip(&z.rows) {
            assert_eq!(a.rank_acceptability, b.rank_acceptability);
            assert_eq!(a.central_weights, b.central_weights);
            assert_eq!(a.mean_rank, b.mean_rank);
            // Exact indicators: a row that is ever first is first at its central
            // weights in every (unperturbed) realisation.
            if a.central_weights.is_some() {
                assert_eq!(b.confidence, Some(1.0));
            }
        }
    }
    st.indicator_noise = Some(0.2);
    let noisy = smaa(&rows, &design, &st).unwrap();
    for s in [&exact, &zero, &noisy] {
        for g in s.groups.iter().chain([&s.global]) {
            let m = g.rows.len();
            for r in &g.rows {
                assert_eq!(r.rank_acceptability.len(), m);
                assert_abs_diff_eq!(
                    r.rank_acceptability.iter().sum::<f64>(),
                    1.0,
                    epsilon = 1e-12
                );
            }
            for k in 0..m {
                let col: f64 = g.rows.iter().map(|r| r.rank_acceptability[k]).sum();
                assert_abs_diff_eq!(col, 1.0, epsilon = 1e-12);
            }
        }
    }
    // The failed row is last in its group whatever the weights.
    let failed = exact.groups[1].rows.iter().find(|r| r.id == 6).unwrap();
    assert_eq!(failed.rank_acceptability, vec![0.0, 0.0, 1.0]);
}

#[test]
fn scopes_and_deterministic_ranks_follow_the_ranking() {
    let design = DesignSettings::default();
    let rows = vec![
        row(1, "a", [2.0, 1.0, 1.0, 1.2, 0.8]),
        row(2, "a", [1.5, 0.5, 2.0, 1.1, 0.9]),
        row(3, "b", [1.8, 0.9, 1.5, 1.25, 0.85]),
        row(4, "b", [1.2, 0.1, 0.5, 1.15, 0.7]),
    ];
    let s = smaa(&rows, &design, &settings(1_000, 1)).unwrap();
    assert_eq!(s.groups.len(), 2);
    assert_eq!(s.groups[0].scope, Scope::Group("a".into()));
    assert_eq!(s.global.scope, Scope::Global);
    let r = rank(&rows, &design).unwrap();
    for (k, g) in r.global.iter().enumerate() {
        let a = s.global.rows.iter().find(|x| x.id == g.id).unwrap();
        assert_eq!(a.deterministic_rank, k + 1);
    }
    for b in &r.best_per_group {
        let g = s
            .groups
            .iter()
            .find(|g| g.scope == Scope::Group(b.group.clone()))
            .unwrap();
        assert_eq!(
            g.rows
                .iter()
                .find(|x| x.deterministic_rank == 1)
                .unwrap()
                .id,
            b.id
        );
    }
}

#[test]
fn large_noise_blurs_a_clear_ranking() {
    let design = DesignSettings::default();
    // Row 1 dominates row 2 by 10 %: exact, it is always first.
    let rows = pair([1.1, 0.9, 0.9, 1.1, 0.9], [1.0, 1.0, 1.0, 1.0, 1.0]);
    let mut st = settings(20_000, 5);
    assert_eq!(first(&smaa(&rows, &design, &st).unwrap(), 1), 1.0);
    // 1 % noise: the 10 % differences survive; 50 %: close to a coin toss.
    st.indicator_noise = Some(0.01);
    let small = smaa(&rows, &design, &st).unwrap();
    assert!(first(&small, 1) > 0.999);
    assert!(small.groups[0].rows[0].confidence.unwrap() > 0.999);
    st.indicator_noise = Some(0.5);
    let big = first(&smaa(&rows, &design, &st).unwrap(), 1);
    assert!(big > 0.5 && big < 0.8, "{big}");
}

#[test]
fn impossible_settings_are_refused_with_their_numbers() {
    let design = DesignSettings::default();
    let rows = pair([2.0, 1.0, 1.0, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0, 1.0]);
    let msg = |spec: &str| {
        let mut st = SmaaSettings::default();
        match st.set_bounds(spec) {
            Err(e) => e.to_string(),
            Ok(()) => smaa(&rows, &design, &st).unwrap_err().to_string(),
        }
    };
    assert!(msg("As=0.5..0.2").contains("lower bound 0.5 exceeds the upper bound 0.2"));
    assert!(msg("As=0.5..,Mp=0.75..").contains("lower bounds sum to 1.25 > 1"));
    assert!(
        msg("As=..0.125,Mp=..0.125,Ts=..0.125,lambda_max=..0.125,lambda_min=..0.125")
            .contains("upper bounds sum to 0.625 < 1")
    );
    assert!(msg("As=0..1.5").contains("must lie in [0, 1]"));
    assert!(msg("As=-0.1..0.5").contains("must lie in [0, 1]"));
    assert!(msg("As=0.1-0.5").contains("NAME=LO..HI"));
    assert!(msg("As").contains("NAME=LO..HI"));
    assert!(msg("As=a..0.5").contains("'a' is not a number"));
    assert!(msg("As=0.1..0.2,As=0.3..0.4").contains("As is given twice"));
    assert!(msg("").contains("NAME=LO..HI"));
    let unknown = msg("Mq=0.1..0.2");
    assert!(unknown.contains("did you mean Mp?"), "{unknown}");
    assert!(unknown.contains("expected one of As, Mp, Ts, lambda_max, lambda_min"));
    // Σ hi = 1.0005 ≥ 1 but a sliver of the simplex: refused by the pilot.
    let sliver = msg("As=..0.2001,Mp=..0.2001,Ts=..0.2001,lambda_max=..0.2001,lambda_min=..0.2001");
    assert!(
        sliver.contains("too little of the weight simplex"),
        "{sliver}"
    );
    assert!(sliver.contains(&MIN_ACCEPTANCE.to_string()));
    // Samples and noise.
    for (samples, noise, want) in [
        (0, None, "weight_samples = 0 is out of range"),
        (10, Some(-0.1), "indicator_noise = -0.1 is out of range"),
        (10, Some(f64::NAN), "indicator_noise = NaN is out of range"),
        (10, Some(2.0), "indicator_noise = 2 is out of range"),
    ] {
        let st = SmaaSettings {
            samples,
            indicator_noise: noise,
            ..Default::default()
        };
        let e = smaa(&rows, &design, &st).unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
    }
    assert!(smaa(&[], &design, &SmaaSettings::default()).is_err());
}

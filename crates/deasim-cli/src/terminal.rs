//! Human-readable terminal output: warnings, the tables and summaries of the
//! commands, and the progress bar and SIGINT/SIGTERM glue of the study commands.

use deasim::design::ranking::Ranking;
use deasim::numerics::solver::Method;
use deasim::physics::material::{ConstitutiveLaw, Material};
use deasim::run::case::Case;
use deasim::run::case::Warning;
use deasim::run::simulate::Simulation;
use deasim_study::run::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

pub use deasim::base::units::format_si as si;

/// Prints each warning on stderr as `warning: …`.
pub fn print_warnings(warnings: &[Warning]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Checks the work of a run before it starts ([`deasim::run::simulate::check_work`]: a run
/// that would exhaust its step budget is refused) and announces a long one on
/// standard error with its estimate.
pub fn announce_work(case: &Case) -> deasim::Result<()> {
    deasim::run::simulate::check_work(case)?;
    let w = deasim::run::simulate::estimate_work(case)?;
    if w.worth_announcing() {
        eprintln!("note: this run needs {}; Ctrl-C stops it", w.describe());
    }
    Ok(())
}

/// [`announce_work`] for the points of a bifurcation or regime map
/// ([`deasim::analysis::bifurcation::check_work`]), the wall time spread over `threads`.
pub fn announce_points(cases: &[Case], threads: usize) -> deasim::Result<()> {
    let w = deasim::analysis::bifurcation::check_work(cases)?;
    let threads = threads.max(1);
    if w.seconds() / threads as f64 > deasim::run::work::ANNOUNCE_SECONDS {
        eprintln!(
            "note: {} points need up to about {:.1e} solver steps in all ({} on {threads} thread{}, at most); Ctrl-C stops them",
            cases.len(),
            w.steps,
            deasim::run::work::wall_time(w.seconds() / threads as f64),
            if threads == 1 { "" } else { "s" }
        );
    }
    Ok(())
}

/// The damping of a case for a header: ` | damping ζ = 0.05` (or `c = 30 1/s`), or
/// nothing when undamped.
pub fn damping(case: &Case) -> String {
    if case.damping_ratio != 0.0 {
        format!(
            " | damping ζ = {}",
            deasim::base::error::number(case.damping_ratio)
        )
    } else if case.damping_coefficient != 0.0 {
        format!(
            " | damping c = {} 1/s",
            deasim::base::error::number(case.damping_coefficient)
        )
    } else {
        String::new()
    }
}

/// The table of `deasim materials`.
pub fn materials(presets: &[Material]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<10} {:>8} {:>5} {:>10} {:>12}  constitutive law",
        "name", "ρ kg/m³", "εr", "ε0 F/m", "μ0 (kPa)"
    );
    for m in presets {
        let law = match m.law() {
            ConstitutiveLaw::Ogden(o) => {
                let terms: Vec<String> = o
                    .terms()
                    .iter()
                    .map(|t| {
                        format!(
                            "μ={:.4e} Pa, α={}",
                            t.mu,
                            deasim::base::error::number(t.alpha)
                        )
                    })
                    .collect();
                format!("Ogden: {}", terms.join("; "))
            }
            ConstitutiveLaw::Invariant(i) => {
                use deasim::physics::material::InvariantModel::*;
                let p = |x: f64| format!("{x:.4e} Pa");
                match *i {
                    NeoHookean { shear_modulus } => format!("neo-Hookean: μ={}", p(shear_modulus)),
                    MooneyRivlin { c10, c01 } => {
                        format!("Mooney–Rivlin: C10={}, C01={}", p(c10), p(c01))
                    }
                    Yeoh { c10, c20, c30 } => {
                        format!("Yeoh: C10={}, C20={}, C30={}", p(c10), p(c20), p(c30))
                    }
                    Gent {
                        shear_modulus,
                        jlim,
                    } => format!(
                        "Gent: μ={}, Jlim={}",
                        p(shear_modulus),
                        deasim::base::error::number(jlim)
                    ),
                    _ => i.name().to_string(),
                }
            }
            other => other.model_name().to_string(),
        };
        let _ = writeln!(
            s,
            "{:<10} {:>8} {:>5} {:>10.4e} {:>12.2}  {law}",
            m.name(),
            m.density(),
            m.relative_permittivity(),
            m.vacuum_permittivity(),
            m.shear_modulus() / 1e3
        );
    }
    s
}

/// The summary of `simulate --critical-amplitude`.
pub fn critical_amplitude(
    case: &Case,
    found: &deasim::analysis::critical::CriticalAmplitude,
    path: &std::path::Path,
) -> String {
    let mut s = String::new();
    let d = &case.drive;
    let _ = writeln!(
        s,
        "critical amplitude of a {} drive{} over {} s (V0 of the one-eighth model; 2V0 across the film)",
        d.waveform().name(),
        if d.waveform().is_periodic() {
            format!(" at {} Hz", deasim::base::error::number(d.frequency()))
        } else {
            String::new()
        },
        deasim::base::error::number(case.duration)
    );
    match (found.voltage_v, found.pulls_in_v) {
        (Some(v), Some(hi)) => {
            let _ = writeln!(
                s,
                "  critical amplitude    {} (survives {}, pulls in at {}{})",
                si(v, "V"),
                si(found.survives_v, "V"),
                si(hi, "V"),
                found
                    .pull_in_time_s
                    .map(|t| format!(" at t = {t:.4} s"))
                    .unwrap_or_default()
            );
        }
        _ => {
            let _ = writeln!(
                s,
                "  critical amplitude    none up to {}: every run survived",
                si(found.survives_v, "V")
            );
        }
    }
    if let Ok(m) = case.model() {
        let _ = writeln!(
            s,
            "  step (energy method)  {}",
            opt(m.dynamic_pull_in_voltage(), |v| si(v, "V"))
        );
        let _ = writeln!(
            s,
            "  static pull-in        {}",
            opt(m.critical_voltage(), |v| si(v, "V"))
        );
    }
    let _ = writeln!(s, "  runs                  {}", found.runs);
    let _ = writeln!(s, "  wrote                 {}", path.display());
    s
}

fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or_else(|| "—".to_string(), f)
}

/// A rate in 1/s with three decimals, or two significant digits when smaller
/// than 0.01 (an exponent of a regular run is often ~1e-5).
pub fn rate(x: f64) -> String {
    if x == 0.0 || x.abs() >= 0.01 || !x.is_finite() {
        format!("{x:.3}")
    } else {
        format!("{x:.1e}")
    }
}

/// The regime in words: its name, λ₁ with its interval, and why when undetermined.
pub fn regime_text(r: &deasim::run::regime::RegimeAnalysis) -> String {
    let mut t = r.regime.to_string();
    if let Some(l) = r.lyapunov {
        t.push_str(&format!(
            " (largest Lyapunov exponent {} ± {} /s)",
            rate(l.exponent),
            rate(l.half_width)
        ));
    }
    if let Some(n) = &r.note {
        t.push_str(&format!("; {n}"));
    }
    t
}

/// The whole film's rows of the summary ([`deasim::run::physical`]): SI, whole film.
fn physical_rows(s: &mut String, p: &deasim::run::physical::Physical) {
    let row = |s: &mut String, k: &str, v: String| {
        let _ = writeln!(s, "  {k:<26} {v}");
    };
    let opt = |x: Option<f64>, unit: &str| x.map_or_else(|| "—".to_string(), |v| si(v, unit));
    row(
        s,
        "whole film at rest",
        format!(
            "{} thick, {} square (the film's values below are all the whole film's)",
            si(p.film_thickness_m, "m"),
            si(p.side_length_m, "m")
        ),
    );
    row(
        s,
        "stroke",
        format!(
            "{} per edge peak-to-peak (side {}); area strain ±{:.4} %",
            si(p.stroke_m, "m"),
            si(2.0 * p.stroke_m, "m"),
            p.area_strain_percent
        ),
    );
    row(
        s,
        "capacitance",
        format!(
            "{} at rest ({} – {}); peak charge {}",
            si(p.capacitance_f, "F"),
            si(p.capacitance_min_f, "F"),
            si(p.capacitance_max_f, "F"),
            si(p.charge_peak_c, "C")
        ),
    );
    row(
        s,
        "current, power",
        match p.current_peak_a {
            Some(i) => format!(
                "peak {}, peak {}; mean {} net, {} supplied per period",
                si(i, "A"),
                opt(p.power_peak_w, "W"),
                opt(p.power_mean_w, "W"),
                opt(p.energy_supplied_per_period_j, "J"),
            ),
            None => "a square wave behind an ideal source carries its charge in an instant (no finite peak current): give --source-resistance".into(),
        },
    );
    if let Some(w) = p.load_work_per_period_j {
        let f = (p.effective_stiffness_n_per_m / p.effective_mass_kg).sqrt()
            / (2.0 * std::f64::consts::PI);
        row(
            s,
            "load",
            format!(
                "m_eff {}, k_eff {} per edge (√(k_eff/m_eff)/2π = {f:.2} Hz); {} delivered to the loads per period, efficiency {}",
                deasim::base::units::format_si(p.effective_mass_kg * 1e3, "g"),
                si(p.effective_stiffness_n_per_m, "N/m"),
                si(w, "J"),
                p.efficiency
                    .map_or_else(|| "—".into(), |e| format!("{:.3} %", 100.0 * e)),
            ),
        );
    }
    row(
        s,
        "blocked force, free stroke",
        format!(
            "{} per edge, {} (statics at the peak voltage)",
            si(p.blocked_force_n, "N"),
            opt(p.free_stroke_m, "m")
        ),
    );
}

/// The summary printed by `deasim simulate`.
pub fn summary(case: &Case, sim: &Simulation, written: &[PathBuf]) -> String {
    let mut s = String::new();
    let drive = &case.drive;
    let _ = writeln!(
        s,
        "deasim simulate: {} | {} ({}, s{} = {:.2} kPa) | {}, {} | {} {} at {}{} | {} s, {}",
        case.material.name(),
        match case.biaxial_y() {
            Some(y) => format!(
                "λ0x = {}, λ0y = {y}, general biaxial (2 DOF)",
                case.prestretch
            ),
            None => format!("λp = {}", case.prestretch),
        },
        case.preload,
        if case.biaxial_y().is_some() { "x" } else { "" },
        sim.prestress_pa / 1e3,
        deasim::base::units::both_views("length", case.geometry.half_length()),
        deasim::base::units::both_views("thickness", case.geometry.half_thickness()),
        deasim::base::units::both_views("voltage", drive.amplitude()),
        drive.waveform(),
        si(drive.frequency(), "Hz"),
        damping(case),
        case.duration,
        if case.solver.method.is_adaptive() {
            let chosen = if case.solver.method == Method::Auto {
                ", chosen automatically"
            } else {
                ""
            };
            format!(
                "{} (rtol {:e}, atol {:e}{chosen})",
                case.method(),
                case.solver.rtol,
                case.solver.atol
            )
        } else {
            format!("rk4 (dt {:e} s)", case.solver.dt)
        }
    );
    let row = |s: &mut String, k: &str, v: String| {
        let _ = writeln!(s, "  {k:<26} {v}");
    };
    row(&mut s, "status", sim.status.name().to_string());
    if let Some(d) = sim.status_detail(case.drive.amplitude()) {
        row(&mut s, "", d);
    }
    if let Some(ind) = &sim.indicators {
        row(
            &mut s,
            "steady amplitude As",
            format!("{:.6}", ind.steady_amplitude),
        );
        row(
            &mut s,
            "overshoot Mp",
            opt(ind.overshoot_percent, |x| format!("{x:.3} %")),
        );
        row(
            &mut s,
            "settling time Ts",
            opt(ind.settling_time, |x| format!("{x:.4} s")),
        );
        row(&mut s, "max stretch λmax", format!("{:.6}", ind.lambda_max));
        row(&mut s, "min stretch λmin", format!("{:.6}", ind.lambda_min));
        if let Some(note) = &ind.note {
            row(&mut s, "note", note.clone());
        }
    }
    if let Some(r) = &sim.regime {
        row(&mut s, "regime", regime_text(r));
        if let Some(a) = r
            .attractor
            .filter(|_| r.regime == deasim::run::regime::Regime::Chaotic)
        {
            row(
                &mut s,
                "attractor As",
                format!(
                    "{:.6} to {:.6} (mean {:.6}) over its last {} periods",
                    a.steady_amplitude.min,
                    a.steady_amplitude.max,
                    a.steady_amplitude.mean,
                    a.periods
                ),
            );
            row(
                &mut s,
                "attractor λmax, λmin",
                format!(
                    "{:.6} to {:.6}, {:.6} to {:.6}",
                    a.lambda_max.min, a.lambda_max.max, a.lambda_min.min, a.lambda_min.max
                ),
            );
        }
    }
    for w in &sim.warnings {
        row(&mut s, "warning", w.clone());
    }
    row(
        &mut s,
        "dominant frequency",
        opt(sim.dominant.map(|p| p.frequency_hz), |f| {
            format!("{f:.2} Hz")
        }),
    );
    row(
        &mut s,
        "natural frequency",
        format!(
            "{:.2} Hz (linearised about the rest state at 0 V{}{})",
            sim.natural_frequency_hz,
            if case.biaxial_y().is_some() {
                "; lowest of the two modes"
            } else if !case.material.maxwell().is_empty() {
                "; equilibrium spring only"
            } else {
                ""
            },
            if case.load.is_none() {
                ""
            } else {
                ", with the load"
            }
        ),
    );
    match (sim.circuit, sim.dissipated_energy_j) {
        (Some(c), _) => {
            row(
                &mut s,
                "circuit",
                format!(
                    "τ = RC = {} (C = {} at rest, whole film)",
                    si(c.time_constant_s, "s"),
                    si(c.capacitance_f, "F")
                ),
            );
            row(
                &mut s,
                "source work",
                format!(
                    "{}: {} lost in the resistance, {} to leakage and damping; at the end {} in the field and {} in the film's motion and strain (whole film)",
                    si(c.source_work_j, "J"),
                    si(c.resistive_loss_j, "J"),
                    si(c.leakage_and_damping_loss_j, "J"),
                    si(c.electrical_energy_j, "J"),
                    si(
                        c.source_work_j
                            - c.resistive_loss_j
                            - c.leakage_and_damping_loss_j
                            - c.electrical_energy_j,
                        "J"
                    )
                ),
            );
        }
        (None, Some(d)) => row(
            &mut s,
            "dissipated energy",
            format!("{} (Maxwell branches and damping, whole film)", si(d, "J")),
        ),
        (None, None) => {}
    }
    row(
        &mut s,
        "static pull-in voltage",
        opt(sim.critical_voltage_v, |v| {
            format!(
                "{} (one-eighth model; {} across the film)",
                si(v, "V"),
                si(2.0 * v, "V")
            )
        }),
    );
    row(
        &mut s,
        "dynamic pull-in voltage",
        opt(sim.dynamic_pull_in_voltage_v, |v| {
            format!(
                "{} ({} across the film; a step from the pre-stretched state, energy method; margin {:.3})",
                si(v, "V"),
                si(2.0 * v, "V"),
                sim.limits.dynamic_pull_in_margin.unwrap_or(f64::NAN)
            )
        }),
    );
    if let Some(p) = &sim.physical {
        physical_rows(&mut s, p);
    }
    let l = &sim.limits;
    row(
        &mut s,
        "peak true field",
        format!(
            "{:.4e} V/m at t = {:.4} s{}",
            l.peak_true_field_v_per_m,
            l.peak_true_field_time_s,
            l.breakdown_margin
                .map_or("; no breakdown field given".to_string(), |m| format!(
                    "; breakdown margin {m:.3}"
                ))
        ),
    );
    if let Some(m) = l.rupture_margin {
        row(&mut s, "rupture margin", format!("{m:.3}"));
    }
    if let (Some(sigma), Some(t)) = (l.min_in_plane_stress_pa, l.min_in_plane_stress_time_s) {
        row(
            &mut s,
            "in-plane stress",
            format!(
                "min {} at t = {t:.4} s ({})",
                si(sigma, "Pa"),
                if sigma < 0.0 {
                    "tension lost: the film wrinkles"
                } else {
                    "in tension throughout"
                }
            ),
        );
    }
    row(
        &mut s,
        "solver work",
        format!(
            "{} RHS evaluations, {} steps ({} rejected)",
            sim.stats.rhs_evaluations, sim.stats.accepted_steps, sim.stats.rejected_steps
        ),
    );
    let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    row(&mut s, "wrote", files.join(", "));
    s
}

/// The flag set by SIGINT or SIGTERM (installed on first use; a second signal exits
/// at once with 130).
pub fn stop_flag() -> &'static AtomicBool {
    static STOP: AtomicBool = AtomicBool::new(false);
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = ctrlc::set_handler(|| {
            if STOP.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            // The running integrations too, at their next step.
            deasim::base::interrupt::request();
        });
    });
    &STOP
}

/// The shard of this Slurm array task (`--shard-from-env`), from its variables.
pub fn slurm_shard() -> deasim_study::Result<deasim_study::shard::Shard> {
    let var = |n: &str| std::env::var(n).ok();
    deasim_study::shard::Shard::from_slurm(
        var("SLURM_ARRAY_TASK_ID").as_deref(),
        var("SLURM_ARRAY_TASK_COUNT").as_deref(),
        var("SLURM_ARRAY_TASK_MIN").as_deref(),
        var("SLURM_ARRAY_TASK_MAX").as_deref(),
    )
}

/// The command line that continues an interrupted study: this one, with `--resume`
/// instead of `--force`, and an array task's `--shard-from-env` spelt out as its
/// `--shard K/N` (so that it also works outside the array, from a shell).
fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--force")
        .flat_map(|a| match (a.as_str(), slurm_shard()) {
            ("--shard-from-env", Ok(s)) => vec!["--shard".to_string(), s.to_string()],
            _ => vec![a],
        })
        .collect();
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    let quoted: Vec<String> = args
        .iter()
        .map(|a| {
            if a.is_empty() || a.contains(|c: char| c.is_whitespace() || "'\"$\\`".contains(c)) {
                format!("'{}'", a.replace('\'', "'\\''"))
            } else {
                a.clone()
            }
        })
        .collect();
    format!("deasim {}", quoted.join(" "))
}

/// A progress bar of `len` cases on stderr when it is a terminal (hidden otherwise).
pub fn progress_bar(len: usize, name: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} cases, {elapsed} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    b.set_message(name.to_string());
    b
}

/// An engine error as the CLI reports it: a stopped run becomes the interruption
/// message with the command that continues it.
pub fn interrupted(e: deasim_study::Error) -> anyhow::Error {
    match e {
        e @ deasim_study::Error::Stopped { .. } => anyhow::Error::new(
            deasim_study::Error::Interrupted(format!("{e}; continue with: {}", resume_command())),
        ),
        e => e.into(),
    }
}

/// The engine's progress on a progress bar.
pub fn on_bar(bar: &ProgressBar) -> impl Fn(Progress) + Sync + '_ {
    move |p| match p {
        Progress::Started { saved, .. } => bar.inc(saved as u64),
        Progress::CaseDone(_) => bar.inc(1),
    }
}

/// Per parameter, its `n` values most often first over the weight draws of `smaa`,
/// with their probability of ranking first, mean rank and rank under the given
/// weights (and, under indicator noise, their confidence factor).
pub fn acceptability_table(smaa: &deasim::design::acceptability::Smaa, n: usize) -> String {
    let st = &smaa.settings;
    let mut s = String::new();
    let noise = st.indicator_noise.map_or(String::new(), |x| {
        format!(", relative indicator noise σ = {x}")
    });
    let _ = writeln!(
        s,
        "  acceptability over {} weight draws (seed {}{noise}): P(first) is the share of weights for which the value ranks first in its parameter",
        st.samples, st.seed
    );
    let conf = st.indicator_noise.is_some();
    let _ = writeln!(
        s,
        "  {:<14} {:<12} {:>8} {:>9} {:>14}{}",
        "parameter",
        "value",
        "P(first)",
        "mean rank",
        "radar rank",
        if conf { " confidence" } else { "" }
    );
    for g in &smaa.groups {
        let mut rows: Vec<_> = g.rows.iter().collect();
        rows.sort_by(|a, b| {
            b.first_rank()
                .total_cmp(&a.first_rank())
                .then(a.deterministic_rank.cmp(&b.deterministic_rank))
        });
        for (k, r) in rows.iter().take(n).enumerate() {
            let c = match (conf, r.confidence) {
                (false, _) => String::new(),
                (true, Some(c)) => format!(" {c:>10.4}"),
                (true, None) => format!(" {:>10}", "—"),
            };
            let _ = writeln!(
                s,
                "  {:<14} {:<12} {:>8.4} {:>9.2} {:>14}{c}",
                if k == 0 { r.group.as_str() } else { "" },
                r.label,
                r.first_rank(),
                r.mean_rank,
                r.deterministic_rank,
            );
        }
    }
    s
}

/// A text table of a ranking (top `n`).
pub fn ranking_table(ranking: &Ranking, n: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  {:>4}  {:<14} {:<12} {:>7} {:>7}",
        "rank", "parameter", "value", "score", "area"
    );
    for (i, r) in ranking.global.iter().take(n).enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  {:<14} {:<12} {:>7.4} {:>7.4}",
            i + 1,
            r.group,
            r.label,
            r.score,
            r.area
        );
    }
    let _ = writeln!(
        s,
        "  parameters by influence (spread of score across their values):"
    );
    for (i, inf) in ranking.influence.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  {:<14} spread {:.4}, best value {} (comprehensive score {:.4})",
            i + 1,
            inf.group,
            inf.spread,
            inf.best_label,
            inf.comprehensive_score
        );
    }
    s
}

//! `deasim reproduce`: runs the paper's whole study, ranked, with the data of every figure
//! (Figs. 2–11) in both preload modes, and a comparison with the paper's findings.
//!
//! Each mode's folder is a journaled study folder run by the same engine as `deasim
//! study` ([`deasim_study::run::run_study`]), so an interrupted reproduce continues
//! with `--resume`.

use crate::args::{DesignArgs, FigureArgs};
use crate::commands::study::{check_threads, RunOptions};
use crate::terminal::{interrupted, on_bar, progress_bar, ranking_table, stop_flag};
use anyhow::{Context, Result};
use clap::Args;
use deasim::design::acceptability::{smaa, Scope, Smaa, SmaaSettings};
use deasim::design::ranking::{self, DesignSettings, Ranking};
use deasim::design::study::{CaseOutcome, PlannedCase, Study};
use deasim::physics::model::Preload;
use deasim_plot::figures::PlotOptions;
use deasim_study::cases::{design_rows, CaseRecord};
use deasim_study::cells::display;
use deasim_study::figure_data::{write_group_data, write_index, FigureIndex};
use deasim_study::folder::write_atomic;
use deasim_study::ranking_files::write_ranking;
use deasim_study::run::{run_study, RunSettings, Start};
use deasim_study::study_file::STUDY_FILE;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `deasim reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output folder.
    #[arg(long, default_value = "out/reproduce")]
    out: PathBuf,
    /// Replace the results in a non-empty --out (only files deasim wrote).
    #[arg(long)]
    force: bool,
    /// Continue an interrupted reproduce in --out: only the cases missing from its
    /// journals run.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    #[command(flatten)]
    design: DesignArgs,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    figures: FigureArgs,
}

/// Runs both modes into --out, prints where.
pub fn run(args: &ReproduceArgs) -> Result<()> {
    check_threads(args.threads)?;
    let settings = args.design.settings()?;
    let opts = RunOptions {
        threads: args.threads,
        quiet: args.quiet,
        max_cases: deasim::design::study::DEFAULT_MAX_CASES,
    };
    let mut plot = args.figures.options()?;
    // The report inlines the SVGs.
    plot.format = plot.format.with_svg();
    let rd = deasim_study::folder::ResultDir::open(
        &args.out,
        deasim_study::folder::IfExists::from_flags(args.resume, args.force),
        deasim_study::folder::Writer::Reproduce,
    )?;
    if args.resume && rd.had_files() {
        check_resumable(&args.out, &opts)?;
    }
    rd.begin_writing()?;
    run_modes(&args.out, &opts, &settings, &plot, args.resume)?;
    rd.finish()?;
    println!(
        "wrote {} (see summary.md and report/index.html)",
        args.out.display()
    );
    Ok(())
}

/// What `reproduce` writes at the top of its folder (beside the lock).
const REPRODUCE_FILES: [&str; 5] = [
    "dead-load",
    "released",
    "report",
    "summary.md",
    "manifest.json",
];

/// Refuses, before anything is written, to resume a folder that is not a reproduce
/// folder (a study's result, say) or whose mode folders hold other studies.
fn check_resumable(out: &Path, opts: &RunOptions) -> Result<()> {
    let mut other: Vec<String> = Vec::new();
    for e in
        std::fs::read_dir(out).with_context(|| format!("cannot read folder {}", out.display()))?
    {
        let name = e?.file_name().to_string_lossy().into_owned();
        if !REPRODUCE_FILES.contains(&name.as_str()) && !name.starts_with('.') {
            other.push(name);
        }
    }
    if !other.is_empty() {
        other.sort();
        anyhow::bail!(deasim::Error::invalid(
            "resume",
            &out.display().to_string(),
            &format!(
                "it is not a reproduce folder (it holds {}): use another --out, or --force to replace what deasim wrote there",
                other.join(", ")
            )
        ));
    }
    for preload in [Preload::DeadLoad, Preload::Released] {
        let dir = out.join(preload.name());
        if dir.join(STUDY_FILE).exists() {
            let study = Study::paper(preload);
            let plan = study.plan_limited(opts.max_cases)?;
            deasim_study::run::check_resume(&study, &plan, &dir, None)?;
        }
    }
    Ok(())
}

/// The preload modes, as folder names.
pub use deasim_study::folder::REPRODUCE_MODES as MODES;

/// Figures 3–9: the paper's parameter group of each.
pub const FIGURE_GROUPS: [(&str, &str); 7] = [
    ("fig3", "length"),
    ("fig4", "thickness"),
    ("fig5", "frequency"),
    ("fig6", "material"),
    ("fig7", "waveform"),
    ("fig8", "voltage"),
    ("fig9", "prestretch"),
];

/// The paper's stated best values (Section 3.3) and first parameter (Section 3.4).
const PAPER_BEST: [(&str, &str); 5] = [
    ("length", "40mm"),
    ("thickness", "0.2mm"),
    ("frequency", "30Hz"),
    ("material", "VHB4910"),
    ("prestretch", "2"),
];

/// What one preload mode produced.
struct ModeResult {
    records: Vec<CaseRecord>,
    survival: Survival,
    ranking: Ranking,
    modulated: Vec<(f64, Ranking)>,
    seconds: f64,
    combinations: Vec<Combination>,
}

/// Whether the best values survive unknown weights: acceptability analyses
/// ([`deasim::design::acceptability`]) of the main OAT space.
struct Survival {
    /// Weights drawn uniformly ([`SURVIVAL_SAMPLES`] draws, seed 1), the given directions.
    weights: Smaa,
    /// The same with relative indicator noise [`SURVIVAL_NOISE`].
    noisy: Smaa,
    /// The ranking with Mp read as larger-is-better (the paper's Section 3.1).
    mp_larger: Ranking,
    /// Its acceptability analysis.
    mp_larger_weights: Smaa,
}

/// Weight draws of the survival analysis.
const SURVIVAL_SAMPLES: usize = 10_000;
/// Its relative indicator noise.
const SURVIVAL_NOISE: f64 = 0.05;
/// The share of weights for which a best value must rank first to be called robust.
const SURVIVAL_MOST: f64 = 0.8;

/// The survival analysis of `rows` ranked with `settings`.
fn survival(rows: &[deasim::design::ranking::Row], settings: &DesignSettings) -> Result<Survival> {
    let draws = SmaaSettings {
        samples: SURVIVAL_SAMPLES,
        seed: 1,
        ..Default::default()
    };
    let mut mp = *settings;
    mp.directions[1] = ranking::Direction::Larger;
    Ok(Survival {
        weights: smaa(rows, settings, &draws)?,
        noisy: smaa(
            rows,
            settings,
            &SmaaSettings {
                indicator_noise: Some(SURVIVAL_NOISE),
                ..draws
            },
        )?,
        mp_larger: ranking::rank(rows, &mp)?,
        mp_larger_weights: smaa(rows, &mp, &draws)?,
    })
}

/// The summary's section on `survival` of `ranking`'s best values.
fn survival_summary(s: &mut String, preload: Preload, ranking: &Ranking, v: &Survival) {
    let _ = writeln!(
        s,
        "### Do the paper's best values survive unknown weights?\n\n\
         The paper does not state its weights. P(first) is the share of {SURVIVAL_SAMPLES} weight \
         vectors, drawn uniformly from the simplex (seed 1; SMAA, Lahdelma et al. 1998), for which \
         the value ranks first among its parameter's values; with noise, every indicator is also \
         multiplied by (1 + {SURVIVAL_NOISE} z), z ~ N(0, 1), in each draw. The paper reads a \
         larger Mp as better in Section 3.1 (overshoot \"effectively improving the overall driving \
         performance\") and as worse in Section 3.2.3 (\"a shorter settling time but a larger \
         overshoot\"); the last columns rank with Mp larger-is-better. \
         (`deasim rank OUT/{mode}/cases.csv --weight-samples {SURVIVAL_SAMPLES} --seed 1 \
         [--indicator-noise {SURVIVAL_NOISE}] [--directions Mp=max]`)\n",
        mode = preload.name()
    );
    let _ = writeln!(
        s,
        "| parameter | paper's best | ours (given weights) | P(first) of ours | with {} % noise | P(first) of the paper's | most often first | ours with Mp larger-is-better | P(first) of ours then | ours stays best |\n|---|---|---|---|---|---|---|---|---|---|",
        SURVIVAL_NOISE * 100.0
    );
    let p_of = |a: &Smaa, g: &str, id: usize| -> f64 {
        a.groups
            .iter()
            .flat_map(|s| s.rows.iter())
            .find(|r| r.group == g && r.id == id)
            .map_or(0.0, |r| r.first_rank())
    };
    for b in &ranking.best_per_group {
        let g = b.group.as_str();
        let modal = v
            .weights
            .groups
            .iter()
            .find(|s| s.scope == Scope::Group(g.to_string()))
            .and_then(|s| s.most_often_first())
            .map_or("—".to_string(), |r| {
                format!("{} ({:.3})", r.label, r.first_rank())
            });
        let mp_best = v
            .mp_larger
            .best_per_group
            .iter()
            .find(|x| x.group == g)
            .map_or("—", |x| x.label.as_str());
        let paper = PAPER_BEST.iter().find(|(pg, _)| *pg == g).map(|p| p.1);
        let paper_p = paper.map_or("—".to_string(), |pv| {
            v.weights
                .groups
                .iter()
                .flat_map(|s| s.rows.iter())
                .find(|r| r.group == g && r.label == pv)
                .map_or("—".to_string(), |r| format!("{:.3}", r.first_rank()))
        });
        let _ = writeln!(
            s,
            "| {g} | {} | {} | {:.3} | {:.3} | {paper_p} | {modal} | {mp_best} | {:.3} | {} |",
            paper.unwrap_or("(not stated)"),
            b.label,
            p_of(&v.weights, g, b.id),
            p_of(&v.noisy, g, b.id),
            p_of(&v.mp_larger_weights, g, b.id),
            if mp_best == b.label { "yes" } else { "no" }
        );
    }
    // The verdict, by stated thresholds: robust = first for most weights, whichever
    // way Mp is read; the rest say what they hinge on.
    let (mut robust, mut weights, mut mp, mut noise) = (vec![], vec![], vec![], vec![]);
    for b in &ranking.best_per_group {
        let g = b.group.as_str();
        let name = format!("{g} {}", b.label);
        let p = p_of(&v.weights, g, b.id);
        let stays = v
            .mp_larger
            .best_per_group
            .iter()
            .any(|x| x.group == g && x.label == b.label);
        if p < SURVIVAL_MOST {
            weights.push(format!("{name} ({p:.2})"));
        }
        if !stays {
            mp.push(name.clone());
        }
        if p >= SURVIVAL_MOST && stays {
            robust.push(name.clone());
        }
        if p_of(&v.noisy, g, b.id) < 0.5 {
            noise.push(name);
        }
    }
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    let _ = writeln!(
        s,
        "\n**Verdict** (robust: first for at least {:.0} % of the weights and whichever way Mp is read): \
         robust — {}; hinge on the weights — {}; hinge on Mp's direction — {}. \
         With {} % indicator noise, first in less than half the draws: {}.\n",
        SURVIVAL_MOST * 100.0,
        list(&robust),
        list(&weights),
        list(&mp),
        SURVIVAL_NOISE * 100.0,
        list(&noise)
    );
}

/// A combination of every parameter's best value, and its regime.
struct Combination {
    /// Whose best values (`the paper's`, `ours`).
    who: &'static str,
    /// (parameter, value) pairs.
    values: Vec<(String, String)>,
    /// The regime of the combined case, or why it could not be built or run.
    regime: std::result::Result<deasim::run::regime::RegimeAnalysis, String>,
}

/// The paper's best values and ours, each combined into one case of `study`, with
/// the regime of that case: combining the radar charts' winners may lead into a
/// chaotic corner that no one-at-a-time case visits.
fn combinations(study: &Study, ranking: &Ranking) -> Vec<Combination> {
    let paper: Vec<(String, String)> = PAPER_BEST
        .iter()
        .map(|(g, v)| (g.to_string(), v.to_string()))
        .collect();
    let ours: Vec<(String, String)> = ranking
        .best_per_group
        .iter()
        .map(|b| (b.group.clone(), b.label.clone()))
        .collect();
    [("the paper's", paper), ("ours", ours)]
        .into_iter()
        .map(|(who, values)| {
            let overrides: Vec<(String, deasim::run::case::RawValue)> = values
                .iter()
                .map(|(k, v)| (k.clone(), deasim::run::case::RawValue::Text(v.clone())))
                .collect();
            let regime = study
                .case_with(&overrides)
                .and_then(|c| deasim::run::simulate::analyse_regime(&c))
                .map_err(|e| e.to_string());
            Combination {
                who,
                values,
                regime,
            }
        })
        .collect()
}

/// A row of `modulator/influence_by_prestretch.csv`: how much each parameter
/// matters at each pre-stretch of the modulator repeat.
#[derive(serde::Serialize)]
struct InfluenceAtPrestretch<'a> {
    /// The modulator's pre-stretch λp.
    #[serde(serialize_with = "display")]
    prestretch: f64,
    /// The parameter.
    parameter: &'a str,
    /// The spread of the score across its values.
    #[serde(serialize_with = "display")]
    spread: f64,
    /// Its best value.
    best_value: &'a str,
}

/// One preload mode: study (journaled in `dir`, continued when `resume`), ranking,
/// modulator rankings, figure data.
fn one_mode(
    dir: &Path,
    preload: Preload,
    opts: &RunOptions,
    settings: &DesignSettings,
    plot: &PlotOptions,
    resume: bool,
) -> Result<ModeResult> {
    let study = Study::paper(preload);
    let t0 = Instant::now();
    let plan = study.plan_limited(opts.max_cases)?;
    // Every case of the main space is drawn (Figs. 2–9).
    let keep = |p: &PlannedCase| p.modulator.is_none();
    let bar = progress_bar(plan.len(), &study.name, opts.quiet);
    let progress = on_bar(&bar);
    let run = run_study(
        &study,
        &plan,
        dir,
        // A mode folder that has its study.json has a journal to continue.
        if resume && dir.join(STUDY_FILE).exists() {
            Start::Resume
        } else {
            Start::Fresh
        },
        None,
        &RunSettings {
            threads: opts.threads,
            save_trajectories: false,
            keep_trajectories: &keep,
            stop: stop_flag(),
            progress: &progress,
        },
    );
    bar.finish_and_clear();
    let run = run.map_err(interrupted)?;
    let records = run.records.clone();
    let outcomes = run.kept_outcomes(opts.threads, &keep)?;
    let seconds = t0.elapsed().as_secs_f64();
    let rows = design_rows(&records, None);
    let ranking = ranking::rank(&rows, settings)?;
    write_ranking(dir, &ranking)?;
    let survival = survival(&rows, settings)?;
    let combinations = combinations(&study, &ranking);
    let mut modulated = Vec::new();
    for &lp in &study.modulator {
        let r = ranking::rank(&design_rows(&records, Some(lp)), settings)?;
        write_ranking(&dir.join(format!("modulator/prestretch={lp}")), &r)?;
        modulated.push((lp, r));
    }
    // Sensitivity of each parameter across the pre-stretch values.
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    // The header by name: written even for no rows.
    w.write_record(["prestretch", "parameter", "spread", "best_value"])?;
    for (lp, r) in &modulated {
        for inf in &r.influence {
            w.serialize(InfluenceAtPrestretch {
                prestretch: *lp,
                parameter: &inf.group,
                spread: inf.spread,
                best_value: &inf.best_label,
            })?;
        }
    }
    write_atomic(
        &dir.join("modulator/influence_by_prestretch.csv"),
        &w.into_inner().map_err(|e| e.into_error())?,
    )?;
    let fig = dir.join("figures");
    std::fs::create_dir_all(&fig).with_context(|| format!("cannot create {}", fig.display()))?;
    let group = |g: &str| -> Vec<&CaseOutcome> {
        outcomes.iter().filter(|o| o.planned.group == g).collect()
    };
    let mut index = FigureIndex {
        study: study.name.clone(),
        paper_numbers: true,
        groups: Vec::new(),
        baseline: deasim_study::records::case_json(&study.baseline_case()?),
    };
    let window = plot.steady_window;
    index.groups.push(write_group_data(
        &fig,
        "fig2",
        "prestretch (Fig. 2 pair)",
        &group("fig2"),
        true,
        window,
    )?);
    for (f, g) in FIGURE_GROUPS {
        index.groups.push(write_group_data(
            &fig,
            &format!("{f}_{g}"),
            g,
            &group(g),
            false,
            window,
        )?);
    }
    write_index(&fig, &index)?;
    let top: Vec<ranking::Scored> = ranking.global.iter().take(10).cloned().collect();
    let mut r10 = ranking.clone();
    r10.global = top;
    let tmp = fig.join(".fig10h");
    write_ranking(&tmp, &r10)?;
    std::fs::rename(
        tmp.join("ranking.csv"),
        fig.join("fig10h_ranking_top10.csv"),
    )?;
    std::fs::rename(tmp.join("radar.csv"), fig.join("fig10_radar.csv"))?;
    std::fs::rename(
        tmp.join("comprehensive.csv"),
        fig.join("fig11_comprehensive_radar.csv"),
    )?;
    std::fs::rename(
        tmp.join("parameter_influence.csv"),
        fig.join("fig11_parameter_ranking.csv"),
    )?;
    std::fs::remove_dir_all(&tmp)?;
    deasim_plot::figures::study_figures(dir, plot)?;
    Ok(ModeResult {
        records,
        survival,
        ranking,
        modulated,
        seconds,
        combinations,
    })
}

fn mode_summary(s: &mut String, preload: Preload, m: &ModeResult) {
    let (records, ranking, modulated, seconds) =
        (&m.records, &m.ranking, &m.modulated[..], m.seconds);
    let _ = writeln!(s, "## Preload mode `{}`\n", preload.name());
    let total = records.len();
    let ok = records.iter().filter(|r| r.status == "ok").count();
    let settled = records.iter().filter(|r| r.settling_time.is_some()).count();
    let _ = writeln!(s, "{total} cases ({ok} ok) in {seconds:.1} s; {settled} of them settle within their run (Ts defined).\n");
    let chaotic: Vec<String> = records
        .iter()
        .filter(|r| r.regime == "chaotic")
        .map(|r| format!("{} = {}", r.parameter, r.value))
        .collect();
    let _ = writeln!(
        s,
        "Regimes (largest Lyapunov exponent, stroboscopic cycles): {}. {}\n",
        deasim_study::cases::regime_counts(records),
        if chaotic.is_empty() {
            "No case is chaotic.".to_string()
        } else {
            format!(
                "Chaotic, so ranked like failed runs (their one-period indicators depend on the solver tolerance): {}.",
                chaotic.join(", ")
            )
        }
    );
    for c in &m.combinations {
        let values: Vec<String> = c.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let verdict = match &c.regime {
            Ok(r) => format!(
                "**{}**{}",
                r.regime,
                r.lyapunov.map_or(String::new(), |l| format!(
                    " (λ₁ = {} ± {} /s)",
                    crate::terminal::rate(l.exponent),
                    crate::terminal::rate(l.half_width)
                ))
            ),
            Err(e) => format!("not run: {e}"),
        };
        let _ = writeln!(
            s,
            "Best values combined, {} ({}): {verdict}.\n",
            c.who,
            values.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "| parameter | paper's best value | ours | agree |\n|---|---|---|---|"
    );
    for (g, paper) in PAPER_BEST {
        let ours = ranking
            .best_per_group
            .iter()
            .find(|b| b.group == g)
            .map_or("—".to_string(), |b| b.label.clone());
        let agree = if ours == paper { "yes" } else { "no" };
        let _ = writeln!(s, "| {g} | {paper} | {ours} | {agree} |");
    }
    for b in &ranking.best_per_group {
        if !PAPER_BEST.iter().any(|(g, _)| *g == b.group) {
            let _ = writeln!(s, "| {} | (not stated) | {} | — |", b.group, b.label);
        }
    }
    let first = ranking
        .comprehensive
        .first()
        .map_or("—", |c| c.group.as_str());
    let most = ranking.influence.first().map_or("—", |c| c.group.as_str());
    let _ = writeln!(
        s,
        "\nParameter to fix first — the most influential one, whose score spreads most across its values (`parameter_influence.csv`): ours **{most}**, the paper's **prestretch**{}. (The comprehensive radar, Fig. 11, compares the parameters' best values instead; it puts **{first}** first.)\n",
        if most == "prestretch" { " (agrees)" } else { " (differs)" }
    );
    survival_summary(s, preload, ranking, &m.survival);
    let _ = writeln!(
        s,
        "Top 10 parameter values (Fig. 10h; equal weights):\n\n```\n{}```\n",
        ranking_table(ranking, 10)
    );
    let _ = writeln!(
        s,
        "Pre-stretch as a modulator — best value of each parameter at each λp:\n"
    );
    let groups: Vec<String> = modulated
        .first()
        .map(|(_, r)| r.best_per_group.iter().map(|b| b.group.clone()).collect())
        .unwrap_or_default();
    let _ = writeln!(s, "| λp | {} |", groups.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(groups.len()));
    for (lp, r) in modulated {
        let cells: Vec<String> = groups
            .iter()
            .map(|g| {
                r.best_per_group
                    .iter()
                    .find(|b| &b.group == g)
                    .map_or("—".into(), |b| b.label.clone())
            })
            .collect();
        let _ = writeln!(s, "| {lp} | {} |", cells.join(" | "));
    }
    let _ = writeln!(s);
}

/// Runs everything and writes `out/{dead-load,released}/…` and `out/summary.md`;
/// `resume` continues the journals of an interrupted run.
fn run_modes(
    out: &Path,
    opts: &RunOptions,
    settings: &DesignSettings,
    plot: &PlotOptions,
    resume: bool,
) -> Result<()> {
    let mut summary = String::new();
    let _ = writeln!(
        summary,
        "# deasim reproduce — Wu, Cole & Wongratanaphisan (Actuators 2026, 15, 252)\n\n\
         The paper's Table A1 study (one parameter at a time around VHB4910, λp = 1.6, L0 = 40 mm, \
         H0 = 1 mm, V0 = 10 kV, 10 Hz sine), the Fig. 2 pair (λp = 1.0 vs 1.2) and the same space \
         repeated at λp = 1.2…2.0, in both preload modes, ranked with equal weights \
         (As, λmax larger is better; Mp, Ts, λmin smaller is better). The paper does not state its \
         weights, so rankings that depend on them may differ for that reason alone.\n"
    );
    let t0 = Instant::now();
    for preload in [Preload::DeadLoad, Preload::Released] {
        let dir = out.join(preload.name());
        let m = one_mode(&dir, preload, opts, settings, plot, resume)?;
        mode_summary(&mut summary, preload, &m);
    }
    let _ = writeln!(
        summary,
        "## Why the results differ from the paper\n\n\
         - **Dead load** (the paper's equations): the pre-stretched state is an equilibrium and the \
           film answers a 10 kV sine with a small forced oscillation at 2f, so amplitude-type \
           indicators are governed by the field (thinner films, higher voltage) and by the \
           closeness of 2f to the film's natural frequency, not by large free oscillations.\n\
         - **Released** (what the paper's figures show): the film is let go from λp⁻² and swings \
           about its stress-free state with an amplitude set by the pre-stretch; λmax, λmin and As \
           then depend mainly on λp and the material, barely on the drive.\n\
         - The model is undamped: most responses never settle, Ts is undefined for them and scores \
           as worst; the paper reports finite settling times, which an undamped model cannot give \
           under a consistent definition.\n\
         - The paper's weights are unknown; we use equal weights (`deasim rank --weights` changes them).\n\n\
         Total wall time: {:.1} s.\n",
        t0.elapsed().as_secs_f64()
    );
    write_atomic(&out.join("summary.md"), summary.as_bytes())?;
    write_report(out)?;
    Ok(())
}

/// Writes `out/report/index.html` from a reproduce folder (both modes and summary.md).
pub fn write_report(out: &Path) -> Result<(std::path::PathBuf, usize)> {
    let summary = std::fs::read_to_string(out.join("summary.md")).ok();
    let studies: Vec<deasim_plot::report::ReportStudy> = MODES
        .iter()
        .map(|m| deasim_plot::report::ReportStudy {
            heading: format!("Preload: {m}"),
            dir: out.join(m),
        })
        .collect();
    Ok(deasim_plot::report::write_report(
        out,
        "deasim reproduce — Wu, Cole & Wongratanaphisan (Actuators 2026, 15, 252)",
        summary.as_deref(),
        &studies,
    )?)
}

//! Argument groups shared by several commands: the case flags ([`CaseFlags`]), the
//! case of `simulate` and `frequency-response` ([`SimulateArgs`]), the figure options
//! ([`FigureArgs`]) and the design method's options ([`DesignArgs`]).

use anyhow::Result;
use clap::Args;
use deasim::base::units::{parse_quantity, Dimension};
use deasim::design::ranking::DesignSettings;
use deasim::run::case::{CaseBuilder, RawValue};
use std::path::PathBuf;

/// How figures are drawn.
#[derive(Debug, Args)]
pub struct FigureArgs {
    /// Image format of the figures: svg, png or both (SVG is always written; png and
    /// both add a PNG of each figure).
    #[arg(long, value_enum, ignore_case = true, default_value_t = deasim_plot::plot::Format::Svg)]
    pub format: deasim_plot::plot::Format,
    /// Leave the drive voltage off the time-response figure of `simulate --plot`.
    #[arg(long)]
    pub no_voltage_trace: bool,
    /// Length of the steady-state detail at the end of a run.
    #[arg(long, default_value = "20ms", allow_hyphen_values = true)]
    pub steady_window: String,
    /// Logarithmic amplitude axis for spectra.
    #[arg(long)]
    pub log_spectrum: bool,
}

impl FigureArgs {
    /// The plot options, validated.
    pub fn options(&self) -> Result<deasim_plot::figures::PlotOptions> {
        let steady_window = parse_quantity("steady_window", &self.steady_window, Dimension::Time)?;
        if steady_window <= 0.0 {
            anyhow::bail!(deasim::Error::out_of_range(
                "steady_window",
                steady_window,
                "must be > 0 s"
            ));
        }
        Ok(deasim_plot::figures::PlotOptions {
            format: self.format.with_svg(),
            voltage_trace: !self.no_voltage_trace,
            steady_window,
            log_spectrum: self.log_spectrum,
        })
    }
}

/// The design method's options, shared by `study`, `rank`, `reproduce` and `merge`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Weights of the indicators, e.g. As=2,Mp=1,Ts=1,lambda_max=1,lambda_min=1 (default all 1).
    #[arg(long)]
    weights: Option<String>,
    /// Directions, e.g. lambda_min=max (defaults: As, lambda_max max; Mp, Ts, lambda_min min).
    #[arg(long)]
    directions: Option<String>,
}

impl DesignArgs {
    /// The design settings: `--weights`, then `--directions`, over the defaults.
    pub fn settings(&self) -> Result<DesignSettings> {
        let mut s = DesignSettings::default();
        if let Some(w) = self.weights.as_deref() {
            s.set_weights(w)?;
        }
        if let Some(d) = self.directions.as_deref() {
            s.set_directions(d)?;
        }
        Ok(s)
    }
}

/// The case flags, shared by `simulate`, `frequency-response` and `study`: one
/// `--<flag>` per key of [`deasim::run::case::KEYS`] (its help and default from there).
/// Every flag is also a key of case files (`--config`) and of a study's `[baseline]`.
#[derive(Debug, Clone, Default)]
pub struct CaseFlags {
    /// The flags given, as (key, value), in table order.
    given: Vec<(&'static str, String)>,
}

impl CaseFlags {
    /// The (key, value) pairs given on the command line.
    pub fn pairs(&self) -> Vec<(&'static str, &str)> {
        self.given.iter().map(|(k, v)| (*k, v.as_str())).collect()
    }
}

impl clap::FromArgMatches for CaseFlags {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut flags = CaseFlags::default();
        flags.update_from_arg_matches(matches)?;
        Ok(flags)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        for key in deasim::run::case::KEYS {
            if let Some(v) = matches.get_one::<String>(key.name) {
                self.given.retain(|(k, _)| *k != key.name);
                self.given.push((key.name, v.clone()));
            }
        }
        let order = |k: &str| deasim::run::case::KEYS.iter().position(|d| d.name == k);
        self.given.sort_by_key(|(k, _)| order(k));
        Ok(())
    }
}

/// The help text of a case flag whose default a study plans differently (its
/// tolerances: [`deasim::design::study::STUDY_RTOL`], [`deasim::design::study::STUDY_ATOL`]).
pub fn study_help(name: &str, default: f64) -> String {
    let meaning = deasim::run::case::KEYS
        .iter()
        .find(|k| k.name == name)
        .map_or("", |k| k.meaning);
    format!("{meaning} [default in a study: {default:e}, unless its [baseline] sets it]")
}

impl Args for CaseFlags {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        deasim::run::case::KEYS.iter().fold(cmd, |cmd, key| {
            cmd.arg(
                clap::Arg::new(key.name)
                    .long(key.flag)
                    .value_name(key.name.to_ascii_uppercase())
                    .help(key.help())
                    .allow_hyphen_values(key.kind.is_numeric()),
            )
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

/// Flags of `deasim simulate`. Every case flag is also a key of `--config` files.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Case file (TOML) with the same keys as these flags; flags override it.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The case flags.
    #[command(flatten)]
    pub flags: CaseFlags,
    /// Output folder [default: out/simulate for simulate, out/frequency-response for
    /// frequency-response].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the indicators as JSON on stdout instead of the summary table.
    #[arg(long)]
    pub json: bool,
}

impl SimulateArgs {
    /// `--out`, or the command's default folder (each command has its own under
    /// `out/`, so that none is inside another's result folder).
    pub fn out_dir(&self, default: &str) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from(default))
    }
}

impl SimulateArgs {
    /// The (key, value) pairs given on the command line.
    pub fn pairs(&self) -> Vec<(&'static str, &str)> {
        self.flags.pairs()
    }
}

impl SimulateArgs {
    /// The settings of a command line's case as a builder: the `--config` file, then
    /// the flags over it (what `simulate` builds), so that a
    /// command can ask which keys were given, and whether as plain numbers.
    pub fn case_builder(&self) -> Result<CaseBuilder> {
        let mut builder = CaseBuilder::new();
        if let Some(path) = &self.config {
            builder.merge_toml_file(path)?;
        }
        let pairs = self.pairs();
        if let Some((film, half)) =
            deasim::run::case::keys::twins_given(pairs.iter().map(|(k, _)| *k))
        {
            let value = pairs
                .iter()
                .find(|(k, _)| *k == film)
                .map_or("", |(_, v)| *v);
            anyhow::bail!(deasim::Error::invalid(
                film,
                value,
                &format!("--{} is given too, and they are one setting ({film} = 2 x {half}): give one of them", half.replace('_', "-"))
            ));
        }
        for (key, value) in pairs {
            builder.set(key, &RawValue::Text(value.to_string()), None)?;
        }
        Ok(builder)
    }
}

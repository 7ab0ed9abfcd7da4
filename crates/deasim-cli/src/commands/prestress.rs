//! `deasim prestress`: the nominal pre-stress s(λp) of a pre-stretch, or the
//! pre-stretch a nominal pre-stress holds (the library's [`deasim::physics::prestretch`]).

use anyhow::Result;
use clap::Args;
use deasim::base::units::{parse_quantity, Dimension};
use deasim::physics::material::{Hyperelastic, Material};
use deasim::physics::prestretch::{nominal_prestress, prestretch_for_stress};

/// `deasim prestress`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("given").required(true).args(["prestretch", "stress"])))]
pub struct PrestressArgs {
    /// Material: preset name or material TOML file.
    #[arg(long, default_value = "VHB4910")]
    material: String,
    /// Pre-stretch ratio λp (>= 1): prints the nominal pre-stress s(λp).
    #[arg(long, conflicts_with = "stress", allow_hyphen_values = true)]
    prestretch: Option<String>,
    /// Nominal pre-stress (e.g. 558kPa): prints the pre-stretch that it holds.
    #[arg(long, allow_hyphen_values = true)]
    stress: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Computes one from the other and prints both.
pub fn run(args: &PrestressArgs) -> Result<()> {
    let material = Material::resolve(&args.material)?;
    let (lp, s) = match (&args.prestretch, &args.stress) {
        (Some(x), None) => {
            let lp = parse_quantity("prestretch", x, Dimension::Dimensionless)?;
            (lp, nominal_prestress(&material, lp)?)
        }
        (None, Some(x)) => {
            let s = parse_quantity("stress", x, Dimension::Stress)?;
            // −0 is 0 (printed as 0.00, not −0.00).
            (prestretch_for_stress(&material, s)?, s + 0.0)
        }
        _ => unreachable!("clap requires exactly one of --prestretch, --stress"),
    };
    if args.json {
        let v = deasim_study::records::PrestressJson {
            material: material.name().into(),
            prestretch: lp,
            prestress_pa: s,
            thickness_stretch: 1.0 / (lp * lp),
        };
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{}: pre-stretch λp = {lp:.6} ⇔ nominal pre-stress s = {:.2} kPa (thickness stretch λ = {:.6}; small-strain shear modulus {:.1} kPa)",
            material.name(),
            s / 1e3,
            1.0 / (lp * lp),
            material.law().shear_modulus() / 1e3
        );
    }
    Ok(())
}

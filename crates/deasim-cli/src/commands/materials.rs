//! `deasim materials`: lists the built-in materials, as a table or as JSON.

use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::material::Material;

/// `deasim materials`.
#[derive(Debug, Args)]
pub struct MaterialsArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Prints the presets.
pub fn run(args: &MaterialsArgs) -> Result<()> {
    let presets = Material::presets();
    if args.json {
        let list: Vec<_> = presets
            .iter()
            .map(deasim_study::records::material_json)
            .collect();
        println!("{}", serde_json::to_string_pretty(&list)?);
    } else {
        print!("{}", terminal::materials(&presets));
    }
    Ok(())
}

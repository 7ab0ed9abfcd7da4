//! `deasim materials`: lists the built-in materials (or the presets and material files
//! named), as a table or as JSON.

use crate::terminal;
use anyhow::Result;
use clap::Args;
use deasim::physics::material::Material;

/// `deasim materials`.
#[derive(Debug, Args)]
pub struct MaterialsArgs {
    /// Presets or material TOML files to show (a file `deasim fit` wrote, say), checked
    /// as every command reads them [default: every preset].
    #[arg(value_name = "MATERIAL")]
    materials: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Prints the presets, or the materials named.
pub fn run(args: &MaterialsArgs) -> Result<()> {
    let presets = if args.materials.is_empty() {
        Material::presets()
    } else {
        args.materials
            .iter()
            .map(|m| Material::resolve(m))
            .collect::<Result<_, _>>()?
    };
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

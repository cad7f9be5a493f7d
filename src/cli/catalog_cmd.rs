//! `motorsizer catalog check|list`.

use std::path::{Path, PathBuf};

use clap::Subcommand;
use motorsizer::catalog::{Catalog, Role};
use motorsizer::units::{rad_s_to_rpm, w_to_kw};

use super::Failure;

/// The default catalog of `catalog list`.
const DEFAULT_CATALOG: &str = "catalogs/motors.csv";

#[derive(Debug, Subcommand)]
pub enum CatalogCommand {
    /// Validate a catalog CSV: report every bad row, print a count by role.
    Check {
        /// The catalog CSV file.
        file: PathBuf,
    },
    /// List the motors of a catalog as a table.
    List {
        /// Only motors fit for this role (traction, fan or hydraulic).
        #[arg(long, value_parser = parse_role)]
        role: Option<Role>,
        /// The catalog CSV file.
        #[arg(default_value = DEFAULT_CATALOG)]
        file: PathBuf,
    },
}

fn parse_role(s: &str) -> Result<Role, String> {
    Role::parse(s)
        .ok_or_else(|| format!("unknown role {s:?}: expected one of traction, fan, hydraulic"))
}

fn load(path: &Path) -> Result<Catalog, Failure> {
    let catalog = Catalog::load(path).map_err(Failure::bad_input)?;
    for w in catalog.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(catalog)
}

pub fn run(cmd: CatalogCommand) -> Result<(), Failure> {
    match cmd {
        CatalogCommand::Check { file } => {
            let catalog = load(&file)?;
            println!(
                "{}: {} motors, all valid",
                file.display(),
                catalog.motors().len()
            );
            for (role, n) in catalog.count_by_role() {
                println!("  {:<10} {n}", role.as_str());
            }
            Ok(())
        }
        CatalogCommand::List { role, file } => {
            let catalog = load(&file)?;
            println!(
                "{:<24} {:<9} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8}  role",
                "id", "cooling", "mass_kg", "cont_nm", "peak_nm", "base_rpm", "max_rpm", "cont_kw",
            );
            for m in catalog
                .motors()
                .iter()
                .filter(|m| role.is_none_or(|r| m.has_role(r)))
            {
                let roles: Vec<&str> = m.roles.iter().map(|r| r.as_str()).collect();
                println!(
                    "{:<24} {:<9} {:>7.1} {:>8.1} {:>8.1} {:>8.0} {:>8.0} {:>8.1}  {}",
                    m.id,
                    m.cooling.as_str(),
                    m.mass_kg,
                    m.cont_torque_nm,
                    m.peak_torque_nm,
                    rad_s_to_rpm(m.base_speed_rad_s),
                    rad_s_to_rpm(m.max_speed_rad_s),
                    w_to_kw(m.cont_power_w),
                    roles.join("|")
                );
            }
            Ok(())
        }
    }
}

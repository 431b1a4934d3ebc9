//! `meadow theory dispersion`: linear dispersion (Airy) and the Biésel piston ratio for one depth
//! and period, from [`crate::theory::dispersion`].
use crate::theory::vegetation::check_positive;
use crate::theory::Dispersion;
use std::process::ExitCode;

/// Arguments of `meadow theory dispersion`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Still-water depth h \[m\] (> 0).
    #[arg(long)]
    pub depth: f64,
    /// Wave period T \[s\] (> 0).
    #[arg(long)]
    pub period: f64,
    /// Print JSON: {"k", "wavelength", "celerity", "group_velocity", "kh", "biesel"}.
    #[arg(long)]
    pub json: bool,
}

/// Run `meadow theory dispersion`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let h = check_positive("depth", args.depth).map_err(|e| e.as_option())?;
    let t = check_positive("period", args.period).map_err(|e| e.as_option())?;
    let d = Dispersion::from_period(t, h);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&d)?);
    } else {
        println!("linear dispersion, h = {h} m, T = {t} s");
        println!("  k              {:.12} 1/m", d.k);
        println!("  wavelength     {:.9} m", d.wavelength);
        println!("  celerity       {:.9} m/s", d.celerity);
        println!("  group_velocity {:.9} m/s", d.group_velocity);
        println!("  kh             {:.9}", d.kh);
        println!("  biesel (H/S)   {:.9}", d.biesel);
    }
    Ok(ExitCode::SUCCESS)
}

//! `meadow theory madsen`: Madsen (1971) second-order piston signal for regular waves
//! (`crate::wavemaker::madsen`, `docs/wave-theory.md` §6): first-order stroke
//! `S₀ = H/m₁`, second-harmonic amplitude `o₂`, Ursell number and its validity limit 8π²/3.
use crate::case::check_positive;
use crate::wavemaker::madsen::{madsen, URSELL_LIMIT};
use std::process::ExitCode;

/// Arguments of `meadow theory madsen`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Wave height H \[m\].
    #[arg(long)]
    pub height: f64,
    /// Wave period T \[s\].
    #[arg(long)]
    pub period: f64,
    /// Still-water depth h \[m\].
    #[arg(long)]
    pub depth: f64,
    /// Print JSON (keys stroke, second_harmonic, ursell, valid, kh, biesel).
    #[arg(long)]
    pub json: bool,
}

/// Run `meadow theory madsen`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let h = check_positive("--height", args.height)?;
    let t = check_positive("--period", args.period)?;
    let d = check_positive("--depth", args.depth)?;
    let m = madsen(h, t, d);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&m)?);
    } else {
        println!("Madsen (1971) piston, H = {h} m, T = {t} s, h = {d} m");
        println!("  kh                     {:.6}", m.kh);
        println!("  Biésel H/S (m1)        {:.6}", m.biesel);
        println!("  stroke S0 = H/m1       {:.6} m", m.stroke);
        println!(
            "  second harmonic o2     {:.6e} m   (X2 = o2 sin(2ωt + 2δ))",
            m.second_harmonic
        );
        println!(
            "  Ursell H L²/h³         {:.3}  ({} the limit 8π²/3 = {:.2})",
            m.ursell,
            if m.valid { "below" } else { "ABOVE" },
            URSELL_LIMIT
        );
    }
    Ok(ExitCode::SUCCESS)
}

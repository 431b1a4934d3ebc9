//! `meadow theory transfer`: the progressive-mode second-order transfer functions of Schäffer
//! (1996) for one ordered frequency pair (`crate::wavemaker::second_order`,
//! `docs/wave-theory.md` §1 and §7): paddle F⁺, F⁻ and bound elevation G⁺, G⁻, all
//! in 1/m, with `X₂ = ½ΣΣ a_na_m [F⁺ sin ψ⁺ + F⁻ sin ψ⁻]`, `η₂ = ½ΣΣ a_na_m [G⁺ cos ψ⁺ + G⁻ cos ψ⁻]`.
use crate::case::check_positive;
use crate::wavemaker::second_order::transfer;
use std::process::ExitCode;

/// Arguments of `meadow theory transfer`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Still-water depth h \[m\].
    #[arg(long)]
    pub depth: f64,
    /// First frequency f_n \[Hz\].
    #[arg(long)]
    pub f1: f64,
    /// Second frequency f_m \[Hz\].
    #[arg(long)]
    pub f2: f64,
    /// Print JSON (keys f_plus, f_minus, g_plus, g_minus).
    #[arg(long)]
    pub json: bool,
}

/// Run `meadow theory transfer`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let h = check_positive("--depth", args.depth)?;
    let f1 = check_positive("--f1", args.f1)?;
    let f2 = check_positive("--f2", args.f2)?;
    let t = transfer(f1, f2, h);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&t)?);
    } else {
        println!("Schäffer (1996) progressive-mode transfer functions, h = {h} m, fn = {f1} Hz, fm = {f2} Hz");
        println!("  F+ (paddle, fn+fm)     {:.12} 1/m", t.f_plus);
        println!("  F- (paddle, fn-fm)     {:.12} 1/m", t.f_minus);
        println!("  G+ (bound, fn+fm)      {:.12} 1/m", t.g_plus);
        println!("  G- (bound, fn-fm)      {:.12} 1/m", t.g_minus);
        if f1 == f2 {
            println!(
                "  (fn = fm: the difference terms are zero-frequency and left out, F- = G- = 0)"
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

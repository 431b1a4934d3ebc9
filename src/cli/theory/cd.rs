//! `meadow theory cd`: a bulk drag coefficient from a published relation, with that relation's
//! own Re/KC (from [`crate::theory::cd`]). Range warnings go to stderr.
use crate::theory::cd::{CdRelation, WaveVegConditions, NU_DEFAULT};
use crate::theory::vegetation::InputError;
use std::process::ExitCode;

/// Arguments of `meadow theory cd`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The relation: mendez-losada2004, ozeren2014, luhar-nepf2016, anderson-smith2014,
    /// jadhav2013, garzon2019, moller2014, cshore-universal.
    #[arg(long)]
    pub relation: String,
    /// Water depth h \[m\] (> 0).
    #[arg(long)]
    pub depth: f64,
    /// Representative wave period \[s\] (> 0).
    #[arg(long)]
    pub period: f64,
    /// Wave height \[m\]: Hrms for random waves, H for regular waves.
    #[arg(long)]
    pub height: f64,
    /// Stem (blade) frontal width b \[m\].
    #[arg(long)]
    pub b: f64,
    /// Canopy height l_v above the bed \[m\].
    #[arg(long)]
    pub lv: f64,
    /// Stem density N [stems/m²] (reported only).
    #[arg(long)]
    pub n: Option<f64>,
    /// Kinematic viscosity [m²/s].
    #[arg(long, default_value_t = NU_DEFAULT)]
    pub nu: f64,
    /// Print JSON: {"relation", "cd", "re", "kc", "q", "velocity", "k", "warnings"}.
    #[arg(long)]
    pub json: bool,
}

/// Run `meadow theory cd`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let rel: CdRelation = args
        .relation
        .parse()
        .map_err(|e: InputError| e.as_option())?;
    let mut c = WaveVegConditions::new(args.depth, args.period, args.height, args.b, args.lv);
    c.density = args.n;
    c.nu = args.nu;
    let r = rel.try_evaluate(&c).map_err(|e| e.as_option())?;
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
        println!(
            "{rel}: h = {} m, T = {} s, height = {} m, b = {} m, l_v = {} m",
            c.depth, c.period, c.height, c.b, c.lv
        );
        println!("  cd       {:.6}", r.cd);
        println!("  re       {}", opt(r.re));
        println!("  kc       {}", opt(r.kc));
        println!("  q        {}", opt(r.q));
        println!("  velocity {:.6} m/s", r.velocity);
    }
    Ok(ExitCode::SUCCESS)
}

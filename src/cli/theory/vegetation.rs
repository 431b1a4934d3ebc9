//! `meadow theory vegetation`: wave-height decay over a bottom-mounted canopy, Dalrymple et al.
//! (1984) for regular waves or Mendez & Losada (2004) for random waves, from
//! [`crate::theory::vegetation::decay`].
use crate::theory::vegetation::{decay, DecayInput, DecayModel, InputError};
use std::process::ExitCode;

/// Arguments of `meadow theory vegetation`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// dalrymple1984 (regular waves, --height = H0) or mendez-losada2004 (random waves,
    /// --height = Hrms0).
    #[arg(long)]
    pub model: String,
    /// Water depth h \[m\] (> 0).
    #[arg(long)]
    pub depth: f64,
    /// Wave period T \[s\] (> 0; for random waves the representative period).
    #[arg(long)]
    pub period: f64,
    /// Height at the leading edge \[m\]: H0 (dalrymple1984) or Hrms0 (mendez-losada2004).
    #[arg(long)]
    pub height: f64,
    /// Bulk drag coefficient Cd (> 0).
    #[arg(long)]
    pub cd: f64,
    /// Frontal area per unit volume a = N b [1/m] (> 0).
    #[arg(long)]
    pub a: f64,
    /// Canopy height l above the bed \[m\] (> 0; l >= h is emergent and clipped to h).
    #[arg(long)]
    pub canopy: f64,
    /// Distance into the canopy for height_at_x \[m\] (>= 0).
    #[arg(long, default_value_t = 0.0)]
    pub x: f64,
    /// Print JSON: {"model", "k", "kh", "alpha" | "beta", "height_at_x", "x", "emergent"}.
    #[arg(long)]
    pub json: bool,
}

/// Run `meadow theory vegetation`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let model: DecayModel = args.model.parse().map_err(|e: InputError| e.as_option())?;
    let input = DecayInput {
        depth: args.depth,
        period: args.period,
        height: args.height,
        cd: args.cd,
        a: args.a,
        canopy: args.canopy,
        x: args.x,
    };
    let r = decay(model, &input).map_err(|e| e.as_option())?;
    if r.emergent {
        eprintln!(
            "warning: canopy {} m >= depth {} m: emergent, clipped to the depth",
            args.canopy, args.depth
        );
    }
    if args.json {
        let mut m = serde_json::Map::new();
        m.insert("model".into(), model.name().into());
        m.insert("k".into(), r.k.into());
        m.insert("kh".into(), r.kh.into());
        m.insert(model.coefficient_name().into(), r.coefficient.into());
        m.insert("height_at_x".into(), r.height_at_x.into());
        m.insert("x".into(), args.x.into());
        m.insert("emergent".into(), r.emergent.into());
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(m))?
        );
    } else {
        println!(
            "{model}: h = {} m, T = {} s, height = {} m",
            args.depth, args.period, args.height
        );
        println!("  k           {:.12} 1/m (kh = {:.6})", r.k, r.kh);
        println!(
            "  {:<11} {:.12} 1/m",
            model.coefficient_name(),
            r.coefficient
        );
        println!("  height_at_x {:.12} m at x = {} m", r.height_at_x, args.x);
    }
    Ok(ExitCode::SUCCESS)
}

//! `meadow decay TABLE.csv`: fit `H0/H = 1 + βx` and `H = H0 e^(−k x)` to a table of wave heights
//! along a canopy ([`crate::analysis::decay`]).

use crate::analysis::decay;
use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `meadow decay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// CSV table with a header, one row per gauge: position \[m\] and wave height \[m\].
    pub file: PathBuf,
    /// Name of the position column.
    #[arg(long, default_value = "x", value_name = "NAME")]
    pub x_column: String,
    /// Name of the height column.
    #[arg(long, default_value = "h", value_name = "NAME")]
    pub h_column: String,
    /// Print JSON (beta, beta_stderr, r2, k_exp, …) instead of a summary.
    #[arg(long)]
    pub json: bool,
}

/// Read two named numeric columns of a CSV table.
fn read_table(args: &Args) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let path = &args.file;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .with_context(|| format!("cannot read `{}`", path.display()))?;
    let header: Vec<String> = rdr.headers()?.iter().map(String::from).collect();
    let find = |name: &str, opt: &str| {
        header.iter().position(|h| h == name).with_context(|| {
            format!(
                "`{}`: no column `{name}` ({opt}; columns: {})",
                path.display(),
                header.join(",")
            )
        })
    };
    let ix = find(&args.x_column, "--x-column")?;
    let ih = find(&args.h_column, "--h-column")?;
    let (mut x, mut h) = (Vec::new(), Vec::new());
    for (r, rec) in rdr.records().enumerate() {
        let rec = rec?;
        for (i, dst) in [(ix, &mut x), (ih, &mut h)] {
            let cell = rec.get(i).unwrap_or("");
            let v: f64 = cell
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .with_context(|| {
                    format!(
                        "`{}` row {}, column `{}`: value `{cell}` is not a finite number",
                        path.display(),
                        r + 1,
                        header[i]
                    )
                })?;
            dst.push(v);
        }
    }
    Ok((x, h))
}

/// Run `meadow decay`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (x, h) = read_table(&args)?;
    let fit = decay::fit_hyperbolic(&x, &h)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&fit)?);
    } else {
        println!(
            "points        {} (H0 = {} m at x0 = {} m)",
            fit.n, fit.h0, fit.x0
        );
        println!(
            "H0/H = 1 + beta (x - x0): beta = {:.6e} ± {:.2e} 1/m, r² = {:.6}",
            fit.beta, fit.beta_stderr, fit.r2
        );
        println!(
            "H = H0 exp(-k (x - x0)):  k    = {:.6e} ± {:.2e} 1/m, r² = {:.6}",
            fit.k_exp, fit.k_exp_stderr, fit.r2_exp
        );
    }
    Ok(ExitCode::SUCCESS)
}

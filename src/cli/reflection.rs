//! `meadow reflection FILE.csv --x x1,x2[,x3] --depth h`: incident/reflected separation of two
//! (Goda & Suzuki 1976) or three (Mansard & Funke 1980) gauge records
//! ([`crate::analysis::reflection`]).

use crate::analysis::reflection;
use crate::io::timeseries;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `meadow reflection`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Full-record FFT, no window. Bins outside the spacing rule (Goda & Suzuki: \
0.05 ≤ Δl/L ≤ 0.45; Mansard & Funke: the equivalent least-squares condition number) are excluded \
and counted."
)]
pub struct Args {
    /// CSV file with a header: a time column \[s\] and the gauge elevations \[m\].
    pub file: PathBuf,
    /// Gauge positions along the flume \[m\], one per gauge column, comma-separated (2 or 3).
    #[arg(
        long = "x",
        value_delimiter = ',',
        required = true,
        allow_hyphen_values = true
    )]
    pub x: Vec<f64>,
    /// Still-water depth \[m\].
    #[arg(long, allow_hyphen_values = true)]
    pub depth: f64,
    /// Name of the time column (default: the first column).
    #[arg(long, value_name = "NAME")]
    pub time: Option<String>,
    /// Gauge columns, comma-separated, in the order of --x (default: all but the time).
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    pub columns: Option<Vec<String>>,
    /// Lowest frequency analysed \[Hz\].
    #[arg(long, value_name = "F")]
    pub fmin: Option<f64>,
    /// Highest frequency analysed \[Hz\].
    #[arg(long, value_name = "F")]
    pub fmax: Option<f64>,
    /// Print JSON instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Write the incident and reflected spectra (bins used) to this CSV.
    #[arg(long, value_name = "OUT.csv")]
    pub spectra: Option<PathBuf>,
}

/// Run `meadow reflection`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let ts = timeseries::read_csv(&args.file, args.time.as_deref(), args.columns.as_deref())?;
    anyhow::ensure!(
        ts.columns.len() == args.x.len(),
        "--x has {} position(s) but {} gauge column(s) were read ({}): give one position per \
         column, or choose the columns with --columns",
        args.x.len(),
        ts.columns.len(),
        ts.names.join(",")
    );
    let eta: Vec<&[f64]> = ts.columns.iter().map(Vec::as_slice).collect();
    let r = reflection::separate(&eta, &args.x, args.depth, ts.dt, args.fmin, args.fmax)?;
    if let Some(path) = &args.spectra {
        timeseries::write_csv(
            path,
            &["f", "s_incident", "s_reflected"],
            &[&r.f, &r.s_incident, &r.s_reflected],
        )?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!("method          {}", r.method.name());
        println!(
            "gauges          {} at x = {:?} m, depth {} m",
            ts.names.join(","),
            args.x,
            args.depth
        );
        println!("Hm0 incident    {:.6} m", r.hm0_incident);
        println!("Hm0 reflected   {:.6} m", r.hm0_reflected);
        println!("Kr              {:.6}", r.kr);
        println!(
            "bins            {} used, {} excluded by the spacing rule (df = {:.6} Hz, {:.6}–{:.6} Hz)",
            r.n_bins_used,
            r.n_bins_excluded,
            r.df,
            r.f.first().copied().unwrap_or(f64::NAN),
            r.f.last().copied().unwrap_or(f64::NAN)
        );
    }
    Ok(ExitCode::SUCCESS)
}

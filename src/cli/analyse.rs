//! `meadow analyse FILE.csv`: Welch spectrum, moments, Hm0 with its confidence interval, periods
//! and zero-crossing statistics of each elevation column of a CSV time series
//! ([`crate::analysis`]; CSV rules in [`crate::io::timeseries`]).

use crate::analysis::moments::SpectralStats;
use crate::analysis::zero_crossing::{Crossing, ZeroCrossingStats};
use crate::analysis::{self, AnalyseOptions, RecordAnalysis};
use crate::io::timeseries;
use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `meadow analyse`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Default nperseg: the largest power of two giving at least 8 segments at 50 % \
overlap (nperseg ≤ 2N/9), capped at 4096. Moments: rectangle rule over the one-sided bins, f = 0 \
excluded. Hm0 interval: chi-square with Welch's equivalent degrees of freedom."
)]
pub struct Args {
    /// CSV file with a header: a time column \[s\] and elevation columns \[m\].
    pub file: PathBuf,
    /// Name of the time column (default: the first column).
    #[arg(long, value_name = "NAME")]
    pub time: Option<String>,
    /// Elevation columns to analyse, comma-separated (default: all but the time).
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    pub columns: Option<Vec<String>>,
    /// Welch segment length in samples (default: see below).
    #[arg(long, value_name = "N")]
    pub nperseg: Option<usize>,
    /// Overlap between segments in samples (default: nperseg/2).
    #[arg(long, value_name = "M")]
    pub noverlap: Option<usize>,
    /// Lowest frequency included in the moments \[Hz\].
    #[arg(long, value_name = "F")]
    pub fmin: Option<f64>,
    /// Highest frequency included in the moments \[Hz\].
    #[arg(long, value_name = "F")]
    pub fmax: Option<f64>,
    /// Confidence level of the Hm0 interval, in (0, 1).
    #[arg(long, default_value_t = 0.90, value_name = "C")]
    pub confidence: f64,
    /// Use zero down-crossings instead of up-crossings.
    #[arg(long)]
    pub down: bool,
    /// Print JSON `{"<column>": {m_1, m0, …, t13}}` instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write the spectra to this CSV (columns f, then one per gauge) [m²/Hz].
    #[arg(long, value_name = "OUT.csv")]
    pub psd: Option<PathBuf>,
    /// Draw the spectra to this PNG.
    #[arg(long, value_name = "OUT.png")]
    pub plot: Option<PathBuf>,
}

/// The JSON record of one column: spectral then wave-by-wave keys, in the documented order.
#[derive(serde::Serialize)]
struct ColumnJson<'a> {
    #[serde(flatten)]
    spectral: &'a SpectralStats,
    #[serde(flatten)]
    waves: &'a ZeroCrossingStats,
}

/// `{"<column>": {…}, …}` in column order.
fn to_json(names: &[String], results: &[RecordAnalysis]) -> anyhow::Result<String> {
    let mut out = String::from("{\n");
    for (i, (name, r)) in names.iter().zip(results).enumerate() {
        let body = serde_json::to_string_pretty(&ColumnJson {
            spectral: &r.spectral,
            waves: &r.waves,
        })?;
        let body = body.replace('\n', "\n  ");
        out.push_str(&format!("  {}: {}", serde_json::to_string(name)?, body));
        out.push_str(if i + 1 < names.len() { ",\n" } else { "\n" });
    }
    out.push('}');
    Ok(out)
}

/// A table row: label, unit, getter.
type Row = (&'static str, &'static str, fn(&RecordAnalysis) -> f64);

fn table(names: &[String], results: &[RecordAnalysis], crossing: Crossing) -> String {
    let rows: [Row; 21] = [
        ("m_1", "m² s", |r| r.spectral.m_1),
        ("m0", "m²", |r| r.spectral.m0),
        ("m1", "m²/s", |r| r.spectral.m1),
        ("m2", "m²/s²", |r| r.spectral.m2),
        ("m4", "m²/s⁴", |r| r.spectral.m4),
        ("Hm0", "m", |r| r.spectral.hm0),
        ("Hm0 CI low", "m", |r| r.spectral.hm0_ci_low),
        ("Hm0 CI high", "m", |r| r.spectral.hm0_ci_high),
        ("Tp (peak bin)", "s", |r| r.spectral.tp),
        ("Tp (parabolic)", "s", |r| r.spectral.tp_parabolic),
        ("Tp (S⁴, Young)", "s", |r| r.spectral.tp_s4),
        ("Tm01", "s", |r| r.spectral.tm01),
        ("Tm02", "s", |r| r.spectral.tm02),
        ("Tm-1,0", "s", |r| r.spectral.tm_10),
        ("waves", "", |r| r.waves.n_waves as f64),
        ("H1/3", "m", |r| r.waves.h13),
        ("H1/10", "m", |r| r.waves.h110),
        ("Hrms", "m", |r| r.waves.hrms),
        ("Hmax", "m", |r| r.waves.hmax),
        ("Tz", "s", |r| r.waves.tz),
        ("T1/3", "s", |r| r.waves.t13),
    ];
    let mut s = String::new();
    s.push_str(&format!("{:<22}", "quantity"));
    for n in names {
        s.push_str(&format!(" {n:>14}"));
    }
    s.push('\n');
    for (label, unit, get) in rows {
        let head = if unit.is_empty() {
            label.to_string()
        } else {
            format!("{label} [{unit}]")
        };
        s.push_str(&format!("{head:<22}"));
        for r in results {
            let v = get(r);
            if label == "waves" {
                s.push_str(&format!(" {:>14}", v as usize));
            } else {
                s.push_str(&format!(" {v:>14.6e}"));
            }
        }
        s.push('\n');
    }
    if let Some(r) = results.first() {
        let sp = &r.spectrum;
        s.push_str(&format!(
            "Welch: nperseg {}, noverlap {}, {} segments, df = {:.6} Hz, {:.1} dof/bin; moments over \
             {:.6}–{:.6} Hz ({} bins); CI at {:.0} %; {} crossings\n",
            sp.nperseg,
            sp.noverlap,
            sp.n_segments,
            sp.df(),
            sp.dof,
            r.band.f_lo,
            r.band.f_hi,
            r.band.n_bins,
            100.0 * r.band.confidence,
            if crossing == Crossing::Up { "up" } else { "down" },
        ));
    }
    s
}

/// Run `meadow analyse`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let ts = timeseries::read_csv(&args.file, args.time.as_deref(), args.columns.as_deref())?;
    let crossing = if args.down {
        Crossing::Down
    } else {
        Crossing::Up
    };
    let opts = AnalyseOptions {
        nperseg: args.nperseg,
        noverlap: args.noverlap,
        fmin: args.fmin,
        fmax: args.fmax,
        confidence: args.confidence,
        crossing,
    };
    let fs = ts.fs();
    let mut results = Vec::with_capacity(ts.columns.len());
    for (name, col) in ts.names.iter().zip(&ts.columns) {
        let r = analysis::analyse(col, fs, &opts).with_context(|| format!("column `{name}`"))?;
        results.push(r);
    }
    if let Some(path) = &args.psd {
        let mut header = vec!["f"];
        header.extend(ts.names.iter().map(String::as_str));
        let mut cols: Vec<&[f64]> = vec![&results[0].spectrum.f];
        cols.extend(results.iter().map(|r| r.spectrum.s.as_slice()));
        timeseries::write_csv(path, &header, &cols)
            .with_context(|| format!("writing --psd {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let curves: Vec<_> = ts
            .names
            .iter()
            .zip(&results)
            .map(|(n, r)| crate::plot::spectrum::SpectrumCurve {
                label: n,
                spectrum: &r.spectrum,
                stats: &r.spectral,
            })
            .collect();
        let title = format!(
            "Welch spectrum of {}",
            args.file
                .file_name()
                .map_or("record".into(), |f| f.to_string_lossy())
        );
        crate::plot::spectrum::draw_spectra(path, &title, &curves)
            .with_context(|| format!("writing --plot {}", path.display()))?;
    }
    if args.json {
        println!("{}", to_json(&ts.names, &results)?);
    } else {
        print!("{}", table(&ts.names, &results, crossing));
    }
    Ok(ExitCode::SUCCESS)
}

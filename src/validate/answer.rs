//! What a finished run says about the wave it was asked for: the table `meadow run` ends with,
//! and the figures behind it, computed from the run folder (`case.toml`, `gauges.csv`,
//! `summary.json`) with the functions the validation checks use ([`Ctx`]).
//!
//! * The analysis window starts when the ramp and the wave front have passed the farthest
//!   elevation gauge outside the damping zone: `t0 = ramp + x_far / c_g + 2T` (c_g by linear
//!   dispersion at the target period; Dean & Dalrymple 1991), and runs to the record's end.
//! * Regular waves, per gauge: the first-harmonic height 2a₁ (least squares over whole periods,
//!   [`crate::analysis::harmonics`]) and the mean zero-down-crossing period against the paddle's
//!   target H and T; the reflection coefficient |Z_R|/|Z_I| separated over those gauges
//!   (Goda & Suzuki 1976 for two, Mansard & Funke 1980 for more; [`separate_regular`]).
//! * Irregular waves, per gauge: Hm0 over the wavemaker's band and Tp (Welch) against Hs and Tp.
//! * The mass error the solver reports, and the figures written.

use super::config::Analysis;
use super::evaluate::{regular_period, stats, target_period, Ctx};
use super::figures::{self, Measure};
use super::record::RunResult;
use crate::analysis::reflection::separate_regular;
use crate::theory::dispersion::Dispersion;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

/// One gauge's line of the table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GaugeAnswer {
    /// Gauge name.
    pub name: String,
    /// Position from the paddle \[m\].
    pub x: f64,
    /// Measured height \[m\] (first harmonic 2a₁, or Hm0).
    pub height: f64,
    /// Measured period \[s\] (mean zero-crossing period, or Tp).
    pub period: f64,
}

/// The table of a finished run.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Answer {
    /// What `height` is (`"H1 = 2a1"` or `"Hm0"`).
    pub height_kind: &'static str,
    /// What `period` is.
    pub period_kind: &'static str,
    /// The paddle's target height \[m\] (H or Hs).
    pub target_height: f64,
    /// The target period \[s\] (T or Tp).
    pub target_period: f64,
    /// The analysis window \[s\].
    pub window: (f64, f64),
    /// Per elevation gauge outside the damping zone.
    pub gauges: Vec<GaugeAnswer>,
    /// Reflection coefficient (regular waves, two or more gauges).
    pub kr: Option<f64>,
    /// Why there is no reflection coefficient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kr_note: Option<String>,
    /// The solver's relative mass error.
    pub mass_error: Option<f64>,
    /// The figures written into the run folder (relative paths).
    pub figures: Vec<String>,
}

/// Analyse the finished run in `dir` and draw its figures (`timeseries.png`, `spectra.png`,
/// `heights_along_flume.png`) there.
pub fn answer(dir: &Path) -> Result<Answer, String> {
    let r = RunResult::load_dir(dir)?;
    let regular = r.case.wavemaker.height().is_some();
    let period = target_period(&r);
    let gauges = analysed_gauges(&r)?;
    let (t0, end) = analysis_window(&r, &gauges, period)?;
    let analysis = Analysis {
        t_start: Some(t0),
        ..Default::default()
    };
    let runs = BTreeMap::from([("run".to_string(), r)]);
    let planned = BTreeSet::new();
    let ctx = Ctx {
        runs: &runs,
        planned: &planned,
        analysis: &analysis,
    };
    let r = &runs["run"];
    let lines = gauge_answers(&ctx, r, &gauges, regular)?;
    let kr = if !regular {
        Err("irregular waves: see `meadow reflection`".to_string())
    } else if gauges.len() < 2 {
        Err("one gauge: two are needed".to_string())
    } else {
        reflection(r, &gauges, t0, end)
    };
    let target = r
        .case
        .wavemaker
        .height()
        .or(r.case.wavemaker.hs())
        .unwrap_or(f64::NAN);
    draw_figures(&ctx, r, dir, &gauges, regular, target)?;
    Ok(Answer {
        height_kind: if regular { "H1 = 2a1" } else { "Hm0" },
        period_kind: if regular { "T (zero-crossing)" } else { "Tp" },
        target_height: target,
        target_period: period,
        window: (t0, end),
        gauges: lines,
        kr: kr.as_ref().ok().copied(),
        kr_note: kr.err(),
        mass_error: r
            .summary
            .as_ref()
            .ok()
            .and_then(|s| s.as_ref().map(|s| s.mass_error)),
        figures: figures_written(dir),
    })
}

/// The elevation gauges outside the damping zone that have a record (name, x), in the case's
/// order; an error if there is none.
fn analysed_gauges(r: &RunResult) -> Result<Vec<(String, f64)>, String> {
    let damp = r
        .case
        .flume
        .damping
        .as_ref()
        .map_or(f64::INFINITY, |d| d.x_start);
    let gauges: Vec<(String, f64)> = r
        .case
        .gauges
        .iter()
        .filter(|g| g.kind.is_elevation() && g.x < damp && r.record.columns.contains_key(&g.name))
        .map(|g| (g.name.clone(), g.x))
        .collect();
    if gauges.is_empty() {
        return Err("no elevation gauge outside the damping zone".into());
    }
    Ok(gauges)
}

/// The analysis window (module doc): from when the ramp and the wave front have passed the
/// farthest of `gauges` to the record's end; an error if that leaves under 4 periods.
fn analysis_window(
    r: &RunResult,
    gauges: &[(String, f64)],
    period: f64,
) -> Result<(f64, f64), String> {
    let x_far = gauges.iter().map(|g| g.1).fold(0.0, f64::max);
    let cg = Dispersion::from_period(period, r.case.flume.depth).group_velocity;
    let t0 = r.case.wavemaker.ramp + x_far / cg + 2.0 * period;
    let end = r.record.end();
    if end - t0 < 4.0 * period {
        return Err(format!(
            "the record ends at {end:.1} s; the wave front passes the last gauge ({x_far} m) at \
             {t0:.1} s: at least 4 periods ({:.1} s) more are needed to say what arrived",
            4.0 * period
        ));
    }
    Ok((t0, end))
}

/// Each gauge's measured height and period over the context's window: 2a₁ and the mean
/// zero-crossing period for a regular wave, Hm0 and Tp over the wavemaker's band otherwise.
fn gauge_answers(
    ctx: &Ctx,
    r: &RunResult,
    gauges: &[(String, f64)],
    regular: bool,
) -> Result<Vec<GaugeAnswer>, String> {
    let mut lines = Vec::new();
    for (g, x) in gauges {
        let (height, per) = if regular {
            (2.0 * ctx.harmonic(r, g, 1)?, ctx.crossings(r, g)?.tz)
        } else {
            let (lo, hi) = ctx.band(r);
            let s = stats(&ctx.spectrum(r, g)?, Some(lo), Some(hi))?;
            (s.hm0, s.tp)
        };
        lines.push(GaugeAnswer {
            name: g.clone(),
            x: *x,
            height,
            period: per,
        });
    }
    Ok(lines)
}

/// Draw the run's figures into `dir`: the validation's run figures and the heights along the
/// flume against the paddle's `target` at every gauge.
fn draw_figures(
    ctx: &Ctx,
    r: &RunResult,
    dir: &Path,
    gauges: &[(String, f64)],
    regular: bool,
    target: f64,
) -> Result<(), String> {
    let names = ["run".to_string()];
    figures::run_figures(ctx, "run", r).map_err(|e| format!("figures: {e}"))?;
    let measure = if regular { Measure::H1 } else { Measure::Hm0 };
    let targets: Vec<figures::HeightReference> = gauges
        .iter()
        .map(|(_, x)| figures::HeightReference {
            run: "run".into(),
            measure,
            x: *x,
            value: target,
            allowed: (None, None),
            mean_over: false,
        })
        .collect();
    figures::heights_along_flume(
        ctx,
        &dir.join("heights_along_flume.png"),
        measure,
        &[(String::new(), names.to_vec())],
        &BTreeMap::new(),
        &targets,
    )
    .map_err(|e| format!("figures: {e}"))
}

/// The figures in the run folder `dir` (relative paths): the three the answer draws, the last
/// snapshot PNG and the ParaView series, those that exist.
fn figures_written(dir: &Path) -> Vec<String> {
    let mut figs: Vec<String> = ["timeseries.png", "spectra.png", "heights_along_flume.png"]
        .iter()
        .filter(|f| dir.join(f).is_file())
        .map(|f| f.to_string())
        .collect();
    if let Some(last) = last_file(&dir.join("png"), "png") {
        figs.push(format!("png/{last}"));
    }
    if dir.join("snapshots.pvd").is_file() {
        figs.push("snapshots.pvd (ParaView)".into());
    }
    figs
}

/// |Z_R| / |Z_I| of the regular wave over the gauges.
fn reflection(r: &RunResult, gauges: &[(String, f64)], t0: f64, t1: f64) -> Result<f64, String> {
    let period = regular_period(r, "the reflection coefficient")?;
    let mut eta = Vec::new();
    let mut dt = 0.0;
    for (g, _) in gauges {
        let (e, fs) = r.record.window(g, t0, t1)?;
        dt = 1.0 / fs;
        eta.push(e);
    }
    let n = eta.iter().map(|e| e.len()).min().unwrap_or(0);
    let views: Vec<&[f64]> = eta.iter().map(|e| &e[..n]).collect();
    let x: Vec<f64> = gauges.iter().map(|g| g.1).collect();
    let (zi, zr) =
        separate_regular(&views, &x, r.case.flume.depth, dt, period).map_err(|e| e.to_string())?;
    Ok(zr.norm() / zi.norm())
}

/// The last file (by name) with extension `ext` in `dir`.
fn last_file(dir: &Path, ext: &str) -> Option<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(&format!(".{ext}")))
        .collect();
    v.sort();
    v.pop()
}

impl Answer {
    /// The table as `meadow run` prints it.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "What arrived (over t = {:.1}-{:.1} s, after the ramp and the wave front):",
            self.window.0, self.window.1
        );
        let _ = writeln!(
            s,
            "  gauge   x [m]   {:>9} [m]  target   error   {} [s]  target   error",
            self.height_kind, self.period_kind
        );
        for g in &self.gauges {
            let _ = writeln!(
                s,
                "  {:<6} {:>5.2}   {:>13.4}  {:>6.4}  {:>+5.1} %  {:>width$.3}  {:>6.3}  {:>+5.1} %",
                g.name,
                g.x,
                g.height,
                self.target_height,
                100.0 * (g.height / self.target_height - 1.0),
                g.period,
                self.target_period,
                100.0 * (g.period / self.target_period - 1.0),
                width = self.period_kind.len() + 4,
            );
        }
        match (&self.kr, &self.kr_note) {
            (Some(k), _) => {
                let _ = writeln!(s, "  reflection Kr = {k:.3} (over the gauges above)");
            }
            (None, why) => {
                let why = why.as_deref().unwrap_or("-");
                let _ = writeln!(s, "  reflection Kr: - ({why})");
            }
        }
        if let Some(m) = self.mass_error {
            let _ = writeln!(s, "  mass error {m:.1e}");
        }
        if !self.figures.is_empty() {
            let _ = writeln!(s, "  figures: {}", self.figures.join(", "));
        }
        s
    }
}

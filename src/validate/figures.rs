//! The figures of a case, computed with the functions its checks use ([`Ctx`]) so that each
//! shows what was judged: per run `timeseries.png` (the analysis window shaded) and
//! `spectra.png` (the Welch spectra of the checks' window and segments, the band of the spectral
//! checks shaded, the wavemaker's target density); per case `heights_along_flume.png` (Hrms over
//! the window at every elevation gauge of every run, with the reference of every Hrms check at
//! one gauge) and `decay_<run>.png` for every `decay_beta` check (the fitted points, the fit and
//! the closed-form reference). `predicted_vs_reference.png` is drawn with the summary
//! ([`super::report`]).

use super::assemble::Vars;
use super::config::CaseConfig;
use super::evaluate::{run_name, Ctx};
use super::plan::Instance;
use super::quantity::{Gauges, Quantity, Reference};
use super::record::RunResult;
use crate::plot::validation::{self as plot, Curve};
use std::collections::BTreeMap;
use std::path::Path;

type DynErr = Box<dyn std::error::Error>;

/// Every figure of a case ([`super::driver`]).
pub fn case_figures(
    ctx: &Ctx,
    cfg: &CaseConfig,
    instances: &[Instance],
    rows: &[(Option<String>, Vars)],
    out_root: &Path,
) -> Result<(), DynErr> {
    for (name, r) in ctx.runs {
        run_figures(ctx, name, r)?;
    }
    let refs = reference_heights(ctx, cfg, instances, rows);
    heights_along_flume(ctx, &out_root.join("heights_along_flume.png"), &refs)?;
    decay_figures(ctx, cfg, instances, rows, out_root)
}

/// `timeseries.png` and `spectra.png` of one run, into its folder.
pub fn run_figures(ctx: &Ctx, name: &str, r: &RunResult) -> Result<(), DynErr> {
    let elevation: Vec<&str> = r
        .case
        .gauges
        .iter()
        .filter(|g| g.kind.is_elevation() && r.record.columns.contains_key(&g.name))
        .map(|g| g.name.as_str())
        .collect();
    let (t0, t1) = ctx.window(r);
    let series: Vec<Curve> = elevation
        .iter()
        .map(|g| Curve {
            label: g.to_string(),
            x: r.record.time.clone(),
            y: r.record.columns[*g].clone(),
        })
        .collect();
    let h = r
        .case
        .wavemaker
        .hs()
        .or(r.case.wavemaker.height())
        .unwrap_or(0.1);
    let title = format!(
        "{name}: elevation at the gauges (offset {:.3} m each); shaded: the analysis window",
        1.5 * h
    );
    plot::timeseries(
        &r.dir.join("timeseries.png"),
        &plot::TimeseriesFigure {
            title: &title,
            series: &series,
            offset: 1.5 * h,
            window: (t0, t1),
        },
    )?;
    spectra(ctx, name, r, &elevation)
}

fn spectra(ctx: &Ctx, name: &str, r: &RunResult, gauges: &[&str]) -> Result<(), DynErr> {
    let curves: Vec<Curve> = gauges
        .iter()
        .filter_map(|g| {
            let s = ctx.spectrum(r, g).ok()?;
            Some(Curve {
                label: g.to_string(),
                x: s.f,
                y: s.s,
            })
        })
        .collect();
    let tp = super::evaluate::target_period(r);
    let f_max = 4.0 / tp;
    let f: Vec<f64> = (1..400).map(|i| i as f64 * f_max / 400.0).collect();
    let target = r
        .case
        .wavemaker
        .target_density(r.case.flume.depth, &f)
        .map(|s| Curve {
            label: "target (wavemaker spectrum of the discrete set)".into(),
            x: f,
            y: s,
        });
    let (t0, t1) = ctx.window(r);
    let band = ctx.band(r);
    let title = format!(
        "{name}: Welch spectra over t = {t0:.1}–{t1:.1} s, {:.1} s segments; shaded: band \
         {:.3}–{:.3} Hz",
        ctx.segment(r),
        band.0,
        band.1
    );
    plot::spectra(
        &r.dir.join("spectra.png"),
        &plot::SpectraFigure {
            title: &title,
            curves: &curves,
            target: target.as_ref(),
            band,
            f_max,
        },
    )
}

/// Hrms over the analysis window at every elevation gauge of every run, against x.
pub fn heights_along_flume(
    ctx: &Ctx,
    path: &Path,
    references: &[(String, f64, f64)],
) -> Result<(), DynErr> {
    if ctx.runs.is_empty() {
        return Ok(());
    }
    let mut runs = Vec::new();
    let mut spans = Vec::new();
    let mut x_max: f64 = 1.0;
    for (name, r) in ctx.runs {
        let mut pts: Vec<(f64, f64)> = r
            .case
            .gauges
            .iter()
            .filter(|g| g.kind.is_elevation())
            .filter_map(|g| Some((g.x, ctx.hrms(r, &g.name).ok().filter(|h| h.is_finite())?)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        runs.push(Curve {
            label: name.clone(),
            x: pts.iter().map(|p| p.0).collect(),
            y: pts.iter().map(|p| p.1).collect(),
        });
        for p in &r.case.vegetation {
            if !spans.contains(&(p.x_start, p.x_end)) {
                spans.push((p.x_start, p.x_end));
            }
        }
        x_max = x_max.max(r.case.flume.length);
    }
    plot::heights_along_flume(
        path,
        &plot::HeightsFigure {
            title: "zero-down-crossing Hrms over the analysis window (shaded: canopy; crosses: \
                    the checks' references)",
            y_desc: "Hrms [m]",
            runs: &runs,
            references,
            spans: &spans,
            x_max,
        },
    )
}

/// `(run, gauge x, reference)` of every Hrms check at one gauge whose reference evaluates.
fn reference_heights(
    ctx: &Ctx,
    cfg: &CaseConfig,
    instances: &[Instance],
    rows: &[(Option<String>, Vars)],
) -> Vec<(String, f64, f64)> {
    let mut out = Vec::new();
    for i in instances {
        let c = &cfg.checks[i.check];
        let (
            Quantity::Hrms {
                run,
                at: Gauges::One(g),
            },
            Some(rf),
        ) = (&c.quantity, &c.reference)
        else {
            continue;
        };
        let row = i.row.as_deref();
        let rn = run_name(run, row);
        let vars = vars_of(rows, row);
        let (Some(r), Ok(v)) = (ctx.runs.get(&rn), ctx.reference(rf, row, &vars, rows)) else {
            continue;
        };
        if let Ok(x) = r.gauge_x(g) {
            out.push((rn, x, v));
        }
    }
    out
}

fn vars_of(rows: &[(Option<String>, Vars)], row: Option<&str>) -> Vars {
    rows.iter()
        .find(|(k, _)| k.as_deref() == row)
        .map(|(_, v)| v.clone())
        .unwrap_or_default()
}

/// `decay_<run>.png` (`_2`, … for further checks of the same run) for every `decay_beta` check.
fn decay_figures(
    ctx: &Ctx,
    cfg: &CaseConfig,
    instances: &[Instance],
    rows: &[(Option<String>, Vars)],
    out_root: &Path,
) -> Result<(), DynErr> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for i in instances {
        let c = &cfg.checks[i.check];
        let Quantity::DecayBeta { run, .. } = &c.quantity else {
            continue;
        };
        let row = i.row.as_deref();
        let (Ok((xs, hs)), Ok(beta)) = (
            ctx.decay_points(&c.quantity, row),
            ctx.quantity(&c.quantity, row, rows),
        ) else {
            continue;
        };
        let theory = match &c.reference {
            Some(rf @ Reference::Theory(t)) => ctx
                .reference(rf, row, &vars_of(rows, row), rows)
                .ok()
                .map(|b| (b, t.display_name())),
            _ => None,
        };
        let rn = run_name(run, row);
        let spans: Vec<(f64, f64)> = ctx.runs.get(&rn).map_or(Vec::new(), |r| {
            r.case
                .vegetation
                .iter()
                .map(|p| (p.x_start, p.x_end))
                .collect()
        });
        let n = seen.entry(rn.clone()).or_insert(0);
        *n += 1;
        let file = match *n {
            1 => format!("decay_{rn}.png"),
            n => format!("decay_{rn}_{n}.png"),
        };
        plot::decay_figure(
            &out_root.join(file),
            &i.label,
            &xs,
            &hs,
            beta,
            theory,
            &spans,
        )?;
    }
    Ok(())
}

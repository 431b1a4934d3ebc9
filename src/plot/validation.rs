//! Validation figures (PNG), drawn from saved gauge records only: elevation time series, Welch
//! spectra against the target JONSWAP spectrum, wave height along the flume for every run of a
//! case (with the canopy span shaded), and meadow against the reference for every check of a
//! case. The flume snapshot over the meadow is the solver's own PNG output (`src/plot/snapshot.rs`,
//! written into each run folder when the case asks for it); it is not redrawn here.

use crate::validate::adapter;
use crate::validate::assemble::{gauge_x, get_f64};
use crate::validate::evaluate::RunResult;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

type DynErr = Box<dyn std::error::Error>;

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// JONSWAP spectral density (Hasselmann et al. 1973) normalised so that 4√m0 = Hs over all f,
/// by numerical quadrature (for the "target" curve only; the wavemaker owns the real target).
fn jonswap(hs: f64, tp: f64, gamma: f64, f: &[f64]) -> Vec<f64> {
    let fp = 1.0 / tp;
    let shape = |x: f64| {
        if x <= 0.0 {
            return 0.0;
        }
        let sig = if x <= fp { 0.07 } else { 0.09 };
        let r = (-(x - fp).powi(2) / (2.0 * sig * sig * fp * fp)).exp();
        x.powi(-5) * (-1.25 * (fp / x).powi(4)).exp() * gamma.powf(r)
    };
    let n = 20000;
    let df = 10.0 * fp / n as f64;
    let m0: f64 = (1..n).map(|i| shape(i as f64 * df) * df).sum();
    let scale = hs * hs / 16.0 / m0;
    f.iter().map(|&x| scale * shape(x)).collect()
}

/// All figures for one case: per run `timeseries.png` and `spectra.png`; for the case
/// `heights_along_flume.png` (Hrms at every elevation gauge, every run).
pub fn case_figures(
    out_root: &Path,
    runs: &BTreeMap<String, RunResult>,
    window: (Option<f64>, Option<f64>),
    references: &[(String, f64, f64)],
) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    for (name, r) in runs {
        timeseries(&r.dir.join("timeseries.png"), name, r)?;
        spectra(&r.dir.join("spectra.png"), name, r)?;
    }
    if !runs.is_empty() {
        heights_along_flume(
            &out_root.join("heights_along_flume.png"),
            runs,
            window,
            references,
        )?;
    }
    Ok(())
}

/// Elevation time series of every gauge (stacked, offset by 3 Hs).
pub fn timeseries(path: &Path, name: &str, r: &RunResult) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    let t = &r.record.time;
    if t.len() < 2 {
        return Ok(());
    }
    let h = get_f64(&r.case, "wavemaker.hs")
        .or_else(|| get_f64(&r.case, "wavemaker.height"))
        .unwrap_or(0.1);
    let ng = r.record.names.len().max(1);
    let root = BitMapBackend::new(path, (1000, 150 + 90 * ng as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let off = 1.5 * h;
    let mut ch = ChartBuilder::on(&root)
        .caption(
            format!("{name}: elevation at the gauges (offset {off:.3} m each)"),
            (crate::plot::FONT_FAMILY, 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(t[0]..t[t.len() - 1], -off..off * (2 * ng) as f64)?;
    ch.configure_mesh()
        .x_desc("t [s]")
        .y_desc("η + offset [m]")
        .draw()?;
    for (i, g) in r.record.names.iter().enumerate() {
        let o = off * (2 * i) as f64;
        let col = &r.record.columns[g];
        ch.draw_series(LineSeries::new(
            t.iter().zip(col).map(|(a, b)| (*a, b + o)),
            colour(i),
        ))?
        .label(g.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], colour(i)));
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Welch spectra at every gauge, with the target JONSWAP spectrum if the run is irregular.
pub fn spectra(path: &Path, name: &str, r: &RunResult) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    let t = &r.record.time;
    if t.len() < 32 {
        return Ok(());
    }
    let tp = get_f64(&r.case, "wavemaker.tp")
        .or_else(|| get_f64(&r.case, "wavemaker.period"))
        .unwrap_or(1.0);
    let fs = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
    let n = ((t[t.len() - 1] - t[0]) / 8.0).max(8.0 * tp) * fs;
    let mut curves = Vec::new();
    let mut smax: f64 = 0.0;
    for g in &r.record.names {
        let Ok(spec) = adapter::welch(&r.record.columns[g], fs, n as usize) else {
            continue;
        };
        let (f, s) = (spec.f, spec.s);
        smax = s
            .iter()
            .zip(&f)
            .filter(|(_, f)| **f < 4.0 / tp)
            .map(|(s, _)| *s)
            .fold(smax, f64::max);
        curves.push((g.clone(), f, s));
    }
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut ch = ChartBuilder::on(&root)
        .caption(
            format!("{name}: spectra at the gauges"),
            (crate::plot::FONT_FAMILY, 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..4.0 / tp, 0.0..smax.max(1e-12) * 1.1)?;
    ch.configure_mesh()
        .x_desc("f [Hz]")
        .y_desc("S [m²/Hz]")
        .draw()?;
    for (i, (g, f, s)) in curves.iter().enumerate() {
        ch.draw_series(LineSeries::new(
            f.iter().zip(s).map(|(a, b)| (*a, *b)),
            colour(i),
        ))?
        .label(g.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], colour(i)));
    }
    if let (Some(hs), Some(tp)) = (
        get_f64(&r.case, "wavemaker.hs"),
        get_f64(&r.case, "wavemaker.tp"),
    ) {
        let gamma = get_f64(&r.case, "wavemaker.gamma").unwrap_or(3.3);
        let f: Vec<f64> = (1..400).map(|i| i as f64 * 4.0 / tp / 400.0).collect();
        let s = jonswap(hs, tp, gamma, &f);
        ch.draw_series(LineSeries::new(f.into_iter().zip(s), BLACK.stroke_width(2)))?
            .label("target JONSWAP")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLACK));
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Hrms at every elevation gauge against x over the analysis window `[t_start, t_end]` (whole
/// record where not given), one line per run, canopy span(s) shaded; `references` `(run, x, H)`
/// drawn as crosses in the run's colour (the checks' reference values, e.g. lab profiles).
pub fn heights_along_flume(
    path: &Path,
    runs: &BTreeMap<String, RunResult>,
    window: (Option<f64>, Option<f64>),
    references: &[(String, f64, f64)],
) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    let mut lines = Vec::new();
    let (mut xmax, mut hmax): (f64, f64) = (1.0, 0.0);
    let mut spans = Vec::new();
    for (name, r) in runs {
        let mut pts = Vec::new();
        for g in &r.record.names {
            if let Some(x) = gauge_x(&r.case, g) {
                let t1 = r.record.time.last().copied().unwrap_or(0.0);
                let (a, b) = (window.0.unwrap_or(0.0), window.1.unwrap_or(t1).min(t1));
                let h = r
                    .record
                    .window(g, a, b)
                    .and_then(|(v, fs)| adapter::hrms(&v, fs))
                    .unwrap_or(f64::NAN);
                if h.is_finite() {
                    pts.push((x, h));
                    hmax = hmax.max(h);
                }
            }
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        xmax = xmax.max(get_f64(&r.case, "flume.length").unwrap_or(1.0));
        for i in 0..8 {
            if let (Some(a), Some(b)) = (
                get_f64(&r.case, &format!("vegetation.{i}.x_start")),
                get_f64(&r.case, &format!("vegetation.{i}.x_end")),
            ) {
                spans.push((a, b));
            }
        }
        lines.push((name.clone(), pts));
    }
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut ch = ChartBuilder::on(&root)
        .caption(
            "Hrms along the flume over the analysis window (shaded: canopy)",
            (crate::plot::FONT_FAMILY, 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..xmax, 0.0..hmax.max(1e-6) * 1.15)?;
    ch.configure_mesh()
        .x_desc("x from paddle [m]")
        .y_desc("Hrms [m]")
        .draw()?;
    for (a, b) in spans {
        ch.draw_series(std::iter::once(Rectangle::new(
            [(a, 0.0), (b, hmax * 1.15)],
            RGBColor(120, 200, 120).mix(0.15).filled(),
        )))?;
    }
    for (i, (name, pts)) in lines.iter().enumerate() {
        ch.draw_series(LineSeries::new(pts.clone(), colour(i)))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], colour(i)));
        ch.draw_series(pts.iter().map(|p| Circle::new(*p, 4, colour(i).filled())))?;
        let refs: Vec<(f64, f64)> = references
            .iter()
            .filter(|r| &r.0 == name)
            .map(|r| (r.1, r.2))
            .collect();
        if !refs.is_empty() {
            ch.draw_series(
                refs.iter()
                    .map(|p| Cross::new(*p, 7, colour(i).stroke_width(3))),
            )?
            .label(format!("{name}: reference"))
            .legend(move |(x, y)| Cross::new((x + 7, y), 5, colour(i).stroke_width(2)));
        }
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// A decay fit: the points `(x, H)` it used, the fitted hyperbola `H0/(1 + β(x − x0))` and,
/// if given, the closed-form one with `β_ref` (same H0, x0: the first point), canopy shaded.
pub fn decay_figure(
    path: &Path,
    title: &str,
    x: &[f64],
    h: &[f64],
    beta: f64,
    reference: Option<(f64, &str)>,
    spans: &[(f64, f64)],
) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    if x.is_empty() {
        return Ok(());
    }
    let (x0, h0) = (x[0], h[0]);
    let xmin = x.iter().cloned().fold(f64::MAX, f64::min);
    let xmax = x.iter().cloned().fold(f64::MIN, f64::max);
    let pad = 0.08 * (xmax - xmin).max(1e-3);
    let (a, b) = (xmin - pad, xmax + pad);
    let hmax = h.iter().cloned().fold(0.0, f64::max) * 1.12;
    let hmin = h.iter().cloned().fold(f64::MAX, f64::min) * 0.85;
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut ch = ChartBuilder::on(&root)
        .caption(title, (crate::plot::FONT_FAMILY, 17))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(a..b, hmin..hmax)?;
    ch.configure_mesh()
        .x_desc("x from paddle [m]")
        .y_desc("wave height used by the fit [m]")
        .draw()?;
    for &(s0, s1) in spans {
        ch.draw_series(std::iter::once(Rectangle::new(
            [(s0.max(a), hmin), (s1.min(b), hmax)],
            RGBColor(120, 200, 120).mix(0.15).filled(),
        )))?;
    }
    let curve = |bt: f64| -> Vec<(f64, f64)> {
        (0..=200)
            .map(|i| {
                let xx = x0 + (xmax - x0) * i as f64 / 200.0;
                (xx, h0 / (1.0 + bt * (xx - x0)))
            })
            .collect()
    };
    ch.draw_series(LineSeries::new(curve(beta), colour(0).stroke_width(2)))?
        .label(format!("fit to meadow, beta = {beta:.4} /m"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], colour(0)));
    if let Some((br, name)) = reference {
        ch.draw_series(DashedLineSeries::new(
            curve(br),
            8,
            5,
            BLACK.stroke_width(2),
        ))?
        .label(format!("{name}, beta = {br:.4} /m"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLACK));
    }
    ch.draw_series(
        x.iter()
            .zip(h)
            .map(|(&xx, &hh)| Circle::new((xx, hh), 5, colour(0).filled())),
    )?
    .label("meadow heights the fit used")
    .legend(|(x, y)| Circle::new((x + 7, y), 4, colour(0).filled()));
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// meadow's value against the reference for every check of a case (1:1 line; green pass, red
/// fail).
pub fn predicted_vs_reference(
    path: &Path,
    name: &str,
    pts: &[(f64, f64, bool)],
) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d)?;
    }
    let lo = pts
        .iter()
        .flat_map(|p| [p.0, p.1])
        .fold(f64::INFINITY, f64::min)
        .min(0.0);
    let hi = pts
        .iter()
        .flat_map(|p| [p.0, p.1])
        .fold(f64::NEG_INFINITY, f64::max)
        * 1.1;
    let root = BitMapBackend::new(path, (700, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut ch = ChartBuilder::on(&root)
        .caption(
            format!("{name}: meadow against reference"),
            (crate::plot::FONT_FAMILY, 18),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(lo..hi, lo..hi)?;
    ch.configure_mesh()
        .x_desc("reference")
        .y_desc("meadow")
        .draw()?;
    ch.draw_series(LineSeries::new(vec![(lo, lo), (hi, hi)], BLACK))?;
    ch.draw_series(pts.iter().map(|(r, v, ok)| {
        let c = if *ok {
            RGBColor(44, 160, 44)
        } else {
            RGBColor(214, 39, 40)
        };
        Circle::new((*r, *v), 5, c.filled())
    }))?;
    root.present()?;
    Ok(())
}

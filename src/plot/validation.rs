//! Validation figures (PNG) from plain data: elevation time series with the analysis window,
//! spectra with the band and the target, wave height along the flume with the canopy span
//! shaded and the checks' reference points, a decay fit, and meadow against the reference for
//! every check of a case. What is drawn is computed by the caller (`crate::validate::figures`,
//! with the functions its checks use); nothing here measures or models anything.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

type DynErr = Box<dyn std::error::Error>;

/// Ten distinguishable colours (matplotlib's "tab10", Vega's category10): a figure's series
/// repeat a colour only beyond ten in one panel.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];

fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// The colour of curve `i` of `n` on one panel: the ten categorical colours while they do not
/// repeat, beyond that a sequential scale (viridis' anchor colours, interpolated) in the order
/// the curves are listed (the case file's gauge order), so that no two curves share a colour.
fn series_colour(i: usize, n: usize) -> RGBColor {
    if n <= COLOURS.len() {
        return colour(i);
    }
    const VIRIDIS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = i as f64 / (n - 1) as f64 * (VIRIDIS.len() - 1) as f64;
    let k = (t.floor() as usize).min(VIRIDIS.len() - 2);
    let w = t - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |p: f64, q: f64| (p + w * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const CANOPY: RGBColor = RGBColor(120, 200, 120);

/// A named curve `(x, y)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// Stacked time series (each offset by `offset` above the previous), the window `[t0, t1]` the
/// checks analyse shaded.
pub struct TimeseriesFigure<'a> {
    /// Caption.
    pub title: &'a str,
    /// One curve per gauge (x = time).
    pub series: &'a [Curve],
    /// Vertical offset between curves \[m\].
    pub offset: f64,
    /// The analysis window \[s\].
    pub window: (f64, f64),
}

/// Draw a [`TimeseriesFigure`].
pub fn timeseries(path: &Path, f: &TimeseriesFigure) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    let (t0, t1) = span(f.series.iter().flat_map(|c| c.x.iter().copied()));
    if f.series.is_empty() || t1 <= t0 {
        return Ok(());
    }
    let n = f.series.len();
    let root = BitMapBackend::new(path, (1000, 150 + 90 * n as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let off = f.offset;
    let (y0, y1) = (-off, off * (2 * n) as f64);
    let mut ch = ChartBuilder::on(&root)
        .caption(f.title, (crate::plot::FONT_FAMILY, 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(t0..t1, y0..y1)?;
    ch.configure_mesh()
        .x_desc("t [s]")
        .y_desc("η + offset [m]")
        .draw()?;
    let (w0, w1) = (f.window.0.max(t0), f.window.1.min(t1));
    ch.draw_series(std::iter::once(Rectangle::new(
        [(w0, y0), (w1, y1)],
        RGBColor(200, 200, 200).mix(0.25).filled(),
    )))?;
    for (i, c) in f.series.iter().enumerate() {
        let o = off * (2 * i) as f64;
        let col = series_colour(i, n);
        ch.draw_series(LineSeries::new(
            c.x.iter().zip(&c.y).map(|(a, b)| (*a, b + o)),
            col,
        ))?
        .label(c.label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], col));
    }
    legend(&mut ch)?;
    root.present()?;
    Ok(())
}

/// Spectra of the gauges with the band shaded and, for an irregular sea, the target.
pub struct SpectraFigure<'a> {
    /// Caption.
    pub title: &'a str,
    /// One spectrum per gauge (x = f \[Hz\], y = S [m²/Hz]).
    pub curves: &'a [Curve],
    /// The target density, if any (drawn thin and grey).
    pub target: Option<&'a Curve>,
    /// The target's estimate over the same window and segments as the curves, if any (drawn
    /// thick and black: what the curves are to be compared with).
    pub target_window: Option<&'a Curve>,
    /// The band of the spectral checks \[Hz\].
    pub band: (f64, f64),
    /// Upper end of the frequency axis \[Hz\].
    pub f_max: f64,
}

/// Draw a [`SpectraFigure`]: two panels on the same frequency axis, the density on a linear
/// axis (where the energy is) above the same curves on a logarithmic one (four decades below the
/// peak: where the tail the flume loses or the bound harmonics show).
pub fn spectra(path: &Path, f: &SpectraFigure) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    if f.curves.is_empty() {
        return Ok(());
    }
    // The axis fits the estimates; the long-record density, whose peak the window's segments
    // smooth away, only when there is no target estimate to compare with (else its peak may run
    // off the top).
    let density = if f.target_window.is_some() {
        None
    } else {
        f.target
    };
    let smax = f
        .curves
        .iter()
        .chain(density)
        .chain(f.target_window)
        .flat_map(|c| c.x.iter().zip(&c.y))
        .filter(|(x, _)| **x <= f.f_max)
        .map(|(_, s)| *s)
        .fold(1e-12, f64::max)
        * 1.1;
    let root = BitMapBackend::new(path, (900, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(f.title, (crate::plot::FONT_FAMILY, 16))?;
    let (upper, lower) = root.split_vertically(440);
    let mut ch = ChartBuilder::on(&upper)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..f.f_max, 0.0..smax)?;
    ch.configure_mesh()
        .x_desc("f [Hz]")
        .y_desc("S [m²/Hz]")
        .draw()?;
    let (b0, b1) = (f.band.0.max(0.0), f.band.1.min(f.f_max));
    ch.draw_series(std::iter::once(Rectangle::new(
        [(b0, 0.0), (b1, smax)],
        RGBColor(200, 200, 200).mix(0.25).filled(),
    )))?;
    let n = f.curves.len();
    for (i, c) in f.curves.iter().enumerate() {
        let col = series_colour(i, n);
        ch.draw_series(LineSeries::new(
            c.x.iter().zip(&c.y).map(|(a, b)| (*a, *b)),
            col,
        ))?
        .label(c.label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], col));
    }
    let grey = RGBColor(120, 120, 120);
    if let Some(t) = f.target {
        // Cut where it runs above the axis (not drawn along the top edge, which would read as
        // a flat peak), and say so in the legend.
        let pts: Vec<(f64, f64)> =
            t.x.iter()
                .zip(&t.y)
                .filter(|(x, _)| **x <= f.f_max)
                .map(|(a, b)| (*a, *b))
                .collect();
        let peak = pts.iter().map(|p| p.1).fold(0.0, f64::max);
        let label = if peak > smax {
            format!("{} (peak {peak:.2e} m²/Hz, above the axis)", t.label)
        } else {
            t.label.clone()
        };
        for (k, piece) in below(&pts, smax).into_iter().enumerate() {
            let s = ch.draw_series(DashedLineSeries::new(piece, 6, 4, grey.stroke_width(1)))?;
            if k == 0 {
                s.label(label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], grey));
            }
        }
    }
    if let Some(t) = f.target_window {
        ch.draw_series(LineSeries::new(
            t.x.iter().zip(&t.y).map(|(a, b)| (*a, *b)),
            BLACK.stroke_width(2),
        ))?
        .label(t.label.clone())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLACK.stroke_width(2)));
    }
    legend(&mut ch)?;
    // The same curves on a log axis, its top fitting the density too (a log axis has room for
    // its peak); values below its floor are drawn on the floor.
    let ltop = f
        .target
        .iter()
        .flat_map(|c| c.x.iter().zip(&c.y))
        .filter(|(x, _)| **x <= f.f_max)
        .map(|(_, s)| *s * 1.1)
        .fold(smax, f64::max);
    let lo = ltop * 1e-4;
    let mut lg = ChartBuilder::on(&lower)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..f.f_max, (lo..ltop).log_scale())?;
    lg.configure_mesh()
        .x_desc("f [Hz]")
        .y_desc("S [m²/Hz] (log)")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    lg.draw_series(std::iter::once(Rectangle::new(
        [(b0, lo), (b1, ltop)],
        RGBColor(200, 200, 200).mix(0.25).filled(),
    )))?;
    let floor = |c: &Curve| -> Vec<(f64, f64)> {
        c.x.iter()
            .zip(&c.y)
            .filter(|(x, _)| **x <= f.f_max)
            .map(|(a, b)| (*a, b.max(lo)))
            .collect()
    };
    for (i, c) in f.curves.iter().enumerate() {
        lg.draw_series(LineSeries::new(floor(c), series_colour(i, n)))?;
    }
    if let Some(t) = f.target {
        lg.draw_series(DashedLineSeries::new(floor(t), 6, 4, grey.stroke_width(1)))?;
    }
    if let Some(t) = f.target_window {
        lg.draw_series(LineSeries::new(floor(t), BLACK.stroke_width(2)))?;
    }
    root.present()?;
    Ok(())
}

/// The pieces of the polyline `pts` at or below `top`, each ending (or starting) where the line
/// crosses `top` (linear interpolation between the points on either side).
fn below(pts: &[(f64, f64)], top: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for (i, &(x, y)) in pts.iter().enumerate() {
        if i > 0 {
            let (x0, y0) = pts[i - 1];
            if (y0 <= top) != (y <= top) {
                let xc = x0 + (top - y0) / (y - y0) * (x - x0);
                cur.push((xc, top));
                if y > top {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
        if y <= top {
            cur.push((x, y));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out.retain(|p| p.len() > 1);
    out
}

/// An interval `(lower, upper)`, `None` where unbounded.
pub type Interval = (Option<f64>, Option<f64>);

/// One run on a heights panel.
pub struct HeightsRun {
    /// Its colour index (the same run definition keeps its colour from panel to panel).
    pub colour: usize,
    /// x along the flume, y the height; the label is the run's name.
    pub curve: Curve,
    /// The checks' references at gauges: `(x, H, allowed interval)`.
    pub references: Vec<(f64, f64, Interval)>,
}

/// One panel of a heights figure (a series row, or the whole case).
pub struct HeightsPanel {
    /// Panel title (empty: none).
    pub title: String,
    /// Its runs.
    pub runs: Vec<HeightsRun>,
    /// Canopy spans `(x_start, x_end)`.
    pub spans: Vec<(f64, f64)>,
}

/// Wave height along the flume, small multiples with shared axes: per panel one line per run,
/// the checks' references as crosses in the run's colour with their tolerance as a bar, the
/// canopy spans shaded.
pub struct HeightsFigure<'a> {
    /// Caption.
    pub title: &'a str,
    /// Axis label of the height.
    pub y_desc: &'a str,
    /// The panels.
    pub panels: &'a [HeightsPanel],
    /// Length of the flume \[m\].
    pub x_max: f64,
}

/// Draw a [`HeightsFigure`].
pub fn heights_along_flume(path: &Path, f: &HeightsFigure) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    if f.panels.is_empty() {
        return Ok(());
    }
    let n = f.panels.len();
    let cols = if n == 1 { 1 } else { n.min(3) };
    let nrows = n.div_ceil(cols);
    let (pw, ph) = if n == 1 {
        (1000u32, 600u32)
    } else {
        (560, 340)
    };
    let width = pw * cols as u32;
    let style = TextStyle::from((crate::plot::FONT_FAMILY, 18).into_font()).color(&BLACK);
    // A title wider than the figure goes on two lines, split at the "; " nearest its middle.
    let fits = |t: &str| -> Result<bool, DynErr> {
        Ok(
            plotters::style::FontDesc::from((crate::plot::FONT_FAMILY, 18))
                .box_size(t)?
                .0
                + 20
                <= width,
        )
    };
    let lines: Vec<&str> = if fits(f.title)? {
        vec![f.title]
    } else {
        let mid = f.title.len() / 2;
        match f
            .title
            .match_indices("; ")
            .map(|(i, _)| i)
            .min_by_key(|&i| i.abs_diff(mid))
        {
            Some(i) => vec![&f.title[..i + 1], &f.title[i + 2..]],
            None => vec![f.title],
        }
    };
    let top_h = 16 + 24 * lines.len() as u32;
    let root = BitMapBackend::new(path, (width, ph * nrows as u32 + top_h)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(top_h);
    for (k, line) in lines.iter().enumerate() {
        let w = top.estimate_text_size(line, &style)?.0 as i32;
        top.draw_text(line, &style, ((width as i32 - w) / 2, 12 + 24 * k as i32))?;
    }
    for (panel, area) in f.panels.iter().zip(body.split_evenly((nrows, cols)).iter()) {
        let mut b = ChartBuilder::on(area);
        b.margin(10).x_label_area_size(35).y_label_area_size(60);
        if !panel.title.is_empty() {
            b.caption(&panel.title, (crate::plot::FONT_FAMILY, 16));
        }
        let (hmin, hmax) = height_range(panel);
        let mut ch = b.build_cartesian_2d(0.0..f.x_max.max(1e-3), hmin..hmax)?;
        ch.configure_mesh()
            .x_desc("x from paddle [m]")
            .y_desc(f.y_desc)
            .draw()?;
        for &(a, b) in &panel.spans {
            ch.draw_series(std::iter::once(Rectangle::new(
                [(a, hmin), (b, hmax)],
                CANOPY.mix(0.15).filled(),
            )))?;
        }
        for r in &panel.runs {
            let c = colour(r.colour);
            let pts: Vec<(f64, f64)> = r
                .curve
                .x
                .iter()
                .copied()
                .zip(r.curve.y.iter().copied())
                .collect();
            ch.draw_series(LineSeries::new(pts.clone(), c))?
                .label(r.curve.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], c));
            ch.draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))?;
            if r.references.is_empty() {
                continue;
            }
            ch.draw_series(
                r.references
                    .iter()
                    .filter(|(_, _, (lo, hi))| lo.is_some() || hi.is_some())
                    .map(|(x, _, (lo, hi))| {
                        let (a, b) = (lo.unwrap_or(hmin).max(hmin), hi.unwrap_or(hmax).min(hmax));
                        PathElement::new(vec![(*x, a), (*x, b)], c.mix(0.35).stroke_width(5))
                    }),
            )?;
            ch.draw_series(
                r.references
                    .iter()
                    .map(|(x, h, _)| Cross::new((*x, *h), 6, c.stroke_width(2))),
            )?
            .label(format!("{}: reference", r.curve.label))
            .legend(move |(x, y)| Cross::new((x + 7, y), 5, c.stroke_width(2)));
        }
        // The legend in the corner with the fewest points and tolerance-bar ends under it (the
        // upper right when tied): a fixed corner hid the last gauge of a flume whose heights
        // rise at its end, and the top of a reference's bar.
        let mut pts: Vec<(f64, f64)> = Vec::new();
        let mut entries = 0;
        for r in &panel.runs {
            pts.extend(r.curve.x.iter().copied().zip(r.curve.y.iter().copied()));
            pts.extend(r.references.iter().map(|(x, h, _)| (*x, *h)));
            // A tolerance bar by its two ends as drawn (clipped to the axes).
            for (x, _, (lo, hi)) in &r.references {
                pts.extend(lo.map(|v| (*x, v.max(hmin))));
                pts.extend(hi.map(|v| (*x, v.min(hmax))));
            }
            entries += 1 + usize::from(!r.references.is_empty());
        }
        let corner = quiet_corner(&pts, (0.0, f.x_max.max(1e-3)), (hmin, hmax), entries);
        ch.configure_series_labels()
            .position(corner)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The legend corner of a panel with axes `x`, `y` that covers the fewest of `pts`: each
/// corner's box is a third of the width and, for `entries` legend lines, about 6 % of the
/// height per line; ties go to the upper right, then upper left, lower right, lower left.
fn quiet_corner(
    pts: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
    entries: usize,
) -> SeriesLabelPosition {
    let (w, h) = (1.0 / 3.0, (0.06 * entries as f64 + 0.04).min(0.9));
    let norm = |(px, py): (f64, f64)| ((px - x.0) / (x.1 - x.0), (py - y.0) / (y.1 - y.0));
    let under = |right: bool, upper: bool| {
        pts.iter()
            .map(|&p| norm(p))
            .filter(|&(u, v)| {
                (if right { u >= 1.0 - w } else { u <= w })
                    && (if upper { v >= 1.0 - h } else { v <= h })
            })
            .count()
    };
    [
        (SeriesLabelPosition::UpperRight, under(true, true)),
        (SeriesLabelPosition::UpperLeft, under(false, true)),
        (SeriesLabelPosition::LowerRight, under(true, false)),
        (SeriesLabelPosition::LowerLeft, under(false, false)),
    ]
    .into_iter()
    .min_by_key(|&(_, n)| n)
    .map(|(c, _)| c)
    .expect("four corners")
}

/// The height axis of a panel: from zero, or zoomed onto the data (heights, references and
/// tolerance bars) when their spread is under 60 % of the largest, so that a few per cent show.
fn height_range(panel: &HeightsPanel) -> (f64, f64) {
    let (lo, hi) = span(
        panel
            .runs
            .iter()
            .flat_map(|r| {
                r.curve.y.iter().copied().chain(
                    r.references
                        .iter()
                        .flat_map(|x| [Some(x.1), x.2 .0, x.2 .1])
                        .flatten(),
                )
            })
            .filter(|h| h.is_finite()),
    );
    if hi.is_nan() || hi <= 0.0 {
        return (0.0, 1e-6);
    }
    if lo > 0.4 * hi {
        // At least 10 % of the largest height tall, so that a 1 % difference looks like one.
        let mid = 0.5 * (lo + hi);
        let half = 0.5 * (hi - lo).max(0.1 * hi);
        let pad = 0.15 * half;
        (mid - half - pad, mid + half + pad)
    } else {
        (0.0, hi * 1.15)
    }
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
    let (xmin, xmax) = span(x.iter().copied());
    let pad = 0.08 * (xmax - xmin).max(1e-3);
    let (a, b) = (xmin - pad, xmax + pad);
    let hmax = h.iter().cloned().fold(0.0, f64::max) * 1.12;
    // The reference curve's end, too (a lab's β may damp far more than meadow's).
    let h_ref_end = reference.map_or(f64::MAX, |(br, _)| h0 / (1.0 + br * (xmax - x0)));
    let hmin = h.iter().cloned().fold(h_ref_end, f64::min).max(0.0) * 0.85;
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
            CANOPY.mix(0.15).filled(),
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
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], colour(0).stroke_width(2)));
    if let Some((br, name)) = reference {
        ch.draw_series(DashedLineSeries::new(
            curve(br),
            8,
            5,
            BLACK.stroke_width(2),
        ))?
        .label(format!("{name}, beta = {br:.4} /m"))
        // Two short dashes, as the curve is drawn.
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (6, 0)], BLACK.stroke_width(2))
                + PathElement::new(vec![(10, 0), (16, 0)], BLACK.stroke_width(2))
        });
    }
    ch.draw_series(
        x.iter()
            .zip(h)
            .map(|(&xx, &hh)| Circle::new((xx, hh), 5, colour(0).filled())),
    )?
    .label("meadow heights the fit used")
    .legend(|(x, y)| Circle::new((x + 7, y), 4, colour(0).filled()));
    legend(&mut ch)?;
    root.present()?;
    Ok(())
}

/// One check on `predicted_vs_reference.png`.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckPoint {
    /// The panel (the quantity and its unit).
    pub axis: String,
    /// The reference.
    pub reference: f64,
    /// meadow's value.
    pub value: f64,
    /// The interval the tolerance allows (`None`: unbounded on that side).
    pub allowed: (Option<f64>, Option<f64>),
    /// Whether the check passed.
    pub pass: bool,
}

/// meadow's value against the reference for every check of a case with a reference: one panel
/// per quantity (its unit on both axes), the 1:1 line, each check's allowed interval as a grey
/// bar at its reference, passes as green discs and failures as red crosses. `skipped` checks
/// (bounds without a reference, failed runs) are counted in the caption.
pub fn predicted_vs_reference(
    path: &Path,
    name: &str,
    pts: &[CheckPoint],
    skipped: usize,
) -> Result<(), DynErr> {
    crate::plot::init_fonts();
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d)?;
    }
    let mut axes: Vec<&str> = Vec::new();
    for p in pts {
        if !axes.contains(&p.axis.as_str()) {
            axes.push(&p.axis);
        }
    }
    if axes.is_empty() {
        return Ok(());
    }
    let cols = axes.len().min(3);
    let nrows = axes.len().div_ceil(cols);
    let side = if cols == 1 { 620u32 } else { 470 };
    let root = BitMapBackend::new(path, (side * cols as u32, side * nrows as u32 + 70))
        .into_drawing_area();
    root.fill(&WHITE)?;
    let (n_pass, n) = (pts.iter().filter(|p| p.pass).count(), pts.len());
    let mut second = format!("{n_pass} of {n} checks within tolerance");
    if skipped > 0 {
        second += &format!("; {skipped} without a reference not drawn");
    }
    let (top, body) = root.split_vertically(70);
    let style = TextStyle::from((crate::plot::FONT_FAMILY, 18).into_font()).color(&BLACK);
    let centre = (side * cols as u32 / 2) as i32;
    for (i, line) in [format!("{name}: meadow against the reference"), second]
        .iter()
        .enumerate()
    {
        let w = top.estimate_text_size(line, &style)?.0 as i32;
        top.draw_text(line, &style, (centre - w / 2, 10 + 26 * i as i32))?;
    }
    let panels = body.split_evenly((nrows, cols));
    for (axis, area) in axes.iter().zip(panels.iter()) {
        let mine: Vec<&CheckPoint> = pts.iter().filter(|p| p.axis == *axis).collect();
        let (lo, hi) = span(mine.iter().flat_map(|p| {
            [p.reference, p.value]
                .into_iter()
                .chain(p.allowed.0)
                .chain(p.allowed.1)
                .filter(|x| x.is_finite())
        }));
        let pad = 0.08 * (hi - lo).max(1e-9 + 0.05 * hi.abs().max(lo.abs()));
        let (lo, hi) = (lo - pad, hi + pad);
        let mut ch = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(lo..hi, lo..hi)?;
        // Plotters' own tick labels round values below 1e-3 to "0.0" (a long-wave variance is
        // ~1e-7 m²): such an axis is labelled in scientific notation.
        let tiny = |v: &f64| format!("{v:.2e}");
        let mut mesh = ch.configure_mesh();
        mesh.x_desc(format!("reference: {axis}"))
            .y_desc(format!("meadow: {axis}"));
        if hi.abs().max(lo.abs()) < 1e-3 {
            mesh.x_label_formatter(&tiny).y_label_formatter(&tiny);
        }
        mesh.draw()?;
        ch.draw_series(LineSeries::new(vec![(lo, lo), (hi, hi)], BLACK))?
            .label("1:1")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLACK));
        let grey = RGBColor(150, 150, 150);
        let bars: Vec<_> = mine
            .iter()
            .map(|p| {
                let (a, b) = (p.allowed.0.unwrap_or(lo), p.allowed.1.unwrap_or(hi));
                PathElement::new(
                    vec![(p.reference, a), (p.reference, b)],
                    grey.stroke_width(6),
                )
            })
            .collect();
        ch.draw_series(bars)?
            .label("allowed by the tolerance")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 15, y)], grey.stroke_width(6))
            });
        let (ok, bad) = (COLOURS[2], COLOURS[1]);
        let passed: Vec<_> = mine.iter().filter(|p| p.pass).collect();
        let failed: Vec<_> = mine.iter().filter(|p| !p.pass).collect();
        if !passed.is_empty() {
            ch.draw_series(
                passed
                    .iter()
                    .map(|p| Circle::new((p.reference, p.value), 5, ok.filled())),
            )?
            .label(format!("pass ({})", passed.len()))
            .legend(move |(x, y)| Circle::new((x + 7, y), 4, ok.filled()));
        }
        if !failed.is_empty() {
            ch.draw_series(
                failed
                    .iter()
                    .map(|p| Cross::new((p.reference, p.value), 6, bad.stroke_width(3))),
            )?
            .label(format!("fail ({})", failed.len()))
            .legend(move |(x, y)| Cross::new((x + 7, y), 5, bad.stroke_width(2)));
        }
        // The legend goes in the corner the points leave free: above the 1:1 line (meadow high)
        // they crowd the upper left, below it the lower right.
        let high = mine.iter().filter(|p| p.value > p.reference).count();
        let corner = if 2 * high > mine.len() {
            SeriesLabelPosition::LowerRight
        } else {
            SeriesLabelPosition::UpperLeft
        };
        ch.configure_series_labels()
            .position(corner)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The smallest and largest of `v` (`(∞, −∞)` when empty).
fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    })
}

type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn legend<'b: 'a, 'a>(ch: &mut Chart<'a, 'b>) -> Result<(), DynErr> {
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The legend leaves the upper right when a point lies there (the last Løvås gauge at the
    /// top right of its axes) and goes to the emptiest corner; with no points it stays upper
    /// right; a corner is judged by the box the legend's lines take, not the whole quadrant.
    #[test]
    fn legend_takes_the_corner_without_points() {
        let name = |c: SeriesLabelPosition| format!("{c:?}");
        let axes = ((0.0, 10.0), (0.0, 1.0));
        let q = |pts: &[(f64, f64)], n| quiet_corner(pts, axes.0, axes.1, n);
        assert_eq!(name(q(&[], 3)), name(SeriesLabelPosition::UpperRight));
        let rising = [(1.0, 0.1), (5.0, 0.3), (9.5, 0.95)];
        assert_eq!(name(q(&rising, 3)), name(SeriesLabelPosition::UpperLeft));
        let crowded = [
            (9.5, 0.95),
            (9.0, 0.9),
            (0.5, 0.95),
            (1.0, 0.9),
            (9.5, 0.05),
            (0.5, 0.1),
            (0.6, 0.05),
        ];
        assert_eq!(name(q(&crowded, 3)), name(SeriesLabelPosition::LowerRight));
        // A point below the legend's box (3 lines: the top 22 %) leaves the upper right free.
        assert_eq!(
            name(q(&[(9.5, 0.7)], 3)),
            name(SeriesLabelPosition::UpperRight)
        );
    }

    /// A line cut at the top: the pieces below it, each ending on the crossing (found by
    /// linear interpolation: the segment (0, 0)–(1, 2) crosses 1 at x = 0.5); a line wholly
    /// below is one piece, one wholly above none.
    #[test]
    fn line_cut_at_the_top() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 2.0), (3.0, 0.0), (4.0, 0.5)];
        let p = below(&pts, 1.0);
        assert_eq!(
            p,
            vec![
                vec![(0.0, 0.0), (0.5, 1.0)],
                vec![(2.5, 1.0), (3.0, 0.0), (4.0, 0.5)]
            ]
        );
        assert_eq!(below(&pts, 3.0), vec![pts.to_vec()]);
        assert!(below(&[(0.0, 2.0), (1.0, 3.0)], 1.0).is_empty());
    }
}

//! `paddle.png` of `meadow paddle`: (top) the target spectrum against the Welch spectrum of the
//! realised target elevation at the paddle, log scale; (bottom) a stretch of the paddle time
//! series (first order, second order, total).
use super::{init_fonts, FONT_FAMILY};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Data of the figure.
pub struct PaddleFigure<'a> {
    /// Frequencies of the target spectrum \[Hz\].
    pub target_f: &'a [f64],
    /// Target spectrum [m²/Hz].
    pub target_s: &'a [f64],
    /// Frequencies of the realised spectrum \[Hz\].
    pub welch_f: &'a [f64],
    /// Realised spectrum [m²/Hz].
    pub welch_s: &'a [f64],
    /// Times of the stretch \[s\].
    pub t: &'a [f64],
    /// First-order displacement \[m\].
    pub x1: &'a [f64],
    /// Second-order displacement (super + sub) \[m\].
    pub x2: &'a [f64],
    /// Total displacement \[m\].
    pub x: &'a [f64],
    /// Title.
    pub title: &'a str,
}

fn range(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (-1.0, 1.0)
    }
}

/// Draw the figure to `path` (PNG, 1000 × 800).
pub fn draw(path: &Path, fig: &PaddleFigure) -> anyhow::Result<()> {
    init_fonts();
    let root = BitMapBackend::new(path, (1000, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(420);
    spectra(&top, fig)?;
    motion(&bottom, fig)?;
    root.present()?;
    Ok(())
}

/// Top panel: the target spectrum and the Welch spectrum of the realised target.
fn spectra(area: &DrawingArea<BitMapBackend, Shift>, fig: &PaddleFigure) -> anyhow::Result<()> {
    let f_hi = fig.target_f.iter().copied().fold(0.0, f64::max).max(1e-3) * 2.2;
    let s_max = fig
        .target_s
        .iter()
        .chain(fig.welch_s)
        .copied()
        .fold(0.0, f64::max)
        .max(1e-30);
    let s_min = s_max * 1e-5;
    let mut ch = ChartBuilder::on(area)
        .caption(fig.title, (FONT_FAMILY, 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..f_hi, (s_min..s_max * 2.0).log_scale())?;
    ch.configure_mesh()
        .x_desc("f [Hz]")
        .y_desc("S [m²/Hz]")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style((FONT_FAMILY, 13))
        .draw()?;
    let clip = |v: f64| v.max(s_min);
    ch.draw_series(LineSeries::new(
        fig.welch_f
            .iter()
            .zip(fig.welch_s)
            .filter(|(f, _)| **f <= f_hi)
            .map(|(&f, &s)| (f, clip(s))),
        &BLUE,
    ))?
    .label("realised target η₁ + η₂ at x = 0 (Welch)")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    ch.draw_series(LineSeries::new(
        fig.target_f
            .iter()
            .zip(fig.target_s)
            .map(|(&f, &s)| (f, clip(s))),
        ShapeStyle::from(&RED).stroke_width(2),
    ))?
    .label("target spectrum")
    .legend(|(x, y)| {
        PathElement::new(
            vec![(x, y), (x + 20, y)],
            ShapeStyle::from(&RED).stroke_width(2),
        )
    });
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 13))
        .draw()?;
    Ok(())
}

/// Bottom panel: the paddle position, total and by order.
fn motion(area: &DrawingArea<BitMapBackend, Shift>, fig: &PaddleFigure) -> anyhow::Result<()> {
    let (t0, t1) = range(fig.t);
    let all: Vec<f64> = fig.x.iter().chain(fig.x1).chain(fig.x2).copied().collect();
    let (lo, hi) = range(&all);
    let pad = 0.1 * (hi - lo);
    let mut ch = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))?;
    ch.configure_mesh()
        .x_desc("t [s]")
        .y_desc("X [m]")
        .label_style((FONT_FAMILY, 13))
        .draw()?;
    let series: [(&[f64], RGBColor, &str); 3] = [
        (fig.x, BLACK, "X (total, ramped)"),
        (fig.x1, BLUE, "X₁ (first order)"),
        (fig.x2, RED, "X₂ (second order)"),
    ];
    for (v, col, name) in series {
        ch.draw_series(LineSeries::new(
            fig.t.iter().zip(v).map(|(&t, &x)| (t, x)),
            &col,
        ))?
        .label(name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col));
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 13))
        .draw()?;
    Ok(())
}

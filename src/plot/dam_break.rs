//! `dam_break.png` of `meadow dambreak`: (top) the surge front Z* = X/a against T* = t √(2g/a)
//! of meadow's runs, DualSPHysics 5.4's record on its own example and the experimental points
//! (Martin & Moyce 1952, figure and table; Koshizuka & Oka 1996); (bottom) each run's front
//! relative to DualSPHysics' record (including the runs at dp = a/60 of check (c)), with check
//! (d)'s ±3 % band over its T* window.
use super::{init_fonts, FONT_FAMILY};
use crate::analysis::front::interpolate;
use crate::sph::dam_break::Series;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A simulated front.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// T*.
    pub t: Vec<f64>,
    /// Z*.
    pub z: Vec<f64>,
    /// Line colour.
    pub colour: RGBColor,
    /// Dashed (else solid).
    pub dashed: bool,
}

const T_MAX: f64 = 3.1;

/// Draw the figure to `path` (PNG, 1100 × 1000): `upper` in the top panel with DualSPHysics'
/// record `dsph` and the experimental `points`, `lower` against `dsph` in the bottom panel.
pub fn draw(
    path: &Path,
    upper: &[Curve],
    lower: &[Curve],
    dsph: &Series,
    points: &[Series],
) -> anyhow::Result<()> {
    init_fonts();
    let root = BitMapBackend::new(path, (1100, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(600);
    fronts(&top, upper, dsph, points)?;
    against_dsph(&bottom, lower, dsph)?;
    root.present()?;
    Ok(())
}

/// Draw `c` as a line (solid or dashed) with its legend entry.
fn curve<'a, 'b: 'a>(
    ch: &mut Chart<'a, 'b>,
    c: &Curve,
    pts: Vec<(f64, f64)>,
) -> anyhow::Result<()> {
    let col = c.colour;
    let style = col.stroke_width(2);
    let anno = if c.dashed {
        ch.draw_series(DashedLineSeries::new(pts, 9, 6, style))?
    } else {
        ch.draw_series(LineSeries::new(pts, style))?
    };
    // A dashed entry shows two dashes, a solid one a line (drawn twice to keep one type).
    let (a, b) = if c.dashed {
        ((0, 9), (15, 24))
    } else {
        ((0, 24), (0, 24))
    };
    anno.label(c.label.as_str()).legend(move |(x, y)| {
        EmptyElement::at((x, y))
            + PathElement::new(vec![(a.0, 0), (a.1, 0)], col.stroke_width(2))
            + PathElement::new(vec![(b.0, 0), (b.1, 0)], col.stroke_width(2))
    });
    Ok(())
}

/// Top panel: Z*(T*).
fn fronts(
    area: &DrawingArea<BitMapBackend, Shift>,
    runs: &[Curve],
    dsph: &Series,
    points: &[Series],
) -> anyhow::Result<()> {
    let mut ch = ChartBuilder::on(area)
        .caption(
            "Dam break (column a wide, 2a high, released without a gate): surge front",
            (FONT_FAMILY, 22),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..T_MAX, 1.0..4.1)?;
    ch.configure_mesh()
        .x_desc("T* = t √(2g/a)")
        .y_desc("Z* = X / a")
        .label_style((FONT_FAMILY, 15))
        .axis_desc_style((FONT_FAMILY, 17))
        .draw()?;
    let clip = |t: &[f64], z: &[f64]| -> Vec<(f64, f64)> {
        t.iter()
            .zip(z)
            .filter(|(a, b)| **a <= T_MAX && b.is_finite())
            .map(|(&a, &b)| (a, b))
            .collect()
    };
    // DualSPHysics wide and underneath, so that a run on top of it leaves it visible.
    ch.draw_series(LineSeries::new(
        clip(&dsph.t_star, &dsph.z_star),
        BLACK.mix(0.55).stroke_width(7),
    ))?
    .label("DualSPHysics 5.4 on its example (DBC, dp = 0.01 m), bed front")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], BLACK.mix(0.55).stroke_width(7)));
    for c in runs {
        curve(&mut ch, c, clip(&c.t, &c.z))?;
    }
    for s in points {
        experimental(&mut ch, s)?;
    }
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 15))
        .draw()?;
    Ok(())
}

type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One experimental series as markers (MM1952 filled red circles, MM1952_table open red
/// circles, KO1996 orange triangles).
fn experimental(ch: &mut Chart, s: &Series) -> anyhow::Result<()> {
    let pts: Vec<(f64, f64)> = s
        .t_star
        .iter()
        .zip(&s.z_star)
        .filter(|(t, _)| **t > 0.0 && **t <= T_MAX)
        .map(|(&t, &z)| (t, z))
        .collect();
    let red = RGBColor(210, 30, 30);
    let orange = RGBColor(230, 130, 0);
    match s.name.as_str() {
        "MM1952" => {
            ch.draw_series(pts.iter().map(|&p| Circle::new(p, 6, red.filled())))?
                .label("Martin & Moyce 1952, Fig. 3 (a = 2.25 in)")
                .legend(move |(x, y)| Circle::new((x + 12, y), 6, red.filled()));
        }
        "MM1952_table" => {
            ch.draw_series(pts.iter().map(|&p| Circle::new(p, 6, red.stroke_width(2))))?
                .label("Martin & Moyce 1952, table (a = 2.25 in)")
                .legend(move |(x, y)| Circle::new((x + 12, y), 6, red.stroke_width(2)));
        }
        _ => {
            ch.draw_series(
                pts.iter()
                    .map(|&p| TriangleMarker::new(p, 8, orange.filled())),
            )?
            .label("Koshizuka & Oka 1996, experiment (a = 0.146 m)")
            .legend(move |(x, y)| TriangleMarker::new((x + 12, y), 8, orange.filled()));
        }
    }
    Ok(())
}

/// Bottom panel: each run's Z* over DualSPHysics' at DualSPHysics' samples, in per cent.
fn against_dsph(
    area: &DrawingArea<BitMapBackend, Shift>,
    runs: &[Curve],
    dsph: &Series,
) -> anyhow::Result<()> {
    let ratios: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|c| {
            dsph.t_star
                .iter()
                .zip(&dsph.z_star)
                .filter(|(t, _)| **t > 0.2 && **t <= T_MAX)
                .filter_map(|(&t, &z)| {
                    interpolate(&c.t, &c.z, t)
                        .ok()
                        .map(|m| (t, 100.0 * (m / z - 1.0)))
                })
                .collect()
        })
        .collect();
    let all = ratios.iter().flatten().map(|p| p.1);
    let lo = all.clone().fold(-3.0, f64::min).floor() - 1.0;
    // Room above the curves for the legend.
    let hi = all.fold(3.0, f64::max).ceil() + 5.0;
    let mut ch = ChartBuilder::on(area)
        .caption(
            "meadow's fronts relative to DualSPHysics' (at its samples); the a = 0.146 m runs \
             are another size and dp, compared in T*, Z*",
            (FONT_FAMILY, 16),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..T_MAX, lo..hi)?;
    ch.configure_mesh()
        .x_desc("T*")
        .y_desc("Z* / Z*(DualSPHysics) − 1 [%]")
        .label_style((FONT_FAMILY, 15))
        .axis_desc_style((FONT_FAMILY, 17))
        .draw()?;
    let grey = RGBColor(120, 120, 120);
    ch.draw_series(std::iter::once(Rectangle::new(
        [(0.8, -3.0), (2.5, 3.0)],
        grey.mix(0.18).filled(),
    )))?
    .label("check (d), the run on DualSPHysics' example: within ±3 % at 0.8 < T* ≤ 2.5")
    .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 24, y + 6)], grey.mix(0.3).filled()));
    ch.draw_series(LineSeries::new(vec![(0.0, 0.0), (T_MAX, 0.0)], BLACK))?;
    for (c, pts) in runs.iter().zip(ratios) {
        curve(&mut ch, c, pts)?;
    }
    ch.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 14))
        .draw()?;
    Ok(())
}

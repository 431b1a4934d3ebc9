//! PNG snapshot of the flume: fluid particles coloured by the **horizontal velocity u** on a
//! diverging scale (blue = negative, towards the paddle; white = 0; red = positive, away from
//! it; symmetric about 0 at
//! ±max|u| of the fluid in view, with a colour bar), boundary particles grey, and the vegetation
//! canopies outlined (patch x range × bed to canopy top; the drag height dashed where an
//! effective height differs), the free surface outlined (the top of the fluid in each column of
//! width dp). The view can be cropped to an x range (`output.png_x`); the vertical exaggeration
//! of the picture is computed and stated in the caption.
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One canopy outline: `x0..x1`, and the bed and canopy-top heights along it.
#[derive(Debug, Clone)]
pub struct CanopyOutline {
    /// Polyline `(x, z)` of the bed under the patch, increasing x.
    pub bed: Vec<(f64, f64)>,
    /// Polyline `(x, z)` of the canopy top (bed + rest height).
    pub top: Vec<(f64, f64)>,
    /// Polyline of the drag height (bed + effective height) if it differs from the top.
    pub drag_top: Option<Vec<(f64, f64)>>,
}

/// What a snapshot shows.
pub struct Frame<'a> {
    /// Simulated time \[s\].
    pub t: f64,
    /// Particle spacing \[m\] (each particle is drawn as a filled square of 1.3 dp).
    pub dp: f64,
    /// Positions \[m\].
    pub x: &'a [f64],
    /// Positions \[m\].
    pub z: &'a [f64],
    /// Horizontal velocity [m/s].
    pub u: &'a [f64],
    /// 0 boundary, 1 fluid.
    pub kind: &'a [u8],
    /// Canopies to outline.
    pub canopies: &'a [CanopyOutline],
    /// Only particles with `x0 ≤ x ≤ x1` (default: all).
    pub crop: Option<(f64, f64)>,
}

/// Diverging colour of `s ∈ [−1, 1]`: blue (−1) → white (0) → red (+1).
pub fn diverging(s: f64) -> RGBColor {
    let s = if s.is_finite() {
        s.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    // Blend white with the end colour by |s|: red (200, 20, 30) above 0, blue (25, 60, 200) below.
    let end = if s >= 0.0 {
        [0.78, 0.08, 0.12]
    } else {
        [0.10, 0.24, 0.78]
    };
    let m = s.abs();
    let ch = |e: f64| (255.0 * (1.0 - m + m * e)).round() as u8;
    RGBColor(ch(end[0]), ch(end[1]), ch(end[2]))
}

/// The part of the flume a snapshot shows and how it is laid out.
struct View {
    /// Particles in view.
    idx: Vec<usize>,
    /// x range [m].
    x: (f64, f64),
    /// z range [m].
    z: (f64, f64),
    /// Largest |u| of the fluid in view [m/s] (the colour scale's end).
    umax: f64,
    /// Height of the plot area [px] and its vertical exaggeration.
    plot_h: f64,
    exaggeration: f64,
}

/// Plot area width [px], colour-bar width, left and bottom label areas, top margin.
const PLOT_W: u32 = 1500;
const BAR_W: u32 = 110;
const LEFT: u32 = 55;
const BOTTOM: u32 = 40;
const TOP: u32 = 40;

impl View {
    /// The particles of `f` in its crop, their bounds padded by dp, and the layout: the plot
    /// area is 1500 px wide, its height at true scale raised to at least 240 px (then the picture
    /// is exaggerated vertically, by the factor the caption gives), at most 900 px.
    fn new(f: &Frame) -> anyhow::Result<View> {
        let inside = |i: usize| f.crop.is_none_or(|(a, b)| f.x[i] >= a && f.x[i] <= b);
        let idx: Vec<usize> = (0..f.x.len()).filter(|&i| inside(i)).collect();
        anyhow::ensure!(!idx.is_empty(), "no particle inside the snapshot's x range");
        let (mut x0, mut x1, mut z0, mut z1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &i in &idx {
            x0 = x0.min(f.x[i]);
            x1 = x1.max(f.x[i]);
            z0 = z0.min(f.z[i]);
            z1 = z1.max(f.z[i]);
        }
        if let Some((a, b)) = f.crop {
            x0 = a;
            x1 = b;
        }
        let pad = f.dp;
        let (x0, x1, z0, z1) = (x0 - pad, x1 + pad, z0 - pad, z1 + pad);
        let umax = idx
            .iter()
            .filter(|&&i| f.kind[i] == 1)
            .map(|&i| f.u[i].abs())
            .filter(|v| v.is_finite())
            .fold(1e-9, f64::max);
        let true_h = PLOT_W as f64 * (z1 - z0) / (x1 - x0).max(1e-9);
        let plot_h = true_h.clamp(240.0, 900.0);
        Ok(View {
            idx,
            x: (x0, x1),
            z: (z0, z1),
            umax,
            plot_h,
            exaggeration: plot_h / true_h,
        })
    }

    fn caption(&self, f: &Frame) -> String {
        format!(
            "t = {:.3} s   horizontal velocity u (colour bar), free surface outlined{}{}{}",
            f.t,
            if (self.exaggeration - 1.0).abs() > 0.01 {
                format!("   vertical exaggeration x{:.1}", self.exaggeration)
            } else {
                "   true scale".into()
            },
            if f.canopies.is_empty() {
                ""
            } else {
                "   canopy outlined"
            },
            if f.canopies.iter().any(|c| c.drag_top.is_some()) {
                " (dashed: drag height)"
            } else {
                ""
            }
        )
    }
}

type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draw `f` to `path`.
pub fn draw(path: &Path, f: &Frame) -> anyhow::Result<()> {
    super::init_fonts();
    let v = View::new(f)?;
    let width = LEFT + PLOT_W + BAR_W + 10;
    let height = v.plot_h as u32 + BOTTOM + TOP;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let (main, bar) = root.split_horizontally(LEFT + PLOT_W + 10);
    let mut chart = ChartBuilder::on(&main)
        .caption(v.caption(f), (super::FONT_FAMILY, 18))
        .margin(5)
        .x_label_area_size(40)
        .y_label_area_size(LEFT - 5)
        .build_cartesian_2d(v.x.0..v.x.1, v.z.0..v.z.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x [m]")
        .y_desc("z [m]")
        .label_style((super::FONT_FAMILY, 13))
        .draw()?;
    // Each particle a square of 1.3 dp: the particles leave the lattice as the wave moves them,
    // and squares of exactly dp then open one-pixel gaps between rows; the overlap closes them
    // (neighbouring colours differ little, the field is what the figure shows).
    let d = 0.65 * f.dp;
    chart.draw_series(v.idx.iter().map(|&i| {
        let c = if f.kind[i] == 1 {
            diverging(f.u[i] / v.umax)
        } else {
            RGBColor(150, 150, 150)
        };
        Rectangle::new(
            [(f.x[i] - d, f.z[i] - d), (f.x[i] + d, f.z[i] + d)],
            c.filled(),
        )
    }))?;
    chart.draw_series(std::iter::once(PathElement::new(
        free_surface(f, &v.idx),
        ShapeStyle::from(&RGBColor(25, 25, 25)).stroke_width(2),
    )))?;
    canopies(&mut chart, f.canopies, v.x)?;
    colour_bar(&bar, v.umax)?;
    root.present()?;
    Ok(())
}

/// The free surface of the fluid particles `idx` of `f`: in each column of width dp (from the
/// leftmost fluid particle), the top (`z + dp/2`) of the highest particle in it and its two
/// neighbouring columns, at the column's centre, in increasing x; columns without fluid are left
/// out (the line joins across them).
fn free_surface(f: &Frame, idx: &[usize]) -> Vec<(f64, f64)> {
    let fluid = || idx.iter().copied().filter(|&i| f.kind[i] == 1);
    let Some(x0) = fluid().map(|i| f.x[i]).reduce(f64::min) else {
        return Vec::new();
    };
    let col = |i: usize| ((f.x[i] - x0) / f.dp + 0.5).floor() as usize;
    let n = fluid().map(col).max().unwrap_or(0) + 1;
    let mut top = vec![f64::NEG_INFINITY; n];
    for i in fluid() {
        let c = col(i);
        top[c] = top[c].max(f.z[i] + 0.5 * f.dp);
    }
    // The highest of each column and its two neighbours: the particles are not on a lattice, and
    // a column of width dp may miss its top row by chance (a notch that is not in the flow).
    (0..n)
        .filter(|&c| top[c].is_finite())
        .map(|c| {
            let z = top[c.saturating_sub(1)..(c + 2).min(n)]
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            (x0 + c as f64 * f.dp, z)
        })
        .collect()
}

/// The canopy outlines (bed to top, the drag height dashed), clipped to the x range.
fn canopies<'b: 'a, 'a>(
    chart: &mut Chart<'a, 'b>,
    canopies: &[CanopyOutline],
    (x0, x1): (f64, f64),
) -> anyhow::Result<()> {
    let clip = |p: &[(f64, f64)]| -> Vec<(f64, f64)> {
        p.iter()
            .map(|&(x, z)| (x.clamp(x0, x1), z))
            .collect::<Vec<_>>()
    };
    let green = ShapeStyle::from(&RGBColor(20, 110, 40));
    for c in canopies {
        let (Some(first), Some(last)) = (c.top.first(), c.top.last()) else {
            continue;
        };
        if last.0 < x0 || first.0 > x1 {
            continue;
        }
        let mut ring = clip(&c.bed);
        ring.extend(clip(&c.top).into_iter().rev());
        if let Some(&p) = ring.first() {
            ring.push(p);
        }
        chart.draw_series(std::iter::once(PathElement::new(
            ring,
            green.stroke_width(3),
        )))?;
        if let Some(dt) = &c.drag_top {
            chart.draw_series(DashedLineSeries::new(
                clip(dt),
                10,
                6,
                green.stroke_width(2),
            ))?;
        }
    }
    Ok(())
}

/// The colour bar of u from −umax to umax.
fn colour_bar(bar: &DrawingArea<BitMapBackend, Shift>, umax: f64) -> anyhow::Result<()> {
    let mut cb = ChartBuilder::on(bar)
        .margin_top(TOP as i32 + 5)
        .margin_bottom(BOTTOM as i32 + 5)
        .margin_right(10)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, -umax..umax)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("u [m/s]")
        .y_label_formatter(&|v| {
            // No "-0.000" at the centre of the bar.
            let v = if v.abs() < 5e-4 * umax { 0.0 } else { *v };
            format!("{v:.3}")
        })
        .label_style((super::FONT_FAMILY, 12))
        .draw()?;
    let steps = 100;
    cb.draw_series((0..steps).map(|k| {
        let a = -umax + 2.0 * umax * k as f64 / steps as f64;
        let b = -umax + 2.0 * umax * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            diverging(0.5 * (a + b) / umax).filled(),
        )
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice of fluid over a row of boundary particles with a canopy outline draws; a crop
    /// with no particle in it is an error saying so.
    #[test]
    fn draws_a_frame_and_refuses_an_empty_crop() {
        let (mut x, mut z, mut u, mut kind) = (vec![], vec![], vec![], vec![]);
        for i in 0..200 {
            for j in 0..12 {
                x.push(0.05 * i as f64);
                z.push(0.05 * j as f64);
                u.push((0.3 * i as f64).sin() * 0.1);
                kind.push(u8::from(j > 0));
            }
        }
        let canopy = CanopyOutline {
            bed: vec![(3.0, 0.0), (5.0, 0.0)],
            top: vec![(3.0, 0.2), (5.0, 0.2)],
            drag_top: Some(vec![(3.0, 0.15), (5.0, 0.15)]),
        };
        let mut frame = Frame {
            t: 1.5,
            dp: 0.05,
            x: &x,
            z: &z,
            u: &u,
            kind: &kind,
            canopies: std::slice::from_ref(&canopy),
            crop: Some((2.0, 6.0)),
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.png");
        draw(&p, &frame).unwrap();
        assert!(std::fs::metadata(&p).unwrap().len() > 5000);
        frame.crop = Some((20.0, 30.0));
        let e = draw(&dir.path().join("e.png"), &frame).unwrap_err();
        assert!(e.to_string().contains("no particle inside"), "{e}");
    }

    /// The outline of a lattice whose columns stand 3 to 7 particles high (a slope, and one
    /// column left empty) runs along the highest top (particle + dp/2) of each column and its
    /// neighbours, boundary particles above the fluid not counted.
    #[test]
    fn free_surface_follows_the_top_of_each_column() {
        let dp = 0.1;
        let (mut x, mut z, mut kind) = (vec![], vec![], vec![]);
        for c in 0..10 {
            let rows = if c == 6 { 0 } else { 3 + c % 5 };
            for r in 0..rows {
                x.push(1.0 + dp * c as f64 + 0.01 * (r % 2) as f64);
                z.push(dp * r as f64);
                kind.push(1);
            }
            x.push(1.0 + dp * c as f64);
            z.push(2.0);
            kind.push(0);
        }
        let u = vec![0.0; x.len()];
        let frame = Frame {
            t: 0.0,
            dp,
            x: &x,
            z: &z,
            u: &u,
            kind: &kind,
            canopies: &[],
            crop: None,
        };
        let idx: Vec<usize> = (0..x.len()).collect();
        let line = free_surface(&frame, &idx);
        assert_eq!(line.len(), 9);
        let height = |c: usize| if c == 6 || c > 9 { 0 } else { 3 + c % 5 };
        for &(xs, zs) in &line {
            let c = ((xs - 1.0) / dp).round() as usize;
            let rows = (c.saturating_sub(1)..=c + 1).map(height).max().unwrap();
            let want = dp * rows as f64 - dp + 0.5 * dp;
            assert!(
                c != 6 && (zs - want).abs() < 1e-12,
                "column {c}: {zs} vs {want}"
            );
        }
    }

    #[test]
    fn diverging_scale_is_white_at_zero_and_saturates_symmetrically() {
        assert_eq!(diverging(0.0), RGBColor(255, 255, 255));
        let (r, b) = (diverging(1.0), diverging(-1.0));
        assert!(r.0 > 150 && r.2 < 60, "{r:?}");
        assert!(b.2 > 150 && b.0 < 60, "{b:?}");
        assert_eq!(diverging(3.0), diverging(1.0));
        assert_eq!(diverging(f64::NAN), diverging(0.0));
        // Monotone fading toward white as |s| decreases.
        assert!(diverging(0.5).1 > diverging(1.0).1 && diverging(-0.5).1 > diverging(-1.0).1);
    }
}

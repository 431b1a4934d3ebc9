//! Spectrum figure for `meadow analyse --plot`: one-sided PSDs on a logarithmic density axis, one
//! line per gauge, the peak frequency marked and Hm0 / Tp / Tm01 / Tm−1,0 annotated per gauge.

use crate::analysis::moments::SpectralStats;
use crate::analysis::Spectrum;
use plotters::prelude::*;
use std::path::Path;

/// One curve of the figure.
pub struct SpectrumCurve<'a> {
    /// Legend label (the column name).
    pub label: &'a str,
    /// The spectrum.
    pub spectrum: &'a Spectrum,
    /// Its statistics (for the annotation and the peak marker).
    pub stats: &'a SpectralStats,
}

/// A colour-blind-safe palette (Okabe & Ito 2008).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Draw the spectra to a PNG at `path` (1000×640 px). Bins with `S ≤ 0` and `f = 0` are not
/// drawn (log axis). `title` heads the figure.
pub fn draw_spectra(path: &Path, title: &str, curves: &[SpectrumCurve]) -> anyhow::Result<()> {
    super::init_fonts();
    anyhow::ensure!(!curves.is_empty(), "nothing to plot");
    let font = super::FONT_FAMILY;
    let (fmax, lo, hi) = limits(curves)?;
    let root = BitMapBackend::new(path, (1000, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (font, 24))
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..fmax, (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("frequency f [Hz]")
        .y_desc("spectral density S(f) [m²/Hz]")
        .label_style((font, 15))
        .axis_desc_style((font, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for (i, c) in curves.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        // Contiguous runs of visible bins, each drawn as its own polyline (no clamping to the floor).
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (&f, &s) in c.spectrum.f.iter().zip(&c.spectrum.s) {
            if f > 0.0 && f <= fmax && s >= lo {
                runs.last_mut().expect("non-empty").push((f, s));
            } else if !runs.last().expect("non-empty").is_empty() {
                runs.push(Vec::new());
            }
        }
        let st = c.stats;
        let label = format!(
            "{}: Hm0 = {:.4} m, Tp = {:.3} s, Tm01 = {:.3} s, Tm-1,0 = {:.3} s",
            c.label, st.hm0, st.tp, st.tm01, st.tm_10
        );
        for run in runs.iter().skip(1).filter(|r| !r.is_empty()) {
            chart.draw_series(LineSeries::new(run.clone(), colour.stroke_width(2)))?;
        }
        chart
            .draw_series(LineSeries::new(runs[0].clone(), colour.stroke_width(2)))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
            });
        // Peak marker: a dashed vertical line at 1/Tp.
        let fp = 1.0 / st.tp;
        if fp.is_finite() {
            let n = 40;
            let ratio = (hi / lo).powf(1.0 / n as f64);
            for j in (0..n).step_by(2) {
                let (y0, y1) = (lo * ratio.powi(j), lo * ratio.powi(j + 1));
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(fp, y0), (fp, y1)],
                    colour.mix(0.6).stroke_width(1),
                )))?;
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .label_font((font, 15))
        .draw()?;
    root.present()?;
    Ok(())
}

/// The axes: `(f_max, S_lo, S_hi)`. Six decades below the highest peak at most, so numerical
/// noise does not dominate, and frequencies up to 1.2× the last bin within five decades of the
/// peak (at least 3 fp).
fn limits(curves: &[SpectrumCurve]) -> anyhow::Result<(f64, f64, f64)> {
    let mut fmax: f64 = 0.0;
    let (mut smin, mut smax) = (f64::INFINITY, 0.0f64);
    for c in curves {
        for (&f, &s) in c.spectrum.f.iter().zip(&c.spectrum.s) {
            if f > 0.0 && s > 0.0 {
                fmax = fmax.max(f);
                smax = smax.max(s);
                smin = smin.min(s);
            }
        }
    }
    anyhow::ensure!(
        smax > 0.0,
        "the spectra are identically zero; nothing to plot on a log axis"
    );
    let mut f_show: f64 = 0.0;
    for c in curves {
        for (&f, &s) in c.spectrum.f.iter().zip(&c.spectrum.s) {
            if s >= smax * 1e-5 {
                f_show = f_show.max(f);
            }
        }
        let fp = 1.0 / c.stats.tp;
        if fp.is_finite() {
            f_show = f_show.max(3.0 * fp);
        }
    }
    Ok((
        (1.2 * f_show).min(fmax),
        smin.max(smax * 1e-6) * 0.5,
        smax * 3.0,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_a_png() {
        let x: Vec<f64> = (0..4096)
            .map(|i| (i as f64 * 0.1).sin() + 0.3 * (i as f64 * 0.37).cos())
            .collect();
        let sp = crate::analysis::welch(&x, 10.0, 512, 256).unwrap();
        let st = SpectralStats::from_spectrum(&sp, None, None).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.png");
        draw_spectra(
            &p,
            "test",
            &[SpectrumCurve {
                label: "g1",
                spectrum: &sp,
                stats: &st,
            }],
        )
        .unwrap();
        assert!(std::fs::metadata(&p).unwrap().len() > 5000);
    }
}

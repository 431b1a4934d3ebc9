//! PNG figures with plotters' bitmap backend. The DejaVu Sans font is embedded in the binary (the
//! `dejavu` crate) and registered with plotters' `ab_glyph` text renderer once per process, so no
//! system fonts or fontconfig are needed.
//!
//! Plotting works on saved time series and spectra only; it never sees particles except through
//! the snapshot arrays handed to it.

pub mod dam_break;
pub mod paddle;
pub mod snapshot;
pub mod spectrum;
pub mod validation;

use std::sync::Once;

static FONT: Once = Once::new();

/// The font family name to use in `TextStyle`s / `("sans-serif", size)` tuples.
pub const FONT_FAMILY: &str = "sans-serif";

/// Register the embedded font with plotters (idempotent; call before drawing any text).
pub fn init_fonts() {
    FONT.call_once(|| {
        use plotters::style::{register_font, FontStyle};
        // The embedded TTF is valid, so registration cannot fail; ignore the Result's unit error.
        let _ = register_font(FONT_FAMILY, FontStyle::Normal, dejavu::sans::regular());
        let _ = register_font(FONT_FAMILY, FontStyle::Bold, dejavu::sans::bold());
        let _ = register_font(FONT_FAMILY, FontStyle::Italic, dejavu::sans::oblique());
        let _ = register_font(FONT_FAMILY, FontStyle::Oblique, dejavu::sans::oblique());
    });
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    /// A figure with text renders without any system font (the embedded one is used).
    #[test]
    fn renders_text_without_system_fonts() {
        super::init_fonts();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.png");
        {
            let root = BitMapBackend::new(&path, (320, 200)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            let mut chart = ChartBuilder::on(&root)
                .caption("meadow", (super::FONT_FAMILY, 20))
                .x_label_area_size(30)
                .y_label_area_size(30)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .unwrap();
            chart.configure_mesh().draw().unwrap();
            chart
                .draw_series(LineSeries::new(vec![(0.0, 0.0), (1.0, 1.0)], &BLUE))
                .unwrap();
            root.present().unwrap();
        }
        assert!(std::fs::metadata(&path).unwrap().len() > 1000);
    }
}

//! Physical and numerical limits of a case, checked after its sections are valid: waves that
//! would break at the paddle and paddle strokes beyond the flume are refused; waves too short
//! for the resolution and gauges inside the damping zone are run with a warning.
//!
//! * Breaking: Miche (1944) `H/L ≤ 0.142 tanh kh` (the steepness limit, deep water 1/7, Michell
//!   1893) and McCowan (1894) `H/h ≤ 0.78` (the solitary-wave limit, shallow water). A regular
//!   wave's H, an irregular sea's Hs at its peak period, is checked at the paddle's depth.
//! * Stroke: the piston amplitude `S/2 = H/(2 F)` with Biésel's transfer function `F = H/S`
//!   (Biésel & Suquet 1951) must be less than half the flume length (an irregular sea: `Hs` at
//!   `Tp`, as a representative stroke); beyond that the piston sweeps the flume.
//! * Resolution: a wavelength under 25 dp is warned. Such waves are not carried: at h/dp 12
//!   (coefh 2, kernel support 5.7 dp) the 1.2–1.4 Hz band of `validation/generation_jonswap`'s
//!   sea, 19–26 dp long, keeps about half its energy 2 m from the paddle and a fifth at 5 m,
//!   with or without artificial viscosity (`docs/studies/artificial_viscosity/`): the kernel is a
//!   sizeable fraction of the wavelength. With an artificial viscosity (a positive
//!   `numerics.viscosity`; 0.001 by default) the warning adds the loss per metre it alone causes
//!   ([`viscous_loss_per_m`]), which it does at every wavelength: with α = 0.001 the standing-wave
//!   tank of `crate::sph::standing_wave` decays within 10 % of that rate from 25 to 65 dp a
//!   wavelength (T 1.2 s in 0.5 m: 1.02 %/m against 1.07 at h/dp 6, λ = 24.5 dp; 0.54 against
//!   0.57 at h/dp 12), and a regular T 0.8 s wave 30 dp long loses 2.65 %/m in the bare flume
//!   (Lamb's rate 2.89 %/m; 0.06 %/m without the viscosity).
//! * Gauges: an elevation gauge or velocity probe inside the damping zone reads waves the zone is
//!   removing; an SWL elevation gauge where the still water is shallower than two smoothing
//!   lengths (2h = 2 coefh √2 dp) has no full kernel of fluid above the bed to scan from, and
//!   reads noise or a dry bed (on the quick tier's 1:30 beach, h/dp 8 offshore, it read Hrms up to
//!   0.3 m in 0.24 m of water).
use super::wavemaker::Wavemaker;
use super::Case;
use super::CaseError;
use crate::theory::dispersion::{biesel, wavenumber, Dispersion};
use std::f64::consts::PI;

/// Miche's steepness coefficient `H/L ≤ 0.142 tanh kh`.
pub const MICHE: f64 = 0.142;
/// McCowan's depth-limited ratio `H/h ≤ 0.78`.
pub const MCCOWAN: f64 = 0.78;
/// The shortest wavelength run without a warning, in particle spacings.
pub const MIN_WAVELENGTH_DP: f64 = 25.0;

/// The largest height a wave of period `period` can have in depth `depth` (the smaller of the
/// Miche and McCowan limits) \[m\].
pub fn breaking_height(period: f64, depth: f64) -> f64 {
    let k = wavenumber(2.0 * PI / period, depth);
    let miche = MICHE * (k * depth).tanh() * 2.0 * PI / k;
    miche.min(MCCOWAN * depth)
}

/// The percentage of its height a linear wave of `period` in `depth` loses per metre to the
/// artificial viscosity's kinematic viscosity `ν = α h c0 / 8` (Monaghan 2005, Rep. Prog. Phys.
/// 68, 1703, in 2D): Lamb's (1932, *Hydrodynamics*) viscous decay of a free-surface wave's
/// amplitude in time, `γ = 2 ν k²`, carried at the group velocity `c_g`: `100 γ / c_g` [%/m].
/// `h` the smoothing length, `c0` the numerical speed of sound.
pub fn viscous_loss_per_m(alpha: f64, h: f64, c0: f64, period: f64, depth: f64) -> f64 {
    let d = Dispersion::from_period(period, depth);
    let nu = crate::sph::terms::viscosity::equivalent_nu(alpha, h, c0);
    100.0 * 2.0 * nu * d.k * d.k / d.group_velocity
}

/// Errors for what cannot run, warnings for what runs badly (module doc).
pub fn check(case: &Case) -> Result<Vec<String>, CaseError> {
    let Some((field, height, period)) = paddle_wave(&case.wavemaker) else {
        return Ok(Vec::new());
    };
    let depth = case.flume.depth;
    refuse_breaking(field, height, period, depth)?;
    let k = wavenumber(2.0 * PI / period, depth);
    refuse_long_stroke(case, field, height, k)?;
    let mut warnings = Vec::new();
    warnings.extend(short_wave_warning(case, period, k));
    warnings.extend(damping_zone_warnings(case));
    warnings.extend(shallow_gauge_warnings(case));
    warnings.extend(wall_column_warnings(case));
    Ok(warnings)
}

/// The wave the limits are checked for: the field it comes from, its height and period (a
/// regular wave's H and T, an irregular sea's Hs and Tp); `None` for a paddle without one.
fn paddle_wave(wm: &Wavemaker) -> Option<(&'static str, f64, f64)> {
    match (wm.height(), wm.period(), wm.hs(), wm.tp()) {
        (Some(h), Some(t), _, _) => Some(("wavemaker.height", h, t)),
        (_, _, Some(hs), Some(tp)) => Some(("wavemaker.hs", hs, tp)),
        _ => None,
    }
}

/// Refuse a wave higher than [`breaking_height`] at the paddle's depth.
fn refuse_breaking(field: &str, height: f64, period: f64, depth: f64) -> Result<(), CaseError> {
    let hb = breaking_height(period, depth);
    if height > hb {
        return Err(CaseError::new(
            field,
            height,
            format!(
                "breaks at the paddle: at most {hb:.4} m for T = {period} s in h = {depth} m \
                 (Miche H/L ≤ 0.142 tanh kh, McCowan H/h ≤ 0.78)"
            ),
        ));
    }
    Ok(())
}

/// Refuse a wave whose piston amplitude (Biésel, wavenumber `k`) reaches half the flume length.
fn refuse_long_stroke(case: &Case, field: &str, height: f64, k: f64) -> Result<(), CaseError> {
    let half_stroke = height / (2.0 * biesel(k * case.flume.depth));
    if half_stroke >= 0.5 * case.flume.length {
        return Err(CaseError::new(
            field,
            height,
            format!(
                "needs a piston amplitude of {half_stroke:.3} m (Biésel), beyond half the flume \
                 length {} m",
                case.flume.length
            ),
        ));
    }
    Ok(())
}

/// The warning for a wavelength (wavenumber `k`) under [`MIN_WAVELENGTH_DP`] particle spacings;
/// with an artificial viscosity, also the loss per metre it alone causes.
fn short_wave_warning(case: &Case, period: f64, k: f64) -> Option<String> {
    let depth = case.flume.depth;
    let wavelength = 2.0 * PI / k;
    let dp = case.particles.dp;
    if wavelength >= MIN_WAVELENGTH_DP * dp {
        return None;
    }
    let num = &case.numerics;
    let viscous = if num.viscosity > 0.0 {
        let h = num.smoothing_length(dp);
        let c0 = num.coefsound * (crate::G * depth).sqrt();
        let loss = viscous_loss_per_m(num.viscosity, h, c0, period, depth);
        format!(
            ", and the artificial viscosity (numerics.viscosity = {}) alone takes {loss:.1} % of \
             its height per metre",
            num.viscosity
        )
    } else {
        String::new()
    };
    Some(format!(
        "wavemaker period {period} s: wavelength {wavelength:.3} m is {:.1} dp, under \
         {MIN_WAVELENGTH_DP} dp (particles.dp = {dp} m): the flume does not carry such a wave \
         (at h/dp 12, waves of 19-26 dp keep about half their energy 2 m from the paddle){viscous}; \
         use a smaller particles.dp",
        wavelength / dp,
    ))
}

/// A warning for each gauge (other than a drag-power gauge) inside the damping zone.
fn damping_zone_warnings(case: &Case) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(d) = &case.flume.damping {
        for g in case
            .gauges
            .iter()
            .filter(|g| g.kind != super::gauges::GaugeKind::DragPower)
        {
            if g.x >= d.x_start {
                warnings.push(format!(
                    "gauge `{}` at x = {} m is inside the damping zone (from {} m): it reads \
                     waves the zone is removing",
                    g.name, g.x, d.x_start
                ));
            }
        }
    }
    warnings
}

/// A warning for each SWL elevation gauge where the still water is shallower than two
/// smoothing lengths.
fn shallow_gauge_warnings(case: &Case) -> Vec<String> {
    let dp = case.particles.dp;
    // The SWL gauge scans up from bed + h (`crate::sph::gauges::elevation`): in still water
    // shallower than 2h it has no full kernel of fluid to start from and reads noise or a dry bed.
    let h = case.numerics.smoothing_length(dp);
    let mut warnings = Vec::new();
    for g in case
        .gauges
        .iter()
        .filter(|g| g.kind == super::gauges::GaugeKind::Elevation)
    {
        let still = case.flume.depth - case.flume.bed_z(g.x);
        if still < 2.0 * h {
            warnings.push(format!(
                "gauge `{}` at x = {} m: still-water depth {still:.3} m is under two smoothing \
                 lengths (2h = {:.3} m with numerics.coefh = {} and particles.dp = {dp} m): the \
                 SWL elevation gauge cannot resolve the surface there; use kind = \"column\" or \
                 a finer dp",
                g.name,
                g.x,
                2.0 * h,
                case.numerics.coefh
            ));
        }
    }
    warnings
}

/// A warning for each mass-column gauge within 4h of the paddle's mean position or of the end
/// wall, where the wider of its two kernels reaches past the wall and the gauge reads high
/// (`crate::sph::gauges::column_elevation`).
fn wall_column_warnings(case: &Case) -> Vec<String> {
    let dp = case.particles.dp;
    let reach = 4.0 * case.numerics.smoothing_length(dp);
    let length = case.flume.length;
    case.gauges
        .iter()
        .filter(|g| g.kind == super::gauges::GaugeKind::Column)
        .filter(|g| g.x < reach || g.x > length - reach)
        .map(|g| {
            format!(
                "gauge `{}` at x = {} m is within 4h = {reach:.3} m of the paddle or the end \
                 wall (flume.length = {length} m): the mass-column gauge's kernel reaches past \
                 the wall and reads high there; place it in [{reach:.3}, {:.3}] m or use \
                 kind = \"elevation\"",
                g.name,
                g.x,
                length - reach
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deep water: Miche's limit is 1/7 of the wavelength times 0.142·7 ≈ 0.994, i.e. H/L → 0.142;
    /// shallow water: McCowan's 0.78 h.
    #[test]
    fn breaking_limits_in_deep_and_shallow_water() {
        let (t, h) = (1.0, 5.0);
        let l = 9.81 * t * t / (2.0 * PI);
        assert!((breaking_height(t, h) / l - MICHE).abs() < 1e-4);
        assert!((breaking_height(20.0, 0.5) - MCCOWAN * 0.5).abs() < 1e-12);
    }

    /// In deep water (`ω² = g k`, `c_g = ω / 2k`) the viscous loss is `100 · 4 ν k³ / ω`; a
    /// 1 s wave in 5 m of water with ν = 10⁻⁶ m²/s (α h c0 = 8·10⁻⁶).
    #[test]
    fn viscous_loss_is_lambs_decay_at_the_group_velocity() {
        let (t, depth, nu) = (1.0, 5.0, 1e-6);
        let omega = 2.0 * PI / t;
        let k = omega * omega / crate::G;
        let deep = 100.0 * 4.0 * nu * k.powi(3) / omega;
        let got = viscous_loss_per_m(1.0, 8e-6, 1.0, t, depth);
        assert!((got / deep - 1.0).abs() < 1e-4, "{got} vs {deep}");
    }

    fn case(extra: &str, wave: &str) -> Result<Case, String> {
        let text = format!(
            "[flume]\nlength = 10.0\ndepth = 0.5\ndamping = {{ x_start = 7.0 }}\n[particles]\ndp = 0.025\n\
             [wavemaker]\n{wave}\n{extra}"
        );
        super::super::CaseFile::from_toml(&text)
            .map_err(|e| e.to_string())?
            .validate("t")
            .map_err(|e| e.to_string())
    }

    /// A 0.6 m wave in 0.5 m of water, and a sea whose Hs breaks, are refused naming the field,
    /// value and limit; an ordinary wave passes without warnings.
    #[test]
    fn breaking_waves_are_refused() {
        let e = case("", "kind = \"regular\"\nheight = 0.6\nperiod = 2.0").unwrap_err();
        assert!(
            e.contains("wavemaker.height") && e.contains("0.6") && e.contains("breaks"),
            "{e}"
        );
        let e = case("", "kind = \"irregular\"\nhs = 0.3\ntp = 1.0").unwrap_err();
        assert!(e.contains("wavemaker.hs") && e.contains("Miche"), "{e}");
        let c = case("", "kind = \"regular\"\nheight = 0.05\nperiod = 1.5").unwrap();
        assert!(check(&c).unwrap().is_empty());
    }

    /// A wavelength under 25 dp and a gauge in the damping zone are warned, naming the values; the
    /// artificial viscosity's loss per metre is named only when there is one.
    #[test]
    fn short_waves_and_gauges_in_the_damping_zone_are_warned() {
        let c = case(
            "[[gauges]]\nname = \"far\"\nx = 8.0\n",
            "kind = \"regular\"\nheight = 0.01\nperiod = 0.5",
        )
        .unwrap();
        let w = check(&c).unwrap();
        assert!(
            w.iter().any(|w| w.contains("0.5 s")
                && w.contains("particles.dp")
                && w.contains("numerics.viscosity = 0.001")
                && w.contains("per metre")),
            "{w:?}"
        );
        assert!(
            w.iter()
                .any(|w| w.contains("`far`") && w.contains("damping")),
            "{w:?}"
        );
        let c = case(
            "[numerics]\nviscosity = 0.0\n",
            "kind = \"regular\"\nheight = 0.01\nperiod = 0.5",
        )
        .unwrap();
        let w = check(&c).unwrap();
        assert!(
            w.iter().any(|w| w.contains("0.5 s")
                && w.contains("particles.dp")
                && !w.contains("per metre")),
            "{w:?}"
        );
    }

    /// A mass-column gauge (the default kind) within 4h of the paddle or the end wall is warned,
    /// naming the gauge and the allowed range; one 4h away, or an SWL gauge there, is not.
    #[test]
    fn column_gauges_next_to_a_wall_are_warned() {
        // h = 2.0 · √2 · 0.025 = 0.0707 m, 4h = 0.283 m.
        let c = super::super::CaseFile::from_toml(
            "[flume]\nlength = 6.0\ndepth = 0.5\n[particles]\ndp = 0.025\n[wavemaker]\n\
             kind = \"regular\"\nheight = 0.05\nperiod = 1.5\n\
             [[gauges]]\nname = \"near\"\nx = 0.25\n[[gauges]]\nname = \"ok\"\nx = 0.29\n\
             [[gauges]]\nname = \"swl\"\nx = 0.25\nkind = \"elevation\"\n\
             [[gauges]]\nname = \"end\"\nx = 5.8\n",
        )
        .unwrap()
        .validate("t")
        .unwrap();
        let w = check(&c).unwrap();
        assert!(
            w.iter()
                .any(|w| w.contains("`near`") && w.contains("[0.283, 5.717]")),
            "{w:?}"
        );
        assert!(w.iter().any(|w| w.contains("`end`")), "{w:?}");
        assert!(
            w.iter()
                .all(|w| !w.contains("`ok`") && !w.contains("`swl`")),
            "{w:?}"
        );
        // One sentence: no run of spaces left by a broken line continuation.
        assert!(w.iter().all(|w| !w.contains("  ")), "{w:?}");
    }

    /// An SWL elevation gauge on a beach where the still water is shallower than 2h is warned,
    /// naming the gauge, the depth and 2h; a mass-column gauge there (the default kind) is not.
    #[test]
    fn elevation_gauges_in_water_shallower_than_two_smoothing_lengths_are_warned() {
        let c = super::super::CaseFile::from_toml(
            "[flume]\nlength = 10.0\ndepth = 0.5\nbed = [[0.0, 0.0], [2.0, 0.0], [10.0, 0.6]]\n\
             [particles]\ndp = 0.025\n[wavemaker]\nkind = \"regular\"\nheight = 0.05\n\
             period = 1.5\n[[gauges]]\nname = \"deep\"\nx = 1.0\nkind = \"elevation\"\n\
             [[gauges]]\nname = \"beach\"\nx = 6.0\nkind = \"elevation\"\n[[gauges]]\n\
             name = \"col\"\nx = 6.0\n",
        )
        .unwrap()
        .validate("t")
        .unwrap();
        // At x = 6 m the bed is at 0.3 m: 0.2 m of water; 2h = 2 · 2.0 · √2 · 0.025 = 0.141 m at
        // the default coefh 2.0 (no warning); with coefh 3.0, 2h = 0.212 m: warned.
        let w = check(&c).unwrap();
        assert!(w.iter().all(|w| !w.contains("`deep`")), "{w:?}");
        let mut c = c;
        c.numerics.coefh = 3.0;
        let w = check(&c).unwrap();
        assert!(
            w.iter()
                .any(|w| w.contains("`beach`") && w.contains("0.200") && w.contains("0.212")),
            "{w:?}"
        );
        assert!(
            w.iter()
                .all(|w| !w.contains("`col`") && !w.contains("`deep`")),
            "{w:?}"
        );
    }

    /// A long, high wave in a short flume needs a stroke beyond half the flume: refused.
    #[test]
    fn strokes_beyond_the_flume_are_refused() {
        let text = "[flume]\nlength = 1.0\ndepth = 0.5\n[particles]\ndp = 0.025\n\
                    [wavemaker]\nkind = \"regular\"\nheight = 0.3\nperiod = 20.0\n";
        let e = super::super::CaseFile::from_toml(text)
            .unwrap()
            .validate("t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("piston amplitude"), "{e}");
    }
}

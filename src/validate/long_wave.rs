//! The bound (second-order subharmonic) long wave of an irregular sea, as the long-wave checks
//! subtract it, from a run's validated case: the Schäffer (1996) G⁻ lines of the wavemaker's
//! components ([`crate::wavemaker::second_order::elevation_lines`], the paddle's `sub_cutoff`),
//! either of the wavemaker target propagated to a gauge by linear theory, or of the short waves
//! measured at the gauge.

use crate::analysis::harmonics;
use crate::case::wavemaker::{IrregularSea, Waves};
use crate::case::Case;
use crate::wavemaker::discretise::Components;
use crate::wavemaker::second_order::{elevation_lines, PairFilter};
use crate::wavemaker::synth::Lines;
use realfft::num_complex::Complex64;

/// The case's irregular sea; an error for regular waves (a bound long wave needs a spectrum).
fn sea(case: &Case) -> Result<&IrregularSea, String> {
    match &case.wavemaker.waves {
        Waves::Irregular(sea) => Ok(sea),
        Waves::Regular { .. } => {
            Err("the bound long wave needs irregular waves (wavemaker.kind = \"irregular\")".into())
        }
    }
}

/// The bound second-order elevation lines of the case's wavemaker target at `x`.
fn target_lines(case: &Case, x: f64) -> Result<(Lines, &IrregularSea), String> {
    let sea = sea(case)?;
    let comps = case.wavemaker.components(case.flume.depth);
    let filter = PairFilter {
        sub_cutoff: sea.sub_cutoff,
    };
    Ok((elevation_lines(&comps, x, filter), sea))
}

/// `lines` without the mean and the lines at or above `f_cut`, evaluated at the times `t`.
fn below(mut lines: Lines, f_cut: f64, t: &[f64]) -> Vec<f64> {
    let df = lines.df;
    for (p, c) in lines.coef.iter_mut().enumerate() {
        if p == 0 || p as f64 * df >= f_cut {
            *c = Complex64::new(0.0, 0.0);
        }
    }
    t.iter().map(|&t| lines.eval(t)).collect()
}

/// The wavemaker target's bound long wave at `x`, below `f_cut`, phase-resolved at the times `t`
/// \[s\] on the simulation's clock. It is the steady target: meaningful after the ramp plus the
/// travel time to `x`. Subtracted from a record it leaves the free (spurious) long wave plus
/// whatever else is below `f_cut` (reflections).
pub fn target_series(case: &Case, x: f64, f_cut: f64, t: &[f64]) -> Result<Vec<f64>, String> {
    let (lines, _) = target_lines(case, x)?;
    Ok(below(lines, f_cut, t))
}

/// The bound long wave of the short waves *measured* in `eta` (samples at the times `t`, `fs`
/// Hz), below `f_cut`: the record over exactly one repeat period `T_r` of the wavemaker from
/// `t[0]` is Fourier analysed at the wavemaker's component frequencies `j Δf`
/// ([`harmonics::lines`]; each falls on a bin since `Δf = 1/T_r`), and the G⁻ lines of those
/// local amplitudes are evaluated. Unlike [`target_series`] it follows the short waves the flume
/// carries there, so their numerical damping, which shrinks their bound wave, is not counted as
/// free long-wave energy. Assumes the short waves travel away from the paddle.
pub fn local_series(
    case: &Case,
    eta: &[f64],
    t: &[f64],
    fs: f64,
    f_cut: f64,
) -> Result<Vec<f64>, String> {
    let sea = sea(case)?;
    let depth = case.flume.depth;
    let target = case.wavemaker.components(depth);
    let tr = target.repeat_period();
    let n = (tr * fs).round() as usize;
    if eta.len() != t.len() || eta.len() < n || n < 16 {
        return Err(format!(
            "the local bound wave needs one whole repeat period ({tr} s = {n} samples) in the window; it has {} samples",
            eta.len()
        ));
    }
    if ((n as f64) / fs - tr).abs() > 1e-6 * tr {
        return Err(format!(
            "the repeat period {tr} s is not a whole number of samples at {fs} Hz"
        ));
    }
    let omega: Vec<f64> = target
        .j
        .iter()
        .map(|&j| 2.0 * std::f64::consts::PI * j as f64 * target.df)
        .collect();
    let amps = harmonics::lines(&eta[..n], &t[..n], &omega);
    let a = amps.iter().map(|z| z.norm()).collect();
    let theta = amps.iter().map(|z| z.arg()).collect();
    let local = Components::new(target.df, target.j.clone(), a, theta, depth);
    let filter = PairFilter {
        sub_cutoff: sea.sub_cutoff,
    };
    Ok(below(elevation_lines(&local, 0.0, filter), f_cut, t))
}

/// Variance \[m²\] of the target's bound long wave below the band's `f_min` at `x`: a line
/// `Re B e^{iωt}` contributes `|B|²/2`. The target is periodic with the repeat period, so this
/// is its variance over any whole repeat period.
pub fn target_variance(case: &Case, x: f64) -> Result<f64, String> {
    let (lines, sea) = target_lines(case, x)?;
    Ok(lines
        .coef
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(p, _)| (*p as f64) * lines.df < sea.f_min)
        .map(|(_, b)| 0.5 * b.norm_sqr())
        .sum())
}

/// Incident-wave variance \[m²\] `Σ |Z_I|²/2` over `[f_lo, f_hi]` Hz of records `eta[p]` (equal
/// lengths, `fs` Hz) at gauges `x[p]` in depth `depth`, each record's mean removed first: the
/// least-squares separation of [`crate::analysis::reflection::separate`] (Goda & Suzuki 1976 for
/// two gauges, Mansard & Funke 1980 for three), which skips ill-conditioned bins.
pub fn incident_variance(
    eta: &[Vec<f64>],
    x: &[f64],
    depth: f64,
    fs: f64,
    f_lo: Option<f64>,
    f_hi: f64,
) -> Result<f64, String> {
    let centred: Vec<Vec<f64>> = eta
        .iter()
        .map(|e| {
            let m = e.iter().sum::<f64>() / e.len().max(1) as f64;
            e.iter().map(|v| v - m).collect()
        })
        .collect();
    let refs: Vec<&[f64]> = centred.iter().map(|e| e.as_slice()).collect();
    let r = crate::analysis::reflection::separate(&refs, x, depth, 1.0 / fs, f_lo, Some(f_hi))
        .map_err(|e| e.to_string())?;
    Ok((r.hm0_incident / 4.0).powi(2))
}

//! The closed-form references of the checks, evaluated from a run's validated case and the
//! heights measured in it:
//!
//! * the wavemaker target's height and period;
//! * vegetation damping: Dalrymple, Kirby & Hwang (1984) α̃ for regular waves and Mendez & Losada
//!   (2004) β̃ for irregular ones ([`crate::theory::vegetation`]), and Dalrymple et al.'s energy
//!   balance with Fenton's (1988) stream-function wave ([`dalrymple_stream_beta`]);
//! * the second harmonic of a regular wave: Stokes' ([`crate::theory::stokes`]) or the
//!   stream-function wave's ([`crate::theory::stream`]), of the target height or of the
//!   fundamental measured at each gauge; the stream-function wave's first-harmonic height 2E₁
//!   of the target height;
//! * the variance of the wavemaker target's bound long wave ([`super::long_wave`]).
//!
//! The Cd of a vegetation theory is the one the run used ([`RunResult::cd_used`]); the canopy
//! height is the height over which the drag acts (the effective height of a flexible canopy).

use super::evaluate::{decay_beta, mean_over, regular_period, target_period, Ctx};
use super::long_wave;
use super::quantity::{Gauges, Height, Theory};
use super::record::RunResult;
use crate::theory::dispersion::Dispersion;
use crate::theory::stream::{Canopy, HeightMeasure, WaveFamily};
use crate::theory::vegetation::{self, CanopyLayer};

/// Evaluate a closed-form reference for series row `row`.
pub fn theory(ctx: &Ctx, t: &Theory, row: Option<&str>) -> Result<f64, String> {
    let r = ctx.run(t.run(), row)?;
    let depth = r.case.flume.depth;
    match t {
        Theory::TargetHeight { .. } => Ok(r
            .case
            .wavemaker
            .hs()
            .or(r.case.wavemaker.height())
            .expect("a wavemaker has hs or height")),
        Theory::TargetPeriod { .. } => Ok(target_period(r)),
        Theory::Dalrymple {
            run,
            at,
            patch,
            height,
        } => {
            let (c, h0) = canopy_and_h0(ctx, r, row, (run, at, *patch, *height))?;
            let k = Dispersion::from_period(regular_period(r, "dalrymple")?, depth).k;
            Ok(vegetation::dalrymple_alpha(k, depth, h0, &[layer(&c)]))
        }
        Theory::MendezLosada {
            run,
            at,
            patch,
            height,
        } => {
            let (c, h0) = canopy_and_h0(ctx, r, row, (run, at, *patch, *height))?;
            let k = Dispersion::from_period(target_period(r), depth).k;
            Ok(vegetation::mendez_losada_beta(k, depth, h0, &[layer(&c)]))
        }
        Theory::DalrympleStream {
            run,
            at,
            gauges,
            patch,
            height,
        } => {
            let (c, h0) = canopy_and_h0(ctx, r, row, (run, at, *patch, *height))?;
            let xs = gauges
                .iter()
                .map(|g| r.gauge_x(g))
                .collect::<Result<Vec<f64>, String>>()?;
            let measure = match height {
                Height::Incident => HeightMeasure::Fundamental,
                _ => HeightMeasure::CrestToTrough,
            };
            let period = regular_period(r, "dalrymple_stream")?;
            dalrymple_stream_beta(&c, h0, measure, period, depth, &xs)
        }
        Theory::Stokes2 { mean_over: g, .. } => second_harmonic(ctx, r, g.as_deref(), false),
        Theory::Stream2 { mean_over: g, .. } => second_harmonic(ctx, r, g.as_deref(), true),
        Theory::Stream1 { .. } => {
            let period = regular_period(r, "a first-harmonic reference")?;
            let height = r.case.wavemaker.height().expect("regular waves");
            let wave = WaveFamily::closed_flume(depth, period)
                .wave(height)
                .map_err(|e| e.to_string())?;
            Ok(2.0 * wave.eta_harmonic(1))
        }
        Theory::BoundLongWave { at, .. } => long_wave::target_variance(&r.case, r.gauge_x(at)?),
    }
}

/// The canopy of a vegetation theory's patch as the theories take it (drag height, the Cd the
/// run used, a = N b) and H0 measured at its gauge: `(run, gauge, patch, height measure)`.
fn canopy_and_h0(
    ctx: &Ctx,
    r: &RunResult,
    row: Option<&str>,
    (run, at, patch, height): (&str, &str, usize, Height),
) -> Result<(Canopy, f64), String> {
    let p = r.patch(patch)?;
    let canopy = Canopy {
        height: p.drag_height,
        cd: r.cd_used(patch)?,
        a: p.a(),
    };
    Ok((canopy, ctx.height(height, run, at, row)?))
}

fn layer(c: &Canopy) -> CanopyLayer {
    CanopyLayer::bottom_mounted(c.height, c.cd, c.a)
}

/// Stokes' or the stream-function wave's second harmonic: of the target height, or the mean
/// over `gauges` of the one of the fundamental measured at each (which takes the flume's loss of
/// fundamental out of the comparison).
fn second_harmonic(
    ctx: &Ctx,
    r: &RunResult,
    gauges: Option<&[String]>,
    stream: bool,
) -> Result<f64, String> {
    let period = regular_period(r, "a second-harmonic reference")?;
    let depth = r.case.flume.depth;
    // a₂ of the wave of height `h`: crest to trough, or (stream function) the fundamental's
    // 2E₁ — the same at Stokes' second order.
    let a2 = |h: f64, fundamental: bool| -> Result<f64, String> {
        if !stream {
            return Ok(crate::theory::stokes::second_harmonic(h, period, depth));
        }
        let fam = WaveFamily::closed_flume(depth, period);
        let wave = if fundamental {
            fam.member_with_fundamental(h)
        } else {
            fam.wave(h)
        };
        Ok(wave.map_err(|e| e.to_string())?.eta_harmonic(2))
    };
    match gauges {
        None => a2(r.case.wavemaker.height().expect("regular waves"), false),
        Some(g) => mean_over(&Gauges::Mean(g.to_vec()), |g| {
            a2(2.0 * ctx.harmonic(r, g, 1)?, true)
        }),
    }
}

/// Dalrymple et al.'s (1984) energy balance for steady nonlinear waves: the β that
/// `H₀/H = 1 + βx` fitted at the gauges' positions `xs` (the first at the leading edge) gives
/// for the heights of [`WaveFamily::decay_heights`] (Fenton's 1988 stream-function wave, zero
/// net mass flux as in a closed flume) from the measured `h0`, heights measured as `measure`.
pub fn dalrymple_stream_beta(
    canopy: &Canopy,
    h0: f64,
    measure: HeightMeasure,
    period: f64,
    depth: f64,
    xs: &[f64],
) -> Result<f64, String> {
    let fam = WaveFamily::closed_flume(depth, period);
    let x0 = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let xi: Vec<f64> = xs.iter().map(|x| x - x0).collect();
    let hs = fam
        .decay_heights(h0, measure, canopy, &xi)
        .map_err(|e| e.to_string())?;
    decay_beta(&xi, &hs)
}

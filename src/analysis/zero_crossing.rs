//! Zero-crossing (wave-by-wave) statistics, with the definitions of
//! `docs/wave-theory.md` §10 (IAHR/PIANC 1986 list of sea-state parameters; Goda 2000,
//! *Random Seas and Design of Maritime Structures*, §2.2):
//!
//! * the record's mean is removed first;
//! * an up-crossing lies between samples `i, i+1` iff `x_i < 0 ≤ x_{i+1}` (down-crossing:
//!   `x_i > 0 ≥ x_{i+1}`), at time `t_i + dt · x_i/(x_i − x_{i+1})` (linear interpolation);
//! * a wave is the samples between two successive crossings (`i+1 … j` for crossings after samples
//!   `i` and `j`); its height is `max − min` of those samples (no interpolation) and its period the
//!   difference of the crossing times; the partial waves before the first and after the last
//!   crossing are dropped;
//! * `H1/3` is the mean of the `⌊N/3⌋` highest waves and `T1/3` the mean of their periods, `H1/10`
//!   likewise with `⌊N/10⌋`; `Hrms = √(mean H²)`; `Hmax`; `Tz` = mean period. Statistics that need
//!   more waves than there are are NaN (`null` in JSON).

use super::{check_finite, check_sampling, AnalysisError};

/// Which zero crossings delimit the waves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Crossing {
    /// Zero up-crossings (`x_i < 0 ≤ x_{i+1}`).
    Up,
    /// Zero down-crossings (`x_i > 0 ≥ x_{i+1}`).
    Down,
}

/// One individual wave.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Wave {
    /// Time of the crossing that starts the wave [s from the first sample].
    pub t_start: f64,
    /// Height `max − min` \[m\].
    pub height: f64,
    /// Period \[s\].
    pub period: f64,
}

/// Wave-by-wave statistics of one record. Field names are JSON keys of `meadow analyse --json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ZeroCrossingStats {
    /// Number of complete waves.
    pub n_waves: usize,
    /// Mean height of the highest third \[m\].
    pub h13: f64,
    /// Mean height of the highest tenth \[m\].
    pub h110: f64,
    /// Root-mean-square height \[m\].
    pub hrms: f64,
    /// Largest height \[m\].
    pub hmax: f64,
    /// Mean zero-crossing period \[s\].
    pub tz: f64,
    /// Mean period of the highest third \[s\].
    pub t13: f64,
}

/// The individual waves of `x` sampled every `dt` seconds (module doc for the definitions).
///
/// Errors: `dt` not finite and positive; a non-finite sample.
pub fn waves(x: &[f64], dt: f64, crossing: Crossing) -> Result<Vec<Wave>, AnalysisError> {
    check_sampling("dt", dt)?;
    check_finite("record", x)?;
    if x.is_empty() {
        return Ok(Vec::new());
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let is_crossing = |a: f64, b: f64| match crossing {
        Crossing::Up => a < 0.0 && b >= 0.0,
        Crossing::Down => a > 0.0 && b <= 0.0,
    };
    let mut out = Vec::new();
    // (sample index after the crossing, crossing time)
    let mut last: Option<(usize, f64)> = None;
    for i in 0..x.len() - 1 {
        let (a, b) = (x[i] - mean, x[i + 1] - mean);
        if !is_crossing(a, b) {
            continue;
        }
        let tc = (i as f64 + a / (a - b)) * dt;
        if let Some((start, t0)) = last {
            let seg = &x[start..=i];
            let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
            for &v in seg {
                hi = hi.max(v);
                lo = lo.min(v);
            }
            out.push(Wave {
                t_start: t0,
                height: hi - lo,
                period: tc - t0,
            });
        }
        last = Some((i + 1, tc));
    }
    Ok(out)
}

impl ZeroCrossingStats {
    /// Statistics of a list of waves (in record order).
    pub fn from_waves(waves: &[Wave]) -> Self {
        let n = waves.len();
        let mut order: Vec<usize> = (0..n).collect();
        // Highest first; ties keep record order (stable sort), so the result is deterministic.
        order.sort_by(|&a, &b| waves[b].height.total_cmp(&waves[a].height));
        let mean_of = |m: usize, f: &dyn Fn(&Wave) -> f64| -> f64 {
            if m == 0 {
                f64::NAN
            } else {
                order[..m].iter().map(|&j| f(&waves[j])).sum::<f64>() / m as f64
            }
        };
        let nf = n as f64;
        Self {
            n_waves: n,
            h13: mean_of(n / 3, &|w| w.height),
            h110: mean_of(n / 10, &|w| w.height),
            hrms: if n == 0 {
                f64::NAN
            } else {
                (waves.iter().map(|w| w.height * w.height).sum::<f64>() / nf).sqrt()
            },
            hmax: if n == 0 {
                f64::NAN
            } else {
                waves[order[0]].height
            },
            tz: if n == 0 {
                f64::NAN
            } else {
                waves.iter().map(|w| w.period).sum::<f64>() / nf
            },
            t13: mean_of(n / 3, &|w| w.period),
        }
    }
}

/// Zero-crossing statistics of `x` sampled every `dt` seconds.
pub fn stats(x: &[f64], dt: f64, crossing: Crossing) -> Result<ZeroCrossingStats, AnalysisError> {
    Ok(ZeroCrossingStats::from_waves(&waves(x, dt, crossing)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record of dyadic samples (exact sums, exact zero mean) whose waves are known by hand:
    /// up-crossings after samples 0, 4, 10 (at 1, 5, 11 dt), down-crossings after 2 and 7.
    #[test]
    fn hand_made_record() {
        let x = [
            -1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.5, 0.5, 0.0, -0.5, -0.5, 0.0, 1.0,
        ];
        assert_eq!(x.iter().sum::<f64>(), 0.0);
        let dt = 0.5;
        let up = waves(&x, dt, Crossing::Up).unwrap();
        assert_eq!(up.len(), 2);
        assert_eq!((up[0].height, up[1].height), (2.0, 1.0));
        assert!((up[0].period - 4.0 * dt).abs() < 1e-15);
        assert!((up[1].period - 6.0 * dt).abs() < 1e-15);
        assert!((up[0].t_start - dt).abs() < 1e-15);
        let down = waves(&x, dt, Crossing::Down).unwrap();
        assert_eq!(down.len(), 1);
        assert_eq!(down[0].height, 1.5);
        assert!((down[0].period - 5.0 * dt).abs() < 1e-15);
        let st = ZeroCrossingStats::from_waves(&up);
        assert_eq!(st.n_waves, 2);
        assert!(st.h13.is_nan() && st.h110.is_nan());
        assert_eq!(st.hmax, 2.0);
        assert!((st.hrms - (2.5f64).sqrt()).abs() < 1e-15);
        assert!((st.tz - 5.0 * dt).abs() < 1e-15);
    }

    #[test]
    fn errors_name_the_value() {
        let e = waves(&[0.0, f64::NAN], 0.1, Crossing::Up).unwrap_err();
        assert!(
            e.to_string().contains("NaN") && e.to_string().contains("sample 1"),
            "{e}"
        );
        let e = waves(&[0.0, 1.0], -0.1, Crossing::Up).unwrap_err();
        assert!(
            e.to_string().contains("dt") && e.to_string().contains("-0.1"),
            "{e}"
        );
    }
}

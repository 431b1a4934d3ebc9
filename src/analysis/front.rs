//! Surge-front records of a dam break, `Z*(T*)` with `Z* = X/a` and `T* = t √(2g/a)` (`X` the
//! front's distance from the back wall, `a` the initial column width; Martin & Moyce 1952, Phil.
//! Trans. R. Soc. A 244, 312–324).
//!
//! A record is a pair of slices `t` (strictly increasing) and `z` of equal length, read as the
//! piecewise-linear curve through its points. Nothing here fits a record to another one:
//!
//! * [`interpolate`] — `Z*` at a given `T*`;
//! * [`first_crossing`] — the first `T*` at which `Z*` reaches a level;
//! * [`front_speed`] — `dZ*/dT*` by least squares on the curve over the part of the record
//!   between the first crossings of `z_lo` and `z_hi`, sampled at [`SPEED_SAMPLES`] equally spaced
//!   `T*`. A sparse record (a few experimental points) is thus weighted by the `T*` extent of each
//!   segment rather than by how many points happen to fall in the range; on a densely sampled
//!   record the result is the least-squares slope of its own samples. A linear `Z*(T*)` gives its
//!   slope exactly;
//! * [`leads`] — `Z*_record(T*) / Z*_ref − 1` at each point of a reference within a `T*` window,
//!   the record interpolated at the reference's own times (the reference is never interpolated);
//!   [`worst_lead`] picks the largest in magnitude.

use super::AnalysisError;

/// Number of equally spaced `T*` at which [`front_speed`] samples the record.
pub const SPEED_SAMPLES: usize = 201;

/// A record's `Z*` against a reference point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Lead {
    /// The reference point's `T*`.
    pub t_star: f64,
    /// The reference point's `Z*`.
    pub z_ref: f64,
    /// The record's `Z*` at `t_star`.
    pub z: f64,
    /// `z / z_ref − 1` (positive: the record is ahead).
    pub lead: f64,
}

/// Check a record: equal lengths, at least two points, all finite, `t` strictly increasing.
fn check(what: &str, t: &[f64], z: &[f64]) -> Result<(), AnalysisError> {
    if z.len() != t.len() {
        return Err(AnalysisError::LengthMismatch {
            what: format!("{what} Z*"),
            got: z.len(),
            expected: t.len(),
        });
    }
    if t.len() < 2 {
        return Err(AnalysisError::TooShort {
            len: t.len(),
            needed: format!("{what} needs at least 2 points"),
        });
    }
    super::check_finite(&format!("{what} T*"), t)?;
    super::check_finite(&format!("{what} Z*"), z)?;
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(AnalysisError::BadSampling {
            name: "T* step (T* must increase strictly)",
            value: t[i + 1] - t[i],
        });
    }
    Ok(())
}

/// Linear interpolation between points `i` and `i + 1` at `at`.
fn lerp(t: &[f64], z: &[f64], i: usize, at: f64) -> f64 {
    let s = (at - t[i]) / (t[i + 1] - t[i]);
    z[i] + s * (z[i + 1] - z[i])
}

/// `Z*` of the record `(t, z)` at `T* = at` (linear between its points).
pub fn interpolate(t: &[f64], z: &[f64], at: f64) -> Result<f64, AnalysisError> {
    check("record", t, z)?;
    let (lo, hi) = (t[0], t[t.len() - 1]);
    if !(at >= lo && at <= hi) {
        return Err(AnalysisError::NotCovered {
            what: "T*".into(),
            value: at,
            lo,
            hi,
        });
    }
    // The segment [t[i], t[i+1]] holding `at` (the last one for at = hi).
    let i = t.partition_point(|&v| v <= at).clamp(1, t.len() - 1) - 1;
    Ok(lerp(t, z, i, at))
}

/// The first `T*` at which the record reaches `Z* = level`: linear between the last point below
/// the level and the first at or above it. An error if the record starts at or above the level
/// (where it crossed is unknown) or never reaches it.
pub fn first_crossing(t: &[f64], z: &[f64], level: f64) -> Result<f64, AnalysisError> {
    check("record", t, z)?;
    let zmax = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    match z.iter().position(|&v| v >= level) {
        Some(i) if i > 0 => {
            let s = (level - z[i - 1]) / (z[i] - z[i - 1]);
            Ok(t[i - 1] + s * (t[i] - t[i - 1]))
        }
        _ => Err(AnalysisError::NotCovered {
            what: "Z* level (the record must start below it and reach it)".into(),
            value: level,
            lo: z[0],
            hi: zmax,
        }),
    }
}

/// The front speed `dZ*/dT*` of the record over `z_lo ≤ Z* ≤ z_hi`: the least-squares slope of
/// the record sampled at [`SPEED_SAMPLES`] equally spaced `T*` between the first crossings of
/// `z_lo` and `z_hi` (module doc).
pub fn front_speed(t: &[f64], z: &[f64], z_lo: f64, z_hi: f64) -> Result<f64, AnalysisError> {
    if z_hi.is_nan() || z_lo.is_nan() || z_hi <= z_lo {
        return Err(AnalysisError::NotCovered {
            what: "Z* range upper end (must exceed the lower end)".into(),
            value: z_hi,
            lo: z_lo,
            hi: f64::INFINITY,
        });
    }
    let t0 = first_crossing(t, z, z_lo)?;
    let t1 = first_crossing(t, z, z_hi)?;
    let n = SPEED_SAMPLES;
    let mut ts = Vec::with_capacity(n);
    let mut zs = Vec::with_capacity(n);
    for k in 0..n {
        let tk = t0 + (t1 - t0) * k as f64 / (n - 1) as f64;
        ts.push(tk);
        zs.push(interpolate(t, z, tk.clamp(t[0], t[t.len() - 1]))?);
    }
    let tm = ts.iter().sum::<f64>() / n as f64;
    let zm = zs.iter().sum::<f64>() / n as f64;
    let sxy: f64 = ts.iter().zip(&zs).map(|(a, b)| (a - tm) * (b - zm)).sum();
    let sxx: f64 = ts.iter().map(|a| (a - tm) * (a - tm)).sum();
    Ok(sxy / sxx)
}

/// The lead of the record `(t, z)` over each reference point with `t_lo < T* ≤ t_hi`: the
/// record interpolated at the point's `T*` (module doc). Reference points outside the record's
/// `T*` span are an error; an empty window gives an empty list.
pub fn leads(
    t: &[f64],
    z: &[f64],
    ref_t: &[f64],
    ref_z: &[f64],
    t_lo: f64,
    t_hi: f64,
) -> Result<Vec<Lead>, AnalysisError> {
    check("record", t, z)?;
    if ref_z.len() != ref_t.len() {
        return Err(AnalysisError::LengthMismatch {
            what: "reference Z*".into(),
            got: ref_z.len(),
            expected: ref_t.len(),
        });
    }
    let mut out = Vec::new();
    for (&tr, &zr) in ref_t.iter().zip(ref_z) {
        if tr > t_lo && tr <= t_hi {
            let zi = interpolate(t, z, tr)?;
            out.push(Lead {
                t_star: tr,
                z_ref: zr,
                z: zi,
                lead: zi / zr - 1.0,
            });
        }
    }
    Ok(out)
}

/// The lead of largest magnitude among [`leads`]; `None` if the window holds no reference point.
pub fn worst_lead(
    t: &[f64],
    z: &[f64],
    ref_t: &[f64],
    ref_z: &[f64],
    t_lo: f64,
    t_hi: f64,
) -> Result<Option<Lead>, AnalysisError> {
    let all = leads(t, z, ref_t, ref_z, t_lo, t_hi)?;
    Ok(all
        .into_iter()
        .fold(None, |best: Option<Lead>, l| match best {
            Some(b) if b.lead.abs() >= l.lead.abs() => Some(b),
            _ => Some(l),
        }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(t0: f64, t1: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| t0 + (t1 - t0) * k as f64 / (n - 1) as f64)
            .collect()
    }

    /// A linear front Z* = 1 + c T* gives its slope c exactly, on regular and irregular
    /// samplings, and its crossings at (level − 1)/c.
    #[test]
    fn linear_front_gives_its_slope() {
        let c = 1.23;
        for t in [
            grid(0.0, 3.0, 31),
            vec![0.0, 0.37, 0.9, 1.41, 1.6, 2.05, 2.2, 2.9, 3.3],
        ] {
            let z: Vec<f64> = t.iter().map(|v| 1.0 + c * v).collect();
            let s = front_speed(&t, &z, 1.44, 3.0).unwrap();
            assert!((s - c).abs() < 1e-12, "{s}");
            let tc = first_crossing(&t, &z, 2.0).unwrap();
            assert!((tc - 1.0 / c).abs() < 1e-12, "{tc}");
            let zi = interpolate(&t, &z, 1.7).unwrap();
            assert!((zi - (1.0 + c * 1.7)).abs() < 1e-12);
        }
    }

    /// A quadratic front Z* = 1 + k T*², finely sampled: the least-squares slope over a
    /// symmetric T* interval [t0, t1] is the derivative at its middle, k (t0 + t1).
    #[test]
    fn quadratic_front_gives_midpoint_derivative() {
        let k = 0.3;
        let t = grid(0.0, 4.0, 4001);
        let z: Vec<f64> = t.iter().map(|v| 1.0 + k * v * v).collect();
        let t0 = ((1.44_f64 - 1.0) / k).sqrt();
        let t1 = ((3.0_f64 - 1.0) / k).sqrt();
        let s = front_speed(&t, &z, 1.44, 3.0).unwrap();
        assert!((s - k * (t0 + t1)).abs() < 1e-5, "{s} vs {}", k * (t0 + t1));
    }

    /// A record 10 % ahead of the reference at every reference time leads by exactly +10 %
    /// there (the reference points inside the window only), and the worst lead is found.
    #[test]
    fn leads_at_reference_points() {
        let rt = [0.0, 0.8, 1.2, 2.0, 2.6];
        let rz = [1.0, 1.2, 1.5, 2.3, 3.0];
        let t: Vec<f64> = rt.to_vec();
        let mut z: Vec<f64> = rz.iter().map(|v| 1.1 * v).collect();
        let l = leads(&t, &z, &rt, &rz, 0.0, 2.5).unwrap();
        assert_eq!(l.len(), 3);
        for x in &l {
            assert!((x.lead - 0.1).abs() < 1e-12, "{x:?}");
        }
        z[2] = 1.5 * 0.85;
        let w = worst_lead(&t, &z, &rt, &rz, 0.0, 2.5).unwrap().unwrap();
        assert!((w.t_star - 1.2).abs() < 1e-15 && (w.lead + 0.15).abs() < 1e-12);
        assert!(worst_lead(&t, &z, &rt, &rz, 2.7, 3.0).unwrap().is_none());
    }

    /// Values outside the record and malformed records are named errors.
    #[test]
    fn bad_input_is_named() {
        let t = [0.0, 1.0, 2.0];
        let z = [1.0, 1.5, 2.0];
        let e = interpolate(&t, &z, 2.5).unwrap_err();
        assert!(e.to_string().contains("2.5"), "{e}");
        let e = first_crossing(&t, &z, 3.0).unwrap_err();
        assert!(matches!(e, AnalysisError::NotCovered { .. }), "{e}");
        let e = first_crossing(&t, &z, 0.5).unwrap_err();
        assert!(matches!(e, AnalysisError::NotCovered { .. }), "{e}");
        let e = interpolate(&[0.0, 1.0, 1.0], &z, 0.5).unwrap_err();
        assert!(e.to_string().contains("increase"), "{e}");
        let e = interpolate(&t, &z[..2], 0.5).unwrap_err();
        assert!(matches!(e, AnalysisError::LengthMismatch { .. }), "{e}");
        assert!(front_speed(&t, &z, 1.8, 1.2).is_err());
    }
}

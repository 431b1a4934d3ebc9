//! Least-squares fits of wave-height decay through a vegetation canopy.
//!
//! * The hyperbolic law of Dalrymple, Kirby & Hwang (1984, J. Waterway Port Coastal Ocean Eng.
//!   110(1) 67–79, regular waves, `H = H0/(1 + α̃ x)`) and Mendez & Losada (2004, Coastal Eng. 51,
//!   `Hrms = Hrms0/(1 + β̃ x)`), written `H0/H(x) = 1 + β x` (`docs/vegetation-theory.md`
//!   §2–§3; the papers' equation numbers were not available here to check).
//! * The exponential law `H = H0 e^(−k x)` of Kobayashi, Raichle & Asano (1993, J. Waterway Port
//!   Coastal Ocean Eng. 119(1) 30–48; `docs/vegetation-theory.md` §4), fitted as `ln(H0/H) = k x`.
//!
//! Both fits take `H0` as the height at the smallest `x` (the canopy's leading edge; the table's x
//! are measured from there, `ξ = x − x_min`) and are linear least squares through the origin on
//! the linearised form (`y = H0/H − 1 = β ξ`, resp. `y = ln(H0/H) = k ξ`), as the Dalrymple form is
//! usually fitted in laboratory studies (the task's "H0/H = 1 + βx by least squares"):
//!
//! ```text
//! β = Σ ξ y / Σ ξ²,   se(β) = √(Σ (y − β ξ)² / (m − 1) / Σ ξ²),   r² = 1 − Σ(y − βξ)² / Σ(y − ȳ)²
//! ```
//!
//! where the sums run over the `m = n − 1` points other than the reference point (whose residual is
//! zero by construction and would overstate the degrees of freedom), and `ȳ` is their mean. `se`
//! needs `m ≥ 2` (NaN otherwise); r² is NaN when all y are equal.

use super::AnalysisError;

/// The result of a decay fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DecayFit {
    /// Reference height `H0` (at the smallest x) \[m\].
    pub h0: f64,
    /// Position of the reference height \[m\].
    pub x0: f64,
    /// Damping coefficient of `H0/H = 1 + β (x − x0)` [1/m].
    pub beta: f64,
    /// Standard error of `beta` [1/m].
    pub beta_stderr: f64,
    /// Coefficient of determination of the hyperbolic fit (on `H0/H`).
    pub r2: f64,
    /// Exponential decay rate of `H = H0 e^(−k (x − x0))` [1/m].
    pub k_exp: f64,
    /// Standard error of `k_exp` [1/m].
    pub k_exp_stderr: f64,
    /// Coefficient of determination of the exponential fit (on `ln(H0/H)`).
    pub r2_exp: f64,
    /// Number of points.
    pub n: usize,
}

/// Through-origin least squares of `y` on `xi`: (slope, stderr, r²).
fn through_origin(xi: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let sxx: f64 = xi.iter().map(|v| v * v).sum();
    let sxy: f64 = xi.iter().zip(y).map(|(a, b)| a * b).sum();
    let slope = sxy / sxx;
    let ss_res: f64 = xi.iter().zip(y).map(|(a, b)| (b - slope * a).powi(2)).sum();
    let m = xi.len();
    let se = if m >= 2 {
        (ss_res / (m - 1) as f64 / sxx).sqrt()
    } else {
        f64::NAN
    };
    let ybar = y.iter().sum::<f64>() / m as f64;
    let ss_tot: f64 = y.iter().map(|b| (b - ybar).powi(2)).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        f64::NAN
    };
    (slope, se, r2)
}

/// Fit `H0/H = 1 + β x` (and `H = H0 e^(−k x)`) to heights `h` \[m\] at positions `x` \[m\]
/// (module doc). Needs at least 2 points, finite positions, a unique smallest x and finite heights
/// > 0.
pub fn fit_hyperbolic(x: &[f64], h: &[f64]) -> Result<DecayFit, AnalysisError> {
    if x.len() != h.len() {
        return Err(AnalysisError::LengthMismatch {
            what: "heights".into(),
            got: h.len(),
            expected: x.len(),
        });
    }
    let n = x.len();
    if n < 2 {
        return Err(AnalysisError::TooFewPoints { n, needed: 2 });
    }
    super::check_finite("x", x)?;
    if let Some(index) = h.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(AnalysisError::BadHeight {
            index,
            value: h[index],
        });
    }
    let mut i0 = 0;
    for i in 1..n {
        if x[i] < x[i0] {
            i0 = i;
        }
    }
    let (x0, h0) = (x[i0], h[i0]);
    let others: Vec<usize> = (0..n).filter(|&i| i != i0).collect();
    if others.iter().any(|&i| x[i] == x0) {
        return Err(AnalysisError::TooFewPoints { n, needed: 2 });
    }
    let xi: Vec<f64> = others.iter().map(|&i| x[i] - x0).collect();
    let y_h: Vec<f64> = others.iter().map(|&i| h0 / h[i] - 1.0).collect();
    let y_e: Vec<f64> = others.iter().map(|&i| (h0 / h[i]).ln()).collect();
    let (beta, beta_stderr, r2) = through_origin(&xi, &y_h);
    let (k_exp, k_exp_stderr, r2_exp) = through_origin(&xi, &y_e);
    Ok(DecayFit {
        h0,
        x0,
        beta,
        beta_stderr,
        r2,
        k_exp,
        k_exp_stderr,
        r2_exp,
        n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact hyperbolic data: β recovered, zero residual, r² = 1.
    #[test]
    fn exact_hyperbola() {
        let beta = 0.125;
        let x = [0.0, 1.0, 2.0, 4.0, 8.0];
        let h: Vec<f64> = x.iter().map(|v| 0.2 / (1.0 + beta * v)).collect();
        let fit = fit_hyperbolic(&x, &h).unwrap();
        assert!((fit.beta - beta).abs() < 1e-15, "{}", fit.beta);
        assert!(fit.beta_stderr < 1e-14);
        assert!((fit.r2 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn bad_heights_named() {
        let e = fit_hyperbolic(&[0.0, 1.0], &[0.1, -0.2]).unwrap_err();
        assert!(
            e.to_string().contains("-0.2") && e.to_string().contains("height 1"),
            "{e}"
        );
        let e = fit_hyperbolic(&[0.0], &[0.1]).unwrap_err();
        assert!(matches!(e, AnalysisError::TooFewPoints { n: 1, .. }));
    }
}

//! Wave-height decay over a field of rigid vegetation: the closed forms of Dalrymple, Kirby &
//! Hwang (1984) for regular waves and of Mendez & Losada (2004) for random (Rayleigh) waves, in
//! the general multi-layer form of Suzuki et al. (2012) (`docs/vegetation-theory.md`
//! §1–§3).
//!
//! Notation: `h` depth, `k` linear wavenumber, σ angular frequency, layer `j` occupies
//! `z_min ≤ s ≤ z_max` above the bed with drag coefficient `Cd_j` and frontal area per unit
//! volume `a_j = N_j b_j`.
//!
//! **Derivation followed.** Linear (Airy) horizontal velocity at height `s` above the bed,
//! `u = (Hσ/2) cosh(ks)/sinh(kh) · cos θ`; Morison drag per unit volume `½ρ Cd a u|u|`
//! (`docs/vegetation-theory.md` §1); the phase average `⟨|cos θ|³⟩ = 4/(3π)` and
//! `∫ cosh³(ks) ds = (sinh³ks + 3 sinh ks)/(3k)` give the time-averaged dissipation per unit bed
//! area
//!
//! ```text
//! ε_v = (2/(3π)) ρ (Hσ/(2 sinh kh))³ Σ_j Cd_j a_j [F(k z_max,j) − F(k z_min,j)] / (3k),
//! F(y) = sinh³ y + 3 sinh y.
//! ```
//!
//! The energy balance `d(E c_g)/dx = −ε_v`, `E = ρgH²/8`, on a flat bed integrates to
//! `H(x) = H0/(1 + α̃ x)` with
//!
//! ```text
//! α̃ = (4/(9π)) H0 k Σ_j Cd_j a_j ΔF_j / ((sinh 2kh + 2kh) sinh kh)      (Dalrymple et al. 1984)
//! ```
//!
//! which for one bottom-mounted layer (`z_min = 0`, `z_max = l`) is Dalrymple et al.'s formula, and
//! for `z_min = d3`, `z_max = d3 + d2` equals the suspended-canopy form (`docs/vegetation-theory.md` §2; by
//! `sinh 3y = 3 sinh y + 4 sinh³ y`). For Rayleigh-distributed heights `⟨H³⟩ = (3√π/4) Hrms³`, so
//! Mendez & Losada's (2004) `β̃ = (3√π/4) α̃|_{H0 = Hrms0}`
//! `= (1/(3√π)) Hrms0 k Σ Cd a ΔF / ((sinh 2kh + 2kh) sinh kh)` (§3 there; SWAN `SVEG`).
//!
//! **Emergent canopies.** Layer limits above the still-water depth are clipped to `h`, as SWAN
//! truncates its layer sum at the water depth and XBeach clips the canopy to the local depth; a canopy with `l ≥ h` therefore gives `F(kh)/sinh kh = sinh² kh + 3` (`docs/vegetation-theory.md` §2).
//!
//! **Range.** `F(kh)·sinh kh` stays finite in `f64` for `kh` up to about 230, far beyond any flume
//! (vegetation damping is negligible long before).

use crate::theory::dispersion::wavenumber;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// A calculator input outside its allowed range. Displays as `` `--depth` = -1: must be > 0 ``.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{name}` = {value}: {allowed}")]
pub struct InputError {
    /// The input's name, as the user knows it (a CLI option or a field).
    pub name: String,
    /// The offending value.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl InputError {
    /// The same error, naming the command-line option `--name` (for the CLI).
    pub fn as_option(&self) -> anyhow::Error {
        anyhow::anyhow!("option --{} = {}: {}", self.name, self.value, self.allowed)
    }

    /// A new error for `name` holding `value`, with the allowed range `allowed`.
    pub fn new(name: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// `value` must be finite and strictly positive.
pub fn check_positive(name: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(InputError::new(name, value, "must be a finite number > 0"))
    }
}

/// `value` must be finite and `≥ 0`.
pub fn check_non_negative(name: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(InputError::new(name, value, "must be a finite number >= 0"))
    }
}

/// One vertical layer of a canopy (Suzuki et al. 2012 schematisation): heights above the bed,
/// its bulk drag coefficient and frontal area per unit volume `a = N b`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CanopyLayer {
    /// Lower end above the bed \[m\] (0 for a bottom-mounted canopy, `d3` for a suspended one).
    pub z_min: f64,
    /// Upper end above the bed \[m\] (clipped to the depth where it matters).
    pub z_max: f64,
    /// Bulk drag coefficient [-].
    pub cd: f64,
    /// Frontal area per unit volume `a = N b` [1/m].
    pub a: f64,
}

impl CanopyLayer {
    /// A canopy standing on the bed with height `l`.
    pub fn bottom_mounted(l: f64, cd: f64, a: f64) -> Self {
        Self {
            z_min: 0.0,
            z_max: l,
            cd,
            a,
        }
    }

    /// A suspended canopy of length `d2` whose lower end sits `d3` above the bed (kelp; `docs/vegetation-theory.md` §2).
    pub fn suspended(d3: f64, d2: f64, cd: f64, a: f64) -> Self {
        Self {
            z_min: d3,
            z_max: d3 + d2,
            cd,
            a,
        }
    }
}

/// `F(y) = sinh³ y + 3 sinh y = 3k ∫₀^{y/k} cosh³(ks) ds` — the vertical integral of the cubed
/// linear velocity profile (Dalrymple et al. 1984; SWAN `SVEG` terms A + B; `docs/vegetation-theory.md` §3).
pub fn depth_factor(y: f64) -> f64 {
    let s = y.sinh();
    s * s * s + 3.0 * s
}

/// `Σ_j Cd_j a_j [F(k min(z_max,j, h)) − F(k min(z_min,j, h))]` [1/m] — the layer sum of Suzuki et
/// al. (2012) as SWAN's `SVEG2` (`docs/vegetation-theory.md` §2), with each layer clipped to the depth `h`.
pub fn layer_sum(k: f64, h: f64, layers: &[CanopyLayer]) -> f64 {
    layers
        .iter()
        .map(|l| {
            let top = l.z_max.min(h);
            let bot = l.z_min.min(h);
            l.cd * l.a * (depth_factor(k * top) - depth_factor(k * bot))
        })
        .sum()
}

/// The common factor `k Σ Cd a ΔF / ((sinh 2kh + 2kh) sinh kh)` [1/m²] of α̃ and β̃.
fn shape(k: f64, h: f64, layers: &[CanopyLayer]) -> f64 {
    let kh = k * h;
    k * layer_sum(k, h, layers) / (((2.0 * kh).sinh() + 2.0 * kh) * kh.sinh())
}

/// Dalrymple et al. (1984) damping coefficient α̃ [1/m] for regular waves of height `h0` at the
/// leading edge, wavenumber `k`, depth `h` (`docs/vegetation-theory.md` §2; multi-layer form as in the module doc):
/// `α̃ = (4/(9π)) H0 k Σ Cd a ΔF / ((sinh 2kh + 2kh) sinh kh)`.
pub fn dalrymple_alpha(k: f64, h: f64, h0: f64, layers: &[CanopyLayer]) -> f64 {
    4.0 / (9.0 * PI) * h0 * shape(k, h, layers)
}

/// Mendez & Losada (2004) damping coefficient β̃ [1/m] for Rayleigh-distributed waves of
/// `hrms0` at the leading edge (`docs/vegetation-theory.md` §3):
/// `β̃ = (1/(3√π)) Hrms0 k Σ Cd a ΔF / ((sinh 2kh + 2kh) sinh kh)`.
pub fn mendez_losada_beta(k: f64, h: f64, hrms0: f64, layers: &[CanopyLayer]) -> f64 {
    1.0 / (3.0 * PI.sqrt()) * hrms0 * shape(k, h, layers)
}

/// Height at distance `x` into the field: `H(x) = H0/(1 + c x)` with `c` = α̃ or β̃
/// (Dalrymple et al. 1984; Mendez & Losada 2004).
pub fn height_at_x(h0: f64, coefficient: f64, x: f64) -> f64 {
    h0 / (1.0 + coefficient * x)
}

/// Time-averaged dissipation per unit bed area [W/m²] of a regular wave of height `height`,
/// closed form (module doc): `ε_v = (2/(3π)) ρ (Hσ/(2 sinh kh))³ Σ Cd a ΔF/(3k)`, σ from linear
/// dispersion.
pub fn dissipation_regular(rho: f64, k: f64, h: f64, height: f64, layers: &[CanopyLayer]) -> f64 {
    let sigma = (crate::G * k * (k * h).tanh()).sqrt();
    let u0 = height * sigma / (2.0 * (k * h).sinh());
    2.0 / (3.0 * PI) * rho * u0 * u0 * u0 * layer_sum(k, h, layers) / (3.0 * k)
}

/// Mendez & Losada (2004) dissipation per unit bed area [W/m²] for Rayleigh waves (`docs/vegetation-theory.md` §3):
/// `ε_v = (1/(2√π)) ρ (gk/(2σ))³ Σ Cd a ΔF/(3k cosh³ kh) Hrms³`.
pub fn dissipation_rayleigh(rho: f64, k: f64, h: f64, hrms: f64, layers: &[CanopyLayer]) -> f64 {
    let sigma = (crate::G * k * (k * h).tanh()).sqrt();
    let c = crate::G * k / (2.0 * sigma);
    let ch = (k * h).cosh();
    1.0 / (2.0 * PI.sqrt()) * rho * c * c * c * layer_sum(k, h, layers) / (3.0 * k * ch * ch * ch)
        * hrms
        * hrms
        * hrms
}

/// Which closed form: regular waves (H) or random waves (Hrms).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DecayModel {
    /// Dalrymple, Kirby & Hwang (1984): regular waves, coefficient α̃, height H.
    Dalrymple1984,
    /// Mendez & Losada (2004): Rayleigh waves, coefficient β̃, height Hrms.
    MendezLosada2004,
}

impl DecayModel {
    /// Every model.
    pub const ALL: [DecayModel; 2] = [DecayModel::Dalrymple1984, DecayModel::MendezLosada2004];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            DecayModel::Dalrymple1984 => "dalrymple1984",
            DecayModel::MendezLosada2004 => "mendez-losada2004",
        }
    }

    /// The JSON key of the damping coefficient: `alpha` or `beta`.
    pub fn coefficient_name(self) -> &'static str {
        match self {
            DecayModel::Dalrymple1984 => "alpha",
            DecayModel::MendezLosada2004 => "beta",
        }
    }
}

impl fmt::Display for DecayModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for DecayModel {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase();
        DecayModel::ALL
            .into_iter()
            .find(|m| m.name() == t)
            .ok_or_else(|| {
                InputError::new(
                    "model",
                    s,
                    "must be one of dalrymple1984, mendez-losada2004",
                )
            })
    }
}

/// Inputs of [`decay`]: one bottom-mounted canopy (the `meadow theory vegetation` calculator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecayInput {
    /// Water depth h \[m\].
    pub depth: f64,
    /// Wave period T \[s\] (for random waves: the representative period, e.g. Tp).
    pub period: f64,
    /// H0 (Dalrymple) or Hrms0 (Mendez & Losada) at the leading edge \[m\].
    pub height: f64,
    /// Bulk drag coefficient Cd [-].
    pub cd: f64,
    /// Frontal area per unit volume a = N b [1/m].
    pub a: f64,
    /// Canopy height l above the bed \[m\] (`l ≥ h`: emergent, clipped to h).
    pub canopy: f64,
    /// Distance into the field at which to report the height \[m\].
    pub x: f64,
}

/// Result of [`decay`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DecayResult {
    /// The model used.
    pub model: DecayModel,
    /// Wavenumber [1/m].
    pub k: f64,
    /// kh.
    pub kh: f64,
    /// α̃ (Dalrymple) or β̃ (Mendez & Losada) [1/m].
    pub coefficient: f64,
    /// H(x) or Hrms(x) \[m\].
    pub height_at_x: f64,
    /// Whether the canopy reaches the surface (l ≥ h) and was clipped to h.
    pub emergent: bool,
}

/// Validate the inputs and evaluate the chosen closed form for a bottom-mounted canopy.
pub fn decay(model: DecayModel, input: &DecayInput) -> Result<DecayResult, InputError> {
    let h = check_positive("depth", input.depth)?;
    let t = check_positive("period", input.period)?;
    let h0 = check_positive("height", input.height)?;
    let cd = check_positive("cd", input.cd)?;
    let a = check_positive("a", input.a)?;
    let l = check_positive("canopy", input.canopy)?;
    let x = check_non_negative("x", input.x)?;
    let k = wavenumber(2.0 * PI / t, h);
    if k * h > 200.0 {
        return Err(InputError::new(
            "period",
            t,
            format!(
                "gives kh = {:.1} > 200 in depth {h} m (deep water: no vegetation damping)",
                k * h
            ),
        ));
    }
    let layers = [CanopyLayer::bottom_mounted(l, cd, a)];
    let coefficient = match model {
        DecayModel::Dalrymple1984 => dalrymple_alpha(k, h, h0, &layers),
        DecayModel::MendezLosada2004 => mendez_losada_beta(k, h, h0, &layers),
    };
    Ok(DecayResult {
        model,
        k,
        kh: k * h,
        coefficient,
        height_at_x: height_at_x(h0, coefficient, x),
        emergent: l >= h,
    })
}

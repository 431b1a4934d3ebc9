//! Published bulk drag-coefficient relations for vegetation under waves, each with its own
//! definition of the Reynolds or Keulegan–Carpenter number and its validity range
//! as their authors and the models that code them (XBeach `bulkdragcoeff`, CSHORE-VEG) define
//! them (`docs/vegetation-theory.md` §5).
//!
//! All velocities are linear (Airy) orbital-velocity amplitudes built from the height and period
//! given in [`WaveVegConditions`], σ = 2π/T, k from linear dispersion, s height above the bed:
//!
//! * `u_top  = (H σ/2) cosh(k min(h, l_v))/sinh(kh)` — at the canopy top (CSHORE-VEG `VEGCDVAL`
//!   `UWTOP`; XBeach `bulkdragcoeff` `um` with α = l_v/h clipped to 1; identical),
//! * `u_base = (H σ/2)/sinh(kh)` — at the bed (CSHORE-VEG `UWBASE`),
//! * `u_can  = (H σ/2) sinh(k l_c)/(k l_c sinh kh)`, `l_c = min(h, l_v)` — averaged over the
//!   canopy (CSHORE-VEG `VEGESHVAL` `UWDEPTHAVG`).
//!
//! **Which height.** Every relation here was coded by its re-users with the root-mean-square
//! height Hrms of random waves (CSHORE-VEG passes `HRMS`, XBeach its `H`, which is Hrms): pass
//! Hrms for random waves and the wave height H for regular waves. **Which period**: the relation's
//! representative period (CSHORE-VEG and XBeach use their representative period, the peak
//! period Tp for spectra; the Anderson & Smith data set of meadow uses the mean period Tz).
//!
//! Ranges outside which a relation was not fitted give a warning in [`CdResult::warnings`], never
//! an error. Where meadow's sources state no range, the result carries a warning saying so.
//!
//! | relation | Cd | number | range (source) |
//! |---|---|---|---|
//! | Mendez & Losada (2004) eq. 40 | `exp(−0.0138 Q)/Q^0.3` | `Q = KC/α^0.76`, `KC = u_top T/b`, `α = min(l_v/h, 1)` | `Q ≥ 7` (XBeach, VERIFIED); `Q ≤ 172` (UNVERIFIED) |
//! | Ozeren et al. (2014) | `0.036 + 50/KC^0.926` | `KC = u_top T/b` (XBeach) | `KC ≥ 10` (XBeach) |
//! | Luhar & Nepf (2016) | `max(10 KC^(−1/3), 1.95)` | `KC = U_m T/b`, `U_m = u_can` | none (the max() covers all KC) |
//! | Anderson & Smith (2014) | `0.11 + (2067.7/Q)^0.64` | `Q = Re_top/(l_v/h)^1.5`, `Re_top = b u_top/ν` | data range of the 14 shipped cases |
//! | Jadhav et al. (2013) | `0.36 + 2600/Re` | `Re = b u_base/ν` | not stated in meadow's sources |
//! | Garzon et al. (2019) | `0.411 + (514/Q)^0.5` | `Q = Re_top/(l_v/h)^5` | not stated |
//! | Möller et al. (2014) | `0.159 + (227.3/Re)^1.615` | `Re = b u_base/ν` | not stated |
//! | CSHORE-VEG flexible "universal" | `0.57 + (1546/Re)^1.11` | `Re = b u_base/ν` | not stated |
//!
//! The CSHORE ratio `l_v/h` in the Anderson & Smith and Garzon `Q` is *not* clipped at 1 (as coded
//! in `VEGCDVAL`), whereas the canopy-top velocity uses `min(h, l_v)`; meadow follows the code.
//! The Anderson & Smith range is DERIVED: `Q` of the 14 dense-canopy cases of
//! `data/anderson_smith_2014/cases.csv` (Hrms, Tz) spans 627 – 2614, and
//! `Re_top` 542 – 2261; the relation was fitted to a larger set (63 cases) whose range is MISSING,
//! so the warning is conservative.
//!
//! [`luhar_nepf_effective_height`] is the effective-height scaling
//! `l_e/l_v = min(1, 0.94 (Ca L)^(−1/4))`, `Ca = ρ b U² l_v³/(EI)`, `L = l_v/A`, `A = U/σ`,
//! `U = u_can` (Luhar & Nepf scaling as coded in CSHORE-VEG `VEGESHVAL`, which cites Lei & Nepf
//! 2019 for it).

use crate::theory::dispersion::wavenumber;
use crate::theory::vegetation::{check_positive, InputError};
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// Kinematic viscosity of water used by the relations' sources [m²/s] (CSHORE-VEG `NU`).
pub const NU_DEFAULT: f64 = 1e-6;

/// Lower bound of Q for Mendez & Losada (2004) eq. 40 (XBeach `bulkdragcoeff` clips below it).
pub const ML2004_Q_MIN: f64 = 7.0;
/// Upper bound of Q for Mendez & Losada (2004) eq. 40 (not verified in a source).
pub const ML2004_Q_MAX: f64 = 172.0;
/// Lower bound of KC for Ozeren et al. (2014) (XBeach `bulkdragcoeff` clips below it).
pub const OZEREN2014_KC_MIN: f64 = 10.0;
/// Range of Q in the 14 shipped Anderson & Smith (2014) cases (DERIVED, module doc).
pub const ANDERSON_SMITH_Q_RANGE: (f64, f64) = (626.0, 2615.0);

/// A published Cd relation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CdRelation {
    /// Mendez & Losada (2004) eq. 40, Laminaria hyperborea mimics.
    MendezLosada2004,
    /// Ozeren et al. (2014), rigid dowels.
    Ozeren2014,
    /// Luhar & Nepf (2016), flat plates.
    LuharNepf2016,
    /// Anderson & Smith (2014), Spartina mimics (CSHORE-VEG rigid default).
    AndersonSmith2014,
    /// Jadhav et al. (2013), field salt marsh.
    Jadhav2013,
    /// Garzon et al. (2019), field salt marsh.
    Garzon2019,
    /// Möller et al. (2014), large flume with real salt marsh.
    Moller2014,
    /// CSHORE-VEG's flexible-vegetation default ("universal").
    CshoreUniversal,
}

impl CdRelation {
    /// Every relation, in the order of the module table.
    pub const ALL: [CdRelation; 8] = [
        CdRelation::MendezLosada2004,
        CdRelation::Ozeren2014,
        CdRelation::LuharNepf2016,
        CdRelation::AndersonSmith2014,
        CdRelation::Jadhav2013,
        CdRelation::Garzon2019,
        CdRelation::Moller2014,
        CdRelation::CshoreUniversal,
    ];

    /// The name used on the command line and in case files.
    pub fn name(self) -> &'static str {
        match self {
            CdRelation::MendezLosada2004 => "mendez-losada2004",
            CdRelation::Ozeren2014 => "ozeren2014",
            CdRelation::LuharNepf2016 => "luhar-nepf2016",
            CdRelation::AndersonSmith2014 => "anderson-smith2014",
            CdRelation::Jadhav2013 => "jadhav2013",
            CdRelation::Garzon2019 => "garzon2019",
            CdRelation::Moller2014 => "moller2014",
            CdRelation::CshoreUniversal => "cshore-universal",
        }
    }

    /// All names, comma-separated (for error messages and `--help`).
    pub fn names() -> String {
        CdRelation::ALL.map(|r| r.name()).join(", ")
    }

    /// Evaluate the relation (no input checks: use [`CdRelation::try_evaluate`] for user input).
    pub fn evaluate(&self, c: &WaveVegConditions) -> CdResult {
        let v = Velocities::new(c);
        let mut warnings = Vec::new();
        let (cd, re, kc, q, velocity) = match self {
            CdRelation::MendezLosada2004 => {
                let kc = v.u_top * c.period / c.b;
                let alpha = (c.lv / c.depth).min(1.0);
                let q = kc / alpha.powf(0.76);
                if q < ML2004_Q_MIN {
                    warnings.push(format!(
                        "mendez-losada2004: Q = {q:.4} < {ML2004_Q_MIN} (XBeach clips Q to 7; outside the fitted range)"
                    ));
                }
                if q > ML2004_Q_MAX {
                    warnings.push(format!(
                        "mendez-losada2004: Q = {q:.4} > {ML2004_Q_MAX} (upper end of the fitted range, UNVERIFIED)"
                    ));
                }
                (
                    (-0.0138 * q).exp() / q.powf(0.3),
                    None,
                    Some(kc),
                    Some(q),
                    v.u_top,
                )
            }
            CdRelation::Ozeren2014 => {
                let kc = v.u_top * c.period / c.b;
                if kc < OZEREN2014_KC_MIN {
                    warnings.push(format!(
                        "ozeren2014: KC = {kc:.4} < {OZEREN2014_KC_MIN} (XBeach clips KC to 10; outside the fitted range)"
                    ));
                }
                (0.036 + 50.0 / kc.powf(0.926), None, Some(kc), None, v.u_top)
            }
            CdRelation::LuharNepf2016 => {
                let kc = v.u_can * c.period / c.b;
                (
                    (10.0 * kc.powf(-1.0 / 3.0)).max(1.95),
                    None,
                    Some(kc),
                    None,
                    v.u_can,
                )
            }
            CdRelation::AndersonSmith2014 => {
                let re = c.b * v.u_top / c.nu;
                let q = re / (c.lv / c.depth).powf(1.5);
                let (lo, hi) = ANDERSON_SMITH_Q_RANGE;
                if !(lo..=hi).contains(&q) {
                    warnings.push(format!(
                        "anderson-smith2014: Q = {q:.1} outside [{lo}, {hi}], the range of the Anderson & Smith cases meadow holds"
                    ));
                }
                (
                    0.11 + (2067.7 / q).powf(0.64),
                    Some(re),
                    None,
                    Some(q),
                    v.u_top,
                )
            }
            CdRelation::Garzon2019 => {
                let re = c.b * v.u_top / c.nu;
                let q = re / (c.lv / c.depth).powi(5);
                warnings.push(no_range(*self));
                (0.411 + (514.0 / q).sqrt(), Some(re), None, Some(q), v.u_top)
            }
            CdRelation::Jadhav2013 => {
                let re = c.b * v.u_base / c.nu;
                warnings.push(no_range(*self));
                (0.36 + 2600.0 / re, Some(re), None, None, v.u_base)
            }
            CdRelation::Moller2014 => {
                let re = c.b * v.u_base / c.nu;
                warnings.push(no_range(*self));
                (
                    0.159 + (227.3 / re).powf(1.615),
                    Some(re),
                    None,
                    None,
                    v.u_base,
                )
            }
            CdRelation::CshoreUniversal => {
                let re = c.b * v.u_base / c.nu;
                warnings.push(no_range(*self));
                (
                    0.57 + (1546.0 / re).powf(1.11),
                    Some(re),
                    None,
                    None,
                    v.u_base,
                )
            }
        };
        CdResult {
            relation: *self,
            cd,
            re,
            kc,
            q,
            velocity,
            k: v.k,
            warnings,
        }
    }

    /// Check the conditions, then [`CdRelation::evaluate`].
    pub fn try_evaluate(&self, c: &WaveVegConditions) -> Result<CdResult, InputError> {
        c.validate()?;
        Ok(self.evaluate(c))
    }
}

fn no_range(r: CdRelation) -> String {
    format!(
        "{}: its validity range is not stated in meadow's sources (data/cd_relations/relations.csv); check that the conditions resemble the source data",
        r.name()
    )
}

impl fmt::Display for CdRelation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CdRelation {
    type Err = InputError;
    /// Parse a name of [`CdRelation::names`] (case-insensitive; `_` accepted for `-`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().to_ascii_lowercase().replace('_', "-");
        CdRelation::ALL
            .into_iter()
            .find(|r| r.name() == t)
            .ok_or_else(|| {
                InputError::new(
                    "relation",
                    s,
                    format!("must be one of {}", CdRelation::names()),
                )
            })
    }
}

/// Incident wave and vegetation conditions from which a relation is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WaveVegConditions {
    /// Water depth h \[m\].
    pub depth: f64,
    /// Representative wave period T \[s\] (module doc: Tp for spectra, or as the source defines).
    pub period: f64,
    /// Wave height \[m\]: Hrms for random waves, H for regular waves (module doc).
    pub height: f64,
    /// Stem (blade) frontal width b \[m\].
    pub b: f64,
    /// Canopy height l_v above the bed \[m\] (may exceed h: emergent).
    pub lv: f64,
    /// Stem density N [stems/m²] (no relation here needs it; kept for reporting).
    pub density: Option<f64>,
    /// Kinematic viscosity ν [m²/s] (default [`NU_DEFAULT`]).
    pub nu: f64,
}

impl WaveVegConditions {
    /// Conditions with ν = 1e-6 m²/s and no density.
    pub fn new(depth: f64, period: f64, height: f64, b: f64, lv: f64) -> Self {
        Self {
            depth,
            period,
            height,
            b,
            lv,
            density: None,
            nu: NU_DEFAULT,
        }
    }

    /// Every quantity must be finite and > 0.
    pub fn validate(&self) -> Result<(), InputError> {
        check_positive("depth", self.depth)?;
        check_positive("period", self.period)?;
        check_positive("height", self.height)?;
        check_positive("b", self.b)?;
        check_positive("lv", self.lv)?;
        check_positive("nu", self.nu)?;
        if let Some(n) = self.density {
            check_positive("n", n)?;
        }
        Ok(())
    }
}

/// Linear orbital-velocity amplitudes of the module doc.
#[derive(Debug, Clone, Copy)]
struct Velocities {
    k: f64,
    u_top: f64,
    u_base: f64,
    u_can: f64,
}

impl Velocities {
    fn new(c: &WaveVegConditions) -> Self {
        let sigma = 2.0 * PI / c.period;
        let k = wavenumber(sigma, c.depth);
        let skh = (k * c.depth).sinh();
        let amp = c.height * sigma / 2.0;
        let lc = c.depth.min(c.lv);
        Self {
            k,
            u_top: amp * (k * lc).cosh() / skh,
            u_base: amp / skh,
            u_can: amp * (k * lc).sinh() / (k * lc * skh),
        }
    }
}

/// The drag coefficient and the numbers it came from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CdResult {
    /// The relation evaluated.
    pub relation: CdRelation,
    /// Bulk drag coefficient [-].
    pub cd: f64,
    /// Reynolds number as the relation defines it (if it uses one).
    pub re: Option<f64>,
    /// Keulegan–Carpenter number as the relation defines it (if it uses one).
    pub kc: Option<f64>,
    /// The relation's modified number Q (if it uses one).
    pub q: Option<f64>,
    /// The orbital velocity amplitude the relation uses [m/s].
    pub velocity: f64,
    /// Wavenumber used [1/m].
    pub k: f64,
    /// Range warnings (printed to stderr by the CLI).
    pub warnings: Vec<String>,
}

/// Result of [`luhar_nepf_effective_height`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EffectiveHeight {
    /// Effective height l_e \[m\].
    pub le: f64,
    /// l_e/l_v.
    pub ratio: f64,
    /// Cauchy number Ca = ρ b U² l_v³/(EI).
    pub ca: f64,
    /// L = l_v/A.
    pub l_over_a: f64,
    /// Canopy-averaged orbital velocity amplitude U [m/s].
    pub u: f64,
}

/// Luhar & Nepf effective stem height `l_e = l_v min(1, 0.94 (Ca L)^(−1/4))` (module doc; CSHORE-VEG
/// `VEGESHVAL`), with flexural rigidity `ei` [N m²] and water density `rho` [kg/m³].
pub fn luhar_nepf_effective_height(
    c: &WaveVegConditions,
    ei: f64,
    rho: f64,
) -> Result<EffectiveHeight, InputError> {
    c.validate()?;
    check_positive("ei", ei)?;
    check_positive("rho", rho)?;
    let v = Velocities::new(c);
    let sigma = 2.0 * PI / c.period;
    let excursion = v.u_can / sigma;
    let ca = rho * c.b * v.u_can * v.u_can * c.lv.powi(3) / ei;
    let l_over_a = c.lv / excursion;
    let ratio = (0.94 * (ca * l_over_a).powf(-0.25)).min(1.0);
    Ok(EffectiveHeight {
        le: ratio * c.lv,
        ratio,
        ca,
        l_over_a,
        u: v.u_can,
    })
}

//! `[[vegetation]]` patches: a canopy of unresolved stems between `x_start` and `x_end`, felt by
//! the flow through the bulk drag term of [`crate::sph::vegetation`] (`docs/vegetation-theory.md`
//! §1, §6).
//!
//! ```toml
//! [[vegetation]]
//! x_start = 10.0          # m from the paddle's mean position
//! x_end   = 15.0
//! height  = 0.15          # canopy height above the local bed [m]; >= depth: emergent
//! n       = 500.0         # stems per m² of bed
//! b       = 0.01          # frontal width of one stem [m]
//! cd      = 1.95          # a number in (0, 10], or a relation name: cd = "anderson-smith2014"
//! # effective_height = 0.1          # or "luhar-nepf" (needs e and i, or ei)
//! # cm = 1.0                        # inertia (added-mass) coefficient, Suzuki et al. 2019
//! # porosity = 0.95                 # canopy porosity, Suzuki et al. 2019 (1 = no correction)
//! # drag_on_vertical = false
//! # [[vegetation.layers]]           # instead of n, b, cd: Suzuki et al. (2012) layers
//! # z_min = 0.0; z_max = 0.05; n = 500.0; b = 0.01; cd = 1.2
//! ```
//!
//! The validated [`Patch`] holds its layers (one layer `[0, height]` without `[[layers]]`), each
//! with `a = N b`, the Cd actually used and — when Cd comes from a relation of
//! [`crate::theory::cd`] — that relation's Re/KC/Q evaluated at the leading edge from the incident
//! waves ([`IncidentWaves`]) and the still-water depth there, `flume.depth − bed(x_start)` (on a
//! flat bed the flume's depth; on a beach the local one).
//!
//! Relation inputs: `height` of the relation = `IncidentWaves::height_rms` shoaled from the
//! paddle's depth to the leading edge's ([`shoaled`]: linear shoaling at the representative
//! period; unchanged on a flat bed), period = `IncidentWaves::period`, `b` of the layer, `l_v` = the
//! patch's (rest) canopy height. Whether the canopy is emergent is judged against the same local
//! depth.

use super::{check_positive, check_range, flume::Flume, CaseError};
use crate::theory::cd::{luhar_nepf_effective_height, CdRelation, WaveVegConditions};
use serde::Deserialize;
use std::f64::consts::PI;

/// Water density used for the Luhar–Nepf Cauchy number [kg/m³].
pub const RHO_WATER: f64 = 1000.0;
/// Largest accepted drag coefficient.
pub const CD_MAX: f64 = 10.0;
/// Largest accepted inertia coefficient.
pub const CM_MAX: f64 = 10.0;

/// The incident waves a relation is evaluated from (built by the caller from the wavemaker).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IncidentWaves {
    /// The height the relations take: Hrms for irregular waves (Hm0/√2), H for regular waves \[m\].
    pub height_rms: f64,
    /// Representative period: T for regular waves, Tp for spectra \[s\].
    pub period: f64,
}

/// The incident waves after linear shoaling from depth `from` to depth `to` without loss: the
/// energy flux `E c_g` is conserved, so `H_to = H_from √(c_g(from)/c_g(to))` (the shoaling
/// coefficient K_s of linear theory, e.g. Dean & Dalrymple 1991, ch. 4), at the representative
/// period; the period is
/// unchanged. Returns `inc` itself when the depths are equal (a flat bed: bitwise unchanged).
pub fn shoaled(inc: IncidentWaves, from: f64, to: f64) -> IncidentWaves {
    if from == to {
        return inc;
    }
    let cg = |h: f64| crate::theory::Dispersion::from_period(inc.period, h).group_velocity;
    IncidentWaves {
        height_rms: inc.height_rms * (cg(from) / cg(to)).sqrt(),
        period: inc.period,
    }
}

/// `cd = 1.2` or `cd = "anderson-smith2014"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum CdFile {
    /// A fixed bulk drag coefficient.
    Value(f64),
    /// A relation name of [`CdRelation::names`].
    Relation(String),
}

/// `effective_height = 0.1` or `effective_height = "luhar-nepf"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum EffectiveHeightFile {
    /// A given effective height \[m\].
    Value(f64),
    /// `"luhar-nepf"`: the Luhar & Nepf scaling ([`luhar_nepf_effective_height`]).
    Relation(String),
}

/// One `[[vegetation.layers]]` entry as written (Suzuki et al. 2012).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerFile {
    /// Lower end above the local bed \[m\].
    pub z_min: f64,
    /// Upper end above the local bed \[m\].
    pub z_max: f64,
    /// Stems per m².
    pub n: f64,
    /// Frontal width \[m\].
    pub b: f64,
    /// Drag coefficient or relation.
    pub cd: CdFile,
}

/// One `[[vegetation]]` patch as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatchFile {
    /// Start of the patch [m from the paddle's mean position].
    pub x_start: f64,
    /// End of the patch \[m\].
    pub x_end: f64,
    /// Canopy (rest) height above the local bed \[m\]; optional with `layers` (then ≥ their tops).
    #[serde(default)]
    pub height: Option<f64>,
    /// Effective height \[m\] or `"luhar-nepf"` for flexible plants.
    #[serde(default)]
    pub effective_height: Option<EffectiveHeightFile>,
    /// Young's modulus E of the stems \[Pa\] (for `effective_height = "luhar-nepf"`).
    #[serde(default)]
    pub e: Option<f64>,
    /// Second moment of area I of a stem \[m⁴\] (with `e`).
    #[serde(default)]
    pub i: Option<f64>,
    /// Flexural rigidity EI [N m²] (instead of `e` and `i`).
    #[serde(default)]
    pub ei: Option<f64>,
    /// Stems per m² (without `layers`).
    #[serde(default)]
    pub n: Option<f64>,
    /// Frontal width of one stem \[m\] (without `layers`).
    #[serde(default)]
    pub b: Option<f64>,
    /// Drag coefficient or relation name (without `layers`).
    #[serde(default)]
    pub cd: Option<CdFile>,
    /// Vertical layers, each with its own N, b, Cd (Suzuki et al. 2012).
    #[serde(default)]
    pub layers: Vec<LayerFile>,
    /// Inertia (added-mass) coefficient (Suzuki et al. 2019; SWASH `cvm`), default 0.
    #[serde(default)]
    pub cm: Option<f64>,
    /// Canopy porosity in (0, 1] (Suzuki et al. 2019), default 1 = no correction.
    #[serde(default)]
    pub porosity: Option<f64>,
    /// Apply the drag to the vertical velocity too (then |u| is the speed).
    #[serde(default)]
    pub drag_on_vertical: bool,
}

/// A validated layer: heights above the bed, `a = N b`, the Cd used and where it came from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Layer {
    /// Lower end above the bed \[m\].
    pub z_min: f64,
    /// Upper end above the bed \[m\] (the effective height for a flexible single-layer patch).
    pub z_max: f64,
    /// Stems per m².
    pub n: f64,
    /// Frontal width \[m\].
    pub b: f64,
    /// Frontal area per unit volume a = N b [1/m].
    pub a: f64,
    /// Solid volume fraction φ = N π b²/4 (stems taken as cylinders of diameter b).
    pub phi: f64,
    /// The drag coefficient used.
    pub cd: f64,
    /// The relation Cd came from, if any.
    pub relation: Option<CdRelation>,
    /// Re at the leading edge as the relation defines it.
    pub re: Option<f64>,
    /// KC at the leading edge as the relation defines it.
    pub kc: Option<f64>,
    /// Q at the leading edge as the relation defines it.
    pub q: Option<f64>,
}

/// A validated patch.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Patch {
    /// Start \[m\].
    pub x_start: f64,
    /// End \[m\].
    pub x_end: f64,
    /// Rest canopy height above the bed \[m\] (top of the highest layer with `layers`).
    pub height: f64,
    /// Height over which the drag acts \[m\]: the effective height if one was given or computed,
    /// else `height`.
    pub drag_height: f64,
    /// The layers (one layer `[0, drag_height]` for a patch without `[[layers]]`).
    pub layers: Vec<Layer>,
    /// Inertia coefficient (0 = none).
    pub cm: f64,
    /// Porosity (1 = no correction).
    pub porosity: f64,
    /// Drag on the vertical velocity too.
    pub drag_on_vertical: bool,
    /// Whether the canopy reaches the still-water surface (height ≥ depth).
    pub emergent: bool,
    /// Range warnings of the Cd relations (and of the effective-height scaling).
    pub warnings: Vec<String>,
}

impl Patch {
    /// `a = N b` of the first layer (for a single-layer patch, the patch's a) [1/m].
    pub fn a(&self) -> f64 {
        self.layers[0].a
    }

    /// The Cd of the first layer (for a single-layer patch, the patch's Cd).
    pub fn cd(&self) -> f64 {
        self.layers[0].cd
    }
}

struct CdOut {
    cd: f64,
    relation: Option<CdRelation>,
    re: Option<f64>,
    kc: Option<f64>,
    q: Option<f64>,
}

/// Resolve a `cd` entry: a number in (0, CD_MAX], or a relation evaluated at the leading edge.
fn resolve_cd(
    field: &str,
    cd: &CdFile,
    b: f64,
    lv: f64,
    depth: f64,
    incident: Option<IncidentWaves>,
    warnings: &mut Vec<String>,
) -> Result<CdOut, CaseError> {
    match cd {
        CdFile::Value(v) => {
            if !(v.is_finite() && *v > 0.0 && *v <= CD_MAX) {
                return Err(CaseError::new(
                    field,
                    v,
                    format!("must lie in (0, {CD_MAX}]"),
                ));
            }
            Ok(CdOut {
                cd: *v,
                relation: None,
                re: None,
                kc: None,
                q: None,
            })
        }
        CdFile::Relation(name) => {
            let rel: CdRelation = name.parse().map_err(|_| {
                CaseError::new(
                    field,
                    format!("{name:?}"),
                    format!(
                        "must be a number in (0, {CD_MAX}] or one of {}",
                        CdRelation::names()
                    ),
                )
            })?;
            let inc = incident.ok_or_else(|| {
                CaseError::new(
                    field,
                    format!("{name:?}"),
                    "a Cd relation needs the incident wave height and period (wavemaker)",
                )
            })?;
            let c = incident_conditions(field, inc, depth, b, lv)?;
            let r = rel.evaluate(&c);
            warnings.extend(r.warnings.iter().map(|w| format!("{field}: {w}")));
            if !(r.cd.is_finite() && r.cd > 0.0 && r.cd <= CD_MAX) {
                return Err(CaseError::new(
                    field,
                    format!("{name:?} (gives Cd = {})", r.cd),
                    format!("the evaluated Cd must lie in (0, {CD_MAX}]"),
                ));
            }
            Ok(CdOut {
                cd: r.cd,
                relation: Some(rel),
                re: r.re,
                kc: r.kc,
                q: r.q,
            })
        }
    }
}

fn incident_conditions(
    field: &str,
    inc: IncidentWaves,
    depth: f64,
    b: f64,
    lv: f64,
) -> Result<WaveVegConditions, CaseError> {
    check_positive(&format!("{field} (incident height)"), inc.height_rms)?;
    check_positive(&format!("{field} (incident period)"), inc.period)?;
    Ok(WaveVegConditions::new(
        depth,
        inc.period,
        inc.height_rms,
        b,
        lv,
    ))
}

fn check_layer_geometry(field: &str, n: f64, b: f64) -> Result<f64, CaseError> {
    let n = check_positive(&format!("{field}.n"), n)?;
    let b = check_positive(&format!("{field}.b"), b)?;
    let phi = n * PI * b * b / 4.0;
    if phi >= 1.0 {
        return Err(CaseError::new(
            format!("{field}.b"),
            b,
            format!("stems of this width at n = {n} /m² would fill the volume (N π b²/4 = {phi:.3} must be < 1)"),
        ));
    }
    Ok(phi)
}

/// Where a patch stands: its field prefix (`vegetation[i]`), the still-water depth at its leading
/// edge and the incident waves shoaled to it.
struct Site {
    f: String,
    depth: f64,
    incident: Option<IncidentWaves>,
}

impl Layer {
    fn new(z_min: f64, z_max: f64, n: f64, b: f64, phi: f64, c: CdOut) -> Self {
        Layer {
            z_min,
            z_max,
            n,
            b,
            a: n * b,
            phi,
            cd: c.cd,
            relation: c.relation,
            re: c.re,
            kc: c.kc,
            q: c.q,
        }
    }
}

impl PatchFile {
    /// Check the patch against the flume and evaluate relation-based Cd from the incident waves
    /// (`None`: only numeric Cd and numeric effective heights are accepted).
    pub fn validate(
        &self,
        i: usize,
        flume: &Flume,
        incident: Option<IncidentWaves>,
    ) -> Result<Patch, CaseError> {
        let f = format!("vegetation[{i}]");
        let (x_start, x_end, depth) = self.extent(&f, flume)?;
        let cm = match self.cm {
            Some(c) => check_range(&format!("{f}.cm"), c, 0.0, CM_MAX, "")?,
            None => 0.0,
        };
        let porosity = match self.porosity {
            Some(p) if p.is_finite() && p > 0.0 && p <= 1.0 => p,
            Some(p) => {
                return Err(CaseError::new(
                    format!("{f}.porosity"),
                    p,
                    "must lie in (0, 1]",
                ))
            }
            None => 1.0,
        };
        let site = Site {
            f,
            depth,
            incident: incident.map(|inc| shoaled(inc, flume.depth, depth)),
        };
        let mut warnings = Vec::new();
        let (height, drag_height, layers) = if self.layers.is_empty() {
            self.single_layer(&site, &mut warnings)?
        } else {
            self.layered(&site, &mut warnings)?
        };
        Ok(Patch {
            x_start,
            x_end,
            height,
            drag_height,
            layers,
            cm,
            porosity,
            drag_on_vertical: self.drag_on_vertical,
            emergent: height >= depth,
            warnings,
        })
    }

    /// `x_start`, `x_end` inside the flume and in order, and the still-water depth at the
    /// leading edge (a patch must start under water).
    fn extent(&self, f: &str, flume: &Flume) -> Result<(f64, f64, f64), CaseError> {
        let x_start = check_range(
            &format!("{f}.x_start"),
            self.x_start,
            0.0,
            flume.length,
            "m (inside the flume)",
        )?;
        let depth = flume.depth - flume.bed_z(x_start);
        if depth <= 0.0 {
            return Err(CaseError::new(
                format!("{f}.x_start"),
                x_start,
                format!(
                    "the bed there is at z = {:.4} m, not below the still-water level {} m: a patch must start under water",
                    flume.bed_z(x_start),
                    flume.depth
                ),
            ));
        }
        let x_end = check_range(
            &format!("{f}.x_end"),
            self.x_end,
            0.0,
            flume.length,
            "m (inside the flume)",
        )?;
        if x_end <= x_start {
            return Err(CaseError::new(
                format!("{f}.x_end"),
                x_end,
                format!("must be > x_start = {x_start}"),
            ));
        }
        Ok((x_start, x_end, depth))
    }

    /// A patch of one layer from the bed (`height`, `n`, `b`, `cd`, optionally an effective
    /// height): `(height, drag height, [layer])`.
    fn single_layer(
        &self,
        site: &Site,
        warnings: &mut Vec<String>,
    ) -> Result<(f64, f64, Vec<Layer>), CaseError> {
        let (f, depth, incident) = (&site.f, site.depth, site.incident);
        let missing =
            |key: &str, allowed: &str| CaseError::new(format!("{f}.{key}"), "missing", allowed);
        let height = self
            .height
            .ok_or_else(|| missing("height", "a canopy height > 0 [m] is required"))?;
        let height = check_positive(&format!("{f}.height"), height)?;
        let n = self
            .n
            .ok_or_else(|| missing("n", "stems per m² > 0 (or [[vegetation.layers]])"))?;
        let b = self
            .b
            .ok_or_else(|| missing("b", "a stem width > 0 [m] (or [[vegetation.layers]])"))?;
        let cd = self.cd.as_ref().ok_or_else(|| {
            missing(
                "cd",
                "a number or a relation name (or [[vegetation.layers]])",
            )
        })?;
        let phi = check_layer_geometry(f, n, b)?;
        let drag_height = self.effective(f, height, b, depth, incident, warnings)?;
        let c = resolve_cd(&format!("{f}.cd"), cd, b, height, depth, incident, warnings)?;
        let layer = Layer::new(0.0, drag_height, n, b, phi, c);
        Ok((height, drag_height, vec![layer]))
    }

    /// A patch of `[[vegetation.layers]]`: `(height, height, layers)`.
    fn layered(
        &self,
        site: &Site,
        warnings: &mut Vec<String>,
    ) -> Result<(f64, f64, Vec<Layer>), CaseError> {
        let f = &site.f;
        for (key, given) in [
            ("n", self.n.is_some()),
            ("b", self.b.is_some()),
            ("cd", self.cd.is_some()),
        ] {
            if given {
                return Err(CaseError::new(
                    format!("{f}.{key}"),
                    "given",
                    "give n, b, cd either for the patch or per [[vegetation.layers]], not both",
                ));
            }
        }
        if self.effective_height.is_some() {
            return Err(CaseError::new(
                format!("{f}.effective_height"),
                "given",
                "an effective height applies to single-layer patches only (give the layers' heights instead)",
            ));
        }
        let top = self
            .layers
            .iter()
            .map(|l| l.z_max)
            .fold(f64::NEG_INFINITY, f64::max);
        let height = match self.height {
            Some(h) => check_positive(&format!("{f}.height"), h)?,
            None => top,
        };
        let layers = self
            .layers
            .iter()
            .enumerate()
            .map(|(j, l)| layer(&format!("{f}.layers[{j}]"), l, height, site, warnings))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((height, height, layers))
    }

    /// The height over which a single-layer patch's drag acts.
    fn effective(
        &self,
        f: &str,
        height: f64,
        b: f64,
        depth: f64,
        incident: Option<IncidentWaves>,
        warnings: &mut Vec<String>,
    ) -> Result<f64, CaseError> {
        let field = format!("{f}.effective_height");
        match &self.effective_height {
            None => {
                if self.e.is_some() || self.i.is_some() || self.ei.is_some() {
                    return Err(CaseError::new(
                        format!("{f}.ei"),
                        "given",
                        "e, i and ei are only used with effective_height = \"luhar-nepf\"",
                    ));
                }
                Ok(height)
            }
            Some(EffectiveHeightFile::Value(v)) => check_range(
                &field,
                *v,
                f64::MIN_POSITIVE,
                height,
                "m (0 < l_e <= height)",
            ),
            Some(EffectiveHeightFile::Relation(name)) => {
                let t = name.trim().to_ascii_lowercase();
                if t != "luhar-nepf" {
                    return Err(CaseError::new(
                        &field,
                        format!("{name:?}"),
                        "must be a number in (0, height] or \"luhar-nepf\"",
                    ));
                }
                let ei = match (self.ei, self.e, self.i) {
                    (Some(ei), None, None) => check_positive(&format!("{f}.ei"), ei)?,
                    (None, Some(e), Some(i)) => {
                        check_positive(&format!("{f}.e"), e)? * check_positive(&format!("{f}.i"), i)?
                    }
                    _ => {
                        return Err(CaseError::new(
                            format!("{f}.ei"),
                            "missing or over-specified",
                            "effective_height = \"luhar-nepf\" needs either ei [N m²] or both e [Pa] and i [m⁴]",
                        ))
                    }
                };
                let inc = incident.ok_or_else(|| {
                    CaseError::new(&field, "\"luhar-nepf\"", "the Luhar-Nepf effective height needs the incident wave height and period (wavemaker)")
                })?;
                let c = incident_conditions(&field, inc, depth, b, height)?;
                let r = luhar_nepf_effective_height(&c, ei, RHO_WATER)
                    .map_err(|e| CaseError::new(&field, e.value, e.allowed))?;
                if r.ratio < 1.0 {
                    warnings.push(format!(
                        "{field}: Luhar-Nepf l_e/l_v = {:.4} (Ca = {:.4e}, L = {:.4}) gives a drag height of {:.4} m",
                        r.ratio, r.ca, r.l_over_a, r.le
                    ));
                }
                Ok(r.le)
            }
        }
    }
}

/// One `[[vegetation.layers]]` entry (field prefix `lf`) inside a canopy of `height`.
fn layer(
    lf: &str,
    l: &LayerFile,
    height: f64,
    site: &Site,
    warnings: &mut Vec<String>,
) -> Result<Layer, CaseError> {
    let within = "m above the bed (within the canopy height)";
    let z_min = check_range(&format!("{lf}.z_min"), l.z_min, 0.0, height, within)?;
    let z_max = check_range(&format!("{lf}.z_max"), l.z_max, 0.0, height, within)?;
    if z_max <= z_min {
        return Err(CaseError::new(
            format!("{lf}.z_max"),
            z_max,
            format!("must be > z_min = {z_min}"),
        ));
    }
    let phi = check_layer_geometry(lf, l.n, l.b)?;
    let c = resolve_cd(
        &format!("{lf}.cd"),
        &l.cd,
        l.b,
        height,
        site.depth,
        site.incident,
        warnings,
    )?;
    Ok(Layer::new(z_min, z_max, l.n, l.b, phi, c))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flume() -> Flume {
        Flume {
            length: 30.0,
            depth: 0.4,
            wall_height: 2.0 * 0.4,
            bed: vec![(0.0, 0.0)],
            damping: None,
        }
    }

    const BASE: &str = "x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = 0.01\n";

    fn parse(extra: &str) -> PatchFile {
        toml::from_str(&format!("{BASE}{extra}")).unwrap()
    }

    fn err(toml: &str, incident: Option<IncidentWaves>) -> CaseError {
        let f: PatchFile = toml::from_str(toml).unwrap();
        f.validate(3, &flume(), incident).unwrap_err()
    }

    #[test]
    fn numeric_patch_carries_a_and_cd() {
        let p = parse("cd = 1.95\n").validate(0, &flume(), None).unwrap();
        assert_eq!(
            (p.a(), p.cd(), p.height, p.drag_height),
            (5.0, 1.95, 0.15, 0.15)
        );
        assert_eq!(p.layers.len(), 1);
        assert!(!p.emergent && p.warnings.is_empty());
        assert_eq!((p.cm, p.porosity, p.drag_on_vertical), (0.0, 1.0, false));
    }

    /// Cd from a relation: the value and Re/Q are those of theory::cd for the incident waves and
    /// the flume depth (Anderson & Smith 2014 case 13 conditions, b and l_v of the patch).
    #[test]
    fn relation_cd_from_incident_waves() {
        let toml = "x_start = 1.0\nx_end = 8.5\nheight = 0.415\nn = 400.0\nb = 0.0064\ncd = \"anderson-smith2014\"\n";
        let f: PatchFile = toml::from_str(toml).unwrap();
        let fl = Flume {
            length: 30.0,
            depth: 0.5334,
            wall_height: 2.0 * 0.5334,
            bed: vec![(0.0, 0.0)],
            damping: None,
        };
        let inc = IncidentWaves {
            height_rms: 0.076901,
            period: 1.286509,
        };
        let p = f.validate(0, &fl, Some(inc)).unwrap();
        let r = CdRelation::AndersonSmith2014.evaluate(&WaveVegConditions::new(
            0.5334, 1.286509, 0.076901, 0.0064, 0.415,
        ));
        assert_eq!(p.cd(), r.cd);
        assert_eq!(p.layers[0].re, r.re);
        assert_eq!(p.layers[0].q, r.q);
        assert_eq!(p.layers[0].relation, Some(CdRelation::AndersonSmith2014));
        // Without incident waves: a clear error naming the field.
        let e = f.validate(0, &fl, None).unwrap_err();
        assert_eq!(e.field, "vegetation[0].cd");
        assert!(e.allowed.contains("incident"));
    }

    /// Linear shoaling against its closed-form limits: Green's law `K_s = (h₁/h₂)^¼` for long
    /// waves, no change between two deep depths, and the known minimum K_s = 0.913 (near
    /// h/L₀ ≈ 0.15) coming from deep water.
    #[test]
    fn shoaling_follows_greens_law_and_the_deep_water_minimum() {
        let inc = |period| IncidentWaves {
            height_rms: 0.1,
            period,
        };
        let long = shoaled(inc(200.0), 0.8, 0.2);
        assert!(
            (long.height_rms / 0.1 - 4f64.powf(0.25)).abs() < 1e-3,
            "{long:?}"
        );
        assert_eq!(long.period, 200.0);
        let deep = shoaled(inc(1.0), 50.0, 10.0);
        assert!((deep.height_rms / 0.1 - 1.0).abs() < 1e-9, "{deep:?}");
        let min = (1..400)
            .map(|i| shoaled(inc(1.0), 100.0, 0.005 * i as f64).height_rms / 0.1)
            .fold(f64::INFINITY, f64::min);
        assert!((min - 0.913).abs() < 1e-3, "minimum K_s {min}");
        assert_eq!(shoaled(inc(1.3), 0.4, 0.4), inc(1.3));
    }

    /// On a beach the relation sees the leading edge's depth and the waves shoaled to it, and a
    /// canopy taller than that depth is emergent; a patch starting on dry land is an error naming
    /// `x_start`.
    #[test]
    fn relation_on_a_beach_uses_the_local_depth() {
        let fl = Flume {
            length: 30.0,
            depth: 0.77,
            wall_height: 1.0,
            bed: vec![(0.0, 0.0), (5.0, 0.0), (25.0, 0.8)],
            damping: None,
        };
        let inc = IncidentWaves {
            height_rms: 0.099,
            period: 2.5,
        };
        let toml = |x0: f64, h: f64| {
            format!("x_start = {x0}\nx_end = {}\nheight = {h}\nn = 1200.0\nb = 0.025\ncd = \"mendez-losada2004\"\n", x0 + 1.0)
        };
        let f: PatchFile = toml::from_str(&toml(15.0, 0.09)).unwrap();
        let p = f.validate(0, &fl, Some(inc)).unwrap();
        // bed at x = 15 is 0.4 m: local depth 0.37 m
        let local = 0.77 - 0.4;
        let ks = (crate::theory::Dispersion::from_period(2.5, 0.77).group_velocity
            / crate::theory::Dispersion::from_period(2.5, local).group_velocity)
            .sqrt();
        let r = CdRelation::MendezLosada2004.evaluate(&WaveVegConditions::new(
            local,
            2.5,
            0.099 * ks,
            0.025,
            0.09,
        ));
        assert!(
            (p.cd() - r.cd).abs() < 1e-12 * r.cd,
            "{} vs {}",
            p.cd(),
            r.cd
        );
        assert_eq!(p.layers[0].kc, r.kc);
        assert!(!p.emergent);
        let flat = CdRelation::MendezLosada2004
            .evaluate(&WaveVegConditions::new(0.77, 2.5, 0.099, 0.025, 0.09));
        assert!(
            (p.cd() - flat.cd).abs() > 1e-3,
            "local Cd must differ from the paddle's"
        );
        let tall: PatchFile = toml::from_str(&toml(15.0, 0.5)).unwrap();
        assert!(tall.validate(0, &fl, Some(inc)).unwrap().emergent);
        let dry: PatchFile = toml::from_str(&toml(24.5, 0.09)).unwrap();
        let e = dry.validate(0, &fl, Some(inc)).unwrap_err();
        assert_eq!(e.field, "vegetation[0].x_start");
        assert!(e.allowed.contains("under water"), "{}", e.allowed);
    }

    #[test]
    fn luhar_nepf_effective_height() {
        let toml = "x_start = 1.0\nx_end = 8.5\nheight = 0.415\nn = 400.0\nb = 0.0064\ncd = 1.0\neffective_height = \"luhar-nepf\"\ne = 172.4e6\ni = 8.2e-11\n";
        let f: PatchFile = toml::from_str(toml).unwrap();
        let fl = Flume {
            length: 30.0,
            depth: 0.5334,
            wall_height: 2.0 * 0.5334,
            bed: vec![(0.0, 0.0)],
            damping: None,
        };
        let inc = IncidentWaves {
            height_rms: 0.076901,
            period: 1.286509,
        };
        let p = f.validate(0, &fl, Some(inc)).unwrap();
        let c = WaveVegConditions::new(0.5334, 1.286509, 0.076901, 0.0064, 0.415);
        let le = crate::theory::cd::luhar_nepf_effective_height(&c, 172.4e6 * 8.2e-11, RHO_WATER)
            .unwrap();
        assert_eq!(p.drag_height, le.le);
        assert_eq!(p.layers[0].z_max, le.le);
        assert!(p.drag_height < 0.415);
        let given: PatchFile =
            toml::from_str(&format!("{BASE}cd = 1.0\neffective_height = 0.1\n")).unwrap();
        assert_eq!(given.validate(0, &flume(), None).unwrap().drag_height, 0.1);
    }

    /// Every bad value names its field, the value and the allowed range.
    #[test]
    fn bad_inputs_name_the_field() {
        let inc = Some(IncidentWaves {
            height_rms: 0.1,
            period: 2.0,
        });
        let cases: Vec<(String, &str, &str)> = vec![
            ("x_start = -1.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].x_start", "-1"),
            ("x_start = 10.0\nx_end = 31.0\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].x_end", "31"),
            ("x_start = 10.0\nx_end = 9.0\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].x_end", "9"),
            ("x_start = 10.0\nx_end = 15.0\nheight = 0.0\nn = 500.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].height", "0"),
            ("x_start = 10.0\nx_end = 15.0\nn = 500.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].height", "missing"),
            ("x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 0.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].n", "0"),
            ("x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = -0.01\ncd = 1.0\n".into(), "vegetation[3].b", "-0.01"),
            ("x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = 0.06\ncd = 1.0\n".into(), "vegetation[3].b", "0.06"),
            (format!("{BASE}cd = 0.0\n"), "vegetation[3].cd", "0"),
            (format!("{BASE}cd = 11.0\n"), "vegetation[3].cd", "11"),
            (format!("{BASE}cd = \"bogus\"\n"), "vegetation[3].cd", "\"bogus\""),
            (format!("{BASE}cd = 1.0\ncm = -1.0\n"), "vegetation[3].cm", "-1"),
            (format!("{BASE}cd = 1.0\nporosity = 1.5\n"), "vegetation[3].porosity", "1.5"),
            (format!("{BASE}cd = 1.0\nporosity = 0.0\n"), "vegetation[3].porosity", "0"),
            (format!("{BASE}cd = 1.0\neffective_height = 0.2\n"), "vegetation[3].effective_height", "0.2"),
            (format!("{BASE}cd = 1.0\neffective_height = \"flexy\"\n"), "vegetation[3].effective_height", "\"flexy\""),
            (format!("{BASE}cd = 1.0\neffective_height = \"luhar-nepf\"\ne = 1e6\n"), "vegetation[3].ei", "missing or over-specified"),
            (format!("{BASE}cd = 1.0\nei = 1.0\n"), "vegetation[3].ei", "given"),
            (format!("{BASE}cd = 1.0\n[[layers]]\nz_min = 0.0\nz_max = 0.1\nn = 1.0\nb = 0.01\ncd = 1.0\n"), "vegetation[3].n", "given"),
            ("x_start = 10.0\nx_end = 15.0\n[[layers]]\nz_min = 0.1\nz_max = 0.05\nn = 1.0\nb = 0.01\ncd = 1.0\n[[layers]]\nz_min = 0.0\nz_max = 0.2\nn = 1.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].layers[0].z_max", "0.05"),
            ("x_start = 10.0\nx_end = 15.0\nheight = 0.1\n[[layers]]\nz_min = 0.0\nz_max = 0.2\nn = 1.0\nb = 0.01\ncd = 1.0\n".into(), "vegetation[3].layers[0].z_max", "0.2"),
            ("x_start = 10.0\nx_end = 15.0\n[[layers]]\nz_min = 0.0\nz_max = 0.2\nn = 1.0\nb = 0.01\ncd = 20.0\n".into(), "vegetation[3].layers[0].cd", "20"),
        ];
        for (toml, field, value) in cases {
            let e = err(&toml, inc);
            assert_eq!(e.field, field, "{toml}");
            assert_eq!(e.value, value, "{toml}");
            assert!(!e.allowed.is_empty());
            assert!(e
                .to_string()
                .starts_with(&format!("case field `{field}` = {value}")));
        }
        // Unknown keys are rejected by serde.
        assert!(toml::from_str::<PatchFile>(&format!("{BASE}cd = 1.0\nheigth = 0.1\n")).is_err());
    }

    /// `cd = 2` (a TOML integer) is a number too.
    #[test]
    fn integer_cd_is_a_number() {
        let f: PatchFile =
            toml::from_str("x_start = 10\nx_end = 15\nheight = 0.15\nn = 500\nb = 0.01\ncd = 2\n")
                .unwrap();
        assert_eq!(f.validate(0, &flume(), None).unwrap().cd(), 2.0);
    }

    #[test]
    fn layered_patch() {
        let toml = "x_start = 10.0\nx_end = 15.0\n[[layers]]\nz_min = 0.0\nz_max = 0.05\nn = 500.0\nb = 0.01\ncd = 1.0\n[[layers]]\nz_min = 0.05\nz_max = 0.3\nn = 100.0\nb = 0.02\ncd = 0.8\n";
        let f: PatchFile = toml::from_str(toml).unwrap();
        let p = f.validate(0, &flume(), None).unwrap();
        assert_eq!(p.height, 0.3);
        assert_eq!(p.layers.len(), 2);
        assert_eq!(p.layers[1].a, 2.0);
        assert_eq!(p.layers[1].phi, 100.0 * PI * 0.02 * 0.02 / 4.0);
    }
}

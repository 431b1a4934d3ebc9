//! `[[gauges]]`: free-surface elevation gauges at a position x, and velocity probes at (x, z).
use super::{check_range, flume::Flume, CaseError};
use serde::{Deserialize, Serialize};

/// What a gauge measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GaugeKind {
    /// Free-surface elevation above still water at x \[m\], DualSPHysics' SWL method (the
    /// half-mass level of the kernel-summed mass; `crate::sph::gauges`). It reads a flowing
    /// wave a few per cent above the particles' mass column (2.5–4.6 % at h/dp 12), so it is an
    /// option (`kind = "elevation"`), no longer the default.
    Elevation,
    /// Free-surface elevation above still water at x \[m\] from the particles' mass column (their
    /// volume at ρ0 per unit length, 1D-kernel weighted; `crate::sph::gauges`): the particles'
    /// own mass balance, what a wave gauge in a laboratory measures. The default of `kind`.
    Column,
    /// Horizontal and vertical velocity at (x, z) [m/s].
    Velocity,
    /// The power the drag of vegetation patch `patch` takes from the flow [W per m of flume
    /// width], twice: as the solver applies it to the particles, and as the integral of
    /// `ρ C |u|³` over the canopy of the interpolated velocity field (`crate::sph::gauges`).
    #[serde(rename = "drag_power")]
    DragPower,
}

impl GaugeKind {
    /// Whether the gauge reads a free-surface elevation.
    pub fn is_elevation(self) -> bool {
        matches!(self, GaugeKind::Elevation | GaugeKind::Column)
    }
}

/// `kind` when a gauge does not write it: the mass column (issue 14 item 3: the SWL method reads
/// flowing waves a few per cent high, the column is the particles' own volume).
fn default_kind() -> GaugeKind {
    GaugeKind::Column
}

/// A gauge as a run's records keep it (`summary.json`, `made_with.json`): its name and the
/// kind this build resolved, so that a run of another default kind is not reused or resumed as
/// one of this build.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GaugeRecord {
    /// Column name.
    pub name: String,
    /// Resolved kind.
    pub kind: GaugeKind,
}

/// The records of `gauges`.
pub fn records(gauges: &[Gauge]) -> Vec<GaugeRecord> {
    gauges
        .iter()
        .map(|g| GaugeRecord {
            name: g.name.clone(),
            kind: g.kind,
        })
        .collect()
}

/// One `[[gauges]]` entry as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeFile {
    /// Column name in `gauges.csv`.
    pub name: String,
    /// Distance from the paddle's mean position \[m\] (not for `drag_power`).
    #[serde(default)]
    pub x: Option<f64>,
    /// Height above the still-water level for velocity probes \[m\] (negative below SWL).
    #[serde(default)]
    pub z: Option<f64>,
    /// `column` (default; the mass column), `elevation` (DualSPHysics' SWL method), `velocity`
    /// or `drag_power`.
    #[serde(default = "default_kind")]
    pub kind: GaugeKind,
    /// The vegetation patch of a `drag_power` gauge (0-based, in the order of `[[vegetation]]`).
    #[serde(default)]
    pub patch: Option<usize>,
}

/// A validated gauge.
#[derive(Debug, Clone)]
pub struct Gauge {
    /// Column name.
    pub name: String,
    /// Position along the flume \[m\].
    pub x: f64,
    /// Height relative to SWL for velocity probes \[m\].
    pub z: f64,
    /// Kind.
    pub kind: GaugeKind,
    /// The vegetation patch of a `drag_power` gauge.
    pub patch: usize,
}

impl GaugeFile {
    /// Check the gauge lies inside the flume (`patches`: the case's vegetation patches).
    pub fn validate(&self, i: usize, flume: &Flume, patches: usize) -> Result<Gauge, CaseError> {
        if self.kind == GaugeKind::DragPower {
            let patch = self.patch.ok_or_else(|| {
                CaseError::new(
                    format!("gauges[{i}].patch"),
                    "missing",
                    "a drag_power gauge names its patch",
                )
            })?;
            if patch >= patches {
                return Err(CaseError::new(
                    format!("gauges[{i}].patch"),
                    patch,
                    format!("the case has {patches} vegetation patches (0-based index)"),
                ));
            }
            return Ok(Gauge {
                name: self.name.clone(),
                x: 0.0,
                z: 0.0,
                kind: self.kind,
                patch,
            });
        }
        if self.patch.is_some() {
            return Err(CaseError::new(
                format!("gauges[{i}].patch"),
                self.patch.unwrap_or(0),
                "only a drag_power gauge takes a patch",
            ));
        }
        let x = self.x.ok_or_else(|| {
            CaseError::new(
                format!("gauges[{i}].x"),
                "missing",
                "the gauge's position [m]",
            )
        })?;
        let x = check_range(&format!("gauges[{i}].x"), x, 0.0, flume.length, "m")?;
        let z = match self.z {
            Some(z) => check_range(
                &format!("gauges[{i}].z"),
                z,
                -flume.depth,
                0.0,
                "m (below SWL)",
            )?,
            None => 0.0,
        };
        Ok(Gauge {
            name: self.name.clone(),
            x,
            z,
            kind: self.kind,
            patch: 0,
        })
    }
}

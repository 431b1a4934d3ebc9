//! `[[gauges]]`: free-surface elevation gauges at a position x, and velocity probes at (x, z).
use super::{check_range, flume::Flume, CaseError};
use serde::Deserialize;

/// What a gauge measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GaugeKind {
    /// Free-surface elevation above still water at x [m], DualSPHysics' SWL method (the
    /// half-mass level of the kernel-summed mass; `crate::sph::gauges`). It reads a flowing
    /// wave a few per cent above the particles' mass column.
    Elevation,
    /// Free-surface elevation above still water at x [m] from the particles' mass column (their
    /// volume at ρ0 per unit length, 1D-kernel weighted; `crate::sph::gauges`). The default.
    Column,
    /// Horizontal and vertical velocity at (x, z) [m/s].
    Velocity,
}

fn default_kind() -> GaugeKind {
    GaugeKind::Column
}

/// One `[[gauges]]` entry as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeFile {
    /// Column name in `gauges.csv`.
    pub name: String,
    /// Distance from the paddle's mean position [m].
    pub x: f64,
    /// Height above the still-water level for velocity probes [m] (negative below SWL).
    #[serde(default)]
    pub z: Option<f64>,
    /// `column` (default; mass column), `elevation` (DualSPHysics' SWL method) or `velocity`.
    #[serde(default = "default_kind")]
    pub kind: GaugeKind,
}

/// A validated gauge.
#[derive(Debug, Clone)]
pub struct Gauge {
    /// Column name.
    pub name: String,
    /// Position along the flume [m].
    pub x: f64,
    /// Height relative to SWL for velocity probes [m].
    pub z: f64,
    /// Kind.
    pub kind: GaugeKind,
}

impl GaugeFile {
    /// Check the gauge lies inside the flume.
    pub fn validate(&self, i: usize, flume: &Flume) -> Result<Gauge, CaseError> {
        let x = check_range(&format!("gauges[{i}].x"), self.x, 0.0, flume.length, "m")?;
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
        })
    }
}

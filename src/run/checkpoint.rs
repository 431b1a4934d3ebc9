//! What a run's checkpoint holds ([`Checkpoint`], written with [`crate::io::checkpoint`]): every
//! particle array, the integrator's clock, the driver's position ([`DriverState`]: the gauge
//! record's next output time and pending sample, the byte length of `gauges.csv`, the snapshot
//! counters, the next checkpoint, the density extremes) and, with active absorption, the
//! piston's correction and the controller's state. The integrator holds no random state; its
//! pre-step arrays and forces are recomputed from the particles at the next step, so a resumed
//! run continues bit for bit.
//!
//! The byte layout (bincode: the fields in order, nested structs inline) is pinned by a test
//! against the layout of earlier builds' checkpoints, field by field, so those resume too.
use super::gauges::GaugeClock;
use super::outputs::Snapshots;
use crate::sph::integrator::{Clock, PistonCorrection};
use crate::sph::particles::Particles;
use crate::wavemaker::absorption::AbsorberState;
use serde::{Deserialize, Serialize};

/// The checkpoint's file name in a run's output folder.
pub const FILE: &str = "checkpoint.bin";

/// Where the run driver stands.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct DriverState {
    /// The gauge record's next output time and pending sample.
    pub gauges: GaugeClock,
    /// Bytes of `gauges.csv` written (the file is cut back to this on resume).
    pub gauge_bytes: u64,
    /// The snapshots written.
    pub snapshots: Snapshots,
    /// Next checkpoint index.
    pub next_checkpoint: u64,
    /// Lowest fluid density seen at a step end [kg/m³].
    pub rho_min: f64,
    /// Highest fluid density seen at a step end [kg/m³].
    pub rho_max: f64,
}

impl Default for DriverState {
    /// The state at t = 0, before the first row.
    fn default() -> Self {
        Self {
            gauges: GaugeClock::default(),
            gauge_bytes: 0,
            snapshots: Snapshots::default(),
            next_checkpoint: 1,
            rho_min: f64::MAX,
            rho_max: f64::MIN,
        }
    }
}

/// A checkpoint.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Checkpoint {
    /// Particles.
    pub particles: Particles,
    /// Clock.
    pub clock: Clock,
    /// The driver's position.
    pub driver: DriverState,
    /// With `[wavemaker.absorption]`: the piston's correction and the controller's state.
    pub absorber: Option<(PistonCorrection, AbsorberState)>,
}

/// The file, next to the checkpoint, that records what a run was started with ([`MadeWith`]).
pub const MADE_WITH_FILE: &str = "made_with.json";

/// What a run was started with beyond its case text: the numerics this build resolved (defaults
/// filled in), the vegetation it derived (Cd, drag heights, the particles' drag cell) and the
/// kind of each gauge. A
/// checkpoint resumes only under a build that resolves the same, so that a default changed
/// between the interruption and the resume does not make one record of two formulations.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MadeWith {
    /// The resolved numerics.
    pub numerics: crate::case::flume::Numerics,
    /// The vegetation report, per patch.
    pub vegetation: Vec<crate::sph::vegetation::PatchReport>,
    /// The gauges with their resolved kinds (empty in the records of builds before it was kept,
    /// which then match no case with gauges: such a checkpoint runs again from the start).
    #[serde(default)]
    pub gauges: Vec<crate::case::gauges::GaugeRecord>,
}

impl MadeWith {
    /// What this build makes of `case`.
    pub fn of(case: &crate::case::Case) -> Self {
        Self {
            numerics: case.numerics.clone(),
            vegetation: super::setup::vegetation_of(case)
                .map(|v| v.report())
                .unwrap_or_default(),
            gauges: crate::case::gauges::records(&case.gauges),
        }
    }

    /// Whether the record in `dir` is this one: `None` without a record (a checkpoint of a
    /// build before the record was kept), else whether it reads and equals `self`.
    pub fn matches_record(&self, dir: &std::path::Path) -> Option<bool> {
        let text = std::fs::read_to_string(dir.join(MADE_WITH_FILE)).ok()?;
        Some(serde_json::from_str::<MadeWith>(&text).is_ok_and(|m| m == *self))
    }

    /// Write the record into `dir`.
    pub fn write(&self, dir: &std::path::Path) -> std::io::Result<()> {
        let json = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        std::fs::write(dir.join(MADE_WITH_FILE), json)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The checkpoint layout of earlier builds, field by field: the driver's position flat, the
    /// absorber's state as one record (correction stroke, velocity, step start, error mean,
    /// still-water reading), and since 2026-12-24 the absorber's two lag stages after it (so a
    /// checkpoint of an absorbing run of an earlier build does not resume; one without
    /// absorption does).
    /// Correction stroke, velocity, step start, error mean, still-water reading, lag stages.
    type EarlierAbsorber = (f64, f64, f64, f64, Option<f64>, [f64; 2]);

    #[derive(Serialize)]
    struct Earlier {
        particles: Particles,
        clock: Clock,
        next_out: u64,
        pending: Option<(f64, Vec<f64>)>,
        gauge_bytes: u64,
        next_vtu: u64,
        next_png: u64,
        vtu_files: Vec<(f64, String)>,
        next_checkpoint: u64,
        rho_min: f64,
        rho_max: f64,
        absorber: Option<EarlierAbsorber>,
    }

    /// A checkpoint's bytes are those of the earlier layout with the same values, so a
    /// checkpoint written by an earlier build resumes.
    #[test]
    fn layout_is_that_of_earlier_checkpoints() {
        let particles = Particles {
            x: vec![0.5, 1.5],
            rho: vec![1000.0, 1001.0],
            ..Default::default()
        };
        let clock = Clock {
            t: 0.36,
            step: 1234,
            dt: 2.5e-4,
        };
        let now = Checkpoint {
            particles: particles.clone(),
            clock: clock.clone(),
            driver: DriverState {
                gauges: GaugeClock {
                    next_out: 37,
                    pending: Some((0.3599, vec![0.01, -0.02])),
                },
                gauge_bytes: 4321,
                snapshots: Snapshots {
                    next_vtu: 2,
                    next_png: 3,
                    vtu_files: vec![(0.0, "vtu/snap_00000.vtu".into())],
                },
                next_checkpoint: 2,
                rho_min: 998.0,
                rho_max: 1003.0,
            },
            absorber: Some((
                PistonCorrection {
                    offset: 0.004,
                    du: 0.0,
                    t_n: 0.36,
                },
                AbsorberState {
                    e_mean: 1e-4,
                    eta0: Some(-2e-4),
                    lag: [1e-3, 2e-3],
                },
            )),
        };
        let earlier = Earlier {
            particles,
            clock,
            next_out: 37,
            pending: Some((0.3599, vec![0.01, -0.02])),
            gauge_bytes: 4321,
            next_vtu: 2,
            next_png: 3,
            vtu_files: vec![(0.0, "vtu/snap_00000.vtu".into())],
            next_checkpoint: 2,
            rho_min: 998.0,
            rho_max: 1003.0,
            absorber: Some((0.004, 0.0, 0.36, 1e-4, Some(-2e-4), [1e-3, 2e-3])),
        };
        let (a, b) = (
            bincode::serialize(&now).unwrap(),
            bincode::serialize(&earlier).unwrap(),
        );
        assert_eq!(a, b);
        let back: Checkpoint = bincode::deserialize(&b).unwrap();
        assert_eq!(back, now);
    }
}

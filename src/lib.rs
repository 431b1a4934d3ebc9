//! # meadow — a numerical wave flume for wave damping by vegetation
//!
//! meadow is a 2D (x–z) weakly-compressible SPH wave flume in the DualSPHysics tradition, with a
//! piston wavemaker driven by first- and second-order wave generation theory, an implicit bulk
//! drag term for unresolved vegetation canopies, and the wave-analysis toolkit that every result is
//! judged by.
//!
//! The pipeline, and the module that owns each stage:
//!
//! 1. [`case`] — a TOML case file (`CaseFile`, deserialised with `deny_unknown_fields`) is checked
//!    into a validated [`case::Case`] with its derived quantities.
//! 2. [`wavemaker`] — the target spectrum, its discretisation and the piston signal (first order
//!    by Biésel, second order by Madsen 1971 / Schäffer 1996), the target elevation, and the
//!    active-absorption controller (probe elevation in, piston velocity correction out).
//! 3. [`sph`] — the solver: particles (structure of arrays), kernel, cell-linked neighbour list,
//!    one file per physical term, boundaries (dynamic boundary particles, piston, damping zone),
//!    symplectic integrator, gauges on a read-only view of the particles.
//! 4. [`run`] — the run driver: a case end to end (the solver, the wavemaker's absorption
//!    controller, gauge sampling at the output times, `gauges.csv`, snapshots, checkpoints,
//!    `summary.json` with the time of each stage).
//! 5. [`analysis`] — Welch spectra, moments, zero-crossing statistics, incident/reflected
//!    separation and decay fits, working on saved time series only.
//! 6. [`theory`] — closed forms: linear dispersion, Biésel, vegetation damping (Dalrymple et al.
//!    1984, Mendez & Losada 2004) and the published drag-coefficient relations.
//! 7. [`io`] and [`plot`] — CSV/JSON/VTU output, checkpoints and PNG figures (font embedded).
//! 8. [`cli`] — one file per subcommand of the `meadow` binary.
//!
//! Conventions (`docs/wave-theory.md` §1): `x` points away from the paddle,
//! `z` is up with `z = 0` at the still-water level for wave theory and the bed at `z = -h`;
//! spectra are one-sided in Hz; `g = 9.81 m/s²` ([`G`]).

// Reference values are quoted with all the digits their sources give.
#![allow(clippy::excessive_precision)]

pub mod analysis;
pub mod case;
pub mod cli;
pub mod io;
pub mod plot;
pub mod run;
pub mod sph;
pub mod theory;
pub mod validate;
pub mod wavemaker;

/// Gravitational acceleration used throughout meadow [m/s²] (the value of DualSPHysics'
/// examples).
pub const G: f64 = 9.81;

//! meadow's integration tests: one test binary, one module per area. Each test asserts against a
//! reference independent of the code (closed form, published number, another tool's definition,
//! a conservation law). The quick validation tier runs from `validation`.

/// Welch spectra, moments, zero-crossing, reflection separation, decay fits.
mod analysis;
/// `checks.toml` validated on load, table-driven checks, the quick-tier baseline.
mod checks_config;
/// Command-line behaviour: `--help`, JSON keys, error messages for bad input.
mod cli;
/// `meadow validate --plan` / `--task` / `--collect` (runs handed to a cluster) against a local
/// validation of the same case, bit for bit.
mod cluster;
/// The SPH flume: hydrostatics, dam break, regular waves, neighbours, reproducibility.
mod flume;
/// Steady nonlinear waves by the stream-function method (Fenton 1988).
mod stream;
/// Closed forms: dispersion, vegetation damping, Cd relations.
mod theory;
/// The validation harness on synthetic records, every case folder, and the quick tier through
/// the solver against its baseline.
mod validation;
/// Vegetation drag in the flume.
mod vegetation;
/// Spectra, discretisation, first- and second-order paddle signals.
mod wavemaker;

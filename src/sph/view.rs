//! [`View`]: a read-only view of a simulation's state for the gauges ([`super::gauges`]) — the
//! particles, sorted by cell, with the cell list that indexes them, the constants and the
//! vegetation. The gauges read it and nothing else, so they do not depend on the integrator that
//! produced it ([`super::integrator::Simulation::view`]).
use super::integrator::Params;
use super::neighbours::Grid;
use super::particles::Particles;
use super::vegetation::VegetationDrag;

/// The state the gauges read (module doc).
#[derive(Clone, Copy)]
pub struct View<'a> {
    /// The particle arrays, sorted by cell: boundary group `0..nb`, then fluid.
    pub p: &'a Particles,
    /// The scheme's constants (kernel, mass, spacing, EOS).
    pub par: &'a Params,
    /// The grid of cells.
    pub grid: &'a Grid,
    /// The fluid group's cell starts: the fluid particles of cell `c` are
    /// `nb + fluid_starts[c] .. nb + fluid_starts[c + 1]`.
    pub fluid_starts: &'a [u32],
    /// The vegetation drag (None: no vegetation).
    pub vegetation: Option<&'a VegetationDrag>,
}

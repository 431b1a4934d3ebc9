//! The SPH wave flume: a 2D weakly-compressible SPH solver in the DualSPHysics 5.x formulation
//! (Domínguez et al. 2022), with dynamic boundary particles (Crespo et al. 2007), a piston
//! wavemaker as moving boundary particles, and the Altomare et al. (2017) damping zone.
//!
//! | file | owns |
//! |---|---|
//! | [`boundary`] | modified dynamic boundary (mDBC): ghost nodes, extrapolated wall density |
//! | [`kernel`] | Wendland C2 kernel |
//! | [`eos`] | Tait equation of state |
//! | [`terms`] | pressure, viscosity, continuity, density diffusion, damping zone (one file each) |
//! | [`particles`] | SoA particle arrays, the initial flume layout |
//! | [`neighbours`] | cell-linked list (counting sort by cell), naive oracle |
//! | [`integrator`] | [`integrator::Simulation`]: forces, time step, symplectic step, checks |
//! | [`gather`] | the interaction loop: one gather kernel, the pair interactions as types |
//! | [`single`] | the pair terms in `f32`, eight neighbours per AVX2 register (`pair_precision = "f32"`) |
//! | [`gauges`] | elevation gauges (mass column, SWL), velocity probes, drag power, on a [`view::View`] |
//! | [`view`] | the read-only view of the state that the gauges take |
//! | [`vegetation`] | the vegetation drag hook |
//! | [`standing_wave`] | a standing wave in a closed tank: the numerics' dissipation against Lamb's viscous decay |
//! | [`dam_break`] | the dam break (Martin & Moyce 1952; DualSPHysics' example): geometry, front record, references |
//!
//! Entry point: [`integrator::Simulation`] (built from a case by [`crate::run::simulation_for`]);
//! a case end to end, with its gauges, outputs and checkpoints, is the run driver's
//! ([`crate::run::run_case`]).
pub mod boundary;
pub mod dam_break;
pub mod eos;
pub mod gather;
pub mod gauges;
pub mod integrator;
pub mod kernel;
pub mod lanes;
pub mod neighbours;
pub mod particles;
pub mod single;
pub mod standing_wave;
pub mod terms;
pub mod vegetation;
pub mod view;

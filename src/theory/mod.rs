//! Closed-form wave and vegetation theory: linear dispersion and the Biésel piston ratio
//! ([`dispersion`]), steady nonlinear waves by the stream-function method ([`stream`]), vegetation damping ([`vegetation`]) and published drag-coefficient relations
//! ([`cd`]). Second-order wavemaker transfer functions live in [`crate::wavemaker`].

pub mod cd;
pub mod dispersion;
pub mod stokes;
pub mod stream;
pub mod vegetation;

pub use dispersion::{biesel, wavenumber, Dispersion};

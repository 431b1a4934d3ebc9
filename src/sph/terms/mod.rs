//! The physical terms of the scheme, one file each, each a small `#[inline]` pair function with
//! its formula and source. The pair loop in [`crate::sph::integrator`] composes them in one pass
//! (static dispatch only). Notation: particle `a` receives, `b` is the neighbour,
//! `r_ab = r_a − r_b`, `v_ab = v_a − v_b`, `∇_a W_ab = r_ab F(r)` (see [`crate::sph::kernel`]).
pub mod continuity;
pub mod damping;
pub mod diffusion;
pub mod pressure;
pub mod shifting;
pub mod viscosity;

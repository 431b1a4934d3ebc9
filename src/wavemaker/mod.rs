//! The wavemaker: from a target spectrum to the piston motion and the target elevation
//! (`docs/wave-theory.md` §1–§7, sign conventions of §1).
//!
//! | stage | module |
//! |---|---|
//! | JONSWAP, Pierson–Moskowitz, table spectra | [`spectrum`] |
//! | equal-Δf components, seeded phases, Hm0 = Hs exactly | [`discretise`] |
//! | first order (Biésel) | [`first_order`] |
//! | regular second order (Madsen 1971) | [`madsen`] |
//! | irregular second order (Schäffer 1996, progressive modes), bound η₂ | [`second_order`] |
//! | line synthesis by one inverse FFT, Hermite evaluation | [`synth`] |
//! | the signal the flume uses | [`paddle`] ([`Paddle`]) |
//! | the target elevation at gauges | [`target`] ([`Target`]) |
//! | active absorption: probe elevation in, piston velocity correction out | [`absorption`] ([`Absorber`]) |

pub mod absorption;
pub mod discretise;
pub mod first_order;
pub mod madsen;
pub mod paddle;
pub mod second_order;
pub mod spectrum;
pub mod synth;
pub mod target;

pub use absorption::Absorber;
pub use paddle::{Paddle, PaddleError};
pub use target::Target;

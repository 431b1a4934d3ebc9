//! Target surface elevation at a position x: the first-order `η₁(x,t) = Σ a cos(ωt − kx + θ)`
//! (`docs/wave-theory.md` §1) and the bound second-order `η₂` of §7 there (G±; for
//! regular waves G⁺ₙₙ, i.e. Stokes second order), for gauges to be compared with.
//!
//! The target is the steady (un-ramped, periodic with T_r) wave field: compare gauges after the
//! ramp plus the travel time `x/c_g`. η₂ is the *bound* wave only, whatever the paddle order
//! (with a first-order paddle the flume also carries spurious free second-order waves). The same
//! `sub_cutoff` as the paddle applies to the difference terms.

use super::discretise::Components;
use super::first_order;
use super::second_order::{self, PairFilter};
use super::synth::Signal;

/// First- and second-order target elevation at one position.
#[derive(Debug, Clone)]
pub struct Target {
    /// Position along the flume \[m\].
    pub x: f64,
    eta1: Signal,
    eta2: Signal,
}

impl Target {
    /// The target at `x` for components `c` (difference pairs filtered by `filter`).
    pub fn new(c: &Components, x: f64, filter: PairFilter) -> Self {
        Self {
            x,
            eta1: Signal::new(&first_order::elevation_lines(c, x)),
            eta2: Signal::new(&second_order::elevation_lines(c, x, filter)),
        }
    }

    /// First-order elevation η₁(x, t) \[m\].
    pub fn eta1(&self, t: f64) -> f64 {
        self.eta1.value(t)
    }

    /// Bound second-order elevation η₂(x, t) \[m\].
    pub fn eta2(&self, t: f64) -> f64 {
        self.eta2.value(t)
    }

    /// `(η₁, η₂)` at every time of `t`.
    pub fn series(&self, t: &[f64]) -> (Vec<f64>, Vec<f64>) {
        (
            t.iter().map(|&t| self.eta1(t)).collect(),
            t.iter().map(|&t| self.eta2(t)).collect(),
        )
    }
}

//! A linear standing wave in a closed tank, and how fast the solver takes its energy: the
//! cleanest measure of the numerics' dissipation of gravity waves (no paddle, no damping zone,
//! no reflection analysis), and one run costs seconds.
//!
//! The tank is one wavelength λ long (walls at both ends, the mode's antinodes there), flat bed,
//! filled to `depth` on the solver's lattice. The particles start from the velocity field of the
//! standing wave `η = a cos kx cos ωt` at the instant `η = 0` (`ωt = π/2`), from its potential
//! `φ = (a g/ω) cosh kz / cosh kh · cos kx · sin ωt` (z from the bed; Dean & Dalrymple 1991,
//! *Water Wave Mechanics for Engineers and Scientists*, the standing-wave potential of its
//! linear theory), `ω² = g k tanh kh`.
//!
//! The velocity field's projection on the mode shape is sampled 40 times a period; its peaks
//! (twice a period, when the surface is flat) fall as `exp(−γt)`, γ the amplitude decay rate
//! ([`StandingDecay::gamma`]; the projection is blind to lattice noise, which is nearly
//! orthogonal to the mode). The kinetic energy's peaks give a second γ that counts noise as wave.
//! A progressive wave of the same k losing energy at the same rate loses `γ / c_g` of its
//! height per metre.
//!
//! The reference: a viscous fluid's standing wave with a free surface and a free-slip bed
//! decays at `γ = 2 ν k²` (Lamb 1932, *Hydrodynamics*, art. 348), and Monaghan's artificial
//! viscosity acts as `ν = α h c0 / 8` in 2D (Monaghan 2005, Rep. Prog. Phys. 68, 1703):
//! [`StandingDecay::gamma_viscous`]. Anything above it is dissipation the numerics add.
use super::integrator::{Blowup, Simulation};
use super::particles::FluidRegion;
use crate::case::flume::{Flume, Numerics};
use crate::G;
use std::f64::consts::PI;

/// The wave and tank.
#[derive(Debug, Clone, Copy)]
pub struct StandingWave {
    /// Target period \[s\] (the tank length is rounded to whole dp, so the period shifts a little).
    pub period: f64,
    /// Still-water depth \[m\].
    pub depth: f64,
    /// Amplitude at the antinodes \[m\].
    pub amp: f64,
    /// Depth over particle spacing.
    pub hdp: f64,
    /// Periods to run.
    pub periods: f64,
}

/// What [`StandingWave::run`] measured.
#[derive(Debug, Clone)]
pub struct StandingDecay {
    /// Tank length = wavelength \[m\].
    pub length: f64,
    /// Wavenumber [1/m].
    pub k: f64,
    /// Linear period of the tank's mode \[s\].
    pub period: f64,
    /// Linear group velocity [m/s].
    pub cg: f64,
    /// Amplitude decay rate of the modal velocity [1/s].
    pub gamma: f64,
    /// Amplitude decay rate from the kinetic energy's peaks [1/s].
    pub gamma_ke: f64,
    /// Lamb's `2 ν k²` with Monaghan's `ν = α h c0 / 8` [1/s].
    pub gamma_viscous: f64,
    /// The modal amplitude (over a) at the first and last peak.
    pub first_last: (f64, f64),
    /// Every peak of the modal amplitude: (t \[s\], amplitude over a).
    pub peaks: Vec<(f64, f64)>,
    /// Particles (fluid and walls).
    pub particles: usize,
    /// Steps taken.
    pub steps: usize,
}

impl StandingDecay {
    /// `γ / c_g` as %/m: the height a progressive wave would lose per metre.
    pub fn loss_per_m(&self, gamma: f64) -> f64 {
        100.0 * gamma / self.cg
    }
}

impl StandingWave {
    /// Run the tank with numerics `num` (on the current rayon pool).
    pub fn run(&self, num: &Numerics) -> Result<StandingDecay, Blowup> {
        let (depth, amp) = (self.depth, self.amp);
        let dp = depth / self.hdp;
        let k0 = crate::theory::dispersion::wavenumber(2.0 * PI / self.period, depth);
        // A whole number of dp, closest to λ (the lattice fills [0, length]).
        let length = (2.0 * PI / k0 / dp).round() * dp;
        let k = 2.0 * PI / length;
        let omega = (G * k * (k * depth).tanh()).sqrt();
        let flume = Flume {
            length,
            depth,
            wall_height: 1.6 * depth,
            bed: vec![(0.0, 0.0)],
            damping: None,
        };
        let layers = num.default_boundary_layers();
        let mut sim = Simulation::new(&flume, dp, layers, num, FluidRegion::BelowSwl, None, 0.0);
        let s = amp * G * k / omega / (k * depth).cosh();
        let mode = |x: f64, z: f64| {
            (
                -(k * z).cosh() * (k * x).sin(),
                (k * z).sinh() * (k * x).cos(),
            )
        };
        for i in sim.p.nb..sim.p.len() {
            let (mu, mw) = mode(sim.p.x[i], sim.p.z[i]);
            sim.p.u[i] = s * mu;
            sim.p.w[i] = s * mw;
        }
        let modal = |sim: &Simulation| -> f64 {
            let (mut num, mut den) = (0.0, 0.0);
            for i in sim.p.nb..sim.p.len() {
                let (mu, mw) = mode(sim.p.x[i], sim.p.z[i]);
                num += sim.p.u[i] * mu + sim.p.w[i] * mw;
                den += mu * mu + mw * mw;
            }
            (num / den / s).abs()
        };
        let m = sim.par.mass;
        let ke = |sim: &Simulation| -> f64 {
            (sim.p.nb..sim.p.len())
                .map(|i| 0.5 * m * (sim.p.u[i].powi(2) + sim.p.w[i].powi(2)))
                .sum()
        };
        let t_mode = 2.0 * PI / omega;
        let dt_s = t_mode / 40.0;
        let mut modes = vec![(0.0, modal(&sim))];
        let mut energies = vec![(0.0, ke(&sim))];
        let mut steps = 0;
        let mut next = dt_s;
        while sim.clock.t < self.periods * t_mode {
            sim.step()?;
            steps += 1;
            if sim.clock.t >= next {
                modes.push((sim.clock.t, modal(&sim)));
                energies.push((sim.clock.t, ke(&sim)));
                next += dt_s;
            }
        }
        let (gamma, peaks) = decay(&modes, dt_s, 1.0);
        let (gamma_ke, _) = decay(&energies, dt_s, 0.5);
        let nu = super::terms::viscosity::equivalent_nu(num.viscosity, sim.par.h, sim.par.eos.c0);
        Ok(StandingDecay {
            length,
            k,
            period: t_mode,
            cg: crate::theory::dispersion::Dispersion::from_omega(omega, depth).group_velocity,
            gamma,
            gamma_ke,
            gamma_viscous: 2.0 * nu * k * k,
            first_last: (
                peaks.first().map_or(f64::NAN, |p| p.1),
                peaks.last().map_or(f64::NAN, |p| p.1),
            ),
            peaks,
            particles: sim.p.len(),
            steps,
        })
    }
}

/// Fits `ln peak = c − γ t / p` to the local maxima of `samples` (each refined by a parabola
/// through its neighbours): `p` = 0.5 for an energy (∝ amplitude²), 1 for an amplitude.
/// Returns γ and the peaks.
pub fn decay(samples: &[(f64, f64)], dt_s: f64, p: f64) -> (f64, Vec<(f64, f64)>) {
    let mut peaks = Vec::new();
    for j in 1..samples.len().saturating_sub(1) {
        let (a, b, c) = (samples[j - 1].1, samples[j].1, samples[j + 1].1);
        if b >= a && b > c {
            let den = a - 2.0 * b + c;
            let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
            peaks.push((samples[j].0 + off * dt_s, b - 0.25 * (a - c) * off));
        }
    }
    let n = peaks.len() as f64;
    let mx = peaks.iter().map(|q| q.0).sum::<f64>() / n;
    let my = peaks.iter().map(|q| q.1.ln()).sum::<f64>() / n;
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for (t, e) in &peaks {
        sxx += (t - mx).powi(2);
        sxy += (t - mx) * (e.ln() - my);
    }
    (-p * sxy / sxx, peaks)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The peak fit recovers the decay of a sampled damped cosine (|cos|: two peaks a period).
    #[test]
    fn decay_fit_recovers_a_damped_cosine() {
        let (w, g, dt) = (2.0 * PI / 1.3, 0.037, 1.3 / 40.0);
        let s: Vec<(f64, f64)> = (0..800)
            .map(|i| {
                let t = i as f64 * dt;
                (t, ((-g * t).exp() * (w * t + 0.3).cos()).abs())
            })
            .collect();
        let (gamma, peaks) = decay(&s, dt, 1.0);
        assert!((gamma / g - 1.0).abs() < 0.01, "γ {gamma}");
        assert!(peaks.len() > 30);
    }
}

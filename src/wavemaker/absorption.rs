//! Active wave absorption at the piston as a controller: the elevation measured at a probe in
//! front of the piston in, a correction of the piston's velocity out
//! ([`crate::case::wavemaker::Absorption`]; Schäffer & Klopman 2000, linear shallow-water form,
//! as DualSPHysics' AWAS, Altomare et al. 2017).
//!
//! At the start of each step the run driver reads the probe (`η_M`, the SWL elevation gauge on
//! the state at the step start) and asks [`Absorber::correction`] for the velocity the piston
//! adds to its signal over the step:
//!
//! `ΔU = w(t) √(g/h) (ẽ − ē) − X_c/τ`, `e = η_T − (η_M − η_M(0))`, `ẽ = L[e]`,
//!
//! `η_T` the target elevation at the probe, ramped as the paddle is (first order, plus the bound
//! second order for a second-order paddle), `η_M(0)` the probe's reading of the still water at
//! t = 0 (its offset from the SWL), `ē` the running mean of `ẽ` (`ē += dt/(τ_m + dt) (ẽ − ē)`,
//! updated from t = 0), `w` the half-cosine engagement from `start` over `engage`, `X_c = ∫ΔU dt`
//! the correction stroke accumulated so far (the solver integrates it with the piston:
//! [`crate::sph::integrator::PistonCorrection`]), `τ` the drift time, and `τ_p = x_p/√(g h)` the
//! time a shallow-water wave takes from the probe at `x_p` to the piston, and `L` two first-order
//! lags of `τ_p/2` each in cascade (`ẽ₁ += (1 − e^{−2dt/τ_p})(e − ẽ₁)`, `ẽ` the same of `ẽ₁`;
//! both zero at t = 0, where `e` is zero): a delay of `τ_p` for the waves (below).
//!
//! Why `√(g/h)(η_T − η_M)`, in linear shallow water: a piston moving at `U` radiates
//! `η_out = √(h/g) U` plus the wall reflection of the incoming wave `η_in`, and the surface in
//! front of it is `η_M = η_in + η_out`. Asking `η_out = η_T` gives `U = √(g/h)(η_T − η_in)` and
//! `η_in = η_M − η_T`, i.e. `U = √(g/h) η_T + √(g/h)(η_T − η_M)`: the target's velocity (whose
//! shallow-water limit is the first term) plus the correction.
//!
//! **Why the delay `τ_p`.** That derivation reads the elevation at the piston; the probe stands
//! `x_p` in front of it (clear of the piston's kernel: 0.25 m at dp 0.03 m), and what it sees
//! there is late or early by `τ_p`: the incoming wave reaches the probe `τ_p` before the piston,
//! and the piston's own reflection and correction reach it `τ_p` after. In linear shallow water,
//! with `z = e^{−iωτ_p}` and `A` the incoming wave at the piston, the probe's error is
//! `−(A/z + A z + √(h/g) ΔU z)`. Answered at once (`ΔU = √(g/h) e(t)`, the form for a probe at
//! the piston) the correction is `−√(g/h) A · 2cos(ωτ_p)/(1 + z)` instead of `−√(g/h) A`: at
//! ωτ_p = 0.38 (T 2.5 s, h 0.3 m, x_p 0.25 m) a fifth of the incoming wave is sent back again,
//! and in a flume closed by a wall the incident wave settled 14 % below that of the same flume
//! without reflection (`tests/flume.rs`, `absorbing_piston_takes_in_the_returning_wave`).
//! Answered `τ_p` later (`ΔU = √(g/h) e(t − τ_p)`) the error solves to `−A/z` and the correction
//! to exactly `−√(g/h) A`, for every frequency — but the loop piston → probe → piston then has
//! gain one at every frequency, and rings undamped at `1/(4τ_p)` (a closed 4.5 m flume stopped
//! at 12.3 s on the correction-stroke limit). The lag `L = (1 + iωτ_p/2)⁻²` instead is the delay
//! to third order in phase (`−2 atan(ωτ_p/2)`) with a gain `1/(1 + (ωτ_p/2)²) < 1`, so the loop
//! is stable: the part of the incoming wave sent back again is
//! `|1 − L (z⁻¹ + z)/(1 + zL)|`, 0.5 % at ωτ_p = 0.2, 1.9 % at 0.38, 5.3 % at 0.6 and 15 % at 0.9
//! (answered at once: 10, 19, 31 and 48 %). Dispersion shortens the waves' true delay by the
//! ratio of √(g h) to their phase speed (3 % at kh 0.46).
use super::paddle::ramp;
use super::Target;
use crate::case::wavemaker::Absorption;
use serde::{Deserialize, Serialize};

/// What the controller carries from step to step (checkpointed).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct AbsorberState {
    /// Running mean `ē` of the lagged elevation error `ẽ` \[m\].
    pub e_mean: f64,
    /// The probe's reading of the still water at t = 0 \[m\] (its offset from the SWL, removed
    /// from every later reading); `None` until the first reading.
    pub eta0: Option<f64>,
    /// The two lag stages `ẽ₁`, `ẽ` of the error (module doc) \[m\].
    pub lag: [f64; 2],
}

/// Where the controller's elevation probe stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// Position \[m\].
    pub x: f64,
    /// Bed height there \[m\].
    pub bed_z: f64,
    /// Still-water level \[m\] (the flume's depth: SWL = bed + depth at the paddle).
    pub depth: f64,
}

/// The absorption controller (module doc).
#[derive(Debug, Clone)]
pub struct Absorber {
    /// The elevation probe.
    pub probe: Probe,
    /// `√(g/h)` [1/s], h the depth at the piston.
    pub gain: f64,
    /// `τ_p = x_p/√(g h)` \[s\]: the shallow-water travel time between the probe and the piston
    /// (module doc).
    pub delay: f64,
    /// Engagement start \[s\].
    pub start: f64,
    /// Engagement time \[s\].
    pub engage: f64,
    /// Drift time constant τ \[s\].
    pub drift_time: f64,
    /// Time constant τ_m of the error's running mean \[s\].
    pub mean_time: f64,
    /// The run stops beyond this correction stroke \[m\].
    pub max_correction: f64,
    /// The target at the probe.
    pub target: Target,
    /// Whether the target includes the bound second order.
    pub second_order: bool,
    /// The paddle's ramp duration \[s\] (the target is ramped as the paddle is).
    pub ramp: f64,
    /// Carried state.
    pub state: AbsorberState,
}

impl Absorber {
    /// The controller of `cfg` with its probe at `probe`, the target `target` there, the
    /// piston's still-water depth `depth_at_piston` \[m\] and the paddle's ramp duration `ramp` \[s\].
    pub fn new(
        cfg: &Absorption,
        probe: Probe,
        target: Target,
        second_order: bool,
        depth_at_piston: f64,
        ramp: f64,
    ) -> Self {
        Self {
            probe,
            gain: (crate::G / depth_at_piston).sqrt(),
            delay: probe.x / (crate::G * depth_at_piston).sqrt(),
            start: cfg.start,
            engage: cfg.engage,
            drift_time: cfg.drift_time,
            mean_time: cfg.mean_time,
            max_correction: cfg.max_correction,
            target,
            second_order,
            ramp,
            state: AbsorberState::default(),
        }
    }

    /// The correction velocity `ΔU` [m/s] over the step `[t, t + dt]` from the probe's reading
    /// `eta_m` \[m\] at `t` and the correction stroke `stroke` = `X_c` \[m\] accumulated so far
    /// (module doc); updates the lag and the running mean.
    pub fn correction(&mut self, t: f64, dt: f64, eta_m: f64, stroke: f64) -> f64 {
        let e = self.error(t, eta_m);
        let s = &mut self.state;
        let k = 1.0 - (-2.0 * dt / self.delay).exp();
        s.lag[0] += k * (e - s.lag[0]);
        s.lag[1] += k * (s.lag[0] - s.lag[1]);
        let e = s.lag[1];
        s.e_mean += dt / (self.mean_time + dt) * (e - s.e_mean);
        let w = ramp(t - self.start, self.engage).0;
        w * self.gain * (e - s.e_mean) - stroke / self.drift_time
    }

    /// The elevation error `e = η_T − (η_M − η_M(0))` at `t` (module doc).
    fn error(&mut self, t: f64, eta_m: f64) -> f64 {
        let r = ramp(t, self.ramp).0;
        let eta0 = *self.state.eta0.get_or_insert(eta_m);
        let eta_t = r
            * (self.target.eta1(t)
                + if self.second_order {
                    self.target.eta2(t)
                } else {
                    0.0
                });
        eta_t - (eta_m - eta0)
    }

    /// Whether the correction stroke `stroke` \[m\] is within `max_correction`; the reason to stop
    /// the run if not.
    pub fn check_stroke(&self, stroke: f64) -> Result<(), String> {
        if stroke.abs() > self.max_correction {
            return Err(format!(
                "the piston's absorption correction stroke {stroke:.4} m exceeds wavemaker.absorption.max_correction = {} m (raise it, or shorten drift_time)",
                self.max_correction
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::CaseFile;

    /// A regular first-order paddle (H 0.02 m, T 2 s, 0.3 m deep, ramp 1 s) with absorption
    /// engaged from `start` over 0.5 s; its controller, probe at 0.5 m on a flat bed.
    fn absorber(start: f64, mean_time: f64) -> Absorber {
        let text = format!(
            "[flume]\nlength = 5.0\ndepth = 0.3\n[particles]\ndp = 0.03\n[wavemaker]\nkind = \"regular\"\nheight = 0.02\nperiod = 2.0\nramp = 1.0\n[wavemaker.absorption]\nstart = {start}\nengage = 0.5\nmean_time = {mean_time}\ndrift_time = 8.0\n[run]\nduration = 10.0\n"
        );
        let case = CaseFile::from_toml(&text).unwrap().validate("a").unwrap();
        let paddle = crate::wavemaker::Paddle::new(&case.wavemaker, 0.3, 10.0).unwrap();
        let probe = Probe {
            x: 0.5,
            bed_z: 0.0,
            depth: 0.3,
        };
        let cfg = case.wavemaker.absorption.as_ref().unwrap();
        Absorber::new(cfg, probe, paddle.target(0.5), false, 0.3, 1.0)
    }

    /// A probe that reads the target (above its first, still-water reading) asks for no
    /// correction but the drift back of the stroke, `−X_c/τ`.
    #[test]
    fn reading_the_target_leaves_only_the_drift() {
        let mut a = absorber(0.0, 4.0);
        assert_eq!(a.correction(0.0, 1e-3, 0.004, 0.0), 0.0);
        for t in [2.0, 3.3, 5.1] {
            let eta_t = a.target.eta1(t);
            let du = a.correction(t, 1e-3, 0.004 + eta_t, 0.01);
            assert!((du + 0.01 / 8.0).abs() < 1e-15, "{du}");
        }
    }

    /// The controller in a linear shallow-water flume (module doc): the probe `x_p = 0.5 m`
    /// in front of a piston reads the target, the incoming wave `A(t + τ_p)` (`A` at the piston)
    /// and what the piston sends out `τ_p` earlier, its reflection of the incoming wave plus the
    /// radiation of its correction, `A(t − τ_p) + √(h/g) ΔU(t − τ_p)`. Driven by an incoming wave
    /// at ωτ_p = 0.38 (as in the flume of `tests/flume.rs`), the part the piston sends back again,
    /// `A + √(h/g) ΔU` at the piston, settles to the closed form `|1 − L (z⁻¹ + z)/(1 + zL)|`
    /// (1.9 %) to 0.3 points — a tenth of the 19 % the controller answering at once would leave;
    /// before `start` nothing is answered.
    #[test]
    fn an_incoming_wave_is_absorbed_as_the_shallow_water_loop_predicts() {
        use rustfft::num_complex::Complex64 as C;
        let (dt, g, depth) = (1e-3, 9.81f64, 0.3);
        let mut a = absorber(0.0, 1e9);
        a.drift_time = 1e12;
        let tau = 0.5 / (g * depth).sqrt();
        assert!((a.delay - tau).abs() < 1e-15);
        let omega = 0.38 / tau;
        let amp = 0.003;
        let start = |t: f64| ramp(t - 1.0, 2.0).0;
        let incoming = |t: f64| amp * start(t) * (omega * t).sin();
        // ΔU at the steps, and its value τ_p back by linear interpolation.
        let mut du: Vec<f64> = Vec::new();
        let lagged = |du: &[f64], t: f64| {
            let s = (t - tau) / dt;
            if s < 0.0 {
                return 0.0;
            }
            let i = s.floor() as usize;
            let f = s - i as f64;
            du[i] * (1.0 - f) + du.get(i + 1).copied().unwrap_or(du[i]) * f
        };
        let n = (40.0 / dt) as usize;
        let mut sent_back: f64 = 0.0;
        let mut early = absorber(100.0, 1e9);
        for i in 0..n {
            let t = i as f64 * dt;
            let eta_t = a.target.eta1(t) * ramp(t, a.ramp).0;
            let eta_m = eta_t
                + incoming(t + tau)
                + incoming(t - tau)
                + (depth / g).sqrt() * if i > 0 { lagged(&du, t) } else { 0.0 };
            let u = a.correction(t, dt, eta_m, 0.0);
            assert_eq!(early.correction(t, dt, eta_m, 0.0), 0.0);
            du.push(u);
            if t > 40.0 - 2.0 * std::f64::consts::TAU / omega {
                sent_back = sent_back.max((incoming(t) + (depth / g).sqrt() * u).abs() / amp);
            }
        }
        let z = C::from_polar(1.0, -0.38);
        let l = (C::new(1.0, 0.19)).powi(-2);
        let theory = (1.0 - l * (1.0 / z + z) / (1.0 + z * l)).norm();
        let at_once = (1.0 - (1.0 / z + z) / (1.0 + z)).norm();
        assert!((theory - 0.019).abs() < 5e-4 && (at_once - 0.192).abs() < 5e-4);
        assert!((sent_back - theory).abs() < 3e-3, "{sent_back} vs {theory}");
    }

    /// The stroke limit stops the run with a message naming the field and its value.
    #[test]
    fn a_stroke_past_the_limit_names_the_field() {
        let a = absorber(0.0, 1.0);
        assert!(a.check_stroke(0.05).is_ok());
        let msg = a.check_stroke(-0.07).unwrap_err();
        assert!(
            msg.contains("wavemaker.absorption.max_correction = 0.06"),
            "{msg}"
        );
    }
}

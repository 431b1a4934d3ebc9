//! Active wave absorption at the piston as a controller: the elevation measured at a probe in
//! front of the piston in, a correction of the piston's velocity out
//! ([`crate::case::wavemaker::Absorption`]; Schäffer & Klopman 2000, linear shallow-water form,
//! as DualSPHysics' AWAS, Altomare et al. 2017).
//!
//! At the start of each step the run driver reads the probe (`η_M`, the SWL elevation gauge on
//! the state at the step start) and asks [`Absorber::correction`] for the velocity the piston
//! adds to its signal over the step:
//!
//! `ΔU = w(t) √(g/h) (e − ē) − X_c/τ`, `e = η_T − (η_M − η_M(0))`,
//!
//! `η_T` the target elevation at the probe, ramped as the paddle is (first order, plus the bound
//! second order for a second-order paddle), `η_M(0)` the probe's reading of the still water at
//! t = 0 (its offset from the SWL), `ē` the running mean of `e` (`ē += dt/(τ_m + dt) (e − ē)`,
//! updated from t = 0), `w` the half-cosine engagement from `start` over `engage`, `X_c = ∫ΔU dt`
//! the correction stroke accumulated so far (the solver integrates it with the piston:
//! [`crate::sph::integrator::PistonCorrection`]) and `τ` the drift time.
//!
//! Why `√(g/h)(η_T − η_M)`, in linear shallow water: a piston moving at `U` radiates
//! `η_out = √(h/g) U` plus the wall reflection of the incoming wave `η_in`, and the surface in
//! front of it is `η_M = η_in + η_out`. Asking `η_out = η_T` gives `U = √(g/h)(η_T − η_in)` and
//! `η_in = η_M − η_T`, i.e. `U = √(g/h) η_T + √(g/h)(η_T − η_M)`: the target's velocity (whose
//! shallow-water limit is the first term) plus the correction.
use super::paddle::ramp;
use super::Target;
use crate::case::wavemaker::Absorption;
use serde::{Deserialize, Serialize};

/// What the controller carries from step to step (checkpointed).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct AbsorberState {
    /// Running mean `ē` of the elevation error `η_T − η_M` \[m\].
    pub e_mean: f64,
    /// The probe's reading of the still water at t = 0 \[m\] (its offset from the SWL, removed
    /// from every later reading); `None` until the first reading.
    pub eta0: Option<f64>,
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
    /// (module doc); updates the running mean.
    pub fn correction(&mut self, t: f64, dt: f64, eta_m: f64, stroke: f64) -> f64 {
        let r = ramp(t, self.ramp).0;
        let eta0 = *self.state.eta0.get_or_insert(eta_m);
        let eta_t = r
            * (self.target.eta1(t)
                + if self.second_order {
                    self.target.eta2(t)
                } else {
                    0.0
                });
        let e = eta_t - (eta_m - eta0);
        let s = &mut self.state;
        s.e_mean += dt / (self.mean_time + dt) * (e - s.e_mean);
        let w = ramp(t - self.start, self.engage).0;
        w * self.gain * (e - s.e_mean) - stroke / self.drift_time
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

    /// Engaged, an incoming wave `a` above the target at the probe is answered by
    /// `ΔU = −√(g/h) a` (the shallow-water radiation of the piston, module doc) less the running
    /// mean's share `dt/(τ_m + dt)` of it; before `start` the controller gives nothing.
    #[test]
    fn an_incoming_wave_is_answered_by_the_shallow_water_velocity() {
        let (dt, tm, amp) = (1e-3, 1e6, 0.003);
        let mut early = absorber(5.0, tm);
        early.correction(0.0, dt, 0.0, 0.0);
        let eta_t = early.target.eta1(2.0);
        assert_eq!(early.correction(2.0, dt, eta_t + amp, 0.0), 0.0);
        let mut a = absorber(0.0, tm);
        a.correction(0.0, dt, 0.0, 0.0);
        let eta_t = a.target.eta1(2.0);
        let du = a.correction(2.0, dt, eta_t + amp, 0.0);
        let expected = -(9.81f64 / 0.3).sqrt() * amp * (1.0 - dt / (tm + dt));
        assert!(
            (du - expected).abs() < 1e-12 * expected.abs(),
            "{du} {expected}"
        );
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

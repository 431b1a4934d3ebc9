//! The case's gauges as the run driver samples them: their CSV columns, one sample of all of
//! them on a [`View`] of the particles, and [`GaugeClock`], which turns the samples at step
//! boundaries into rows at the output times.
//!
//! **Output times.** Rows are written at `t_k = k · output.gauge_interval`, independent of dt.
//! The time step is not altered to hit them (so the step count is that of the free-running
//! scheme, as in the benchmark): the row at `t_k` is the linear interpolation in time between the
//! gauge values at the two step boundaries `t_n ≤ t_k ≤ t_{n+1}`, each evaluated on the sorted
//! state of that step boundary.
use crate::case::flume::Flume;
use crate::case::gauges::{Gauge, GaugeKind};
use crate::sph::gauges::{column_elevation, drag_power, elevation, velocity};
use crate::sph::view::View;
use serde::{Deserialize, Serialize};

/// The CSV column names of a gauge list (`name` for elevation, `name_u`, `name_w` for velocity,
/// `name_particles`, `name_field` for drag power).
pub fn columns(gauges: &[Gauge]) -> Vec<String> {
    let mut c = Vec::new();
    for g in gauges {
        match g.kind {
            GaugeKind::Elevation | GaugeKind::Column => c.push(g.name.clone()),
            GaugeKind::Velocity => {
                c.push(format!("{}_u", g.name));
                c.push(format!("{}_w", g.name));
            }
            GaugeKind::DragPower => {
                c.push(format!("{}_particles", g.name));
                c.push(format!("{}_field", g.name));
            }
        }
    }
    c
}

/// All gauge values in column order ([`columns`]). Velocity probes take `z` relative to SWL (as
/// the case file) and are converted to solver coordinates (`z + depth`).
pub fn sample(v: &View, flume: &Flume, gauges: &[Gauge]) -> Vec<f64> {
    let mut out = Vec::new();
    for g in gauges {
        match g.kind {
            GaugeKind::Elevation => out.push(elevation(v, flume, g.x)),
            GaugeKind::Column => out.push(column_elevation(v, flume, g.x)),
            GaugeKind::Velocity => {
                let (u, w) = velocity(v, g.x, g.z + flume.depth);
                out.push(u);
                out.push(w);
            }
            GaugeKind::DragPower => {
                let (a, b) = drag_power(v, g.patch);
                out.push(a);
                out.push(b);
            }
        }
    }
    out
}

/// Where the gauge record stands (checkpointed): the next output time and the sample at the
/// step start preceding it, awaiting the sample at the step's end to be interpolated with.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
pub struct GaugeClock {
    /// Index k of the next output time k · interval.
    pub next_out: u64,
    /// `(t_n, values)`: the sample at the start of the step in which the next output time
    /// falls.
    pub pending: Option<(f64, Vec<f64>)>,
}

impl GaugeClock {
    /// The rows due now, at a step boundary `t` whose sample is `now`: those output times
    /// `t_k ≤ t` (and `≤ duration`) since the pending sample, linearly interpolated between it and
    /// `now` (module doc). Takes the pending sample; `eps` is the tolerance on times \[s\].
    pub fn rows(
        &mut self,
        t: f64,
        now: &[f64],
        interval: f64,
        duration: f64,
        eps: f64,
    ) -> Vec<(f64, Vec<f64>)> {
        let mut rows = Vec::new();
        let Some((tp, gp)) = self.pending.take() else {
            return rows;
        };
        loop {
            let tk = self.next_out as f64 * interval;
            if tk > t + eps || tk > duration + eps {
                break;
            }
            let s = if t > tp { (tk - tp) / (t - tp) } else { 1.0 };
            let row: Vec<f64> = gp.iter().zip(now).map(|(a, b)| a + s * (b - a)).collect();
            rows.push((tk, row));
            self.next_out += 1;
        }
        rows
    }

    /// Whether the next output time falls in the step `[t, t + dt]` (and not past `duration`):
    /// then the sample at `t` is to be held ([`GaugeClock::hold`]).
    pub fn due_within(&self, t: f64, dt: f64, interval: f64, duration: f64, eps: f64) -> bool {
        let tk = self.next_out as f64 * interval;
        tk <= t + dt + eps && tk <= duration + eps
    }

    /// Hold the sample `values` at `t` until the step's end.
    pub fn hold(&mut self, t: f64, values: Vec<f64>) {
        self.pending = Some((t, values));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows at 0.1 s intervals between samples at 0.07 s and 0.25 s of a linear signal
    /// `1 + 2t` read that signal at 0.1 and 0.2 s, and the clock moves on to 0.3 s.
    #[test]
    fn rows_interpolate_linearly_between_step_boundaries() {
        let mut c = GaugeClock {
            next_out: 1,
            pending: None,
        };
        assert!(c.due_within(0.07, 0.18, 0.1, 1.0, 1e-12));
        c.hold(0.07, vec![1.0 + 2.0 * 0.07]);
        let rows = c.rows(0.25, &[1.0 + 2.0 * 0.25], 0.1, 1.0, 1e-12);
        assert_eq!(rows.len(), 2);
        for (r, t) in rows.iter().zip([0.1, 0.2]) {
            assert!((r.0 - t).abs() < 1e-15);
            assert!((r.1[0] - (1.0 + 2.0 * t)).abs() < 1e-14, "{r:?}");
        }
        assert_eq!(c.next_out, 3);
        assert!(c.pending.is_none());
        assert!(!c.due_within(0.25, 0.04, 0.1, 1.0, 1e-12));
    }

    /// No row past the duration, and none without a pending sample.
    #[test]
    fn no_row_past_the_duration() {
        let mut c = GaugeClock::default();
        assert!(c.rows(1.0, &[0.0], 0.1, 1.0, 1e-12).is_empty());
        c.next_out = 10;
        c.hold(0.95, vec![0.0]);
        assert_eq!(c.rows(1.2, &[1.0], 0.1, 1.0, 1e-12).len(), 1);
        assert!(!c.due_within(1.2, 0.1, 0.1, 1.0, 1e-12));
    }
}

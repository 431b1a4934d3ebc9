//! Vegetation drag: the bulk Morison drag of an unresolved canopy on the SPH fluid particles
//! inside it, integrated semi-implicitly.
//!
//! **Term.** Per unit mass (vegetation note §5.1; Dalrymple et al. 1984; SWASH, Suzuki et al.
//! 2019)
//!
//! ```text
//! a_veg = −C u|u|,     C = Σ_layers ½ Cd_j a_j / n_p³,     a_j = N_j b_j,
//! ```
//!
//! summed over the layers `j` of every patch that contains the particle (Suzuki et al. 2012
//! layers; overlapping patches add), with `n_p` the porosity of the patch (Suzuki et al. 2019,
//! the `cvegu(:,:,1)/n³` correction of SWASH after Burcharth & Andersen 1995; `n_p = 1` by
//! default). By default only the horizontal velocity is damped (`|u|` = |u_x|); with
//! `drag_on_vertical` both components are, with `|u|` the speed (SWASH `ivegw`, note §5.6).
//!
//! **Integration.** SWASH's Picard linearisation (`SwashExpDep1DHflow`, note §5.6): drag =
//! `C |uⁿ| uⁿ⁺¹`, so
//!
//! ```text
//! u ← u / (1 + dt C |u| / (1 + M)),     M = Σ_layers cm φ_j / n_p²,   φ_j = N_j π b_j²/4,
//! ```
//!
//! applied to the velocity after the solver's other accelerations. It is unconditionally stable
//! and never reverses the flow, so dense canopies do not limit the time step. For a uniform
//! current the map `u_{m+1} = u_m/(1 + dt C u_m)` is a first-order scheme for
//! `du/dt = −C u|u|`, whose exact solution is `u(t) = u0/(1 + C u0 t)` (tested:
//! `uniform_current_follows_exact_decay`).
//!
//! **Inertia.** With `cm > 0` the Morison inertia (added mass) of the stems enters as SWASH's
//! `cvegu(:,:,2) = cm (π/4) Σ N b²` factor `(1 + M)` on the time derivative of the momentum
//! equation (Suzuki et al. 2019): `(1 + M) du/dt = a − C u|u|`, with `a` every other acceleration
//! (pressure, gravity, viscosity). The solver divides `a` by `1 + M` inside the canopy
//! ([`VegetationDrag::inertia_factors`], at each force evaluation: horizontal component always,
//! vertical with `drag_on_vertical`, as the drag), and this hook divides the drag deceleration by
//! it; in still water `a = 0` and nothing changes.
//!
//! **Particle cells.** Each fluid particle carries the fluid of a `dp × dp` cell around it, so
//! it feels the drag times the fraction of that cell inside the canopy, `f = f_x f_z`, with `f_x`
//! the fraction of `[x − dp/2, x + dp/2]` in `[x_start, x_end)` and `f_z` that of
//! `[s − dp/2, s + dp/2]` in `[z_min, z_max)` (`s = z − bed(x)`, the height above the bed). The
//! sum of `f dp²` over a lattice of particles is then exactly the canopy's area, wherever the
//! lattice rows fall relative to the canopy top and edges: a canopy 2.3 dp tall gets 2.3 rows'
//! worth of drag, not the 2 or 3 whose centres it contains (a point test). The drag stays on the
//! particles that carry the canopy's fluid, not spread over a kernel length (which would put drag
//! up to 2h above the canopy, where the closed forms of §5.2 take the flow as drag-free). Without
//! a particle size ([`VegetationDrag::with_particle_size`]) a particle is a point: sharp
//! half-open intervals, which tile stacked layers and adjacent patches without double counting,
//! as the fractions do.
//!
//! **Cost.** Patches are reduced at construction to their x-bounds; particles outside the union's
//! x-range cost one comparison pair (measured in `benches/vegetation.rs`). No reductions:
//! every particle is updated independently, so results are bitwise identical for any thread count.
//!
//! Conventions: `z` is height above the flume datum; the bed is at `z = bed(x)` (0 on the flat
//! part of the flume, still-water level at `z = depth`). `x`, `z`, `u`, `w` hold the fluid particles
//! only.

use crate::case::vegetation::{Layer, Patch};
use serde::Serialize;

/// One layer reduced to what the particle loop needs.
#[derive(Debug, Clone, Copy)]
struct DragLayer {
    z_min: f64,
    z_max: f64,
    /// ½ Cd a / n³ [1/m].
    c: f64,
    /// cm φ / n² [-].
    m: f64,
}

#[derive(Debug, Clone)]
struct DragPatch {
    x_start: f64,
    x_end: f64,
    vertical: bool,
    layers: Vec<DragLayer>,
}

/// The vegetation drag of a case, ready for the solver.
pub struct VegetationDrag {
    patches: Vec<DragPatch>,
    reports: Vec<PatchReport>,
    /// Union of the patches' x-ranges (empty: `x_lo > x_hi`).
    x_lo: f64,
    x_hi: f64,
    bed: Box<dyn Fn(f64) -> f64 + Send + Sync>,
    /// Half the particle spacing: each particle stands for the cell `±half` around it (0: a
    /// point, sharp edges).
    half: f64,
}

impl std::fmt::Debug for VegetationDrag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VegetationDrag")
            .field("patches", &self.patches)
            .field("x_lo", &self.x_lo)
            .field("x_hi", &self.x_hi)
            .finish()
    }
}

/// Per-layer figures for the run summary.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct LayerReport {
    /// Lower end above the bed \[m\].
    pub z_min: f64,
    /// Upper end above the bed \[m\].
    pub z_max: f64,
    /// a = N b [1/m].
    pub a: f64,
    /// Cd used.
    pub cd: f64,
    /// Relation name, if Cd came from one.
    pub relation: Option<String>,
    /// Re at the leading edge as the relation defines it.
    pub re: Option<f64>,
    /// KC at the leading edge as the relation defines it.
    pub kc: Option<f64>,
    /// Q at the leading edge as the relation defines it.
    pub q: Option<f64>,
}

/// Per-patch figures for the run summary. `a`, `cd`, `re`, `kc`, `q` are those of the first
/// layer (for a single-layer patch: the patch's); all layers are in `layers`.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct PatchReport {
    /// Start \[m\].
    pub x_start: f64,
    /// End \[m\].
    pub x_end: f64,
    /// Height over which the drag acts \[m\].
    pub drag_height: f64,
    /// a = N b [1/m].
    pub a: f64,
    /// Cd used.
    pub cd: f64,
    /// Re at the leading edge as the relation defines it.
    pub re: Option<f64>,
    /// KC at the leading edge as the relation defines it.
    pub kc: Option<f64>,
    /// Q at the leading edge as the relation defines it.
    pub q: Option<f64>,
    /// Inertia coefficient.
    pub cm: f64,
    /// Porosity.
    pub porosity: f64,
    /// Drag on the vertical velocity too.
    pub drag_on_vertical: bool,
    /// Every layer.
    pub layers: Vec<LayerReport>,
    /// Range warnings of the Cd relations.
    pub warnings: Vec<String>,
    /// The side of the cell over which each particle weighs its drag \[m\] (`dp` with
    /// `numerics.canopy_cells`, module doc *Particle cells*; 0: each particle is a point, as in
    /// summaries written before this was recorded).
    #[serde(default)]
    pub particle_cell: f64,
}

fn layer_report(l: &Layer) -> LayerReport {
    LayerReport {
        z_min: l.z_min,
        z_max: l.z_max,
        a: l.a,
        cd: l.cd,
        relation: l.relation.map(|r| r.name().to_string()),
        re: l.re,
        kc: l.kc,
        q: l.q,
    }
}

/// `|u_x|³`, or `|U|³` with drag on the vertical velocity too.
#[inline]
fn cube_speed(vertical: bool, u: f64, w: f64) -> f64 {
    if vertical {
        (u * u + w * w).powf(1.5)
    } else {
        (u * u).abs() * u.abs()
    }
}

/// The fraction of the interval `[c − d, c + d]` inside `[lo, hi)`; for `d = 0`, whether `c`
/// lies in it (1 or 0).
#[inline]
fn inside(c: f64, d: f64, lo: f64, hi: f64) -> f64 {
    if d == 0.0 {
        return if c >= lo && c < hi { 1.0 } else { 0.0 };
    }
    ((c + d).min(hi) - (c - d).max(lo)).max(0.0) / (2.0 * d)
}

impl VegetationDrag {
    /// Build the drag of `patches` over a bed at elevation `bed(x)` [m above the flume datum].
    pub fn new(patches: &[Patch], bed: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        let mut x_lo = f64::INFINITY;
        let mut x_hi = f64::NEG_INFINITY;
        let mut out = Vec::with_capacity(patches.len());
        let mut reports = Vec::with_capacity(patches.len());
        for p in patches {
            x_lo = x_lo.min(p.x_start);
            x_hi = x_hi.max(p.x_end);
            let n3 = p.porosity.powi(3);
            let n2 = p.porosity.powi(2);
            out.push(DragPatch {
                x_start: p.x_start,
                x_end: p.x_end,
                vertical: p.drag_on_vertical,
                layers: p
                    .layers
                    .iter()
                    .map(|l| DragLayer {
                        z_min: l.z_min,
                        z_max: l.z_max,
                        c: 0.5 * l.cd * l.a / n3,
                        m: p.cm * l.phi / n2,
                    })
                    .collect(),
            });
            let first = layer_report(&p.layers[0]);
            reports.push(PatchReport {
                x_start: p.x_start,
                x_end: p.x_end,
                drag_height: p.drag_height,
                a: first.a,
                cd: first.cd,
                re: first.re,
                kc: first.kc,
                q: first.q,
                cm: p.cm,
                porosity: p.porosity,
                drag_on_vertical: p.drag_on_vertical,
                layers: p.layers.iter().map(layer_report).collect(),
                warnings: p.warnings.clone(),
                particle_cell: 0.0,
            });
        }
        Self {
            patches: out,
            reports,
            x_lo,
            x_hi,
            bed: Box::new(bed),
            half: 0.0,
        }
    }

    /// Weigh each particle's drag by the fraction of its cell (`dp × dp` around it) inside the
    /// canopy (module doc: particle cells); without this, each particle is a point.
    pub fn with_particle_size(mut self, dp: f64) -> Self {
        self.half = 0.5 * dp;
        for r in &mut self.reports {
            r.particle_cell = dp;
        }
        self
    }

    /// Whether any patch exists.
    pub fn is_empty(&self) -> bool {
        self.patches.is_empty()
    }

    /// Drag and added-mass coefficients `(C_h, C_v, M)` at (x, z): horizontal drag `C_h`, drag also
    /// on the vertical `C_v` (the part of `C_h` whose patch has `drag_on_vertical`), added mass M.
    #[inline]
    fn coefficients(&self, x: f64, z: f64) -> (f64, f64, f64) {
        let (mut ch, mut cv, mut m) = (0.0, 0.0, 0.0);
        let d = self.half;
        if x + d < self.x_lo || x - d >= self.x_hi {
            return (ch, cv, m);
        }
        let s = z - (self.bed)(x);
        for p in &self.patches {
            let fx = inside(x, d, p.x_start, p.x_end);
            if fx == 0.0 {
                continue;
            }
            for l in &p.layers {
                let f = fx * inside(s, d, l.z_min, l.z_max);
                if f > 0.0 {
                    ch += f * l.c;
                    m += f * l.m;
                    if p.vertical {
                        cv += f * l.c;
                    }
                }
            }
        }
        (ch, cv, m)
    }

    /// The drag coefficient `Σ f C` of patch `k` at (x, z) (the cell fraction `f` inside each
    /// layer; module doc).
    fn patch_coefficient(&self, k: usize, x: f64, z: f64) -> f64 {
        let p = &self.patches[k];
        let d = self.half;
        let fx = inside(x, d, p.x_start, p.x_end);
        if fx == 0.0 {
            return 0.0;
        }
        let s = z - (self.bed)(x);
        p.layers
            .iter()
            .map(|l| fx * inside(s, d, l.z_min, l.z_max) * l.c)
            .sum()
    }

    /// The power [W per m of width] the drag of patch `k` takes from fluid particles of mass `m`
    /// at (`x`, `z`) with velocities (`u`, `w`): `Σ m C |u|³` (`|u_x|³`, or `|U|³` with
    /// `drag_on_vertical`), the rate of the module doc's term before its linearisation; summed in
    /// index order.
    pub fn particle_power(
        &self,
        k: usize,
        x: &[f64],
        z: &[f64],
        u: &[f64],
        w: &[f64],
        m: f64,
    ) -> f64 {
        let p = &self.patches[k];
        let (lo, hi) = (p.x_start - self.half, p.x_end + self.half);
        let mut sum = 0.0;
        for i in 0..x.len() {
            if x[i] <= lo || x[i] >= hi {
                continue;
            }
            let c = self.patch_coefficient(k, x[i], z[i]);
            if c > 0.0 {
                sum += m * c * cube_speed(p.vertical, u[i], w[i]);
            }
        }
        sum
    }

    /// The power [W per m of width] of patch `k`'s drag integrated over its canopy from a
    /// velocity field, `∫ ρ C |u|³ dA` (the midpoint rule on a grid of step ≤ `step` fitted to
    /// each layer and to the patch's length; `velocity(x, z)` may return NaN where there is no
    /// water, which counts as no flow).
    pub fn field_power(
        &self,
        k: usize,
        rho: f64,
        step: f64,
        velocity: impl Fn(f64, f64) -> (f64, f64),
    ) -> f64 {
        let p = &self.patches[k];
        let nx = ((p.x_end - p.x_start) / step).ceil().max(1.0) as usize;
        let dx = (p.x_end - p.x_start) / nx as f64;
        let mut sum = 0.0;
        for l in &p.layers {
            let nz = ((l.z_max - l.z_min) / step).ceil().max(1.0) as usize;
            let dz = (l.z_max - l.z_min) / nz as f64;
            for i in 0..nx {
                let x = p.x_start + (i as f64 + 0.5) * dx;
                let bed = (self.bed)(x);
                for j in 0..nz {
                    let (u, w) = velocity(x, bed + l.z_min + (j as f64 + 0.5) * dz);
                    let q = cube_speed(p.vertical, u, w);
                    if q.is_finite() {
                        sum += rho * l.c * q * dx * dz;
                    }
                }
            }
        }
        sum
    }

    /// Whether any layer has an added mass (`cm > 0`).
    pub fn has_inertia(&self) -> bool {
        self.patches
            .iter()
            .any(|p| p.layers.iter().any(|l| l.m > 0.0))
    }

    /// The added-mass factors `(1 + M_x, 1 + M_z)` at (x, z) for the horizontal and the vertical
    /// acceleration: `M_x` of every patch, `M_z` of those with `drag_on_vertical` (1 outside the
    /// canopy; module doc, *Inertia*).
    pub fn inertia_factors(&self, x: f64, z: f64) -> (f64, f64) {
        let (mut mx, mut mz) = (0.0, 0.0);
        let d = self.half;
        if x + d <= self.x_lo || x - d >= self.x_hi {
            return (1.0, 1.0);
        }
        let s = z - (self.bed)(x);
        for p in &self.patches {
            let fx = inside(x, d, p.x_start, p.x_end);
            if fx == 0.0 {
                continue;
            }
            for l in &p.layers {
                let m = fx * inside(s, d, l.z_min, l.z_max) * l.m;
                mx += m;
                if p.vertical {
                    mz += m;
                }
            }
        }
        (1.0 + mx, 1.0 + mz)
    }

    /// Apply the semi-implicit drag for one step `dt` to the fluid particles at (`x`, `z`) with
    /// velocities (`u`, `w`) (module doc). Particles outside every canopy are not written.
    ///
    /// Where patches with and without `drag_on_vertical` overlap, the horizontal component feels
    /// all of them (with |u_x| from the horizontal-only part and the speed from the other) —
    /// implemented as one factor per component: `u ← u/(1 + dt (C_hx |u| + C_v |U|)/(1 + M))`.
    pub fn apply(&self, x: &[f64], z: &[f64], u: &mut [f64], w: &mut [f64], dt: f64) {
        assert!(
            x.len() == z.len() && z.len() == u.len() && u.len() == w.len(),
            "VegetationDrag::apply: slices of different lengths"
        );
        if self.patches.is_empty() {
            return;
        }
        for i in 0..x.len() {
            let xi = x[i];
            if xi < self.x_lo || xi >= self.x_hi {
                continue;
            }
            let (ch, cv, m) = self.coefficients(xi, z[i]);
            if ch == 0.0 {
                continue;
            }
            let ui = u[i];
            let wi = w[i];
            let inv = 1.0 / (1.0 + m);
            if cv == 0.0 {
                u[i] = ui / (1.0 + dt * ch * ui.abs() * inv);
            } else {
                let speed = (ui * ui + wi * wi).sqrt();
                let horizontal_only = ch - cv;
                u[i] = ui / (1.0 + dt * (horizontal_only * ui.abs() + cv * speed) * inv);
                w[i] = wi / (1.0 + dt * cv * speed * inv);
            }
        }
    }

    /// Per-patch figures for the run summary.
    pub fn report(&self) -> Vec<PatchReport> {
        self.reports.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::flume::Flume;
    use crate::case::vegetation::PatchFile;

    fn flume() -> Flume {
        Flume {
            length: 30.0,
            depth: 0.4,
            wall_height: 2.0 * 0.4,
            bed: vec![(0.0, 0.0)],
            damping: None,
        }
    }

    fn patch(toml: &str) -> Patch {
        let f: PatchFile = toml::from_str(toml).unwrap();
        f.validate(0, &flume(), None).unwrap()
    }

    fn simple() -> Patch {
        patch("x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 1.95\n")
    }

    /// Particles on a grid around the patch, with velocities of both signs.
    fn grid() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut x, mut z, mut u, mut w) = (vec![], vec![], vec![], vec![]);
        for i in 0..300 {
            for j in 0..40 {
                x.push(8.0 + 0.025 * i as f64 + 0.001);
                z.push(0.005 + 0.01 * j as f64);
                u.push(0.3 * ((i * 7 + j * 3) as f64).sin());
                w.push(0.1 * ((i * 5 + j * 11) as f64).cos());
            }
        }
        (x, z, u, w)
    }

    /// With particle cells, the drag coefficient summed over a lattice of particles (rows at
    /// (j + ½) dp above the bed, as the flume fills it) times dp² is the canopy's area
    /// `C (x_end − x_start) height` exactly, wherever the canopy top falls between the rows
    /// (heights 2.3, 2.55, 2.8 dp) and the columns fall relative to its edges (shifted by 0, dp/4,
    /// dp/2), on a flat bed and on a slope; a point test misses up to a row.
    #[test]
    fn particle_cells_give_the_canopy_area_on_any_lattice() {
        let dp = 0.02;
        let c = 0.5 * 1.95 * 500.0 * 0.01;
        for slope in [0.0, 0.05] {
            for (top, shift) in [(2.3, 0.0), (2.55, 0.25), (2.8, 0.5), (2.3, 0.5)] {
                let hc = top * dp;
                let p = patch(&format!(
                    "x_start = 0.5\nx_end = 0.8\nheight = {hc}\nn = 500.0\nb = 0.01\ncd = 1.95\n"
                ));
                let drag = VegetationDrag::new(std::slice::from_ref(&p), move |x| slope * x)
                    .with_particle_size(dp);
                let point = VegetationDrag::new(&[p], move |x| slope * x);
                let (mut sum, mut sum_point) = (0.0, 0.0);
                for i in 0..60 {
                    let x = 0.4 + (i as f64 + shift) * dp;
                    for j in 0..10 {
                        let z = slope * x + (j as f64 + 0.5) * dp;
                        sum += drag.coefficients(x, z).0 * dp * dp;
                        sum_point += point.coefficients(x, z).0 * dp * dp;
                    }
                }
                let want = c * 0.3 * hc;
                assert!(
                    (sum / want - 1.0).abs() < 1e-9,
                    "slope {slope} top {top} dp, shift {shift}: {sum} vs {want}"
                );
                if top == 2.3 {
                    assert!(
                        (sum_point / want - 1.0).abs() > 0.05,
                        "the point test: {sum_point}"
                    );
                }
            }
        }
    }

    /// Particles outside the patches (in x) and above the canopy keep their velocities bitwise;
    /// those inside are damped, never reversed.
    #[test]
    fn outside_and_above_untouched_bitwise() {
        let drag = VegetationDrag::new(&[simple()], |_| 0.0);
        let (x, z, u0, w0) = grid();
        let (mut u, mut w) = (u0.clone(), w0.clone());
        drag.apply(&x, &z, &mut u, &mut w, 1e-3);
        let mut inside = 0;
        for i in 0..x.len() {
            let in_canopy = x[i] >= 10.0 && x[i] < 15.0 && z[i] < 0.15;
            if in_canopy {
                inside += 1;
                assert!(u[i].abs() < u0[i].abs() || u0[i] == 0.0);
                assert!(u[i] * u0[i] >= 0.0);
            } else {
                assert_eq!(u[i].to_bits(), u0[i].to_bits(), "u at ({}, {})", x[i], z[i]);
            }
            // Horizontal-only by default: w untouched everywhere.
            assert_eq!(w[i].to_bits(), w0[i].to_bits());
        }
        assert!(inside > 1000);
    }

    /// The bed function is honoured: on a raised bed, the canopy rises with it.
    #[test]
    fn canopy_follows_the_bed() {
        let drag = VegetationDrag::new(&[simple()], |x| 0.1 * (x - 10.0));
        let (x, z) = (vec![12.0, 12.0, 12.0], vec![0.19, 0.21, 0.36]);
        let (mut u, mut w) = (vec![0.2; 3], vec![0.0; 3]);
        drag.apply(&x, &z, &mut u, &mut w, 0.01);
        // bed(12) = 0.2: z = 0.19 is below the bed (not fluid in practice; s < 0: untouched),
        // 0.21 is inside, 0.36 (s = 0.16) is above the canopy.
        assert_eq!(u[0], 0.2);
        assert!(u[1] < 0.2);
        assert_eq!(u[2], 0.2);
    }

    /// A uniform current under repeated application follows the discrete map exactly, and the
    /// exact solution u(t) = u0/(1 + ½ Cd a u0 t) of du/dt = −½ Cd a u|u| within 1 % for
    /// dt = 1e-3 s (C u0 dt = 2.9e-3), over t = 10 s (u falls to 26 % of u0).
    #[test]
    fn uniform_current_follows_exact_decay() {
        let p = simple();
        let c = 0.5 * 1.95 * 5.0;
        let drag = VegetationDrag::new(&[p], |_| 0.0);
        let u0 = 0.6;
        let dt = 1e-3;
        let x = vec![12.0, 13.0];
        let z = vec![0.05, 0.1];
        let mut u = vec![u0, -u0];
        let mut w = vec![0.0, 0.0];
        let mut map = u0;
        let mut worst: f64 = 0.0;
        for step in 1..=10_000 {
            drag.apply(&x, &z, &mut u, &mut w, dt);
            map /= 1.0 + dt * c * map;
            assert_eq!(u[0].to_bits(), map.to_bits(), "step {step}");
            assert_eq!(
                u[1].to_bits(),
                (-map).to_bits(),
                "sign symmetry at step {step}"
            );
            let t = step as f64 * dt;
            let exact = u0 / (1.0 + c * u0 * t);
            worst = worst.max((u[0] - exact).abs() / exact);
        }
        assert!(worst < 0.01, "worst relative error {worst}");
        assert!(u[0] / u0 < 0.3);
    }

    /// Layers sum (Suzuki et al. 2012): two tiled layers act like one layer of the same Cd a;
    /// a layer's own Cd a applies in its height range only.
    #[test]
    fn layers_sum_and_select_heights() {
        let layered = patch(
            "x_start = 10.0\nx_end = 15.0\n\
             [[layers]]\nz_min = 0.0\nz_max = 0.05\nn = 500.0\nb = 0.01\ncd = 1.0\n\
             [[layers]]\nz_min = 0.05\nz_max = 0.15\nn = 250.0\nb = 0.01\ncd = 2.0\n\
             [[layers]]\nz_min = 0.0\nz_max = 0.15\nn = 100.0\nb = 0.02\ncd = 0.5\n",
        );
        let drag = VegetationDrag::new(&[layered], |_| 0.0);
        let c_low = 0.5 * (1.0 * 5.0 + 0.5 * 2.0);
        let c_high = 0.5 * (2.0 * 2.5 + 0.5 * 2.0);
        let (x, z) = (vec![11.0, 11.0, 11.0, 11.0], vec![0.02, 0.05, 0.1, 0.15]);
        let mut u = vec![0.4; 4];
        let mut w = vec![0.0; 4];
        let dt = 0.01;
        drag.apply(&x, &z, &mut u, &mut w, dt);
        assert_eq!(u[0], 0.4 / (1.0 + dt * c_low * 0.4));
        assert_eq!(u[1], 0.4 / (1.0 + dt * c_high * 0.4)); // z = 0.05 belongs to the upper layer
        assert_eq!(u[2], 0.4 / (1.0 + dt * c_high * 0.4));
        assert_eq!(u[3], 0.4); // the canopy top is exclusive
    }

    /// An emergent canopy (height ≥ depth) damps the whole water column, crests included.
    #[test]
    fn emergent_canopy_damps_whole_column() {
        let p =
            patch("x_start = 10.0\nx_end = 15.0\nheight = 0.6\nn = 500.0\nb = 0.01\ncd = 1.0\n");
        assert!(p.emergent);
        let drag = VegetationDrag::new(&[p], |_| 0.0);
        let z: Vec<f64> = (0..50).map(|j| 0.005 + 0.01 * j as f64).collect(); // up to 0.495 > SWL
        let x = vec![12.0; z.len()];
        let mut u = vec![0.3; z.len()];
        let mut w = vec![0.0; z.len()];
        drag.apply(&x, &z, &mut u, &mut w, 0.01);
        let expect = 0.3 / (1.0 + 0.01 * 0.5 * 5.0 * 0.3);
        assert!(u.iter().all(|&v| v == expect));
    }

    /// With drag_on_vertical both components are damped with |u| the speed.
    #[test]
    fn vertical_drag_uses_speed() {
        let p = patch("x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 2.0\ndrag_on_vertical = true\n");
        let drag = VegetationDrag::new(&[p], |_| 0.0);
        let (mut u, mut w) = (vec![0.3], vec![-0.4]);
        drag.apply(&[11.0], &[0.1], &mut u, &mut w, 0.01);
        let f = 1.0 + 0.01 * 5.0 * 0.5;
        assert_eq!(u[0], 0.3 / f);
        assert_eq!(w[0], -0.4 / f);
    }

    /// Inertia (cm) and porosity enter as documented: u/(1 + dt C|u|/(1+M)), C = ½Cd a/n³,
    /// M = cm φ/n², φ = N π b²/4.
    #[test]
    fn inertia_and_porosity() {
        let p = patch("x_start = 10.0\nx_end = 15.0\nheight = 0.15\nn = 500.0\nb = 0.01\ncd = 2.0\ncm = 1.5\nporosity = 0.9\n");
        let drag = VegetationDrag::new(&[p], |_| 0.0);
        let phi = 500.0 * std::f64::consts::PI * 0.01 * 0.01 / 4.0;
        let m = 1.5 * phi / 0.81;
        let c = 0.5 * 2.0 * 5.0 / 0.729;
        let (mut u, mut w) = (vec![0.3], vec![0.0]);
        drag.apply(&[11.0], &[0.1], &mut u, &mut w, 0.01);
        assert!((u[0] - 0.3 / (1.0 + 0.01 * c * 0.3 / (1.0 + m))).abs() < 1e-16);
        let (fx, fz) = drag.inertia_factors(11.0, 0.1);
        assert!((fx - (1.0 + m)).abs() < 1e-16);
        assert_eq!(fz, 1.0, "horizontal-only patch: no vertical added mass");
        assert_eq!(drag.inertia_factors(11.0, 0.2), (1.0, 1.0));
    }

    /// Same input → same bits, whether applied to the whole set or chunk by chunk (as two threads
    /// would), since every particle is updated independently.
    #[test]
    fn chunked_application_is_bitwise_identical() {
        let drag = VegetationDrag::new(&[simple()], |_| 0.0);
        let (x, z, u0, w0) = grid();
        let (mut u1, mut w1) = (u0.clone(), w0.clone());
        drag.apply(&x, &z, &mut u1, &mut w1, 2e-3);
        let (mut u2, mut w2) = (u0, w0);
        let half = x.len() / 2 + 17;
        let (ua, ub) = u2.split_at_mut(half);
        let (wa, wb) = w2.split_at_mut(half);
        drag.apply(&x[..half], &z[..half], ua, wa, 2e-3);
        drag.apply(&x[half..], &z[half..], ub, wb, 2e-3);
        assert!(u1.iter().zip(&u2).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(w1.iter().zip(&w2).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn report_carries_a_and_cd() {
        let drag = VegetationDrag::new(&[simple()], |_| 0.0);
        let r = drag.report();
        assert_eq!(r.len(), 1);
        assert_eq!(
            (r[0].a, r[0].cd, r[0].x_start, r[0].x_end),
            (5.0, 1.95, 10.0, 15.0)
        );
        assert!(r[0].re.is_none());
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json[0]["layers"][0]["a"], 5.0);
    }
}

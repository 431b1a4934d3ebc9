//! Integration tests: vegetation (see tests.rs for the list).
//!
//! Through the solver's time step: a uniform current decelerating under
//! the canopy drag follows the exact solution of the drag law.

use meadow::case::flume::{Diffusion, Flume, Numerics};
use meadow::case::vegetation::PatchFile;
use meadow::sph::integrator::{Clock, Simulation};
use meadow::sph::neighbours::Grid;
use meadow::sph::particles::{FluidRegion, Particles};
use meadow::sph::vegetation::VegetationDrag;

/// A uniform current decelerating in a vegetated channel follows `u(t) = u₀/(1 + ½ Cd a u₀ t)`,
/// the exact solution of `du/dt = −½ Cd a u|u|` (`docs/vegetation-theory.md` §1; Dalrymple et al. 1984's
/// drag law), within 1 % — here through [`Simulation::step`], i.e. with the drag hook where the
/// symplectic step applies it (after the corrector's kick, before the final drift).
///
/// Why this is the periodic channel of the issue: the solver has no periodic boundaries, but what
/// a periodic channel buys is a flow with no gradients — every particle moves at the same u, so
/// the pressure (uniform density ρ0 ⇒ p = 0 by the Tait EOS), the artificial viscosity (∝ u_ab·r_ab
/// = 0), the continuity term (∝ u_ab = 0) and the density diffusion (switched off; δ-SPH of a
/// uniform density is zero anyway) all vanish. A free block of fluid particles away from any wall
/// has exactly that: no boundary particles, every pair at zero relative velocity. Gravity (built
/// into the solver) only adds the same vertical velocity to every particle, which the horizontal
/// drag does not see (`|u| = |u_x|`, drag on the horizontal only), so the block stays uniform
/// (checked) and its u obeys the ODE. The patch covers the block for the whole run (the drag's
/// bed is put well below the falling block and the canopy is taller than its fall).
#[test]
fn uniform_current_decelerates_as_the_drag_law() {
    let (cd, n, b, u0) = (1.0, 1000.0, 0.02, 0.5);
    let c = 0.5 * cd * n * b; // ½ Cd a [1/m], a = N b = 20 /m
    let flume = Flume {
        length: 1.0,
        depth: 0.5,
        wall_height: 0.6,
        bed: vec![(0.0, 0.0)],
        damping: None,
    };
    let num = Numerics {
        diffusion: Diffusion::None,
        ..Numerics::default()
    };
    let dp = 0.05;
    let mut sim = Simulation::new(&flume, dp, 3, &num, FluidRegion::BelowSwl, None, 0.0);
    // A free 8 × 8 block, no boundary particles, in a domain large enough for its fall.
    let mut p = Particles::default();
    for i in 0..8 {
        for j in 0..8 {
            p.x.push(0.3 + dp * i as f64);
            p.z.push(0.1 + dp * j as f64);
            p.u.push(u0);
            p.w.push(0.0);
            p.rho.push(num.rho0);
            p.id.push((8 * i + j) as u32);
            p.kind.push(0);
            p.xrest.push(0.0);
            p.gdx.push(0.0);
            p.gdz.push(0.0);
        }
    }
    assert!(
        p.len() < sim.p.len(),
        "the block must fit the solver's scratch sizes"
    );
    sim.grid = Grid::new(-1.0, 3.0, -5.0, 2.0, 2.0 * sim.par.h);
    sim.restore(
        p,
        Clock {
            t: 0.0,
            step: 0,
            dt: 0.0,
        },
    );
    // One patch over the whole flume, canopy 10 m tall over a bed put at z = −5 m.
    let patch: PatchFile = toml::from_str(&format!(
        "x_start = 0.0\nx_end = 1.0\nheight = 10.0\nn = {n}\nb = {b}\ncd = {cd}\n"
    ))
    .unwrap();
    let patch = patch.validate(0, &flume, None).unwrap();
    sim.vegetation = Some(VegetationDrag::new(&[patch], |_| -5.0));

    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for t_check in [0.05, 0.1, 0.2, 0.3, 0.4] {
        while sim.clock.t < t_check {
            sim.step().unwrap();
        }
        let t = sim.clock.t;
        let exact = u0 / (1.0 + c * u0 * t);
        let p = &sim.p;
        let u_first = p.u[p.nb];
        for i in p.nb..p.len() {
            assert_eq!(
                p.u[i], u_first,
                "the block stays uniform (particle {i}, t = {t})"
            );
            assert!(p.x[i] > 0.0 && p.x[i] < 1.0, "the block left the patch");
        }
        let err = (u_first - exact).abs() / exact;
        worst = worst.max(err);
        checked += 1;
        assert!(
            err < 0.01,
            "t = {t}: u = {u_first}, exact u0/(1 + ½Cd a u0 t) = {exact}, error {err}"
        );
    }
    // By t = 0.4 s the current has slowed to a third: the test sees the drag, not noise.
    assert!(sim.p.u[sim.p.nb] < 0.4 * u0);
    assert_eq!(checked, 5);
    eprintln!("uniform current under drag: worst relative error {worst:.2e} over 0.4 s");
}

/// The Morison inertia acts on the whole acceleration, not only on the drag (Suzuki et al. 2019:
/// `(1 + M) du/dt = a − C u|u|`): a free block of fluid (no walls, so the only other
/// acceleration is gravity) falling through a canopy with `drag_on_vertical` and `cm = 1`
/// (M = cm N π b²/4 = 0.314) falls as `w = −g t/(1 + M)` (drag negligible, Cd a = 2·10⁻⁵ /m),
/// within 0.5 %, where without the added mass it would fall as `−g t`.
#[test]
fn added_mass_slows_the_whole_acceleration() {
    let flume = Flume {
        length: 1.0,
        depth: 0.5,
        wall_height: 0.6,
        bed: vec![(0.0, 0.0)],
        damping: None,
    };
    let num = Numerics {
        diffusion: Diffusion::None,
        ..Numerics::default()
    };
    let dp = 0.05;
    let mut sim = Simulation::new(&flume, dp, 3, &num, FluidRegion::BelowSwl, None, 0.0);
    let mut p = Particles::default();
    for i in 0..8 {
        for j in 0..8 {
            p.x.push(0.3 + dp * i as f64);
            p.z.push(0.1 + dp * j as f64);
            p.u.push(0.0);
            p.w.push(0.0);
            p.rho.push(num.rho0);
            p.id.push((8 * i + j) as u32);
            p.kind.push(0);
            p.xrest.push(0.0);
            p.gdx.push(0.0);
            p.gdz.push(0.0);
        }
    }
    sim.grid = Grid::new(-1.0, 3.0, -5.0, 2.0, 2.0 * sim.par.h);
    sim.restore(
        p,
        Clock {
            t: 0.0,
            step: 0,
            dt: 0.0,
        },
    );
    let (n, b, cm) = (1000.0, 0.02, 1.0);
    let patch: PatchFile = toml::from_str(&format!(
        "x_start = 0.0\nx_end = 1.0\nheight = 10.0\nn = {n}\nb = {b}\ncd = 1e-6\ncm = {cm}\ndrag_on_vertical = true\n"
    ))
    .unwrap();
    let patch = patch.validate(0, &flume, None).unwrap();
    sim.vegetation = Some(VegetationDrag::new(&[patch], |_| -5.0));
    let m = cm * n * std::f64::consts::PI * b * b / 4.0;
    while sim.clock.t < 0.2 {
        sim.step().unwrap();
    }
    let t = sim.clock.t;
    let w = sim.p.w[sim.p.nb];
    let exact = -meadow::G * t / (1.0 + m);
    eprintln!("block under added mass: w = {w:.5} m/s at t = {t:.4}, -g t/(1+M) = {exact:.5}");
    assert!((w / exact - 1.0).abs() < 0.005, "w = {w}, exact {exact}");
}

/// Runs the case `text` (quietly, in a temporary folder named `tag`) and returns the time means
/// over 3 s to its end of its drag-power gauge `veg`: (on the particles, from the field).
fn run_drag_power(text: &str, tag: &str) -> (f64, f64) {
    let case = meadow::case::CaseFile::from_toml(text)
        .unwrap()
        .validate(tag)
        .unwrap();
    let dir = std::env::temp_dir().join(format!("meadow_{tag}"));
    let opts = meadow::run::RunOptions {
        quiet: true,
        ..Default::default()
    };
    meadow::run::run_case(&case, &dir, &opts).unwrap();
    let pf = mean_drag_power(&dir, "veg", 3.0);
    let _ = std::fs::remove_dir_all(&dir);
    pf
}

/// Time-mean columns `name_particles` and `name_field` of a drag-power gauge over `[t0, ∞)`.
fn mean_drag_power(dir: &std::path::Path, name: &str, t0: f64) -> (f64, f64) {
    let text = std::fs::read_to_string(dir.join("gauges.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |c: &str| head.iter().position(|h| *h == c).unwrap();
    let (ip, iff) = (
        col(&format!("{name}_particles")),
        col(&format!("{name}_field")),
    );
    let (mut sp, mut sf, mut n) = (0.0, 0.0, 0);
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        if v[0] >= t0 {
            sp += v[ip];
            sf += v[iff];
            n += 1;
        }
    }
    (sp / n as f64, sf / n as f64)
}

/// A thin canopy on a slope receives the drag work of the flow it stands in: regular waves
/// (H 0.03 m, T 1.2 s, h 0.2 m, dp 0.02 m) over a 1:20 slope with a canopy 2.3 dp tall. The
/// power the particles' drag takes, time-averaged over 3–6 s, is within 10 % of `∫ ½ρ Cd a |u|³`
/// over the canopy computed from the flume's own (interpolated) velocity field,
/// and moving the canopy top by dp/2 relative to the particle rows (2.8 dp) changes that ratio by
/// less than 3 % — the canopy's drag does not depend on where the rows fall. Numerics: mDBC walls
/// with free slip, coefh 2.0, `canopy_cells = true` (particle-cell fractions, the default).
/// On a slope the rows' heights above the bed vary along the canopy, so particles as points
/// (`canopy_cells = false`) pass this too (ratios 1.041 and 1.052 measured); the flat-bed test
/// below is the one that tells the two apart.
#[test]
fn thin_canopy_receives_the_drag_work_of_its_flow() {
    let dp = 0.02;
    let mut ratios = Vec::new();
    for top in [2.3, 2.8] {
        let text = format!(
            r#"
            [flume]
            length = 3.0
            depth = 0.2
            damping = {{ x_start = 2.4 }}
            beach = [{{ x_start = 1.0, slope = 0.05 }}]
            [particles]
            dp = {dp}
            [numerics]
            coefsound = 10.0
            boundary = "mdbc"
            coefh = 2.0
            canopy_cells = true
            [wavemaker]
            kind = "regular"
            height = 0.03
            period = 1.2
            ramp = 1.2
            [run]
            duration = 6.0
            [[vegetation]]
            x_start = 1.2
            x_end = 2.0
            height = {hc}
            n = 1000.0
            b = 0.005
            cd = 1.0
            [[gauges]]
            name = "veg"
            kind = "drag_power"
            patch = 0
            "#,
            hc = top * dp
        );
        let (p, f) = run_drag_power(&text, &format!("thin_canopy_{top}"));
        eprintln!(
            "canopy {top} dp: drag power on particles {p:.4e} W/m, field {f:.4e} W/m, ratio {:.4}",
            p / f
        );
        assert!(
            f > 0.0 && (p / f - 1.0).abs() < 0.10,
            "canopy {top} dp: {p} vs {f}"
        );
        ratios.push(p / f);
    }
    assert!(
        (ratios[1] / ratios[0] - 1.0).abs() < 0.03,
        "ratios {ratios:?}"
    );
}

/// Drag power on the particles against `∫ ½ρ Cd a |u|³` over the canopy from the flume's own
/// velocity field (time means over 3–6 s) of a thin layer `[z0, z0 + 2.3 dp)` above a flat bed
/// (regular waves H 0.03 m, T 1.2 s, h 0.2 m, dp 0.02 m), with particle cells or points.
fn flat_layer_drag_ratio(z0_dp: f64, cells: bool) -> f64 {
    let dp = 0.02;
    let text = format!(
        r#"
        [flume]
        length = 3.0
        depth = 0.2
        damping = {{ x_start = 2.4 }}
        [particles]
        dp = {dp}
        [numerics]
        coefsound = 10.0
        canopy_cells = {cells}
        [wavemaker]
        kind = "regular"
        height = 0.03
        period = 1.2
        ramp = 1.2
        [run]
        duration = 6.0
        [[vegetation]]
        x_start = 1.0
        x_end = 2.0
        height = {top}
        [[vegetation.layers]]
        z_min = {z0}
        z_max = {top}
        n = 1000.0
        b = 0.005
        cd = 1.0
        [[gauges]]
        name = "veg"
        kind = "drag_power"
        patch = 0
        "#,
        z0 = z0_dp * dp,
        top = (z0_dp + 2.3) * dp
    );
    let (p, f) = run_drag_power(&text, &format!("thin_layer_{z0_dp}_{cells}"));
    eprintln!(
        "layer [{z0_dp}, {}) dp, cells {cells}: particles {p:.4e} W/m, field {f:.4e} W/m, ratio {:.4}",
        z0_dp + 2.3,
        p / f
    );
    assert!(f > 0.0, "no drag work in the field");
    p / f
}

/// Issue 14 item 4 on a flat bed, where the rows' heights above the bed are the same all along
/// the canopy: a layer 2.3 dp thick, and the same layer shifted up by dp/2 relative to the
/// particle rows, each receive their flow's drag work within 10 %, and the shift changes that
/// by less than 3 % — with particle cells (the default). As points the shift takes the layer
/// from 2 rows to 3 (rows at 0.5, 1.5, 2.5 dp above the bed): the control asserts that this
/// configuration does tell the two apart (the ratio moves by more than 20 %).
#[test]
fn thin_canopy_drag_does_not_depend_on_where_the_rows_fall() {
    let low = flat_layer_drag_ratio(0.0, true);
    let high = flat_layer_drag_ratio(0.5, true);
    for r in [low, high] {
        assert!((r - 1.0).abs() < 0.10, "cells: ratio {r}");
    }
    assert!((high / low - 1.0).abs() < 0.03, "cells: {low} -> {high}");
    let low_p = flat_layer_drag_ratio(0.0, false);
    let high_p = flat_layer_drag_ratio(0.5, false);
    assert!(
        (high_p / low_p - 1.0).abs() > 0.20,
        "points: {low_p} -> {high_p} (the control no longer discriminates)"
    );
}

//! Integration tests: vegetation (see tests.rs for the list).
//!
//! Issue 5's first must-show through the solver's time step: a uniform current decelerating under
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

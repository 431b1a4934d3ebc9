//! Integration tests: steady nonlinear waves by the stream-function method
//! (`meadow::theory::stream`, Fenton 1988). References independent of the code: linear theory in
//! the small-amplitude limit, Stokes' second-order harmonic and third-order celerity (the error
//! must fall as the next power of the wave steepness), the second-order mass flux E/c that the
//! return current of a closed flume carries back, the surface conditions between the collocation
//! points, Fenton's (1990) highest-wave fit, and Dalrymple et al.'s (1984) linear drag work and
//! E c_g flux in the small-amplitude limit.

use meadow::theory::stream::{
    highest_wave, Canopy, Current, HeightMeasure, StreamError, StreamWave, WaveFamily,
};
use meadow::theory::vegetation::{dissipation_regular, CanopyLayer};
use meadow::theory::{wavenumber, Dispersion};
use std::f64::consts::PI;

const G: f64 = 9.81;
const RHO: f64 = 1000.0;

/// The error `e2` at the smaller amplitude is below `bound`, and halving the amplitude divided the
/// error by a factor in `ratio` (2^order for an error of that order).
fn assert_order(e1: f64, e2: f64, bound: f64, ratio: std::ops::Range<f64>, what: &str) {
    assert!(e2.abs() < bound, "{what}: {e2}");
    let r = e1 / e2;
    assert!(
        ratio.contains(&r),
        "{what}: error ratio {r} outside {ratio:?}"
    );
}

fn solve(h: f64, height: f64, t: f64, current: Current) -> StreamWave {
    StreamWave::solve(h, height, t, current, 24).unwrap()
}

/// H → 0: the wavenumber is linear dispersion's and the velocity is Airy's.
#[test]
fn small_waves_are_linear() {
    let (h, t) = (0.5, 1.5);
    let w = solve(h, 1e-6, t, Current::Eulerian(0.0));
    let k = wavenumber(2.0 * PI / t, h);
    assert!((w.k - k).abs() / k < 1e-9, "k {} vs {k}", w.k);
    let omega = 2.0 * PI / t;
    for z in [-0.45, -0.25, -0.05] {
        let airy = 0.5e-6 * omega * (k * (z + h)).cosh() / (k * h).sinh();
        let u1 = w.u_harmonic(1, z);
        assert!((u1 - airy).abs() / airy < 1e-6, "z {z}: u1 {u1} vs {airy}");
    }
}

/// Stokes' third-order celerity for zero Eulerian current (Fenton 1985, J. Waterway Port Coastal
/// Ocean Eng. 111, in his ε = kH/2 form; it equals Dean & Dalrymple's (1991, Ch. 11)
/// c² = c₀²[1 + (ka)² (9 − 8 cosh² kh + 8 cosh⁴ kh)/(8 sinh⁴ kh)]): c √(k/g) = C0 + ε² C2 with ε = kH/2,
/// C0 = √tanh kh, C2 = C0 (2 + 7S²)/(4(1 − S)²), S = sech 2kh. The stream-function solution must
/// approach it with an error of O(ε⁴): halving H divides the error by about 16.
#[test]
fn celerity_approaches_stokes_third_order() {
    let (h, t) = (0.5, 1.5);
    let err = |height: f64| {
        let w = solve(h, height, t, Current::Eulerian(0.0));
        let kh = w.k * h;
        let eps = 0.5 * w.k * height;
        let s = 1.0 / (2.0 * kh).cosh();
        let c0 = kh.tanh().sqrt();
        let c2 = c0 * (2.0 + 7.0 * s * s) / (4.0 * (1.0 - s) * (1.0 - s));
        let stokes = (c0 + eps * eps * c2) * (G / w.k).sqrt();
        (w.celerity - stokes) / stokes
    };
    let (e1, e2) = (err(0.04), err(0.02));
    eprintln!("Stokes 3 celerity: relative error {e1:.3e} (H 0.04), {e2:.3e} (H 0.02)");
    assert_order(e1, e2, 2e-5, 12.0..20.0, "celerity, O(ε⁴)");
}

/// Stokes' second-order harmonic (Stokes 1847; the G⁺ₙₙ limit of `docs/wave-theory.md` §7):
/// E₂ = (k E₁²/4) cosh kh (2 + cosh 2kh)/sinh³ kh, error O(ε²) relative.
#[test]
fn second_harmonic_approaches_stokes_second_order() {
    let (h, t) = (0.4, 1.6);
    let err = |height: f64| {
        let w = solve(h, height, t, Current::MassTransport(0.0));
        let (k, a) = (w.k, w.eta_harmonic(1));
        let kh = k * h;
        let stokes = 0.25 * k * a * a * kh.cosh() * (2.0 + (2.0 * kh).cosh()) / kh.sinh().powi(3);
        (w.eta_harmonic(2) - stokes) / stokes
    };
    let (e1, e2) = (err(0.02), err(0.01));
    eprintln!("Stokes 2 harmonic: relative error {e1:.3e} (H 0.02), {e2:.3e} (H 0.01)");
    assert_order(e1, e2, 0.02, 3.0..5.0, "second harmonic, O(ε²)");
}

/// A closed flume (no net mass flux) carries the waves' second-order mass flux E/(ρc) =
/// gH²/(8c) back as a uniform Eulerian return current ū_E = −gH²/(8ch) (Longuet-Higgins &
/// Stewart 1964; Dean & Dalrymple 1991 §10.6). With zero Eulerian current the mass-transport
/// velocity is +gH²/(8ch).
#[test]
fn return_current_carries_the_stokes_mass_flux() {
    let (h, t, height) = (0.4, 1.6, 0.01);
    let closed = solve(h, height, t, Current::MassTransport(0.0));
    let open = solve(h, height, t, Current::Eulerian(0.0));
    let expect = G * height * height / (8.0 * closed.celerity * h);
    eprintln!(
        "return current {:.4e}, drift {:.4e}, expected {expect:.4e}",
        closed.mean_eulerian, open.mass_transport
    );
    assert!((closed.mean_eulerian + expect).abs() / expect < 0.02);
    assert!((open.mass_transport - expect).abs() / expect < 0.02);
    assert!(closed.mass_transport.abs() < 1e-12 && open.mean_eulerian.abs() < 1e-12);
}

/// Between the collocation points the solution still satisfies Bernoulli and the kinematic
/// condition (Fenton 1988 §5's check), here for a wave at 60 % of the highest (Fenton 1990), and
/// the crest-to-trough height is the one asked for.
#[test]
fn surface_conditions_hold_between_the_points() {
    let (h, t) = (0.5, 2.0);
    let l = 2.0 * PI / wavenumber(PI, h);
    let height = 0.6 * highest_wave(h, l);
    let w = solve(h, height, t, Current::MassTransport(0.0));
    let res = w.surface_residual(97);
    eprintln!("H {height:.4} m: surface residual {res:.2e}");
    assert!(res < 1e-5, "{res}");
    assert!((w.eta(0.0) - w.eta(PI) - height).abs() < 1e-12);
    assert!((w.crest - w.eta(0.0)).abs() < 1e-12);
}

/// Fenton's (1990) fit to the highest waves tends to Michell's deep-water H/L = 0.1412 and to the
/// solitary wave's H/h = 0.833 (McCowan/Williams), and a wave above it has no solution: the error
/// says so.
#[test]
fn highest_wave_limits_and_the_error_beyond() {
    assert!((highest_wave(1e3, 1.0) - 0.141063).abs() < 1e-3);
    assert!((highest_wave(1.0, 1e6) - 0.833).abs() < 1e-3);
    let (h, t) = (0.5, 2.0);
    let l = 2.0 * PI / wavenumber(PI, h);
    let e =
        StreamWave::solve(h, 1.3 * highest_wave(h, l), t, Current::Eulerian(0.0), 24).unwrap_err();
    assert!(matches!(e, StreamError::NoConvergence { .. }), "{e}");
    assert!(e.to_string().contains("highest steady wave"), "{e}");
    let e = StreamWave::solve(h, -0.1, t, Current::Eulerian(0.0), 24).unwrap_err();
    assert!(e.to_string().contains("`height` = -0.1"), "{e}");
}

/// H → 0: the energy flux is E c_g = ρgH²c_g/8 and the drag work is Dalrymple et al.'s (1984)
/// ε_v, both with a relative error O(H²); the nonlinear-to-Dalrymple decay factor → 1 likewise.
#[test]
fn flux_and_drag_work_tend_to_linear_theory() {
    let (h, t, cd, a, l) = (0.4, 1.6, 1.0, 10.0, 0.24);
    let lin = Dispersion::from_period(t, h);
    let errs = |height: f64| {
        let w = solve(h, height, t, Current::MassTransport(0.0));
        let f = w.energy_flux(RHO) / (0.125 * RHO * G * height * height * lin.group_velocity) - 1.0;
        let layer = CanopyLayer::bottom_mounted(l, cd, a);
        let lin_d = dissipation_regular(RHO, lin.k, h, height, &[layer]);
        let d = w.drag_dissipation(RHO, cd, a, l) / lin_d - 1.0;
        let fam = WaveFamily::closed_flume(h, t);
        let canopy = Canopy { height: l, cd, a };
        let fac = |m, measure| fam.dalrymple_factor(m, measure, &canopy).unwrap().factor;
        let x = fac(2.0 * w.eta_harmonic(1), HeightMeasure::Fundamental) - 1.0;
        let y = fac(height, HeightMeasure::CrestToTrough) - 1.0;
        (f, d, x, y)
    };
    let (f1, d1, x1, y1) = errs(0.01);
    let (f2, d2, x2, y2) = errs(0.005);
    eprintln!(
        "flux {f1:.3e} {f2:.3e}; drag {d1:.3e} {d2:.3e}; factor-1 {x1:.3e} {x2:.3e}, {y1:.3e} {y2:.3e}"
    );
    for (e1, e2) in [(f1, f2), (d1, d2), (x1, x2), (y1, y2)] {
        assert_order(e1, e2, 1e-3, 3.0..5.5, "flux / drag / factor, O(H²)");
    }
}

/// The height whose steady wave has a given fundamental: its fundamental is that one.
#[test]
fn height_for_a_fundamental_round_trips() {
    let (h, t) = (0.4, 1.6);
    let fam = WaveFamily::closed_flume(h, t);
    let height = fam.height_for_fundamental(0.0738).unwrap();
    let w = solve(h, height, t, Current::MassTransport(0.0));
    assert!((2.0 * w.eta_harmonic(1) - 0.0738).abs() < 1e-12);
    assert!(
        height > 0.0738,
        "a crest-to-trough height exceeds its fundamental's: {height}"
    );
}

fn meadow(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_meadow"))
        .args(args)
        .output()
        .unwrap()
}

/// `meadow theory stream --json`: the documented keys; a small wave gives Airy's velocity and a
/// decay factor of 1; a level above the trough and a height above the highest wave are refused
/// with the option, the value and the limit.
#[test]
fn cli_stream_json_and_errors() {
    let out = meadow(&[
        "theory", "stream", "--height", "0.0005", "--period", "1.6", "--depth", "0.4", "--z=-0.3",
        "--canopy", "0.24", "--a", "10", "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "wave",
        "linear",
        "harmonics",
        "ursell",
        "highest_wave",
        "energy_flux",
        "velocity",
        "dalrymple_factor",
    ] {
        assert!(v.get(key).is_some(), "key {key}");
    }
    let lvl = &v["velocity"][0];
    let ratio = lvl["u"][0].as_f64().unwrap() / lvl["airy_same_e1"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() < 1e-4, "{ratio}");
    let f = v["dalrymple_factor"]["fundamental"].as_f64().unwrap();
    assert!((f - 1.0).abs() < 1e-4, "{f}");
    let k = v["wave"]["k"].as_f64().unwrap();
    assert!((k - wavenumber(2.0 * PI / 1.6, 0.4)).abs() < 1e-5 * k);

    let out = meadow(&[
        "theory", "stream", "--height", "0.08", "--period", "1.6", "--depth", "0.4", "--z=0.1",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("--z = 0.1: must be below the trough"),
        "{err}"
    );
    let out = meadow(&[
        "theory", "stream", "--height", "0.5", "--period", "1.6", "--depth", "0.4",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("highest steady wave"),
        "{err}"
    );
}

/// For small waves the integrated nonlinear energy balance is Dalrymple's hyperbola
/// H₀/(1 + α̃x) (to O(H²)); for the case-c wave it decays more slowly than α̃ × the factor at H₀
/// would say, because the wave becomes more linear as it decays: the fitted β lies between α̃ ×
/// factor(H₀) and α̃.
#[test]
fn integrated_decay_is_dalrymple_for_small_waves() {
    let (h, t) = (0.4, 1.6);
    let fam = WaveFamily::closed_flume(h, t);
    let canopy = Canopy {
        height: 0.24,
        cd: 1.0,
        a: 10.0,
    };
    let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
    let k = wavenumber(2.0 * PI / t, h);
    let layer = CanopyLayer::bottom_mounted(0.24, 1.0, 10.0);
    let beta_of = |h0: f64| {
        let hs = fam
            .decay_heights(h0, HeightMeasure::Fundamental, &canopy, &xs)
            .unwrap();
        let xi = &xs[1..];
        let y: Vec<f64> = hs[1..].iter().map(|v| h0 / v - 1.0).collect();
        let beta = xi.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>()
            / xi.iter().map(|a| a * a).sum::<f64>();
        let alpha = meadow::theory::vegetation::dalrymple_alpha(k, h, h0, &[layer]);
        (hs, beta, alpha)
    };
    // Small wave: within 0.2 % of the hyperbola everywhere.
    let (hs, _, alpha) = beta_of(0.005);
    for (x, v) in xs.iter().zip(&hs) {
        let d = 0.005 / (1.0 + alpha * x);
        assert!((v - d).abs() / d < 2e-3, "x {x}: {v} vs {d}");
    }
    // The case-c wave: bracketed.
    let (_, beta, alpha) = beta_of(0.0738);
    let f0 = fam
        .dalrymple_factor(0.0738, HeightMeasure::Fundamental, &canopy)
        .unwrap()
        .factor;
    eprintln!(
        "beta {beta:.5}, alpha {alpha:.5}, alpha x factor(H0) {:.5}",
        alpha * f0
    );
    assert!(beta > alpha * f0 && beta < alpha, "{beta} vs {alpha}, {f0}");
}

/// The harness's reference (`validate::references::dalrymple_stream_beta`, fitted at gauge
/// positions that start at an arbitrary x) is Dalrymple's α̃ for a small wave.
#[test]
fn harness_reference_is_dalrymple_for_small_waves() {
    let xs = [3.0, 4.0, 5.0, 6.0, 7.0];
    let canopy = meadow::theory::stream::Canopy {
        height: 0.24,
        cd: 1.0,
        a: 10.0,
    };
    let beta = meadow::validate::references::dalrymple_stream_beta(
        &canopy,
        0.004,
        HeightMeasure::Fundamental,
        1.6,
        0.4,
        &xs,
    )
    .unwrap();
    let k = meadow::theory::Dispersion::from_period(1.6, 0.4).k;
    let layer = meadow::theory::vegetation::CanopyLayer::bottom_mounted(0.24, 1.0, 10.0);
    let alpha = meadow::theory::vegetation::dalrymple_alpha(k, 0.4, 0.004, &[layer]);
    assert!((beta - alpha).abs() / alpha < 2e-3, "{beta} vs {alpha}");
}

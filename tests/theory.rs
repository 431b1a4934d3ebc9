//! Integration tests: theory (see tests.rs for the list) — the `meadow theory` calculators, the
//! vegetation damping closed forms (Dalrymple et al. 1984; Mendez & Losada 2004; Suzuki et al.
//! 2012 layers) and the published Cd relations. References: the numerical check value of the
//! the worked value of `docs/vegetation-theory.md` §2, limits and identities of the formulas, an energy balance integrated
//! numerically from linear velocity profiles (not from the closed form), the Anderson & Smith
//! cases' dispersion column, and each relation written out by hand from
//! `data/cd_relations/relations.csv`.

use meadow::theory::cd::{luhar_nepf_effective_height, CdRelation, WaveVegConditions};
use meadow::theory::vegetation::{
    dalrymple_alpha, decay, depth_factor, dissipation_rayleigh, dissipation_regular, layer_sum,
    mendez_losada_beta, CanopyLayer, DecayInput, DecayModel,
};
use meadow::theory::wavenumber;
use std::f64::consts::PI;
use std::process::Command;

const G: f64 = 9.81;
const RHO: f64 = 1000.0;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The worked case of `docs/vegetation-theory.md` §2: h = 0.4 m, T = 2 s, H0 = 0.2 m, b = 0.01 m, N = 500 /m²,
/// l = 0.15 m, Cd = 1.95.
fn note_case() -> (f64, f64, f64, [CanopyLayer; 1]) {
    let h = 0.4;
    let k = wavenumber(2.0 * PI / 2.0, h);
    (
        h,
        k,
        0.2,
        [CanopyLayer::bottom_mounted(0.15, 1.95, 500.0 * 0.01)],
    )
}

// ---------------------------------------------------------------------------------------------
// Vegetation damping closed forms
// ---------------------------------------------------------------------------------------------

/// The numerical check value 0.158892 1/m of `docs/vegetation-theory.md` §2 (printed to 6 digits).
#[test]
fn dalrymple_note_check_value() {
    let (h, k, h0, layers) = note_case();
    let alpha = dalrymple_alpha(k, h, h0, &layers);
    assert!((alpha - 0.158892).abs() < 5e-7, "alpha = {alpha}");
}

/// The same value through the suspended-canopy form coded with sinh 3y (Zhu et al.; `docs/vegetation-theory.md` §2):
/// kD = Cd b N k/(9π) (9 sinh k(d2+d3) − 9 sinh k d3 + sinh 3k(d2+d3) − sinh 3k d3) /
/// (sinh kh (2kh + sinh 2kh)), α̃ = kD H0 — for d3 = 0 and for a suspended canopy d3 = 0.1 m.
#[test]
fn dalrymple_equals_sinh3y_form_bottom_and_suspended() {
    let (h, k, h0, _) = note_case();
    let (cd, b, n) = (1.95, 0.01, 500.0);
    for (d3, d2) in [(0.0f64, 0.15f64), (0.1, 0.15), (0.05, 0.3), (0.2, 0.5)] {
        let top = (d2 + d3).min(h);
        let bot = d3.min(h);
        let kd = cd * b * n * k / (9.0 * PI)
            * (9.0 * (k * top).sinh() - 9.0 * (k * bot).sinh() + (3.0 * k * top).sinh()
                - (3.0 * k * bot).sinh())
            / ((k * h).sinh() * (2.0 * k * h + (2.0 * k * h).sinh()));
        let ours = dalrymple_alpha(k, h, h0, &[CanopyLayer::suspended(d3, d2, cd, b * n)]);
        assert!(
            rel(ours, kd * h0) < 1e-13,
            "d3={d3} d2={d2}: {ours} vs {}",
            kd * h0
        );
    }
}

/// Emergent limit: with l = h (and l > h, clipped) F(kh)/sinh kh = sinh² kh + 3 (`docs/vegetation-theory.md` §2).
#[test]
fn emergent_limit() {
    for (h, t) in [(0.4, 2.0), (1.0, 1.2), (0.3, 4.0)] {
        let k = wavenumber(2.0 * PI / t, h);
        let kh = k * h;
        let expected = 4.0 / (9.0 * PI) * 1.2 * 3.0 * 0.1 * k * ((kh.sinh()).powi(2) + 3.0)
            / ((2.0 * kh).sinh() + 2.0 * kh);
        for l in [h, 1.5 * h, 10.0 * h] {
            let a = dalrymple_alpha(k, h, 0.1, &[CanopyLayer::bottom_mounted(l, 1.2, 3.0)]);
            assert!(rel(a, expected) < 1e-13, "h={h} l={l}: {a} vs {expected}");
        }
    }
}

/// β̃/α̃ = 3√π/4 at equal heights (the Rayleigh mean of H³, `docs/vegetation-theory.md` §3).
#[test]
fn beta_over_alpha() {
    let (h, k, h0, layers) = note_case();
    let r = mendez_losada_beta(k, h, h0, &layers) / dalrymple_alpha(k, h, h0, &layers);
    assert!((r - 3.0 * PI.sqrt() / 4.0).abs() < 1e-14, "{r}");
}

/// Layers that tile a canopy (Suzuki et al. 2012) sum to the single-layer result; an empty
/// layer list damps nothing; a layer above the surface contributes nothing.
#[test]
fn layers_tile_the_canopy() {
    let (h, k, h0, layers) = note_case();
    let one = dalrymple_alpha(k, h, h0, &layers);
    let tiled = [
        CanopyLayer {
            z_min: 0.0,
            z_max: 0.05,
            cd: 1.95,
            a: 5.0,
        },
        CanopyLayer {
            z_min: 0.05,
            z_max: 0.12,
            cd: 1.95,
            a: 5.0,
        },
        CanopyLayer {
            z_min: 0.12,
            z_max: 0.15,
            cd: 1.95,
            a: 5.0,
        },
        CanopyLayer {
            z_min: 0.5,
            z_max: 0.9,
            cd: 1.0,
            a: 10.0,
        },
    ];
    assert!(rel(dalrymple_alpha(k, h, h0, &tiled), one) < 1e-13);
    assert_eq!(layer_sum(k, h, &[]), 0.0);
    // Two species in one height range: Cd a adds.
    let two = [
        CanopyLayer::bottom_mounted(0.15, 1.0, 5.0),
        CanopyLayer::bottom_mounted(0.15, 0.95, 5.0),
    ];
    assert!(rel(dalrymple_alpha(k, h, h0, &two), one) < 1e-13);
}

/// The two published dissipation forms agree: Mendez & Losada's Rayleigh ε_v (SWAN `SVEG`, `docs/vegetation-theory.md` §3)
/// equals (3√π/4) times the regular-wave ε_v at H = Hrms.
#[test]
fn rayleigh_dissipation_is_three_root_pi_over_four_regular() {
    let (h, k, _, layers) = note_case();
    let r = dissipation_rayleigh(RHO, k, h, 0.1, &layers)
        / dissipation_regular(RHO, k, h, 0.1, &layers);
    assert!((r - 3.0 * PI.sqrt() / 4.0).abs() < 1e-13, "{r}");
}

/// Composite Simpson rule on [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let dx = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + i as f64 * dx);
    }
    s * dx / 3.0
}

/// Dissipation per unit bed area of a regular wave of height `height` by quadrature of
/// ½ ρ Cd a |u|³ over the canopy depth and one wave period, u from the linear velocity profile
/// u(s, θ) = (Hσ/2) cosh(ks)/sinh(kh) cos θ. The phase integral is split where cos θ changes sign.
fn eps_quadrature(k: f64, h: f64, height: f64, layers: &[CanopyLayer]) -> f64 {
    let sigma = (G * k * (k * h).tanh()).sqrt();
    let amp = height * sigma / 2.0 / (k * h).sinh();
    let mut total = 0.0;
    for l in layers {
        let (lo, hi) = (l.z_min.min(h), l.z_max.min(h));
        if hi <= lo {
            continue;
        }
        let over_depth = |s: f64| {
            let u = amp * (k * s).cosh();
            let per_phase = |th: f64| (u * th.cos()).abs().powi(3);
            let n = 200;
            (simpson(per_phase, -PI / 2.0, PI / 2.0, n) + simpson(per_phase, PI / 2.0, 1.5 * PI, n))
                / (2.0 * PI)
        };
        total += 0.5 * RHO * l.cd * l.a * simpson(over_depth, lo, hi, 200);
    }
    total
}

/// Integrate d(E c_g)/dx = −ε(H) by RK4 from H0 over `length` with `steps` steps, E = ρgH²/8.
fn rk4_height(
    k: f64,
    h: f64,
    h0: f64,
    length: f64,
    steps: usize,
    eps: &dyn Fn(f64) -> f64,
) -> Vec<(f64, f64)> {
    let sigma = (G * k * (k * h).tanh()).sqrt();
    let cg = sigma / (2.0 * k) * (1.0 + 2.0 * k * h / (2.0 * k * h).sinh());
    let flux_to_h = |f: f64| (8.0 * f / (RHO * G * cg)).sqrt();
    let rhs = |f: f64| -eps(flux_to_h(f));
    let dx = length / steps as f64;
    let mut f = RHO * G * h0 * h0 * cg / 8.0;
    let mut out = vec![(0.0, h0)];
    for i in 0..steps {
        let k1 = rhs(f);
        let k2 = rhs(f + 0.5 * dx * k1);
        let k3 = rhs(f + 0.5 * dx * k2);
        let k4 = rhs(f + dx * k3);
        f += dx / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        out.push(((i + 1) as f64 * dx, flux_to_h(f)));
    }
    out
}

/// Independent check of Dalrymple et al. (1984): the energy balance integrated numerically with
/// the dissipation from quadrature of the linear velocity field matches H0/(1 + α̃x) to 1e-6,
/// for the canopy of `docs/vegetation-theory.md` §2, a suspended canopy and a two-layer canopy.
#[test]
fn dalrymple_matches_numerical_energy_balance() {
    let (h, k, h0, note) = note_case();
    let cases: Vec<Vec<CanopyLayer>> = vec![
        note.to_vec(),
        vec![CanopyLayer::suspended(0.1, 0.2, 1.2, 8.0)],
        vec![
            CanopyLayer {
                z_min: 0.0,
                z_max: 0.1,
                cd: 2.0,
                a: 4.0,
            },
            CanopyLayer {
                z_min: 0.1,
                z_max: 0.3,
                cd: 0.8,
                a: 1.5,
            },
        ],
    ];
    for layers in cases {
        let alpha = dalrymple_alpha(k, h, h0, &layers);
        let eps = |hh: f64| eps_quadrature(k, h, hh, &layers);
        for (x, hx) in rk4_height(k, h, h0, 10.0, 100, &eps) {
            let closed = h0 / (1.0 + alpha * x);
            assert!(
                rel(hx, closed) < 1e-6,
                "x={x}: {hx} vs {closed} ({layers:?})"
            );
        }
    }
}

/// Independent check of Mendez & Losada (2004): the same energy balance with E = ρgHrms²/8 and
/// the dissipation averaged over a Rayleigh distribution of heights by quadrature,
/// p(H) = 2H/Hrms² exp(−H²/Hrms²), matches Hrms0/(1 + β̃x) to 1e-6.
#[test]
fn mendez_losada_matches_numerical_energy_balance() {
    let (h, k, hrms0, layers) = note_case();
    let beta = mendez_losada_beta(k, h, hrms0, &layers);
    // ε for one unit height by quadrature; the height distribution by quadrature as well.
    let eps_unit = eps_quadrature(k, h, 1.0, &layers);
    let eps = |hrms: f64| {
        let p = |hh: f64| {
            eps_unit * hh.powi(3) * 2.0 * hh / (hrms * hrms) * (-(hh * hh) / (hrms * hrms)).exp()
        };
        simpson(p, 0.0, 7.0 * hrms, 400)
    };
    for (x, hx) in rk4_height(k, h, hrms0, 10.0, 100, &eps) {
        let closed = hrms0 / (1.0 + beta * x);
        assert!(rel(hx, closed) < 1e-6, "x={x}: {hx} vs {closed}");
    }
}

/// The depth factor F(y) = sinh³y + 3 sinh y is 3k ∫ cosh³ (checked by quadrature).
#[test]
fn depth_factor_is_integral_of_cosh_cubed() {
    for y in [0.1, 0.7, 2.0, 5.0] {
        let q = 3.0 * simpson(|s: f64| s.cosh().powi(3), 0.0, y, 10000);
        assert!(rel(depth_factor(y), q) < 1e-11, "y={y}");
    }
}

#[test]
fn decay_validates_inputs_and_reports_height() {
    let ok = DecayInput {
        depth: 0.4,
        period: 2.0,
        height: 0.2,
        cd: 1.95,
        a: 5.0,
        canopy: 0.15,
        x: 3.0,
    };
    let r = decay(DecayModel::Dalrymple1984, &ok).unwrap();
    assert!((r.height_at_x - 0.2 / (1.0 + 3.0 * r.coefficient)).abs() < 1e-15);
    assert!(!r.emergent);
    let e = decay(
        DecayModel::MendezLosada2004,
        &DecayInput { canopy: 0.5, ..ok },
    )
    .unwrap();
    assert!(e.emergent);
    for (bad, name) in [
        (DecayInput { depth: 0.0, ..ok }, "depth"),
        (DecayInput { depth: -1.0, ..ok }, "depth"),
        (
            DecayInput {
                period: f64::NAN,
                ..ok
            },
            "period",
        ),
        (DecayInput { height: 0.0, ..ok }, "height"),
        (DecayInput { cd: -1.0, ..ok }, "cd"),
        (DecayInput { a: 0.0, ..ok }, "a"),
        (DecayInput { canopy: 0.0, ..ok }, "canopy"),
        (DecayInput { x: -1.0, ..ok }, "x"),
    ] {
        let err = decay(DecayModel::Dalrymple1984, &bad).unwrap_err();
        assert_eq!(err.name, name);
    }
    assert_eq!(
        "mendez-losada2004".parse::<DecayModel>().unwrap(),
        DecayModel::MendezLosada2004
    );
    assert!("dalrymple".parse::<DecayModel>().is_err());
}

// ---------------------------------------------------------------------------------------------
// Cd relations, each written out from data/cd_relations/relations.csv
// ---------------------------------------------------------------------------------------------

/// Linear quantities for the hand computations, written with exponentials rather than the
/// library's hyperbolic functions: (σ, k, sinh kh).
fn lin(h: f64, t: f64) -> (f64, f64, f64) {
    let sigma = 2.0 * PI / t;
    // k by bisection on σ² = g k tanh kh (independent of the library's Newton solver).
    let (mut lo, mut hi) = (1e-9, 1e3);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        let th = (1.0 - (-2.0 * m * h).exp()) / (1.0 + (-2.0 * m * h).exp());
        if G * m * th < sigma * sigma {
            lo = m
        } else {
            hi = m
        }
    }
    let k = 0.5 * (lo + hi);
    (sigma, k, 0.5 * ((k * h).exp() - (-k * h).exp()))
}

fn cosh_e(x: f64) -> f64 {
    0.5 * (x.exp() + (-x).exp())
}

/// A submerged test point: h = 0.5 m, T = 2 s, H = 0.1 m, b = 0.01 m, l_v = 0.3 m.
fn point() -> WaveVegConditions {
    WaveVegConditions::new(0.5, 2.0, 0.1, 0.01, 0.3)
}

#[test]
fn mendez_losada_2004_eq40_by_hand() {
    let c = point();
    let (s, k, skh) = lin(c.depth, c.period);
    let um = c.height * s / 2.0 * cosh_e(k * 0.6 * c.depth) / skh; // α = 0.3/0.5 = 0.6
    let kc = um * c.period / c.b;
    let q = kc / 0.6f64.powf(0.76);
    let cd = (-0.0138 * q).exp() / q.powf(0.3);
    let r = CdRelation::MendezLosada2004.evaluate(&c);
    assert!(
        rel(r.kc.unwrap(), kc) < 1e-10 && rel(r.q.unwrap(), q) < 1e-10 && rel(r.cd, cd) < 1e-10
    );
    assert!(r.re.is_none());
    assert!(r.warnings.is_empty(), "{:?}", r.warnings); // Q ≈ 40 lies in [7, 172]
                                                        // Emergent: α is clipped to 1 (XBeach), velocity at the surface.
    let e = WaveVegConditions { lv: 0.8, ..c };
    let um = c.height * s / 2.0 * cosh_e(k * c.depth) / skh;
    let q = um * c.period / c.b;
    assert!(rel(CdRelation::MendezLosada2004.evaluate(&e).q.unwrap(), q) < 1e-10);
}

#[test]
fn mendez_losada_2004_warns_below_q7() {
    // Very small waves: KC well below 7.
    let c = WaveVegConditions {
        height: 0.005,
        b: 0.05,
        ..point()
    };
    let r = CdRelation::MendezLosada2004.evaluate(&c);
    assert!(r.q.unwrap() < 7.0);
    assert_eq!(r.warnings.len(), 1);
    assert!(
        r.warnings[0].contains("Q =") && r.warnings[0].contains("< 7"),
        "{:?}",
        r.warnings
    );
}

#[test]
fn ozeren_2014_by_hand_and_kc_warning() {
    let c = point();
    let (s, k, skh) = lin(c.depth, c.period);
    let kc = c.height * s / 2.0 * cosh_e(k * 0.3) / skh * c.period / c.b;
    let r = CdRelation::Ozeren2014.evaluate(&c);
    assert!(rel(r.cd, 0.036 + 50.0 / kc.powf(0.926)) < 1e-10);
    assert!(r.warnings.is_empty());
    let small = CdRelation::Ozeren2014.evaluate(&WaveVegConditions {
        height: 0.005,
        b: 0.05,
        ..c
    });
    assert!(
        small.kc.unwrap() < 10.0 && small.warnings.len() == 1 && small.warnings[0].contains("KC")
    );
}

#[test]
fn luhar_nepf_2016_by_hand_and_plateau() {
    let c = point();
    let (s, k, skh) = lin(c.depth, c.period);
    // Canopy-averaged amplitude: (Hσ/2) (1/l) ∫0^l cosh(ks) ds / sinh kh, l = 0.3.
    let l = 0.3;
    let um = c.height * s / 2.0 * (0.5 * ((k * l).exp() - (-k * l).exp())) / (k * l) / skh;
    let kc = um * c.period / c.b;
    let r = CdRelation::LuharNepf2016.evaluate(&c);
    assert!(rel(r.kc.unwrap(), kc) < 1e-10);
    assert!(rel(r.cd, (10.0 * kc.powf(-1.0 / 3.0)).max(1.95)) < 1e-10);
    // The plateau 1.95 beyond KC = (10/1.95)³ ≈ 134.9; 10 KC^(-1/3) below it.
    assert_eq!(
        CdRelation::LuharNepf2016
            .evaluate(&WaveVegConditions { b: 0.0005, ..c })
            .cd,
        1.95
    );
    let small = CdRelation::LuharNepf2016.evaluate(&WaveVegConditions { b: 0.2, ..c });
    assert!(small.kc.unwrap() < 134.0 && small.cd > 1.95);
}

/// Anderson & Smith (2014) at the 14 cases of the shipped data set, via the CSHORE-VEG definitions
/// (Re_top with u_top at min(h, l_v), Q = Re_top/(l_v/h)^1.5, T = Tz, Hrms): the wavenumber
/// reproduces the data set's kh column, and Cd the relation written out by hand.
#[test]
fn anderson_smith_2014_on_the_data_set_cases() {
    // meadow's transcription of the shared Anderson & Smith table (data/, with provenance);
    // `kh_Tz` is the independently computed kh column of the shared data set.
    let text = include_str!("../data/anderson_smith_2014/cases.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ih, ihrms, itz, ikh, icase) = (
        col("h_m"),
        col("Hrms_incident_m"),
        col("Tz_s"),
        col("kh_Tz"),
        col("case"),
    );
    let mut n = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let (h, hrms, tz, kh_csv): (f64, f64, f64, f64) = (
            f[ih].parse().unwrap(),
            f[ihrms].parse().unwrap(),
            f[itz].parse().unwrap(),
            f[ikh].parse().unwrap(),
        );
        let f = [f[icase]];
        let c = WaveVegConditions::new(h, tz, hrms, 0.0064, 0.415);
        let r = CdRelation::AndersonSmith2014.evaluate(&c);
        assert!(
            (r.k * h - kh_csv).abs() < 5e-4,
            "case {}: kh {} vs {kh_csv}",
            f[0],
            r.k * h
        );
        let (s, k, skh) = lin(h, tz);
        let u_top = hrms * cosh_e(k * h.min(0.415)) / (2.0 * skh) * s;
        let re = 0.0064 * u_top / 1e-6;
        let q = re / (0.415 / h).powf(1.5);
        assert!(rel(r.re.unwrap(), re) < 1e-10 && rel(r.q.unwrap(), q) < 1e-10);
        assert!(rel(r.cd, 0.11 + (2067.7 / q).powf(0.64)) < 1e-10);
        assert!(r.warnings.is_empty(), "case {}: {:?}", f[0], r.warnings);
        n += 1;
    }
    assert_eq!(n, 14);
    // Far outside the data: a warning.
    let big =
        CdRelation::AndersonSmith2014.evaluate(&WaveVegConditions::new(0.5, 2.0, 0.3, 0.05, 0.415));
    assert_eq!(big.warnings.len(), 1);
}

#[test]
fn base_velocity_relations_by_hand() {
    let c = point();
    let (s, _, skh) = lin(c.depth, c.period);
    let re = c.b * (c.height / (2.0 * skh)) * s / 1e-6;
    let cases = [
        (CdRelation::Jadhav2013, 0.36 + 2600.0 / re),
        (CdRelation::Moller2014, 0.159 + (227.3 / re).powf(1.615)),
        (CdRelation::CshoreUniversal, 0.57 + (1546.0 / re).powf(1.11)),
    ];
    for (r, cd) in cases {
        let out = r.evaluate(&c);
        assert!(rel(out.re.unwrap(), re) < 1e-10, "{r}");
        assert!(rel(out.cd, cd) < 1e-10, "{r}: {} vs {cd}", out.cd);
        assert!(out.kc.is_none() && out.q.is_none());
        assert_eq!(out.warnings.len(), 1, "{r}: the range is not known, say so");
    }
}

#[test]
fn garzon_2019_by_hand() {
    let c = point();
    let (s, k, skh) = lin(c.depth, c.period);
    let re = c.b * c.height * cosh_e(k * 0.3) / (2.0 * skh) * s / 1e-6;
    let q = re / 0.6f64.powi(5);
    let r = CdRelation::Garzon2019.evaluate(&c);
    assert!(rel(r.q.unwrap(), q) < 1e-10 && rel(r.cd, 0.411 + (514.0 / q).sqrt()) < 1e-10);
}

#[test]
fn relation_names_parse_and_reject() {
    for r in CdRelation::ALL {
        assert_eq!(r.name().parse::<CdRelation>().unwrap(), r);
        assert_eq!(r.name().to_uppercase().parse::<CdRelation>().unwrap(), r);
    }
    let e = "mendez".parse::<CdRelation>().unwrap_err();
    assert_eq!(e.name, "relation");
    assert!(e.allowed.contains("anderson-smith2014") && e.allowed.contains("jadhav2013"));
    let bad = WaveVegConditions { b: 0.0, ..point() };
    assert_eq!(
        CdRelation::Jadhav2013.try_evaluate(&bad).unwrap_err().name,
        "b"
    );
    let bad = WaveVegConditions {
        depth: -0.5,
        ..point()
    };
    assert_eq!(
        CdRelation::Jadhav2013.try_evaluate(&bad).unwrap_err().name,
        "depth"
    );
}

/// Luhar–Nepf effective height, written out from the CSV (CSHORE-VEG definitions), with a stiff
/// stem giving l_e = l_v.
#[test]
fn luhar_nepf_effective_height_by_hand() {
    // Anderson & Smith stems: b = 6.4 mm, E = 172.4 MPa, I = π (b/2)⁴/4.
    let c = WaveVegConditions::new(0.5334, 1.286509, 0.076901, 0.0064, 0.415);
    let ei = 172.4e6 * PI * (0.0064f64 / 2.0).powi(4) / 4.0;
    let (s, k, skh) = lin(c.depth, c.period);
    let lc: f64 = 0.415;
    let u = c.height * s / 2.0 * (0.5 * ((k * lc).exp() - (-k * lc).exp())) / (k * lc) / skh;
    let a_exc = u / s;
    let ca = 1000.0 * c.b * u * u * lc.powi(3) / ei;
    let ratio = (0.94 * (ca * lc / a_exc).powf(-0.25)).min(1.0);
    let r = luhar_nepf_effective_height(&c, ei, 1000.0).unwrap();
    assert!(rel(r.ratio, ratio) < 1e-10 && rel(r.ca, ca) < 1e-10);
    assert!(r.ratio < 1.0 && r.ratio > 0.0);
    assert!((r.le - r.ratio * 0.415).abs() < 1e-15);
    let stiff = luhar_nepf_effective_height(&c, ei * 1e6, 1000.0).unwrap();
    assert_eq!(stiff.ratio, 1.0);
    assert_eq!(
        luhar_nepf_effective_height(&c, 0.0, 1000.0)
            .unwrap_err()
            .name,
        "ei"
    );
}

// ---------------------------------------------------------------------------------------------
// The calculators on the command line
// ---------------------------------------------------------------------------------------------

fn meadow(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_meadow"))
        .args(args)
        .output()
        .unwrap()
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `docs/wave-theory.md` §4 reference solution h = 1 m, T = 1.5 s: k = 1.8747723538629102,
/// H/S = 1.6217468809802.
#[test]
fn cli_dispersion_json() {
    let v = json(&meadow(&[
        "theory",
        "dispersion",
        "--depth",
        "1",
        "--period",
        "1.5",
        "--json",
    ]));
    let k = v["k"].as_f64().unwrap();
    assert!(rel(k, 1.8747723538629102) < 1e-14);
    assert!((v["biesel"].as_f64().unwrap() - 1.6217468809802).abs() < 1e-12);
    assert!(
        rel(
            v["wavelength"].as_f64().unwrap(),
            2.0 * PI / 1.8747723538629102
        ) < 1e-14
    );
    let c = v["celerity"].as_f64().unwrap();
    assert!(rel(c, 2.0 * PI / 1.5 / k) < 1e-14);
    let kh = v["kh"].as_f64().unwrap();
    assert!(
        rel(
            v["group_velocity"].as_f64().unwrap(),
            c / 2.0 * (1.0 + 2.0 * kh / (2.0 * kh).sinh())
        ) < 1e-14
    );
}

#[test]
fn cli_vegetation_json_alpha_and_beta() {
    let common = [
        "--depth", "0.4", "--period", "2", "--height", "0.2", "--cd", "1.95", "--a", "5",
        "--canopy", "0.15", "--x", "2", "--json",
    ];
    let mut a = vec!["theory", "vegetation", "--model", "dalrymple1984"];
    a.extend(common);
    let v = json(&meadow(&a));
    let alpha = v["alpha"].as_f64().unwrap();
    assert!((alpha - 0.158892).abs() < 5e-7);
    assert!(
        rel(
            v["height_at_x"].as_f64().unwrap(),
            0.2 / (1.0 + 2.0 * alpha)
        ) < 1e-14
    );
    assert!(v["k"].as_f64().unwrap() > 0.0 && v.get("beta").is_none());
    let mut b = vec!["theory", "vegetation", "--model", "mendez-losada2004"];
    b.extend(common);
    let v = json(&meadow(&b));
    assert!(rel(v["beta"].as_f64().unwrap(), alpha * 3.0 * PI.sqrt() / 4.0) < 1e-12);
}

#[test]
fn cli_cd_json_and_warning_on_stderr() {
    let out = meadow(&[
        "theory",
        "cd",
        "--relation",
        "mendez-losada2004",
        "--depth",
        "0.5",
        "--period",
        "2",
        "--height",
        "0.005",
        "--b",
        "0.05",
        "--lv",
        "0.3",
        "--json",
    ]);
    let v = json(&out);
    assert!(v["cd"].as_f64().unwrap() > 0.0 && v["q"].as_f64().unwrap() < 7.0);
    assert_eq!(v["relation"], "mendez-losada2004");
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning: mendez-losada2004: Q ="));
}

/// Bad input names the option, the value and the allowed range.
#[test]
fn cli_bad_inputs() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["theory", "dispersion", "--depth", "0", "--period", "2"],
            "--depth = 0: must be a finite number > 0",
        ),
        (
            &["theory", "dispersion", "--depth", "-1", "--period", "2"],
            "--depth = -1",
        ),
        (
            &["theory", "dispersion", "--depth", "1", "--period", "NaN"],
            "--period = NaN",
        ),
        (
            &[
                "theory",
                "vegetation",
                "--model",
                "kobayashi",
                "--depth",
                "1",
                "--period",
                "2",
                "--height",
                "0.1",
                "--cd",
                "1",
                "--a",
                "1",
                "--canopy",
                "0.5",
            ],
            "--model = kobayashi: must be one of dalrymple1984, mendez-losada2004",
        ),
        (
            &[
                "theory",
                "cd",
                "--relation",
                "nepf",
                "--depth",
                "1",
                "--period",
                "2",
                "--height",
                "0.1",
                "--b",
                "0.01",
                "--lv",
                "0.5",
            ],
            "--relation = nepf: must be one of",
        ),
    ];
    for (args, msg) in cases {
        let out = meadow(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    let out = meadow(&[
        "theory",
        "cd",
        "--relation",
        "jadhav2013",
        "--depth",
        "1",
        "--period",
        "2",
        "--height",
        "0.1",
        "--b",
        "-0.01",
        "--lv",
        "0.5",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--b = -0.01"));
}

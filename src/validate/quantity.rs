//! The validated vocabulary of a check: quantities, references and tolerances with every run,
//! gauge and column name checked against the case ([`super::config`] builds them from
//! [`super::spec`]). Run names are unexpanded (`veg_as`); with a series, the row's key is added
//! when a check is evaluated on a row.

pub use super::spec::{BoundWave, Height};

/// The gauges a one-gauge quantity is read at.
#[derive(Debug, Clone, PartialEq)]
pub enum Gauges {
    /// One gauge (`at`).
    One(String),
    /// The mean of the quantity over these gauges (`mean_over`).
    Mean(Vec<String>),
}

impl Gauges {
    /// The gauge names.
    pub fn names(&self) -> &[String] {
        match self {
            Gauges::One(g) => std::slice::from_ref(g),
            Gauges::Mean(v) => v,
        }
    }
}

/// An extracted quantity (`kind = …` in `checks.toml`; `validation/README.md` defines each).
#[derive(Debug, Clone, PartialEq)]
pub enum Quantity {
    /// Spectral Hm0 = 4√m0 over the analysis band \[m\].
    Hm0 { run: String, at: Gauges },
    /// Hm0 of an irregular run as the whole realisation of its sea would give it: the window's
    /// Hm0 times `Hs / Hm0_target`, where `Hm0_target` is the same estimate (window, Welch
    /// segments, band) of the paddle's first-order target elevation at the gauge
    /// ([`crate::wavemaker::Target`]) \[m\]. A window of a few tens of peak periods holds a
    /// random part of the realisation (its target Hm0 can be 15 % off Hs); this takes that
    /// sampling out of a comparison with a laboratory's long-record height.
    Hm0Realised { run: String, at: Gauges },
    /// Peak period 1/f of the discrete Welch peak in the band \[s\].
    Tp { run: String, at: Gauges },
    /// Zero-down-crossing Hrms \[m\].
    Hrms { run: String, at: Gauges },
    /// Zero-down-crossing H1/3 \[m\].
    H13 { run: String, at: Gauges },
    /// Goda & Suzuki (1976) reflection coefficient of two gauges.
    Kr { run: String, pair: [String; 2] },
    /// β of `H0/H − 1 = β (x − x0)` along `gauges` [1/m]; with `normalise`, each H divided by the
    /// same gauge's H in that run and multiplied by its first-gauge H.
    DecayBeta {
        run: String,
        gauges: Vec<String>,
        normalise: Option<String>,
        height: Height,
    },
    /// `1 − H(to)/H(from)`, optionally divided by the same ratio of the `normalise` run.
    Attenuation {
        run: String,
        from: String,
        to: String,
        normalise: Option<String>,
        height: Height,
    },
    /// Elevation variance of the bins `0 < f ≤ f_cut` \[m²\].
    LowFreqVariance { run: String, at: Gauges, f_cut: f64 },
    /// Variance below `f_cut` \[m²\] of the record minus the phase-resolved bound long wave.
    FreeLongWaveVariance {
        run: String,
        at: Gauges,
        f_cut: f64,
        bound: BoundWave,
    },
    /// Variance below `f_cut` \[m²\] of the incident free long wave separated over `gauges`.
    IncidentFreeLongWaveVariance {
        run: String,
        gauges: Vec<String>,
        f_cut: f64,
        f_lo: Option<f64>,
        bound: BoundWave,
    },
    /// Height 2a₁ of the first harmonic of a regular wave \[m\].
    Harmonic1 { run: String, at: Gauges },
    /// Amplitude of the 2f harmonic of a regular wave \[m\].
    Harmonic2 { run: String, at: Gauges },
    /// `(max − min)/mean` of the 2f amplitude over `gauges`.
    Harmonic2Spread { run: String, gauges: Vec<String> },
    /// `num / den`.
    Ratio {
        num: Box<Quantity>,
        den: Box<Quantity>,
    },
    /// `√(mean ((q − ref)/ref)²)` over the series rows that have `of`'s runs, minus `exclude`.
    RmsRelError {
        of: Box<Quantity>,
        reference: Box<Reference>,
        exclude: Vec<String>,
    },
}

/// What a quantity is compared with.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// A number (written, or read from a table cell when the case was loaded).
    Value(f64),
    /// A numeric column of the series row, times `scale`.
    Column { column: String, scale: f64 },
    /// A product of variables (series columns, calibrations, lookups) and numbers.
    Expr(String),
    /// A closed-form prediction.
    Theory(Theory),
    /// A quantity measured on another run.
    Measured(Box<Quantity>),
}

/// Closed-form references (`validation/README.md`).
#[derive(Debug, Clone, PartialEq)]
pub enum Theory {
    /// The wavemaker's target Hs (irregular) or H (regular).
    TargetHeight { run: String },
    /// The wavemaker's target Tp (irregular) or T (regular).
    TargetPeriod { run: String },
    /// Dalrymple, Kirby & Hwang (1984) α̃ with H0 measured at `at`.
    Dalrymple {
        run: String,
        at: String,
        patch: usize,
        height: Height,
    },
    /// Dalrymple et al.'s energy balance with Fenton's (1988) stream-function wave, fitted at
    /// `gauges` as the measured β is.
    DalrympleStream {
        run: String,
        at: String,
        gauges: Vec<String>,
        patch: usize,
        height: Height,
    },
    /// Mendez & Losada (2004) β̃ with Hrms0 measured at `at`, k at the target Tp.
    MendezLosada {
        run: String,
        at: String,
        patch: usize,
        height: Height,
    },
    /// Stokes' bound second harmonic of the target H, or (with gauges) the mean over them of the
    /// one of the fundamental measured there.
    Stokes2 {
        run: String,
        mean_over: Option<Vec<String>>,
    },
    /// The second harmonic of Fenton's stream-function wave of the target H, or (with gauges) of
    /// the member with each gauge's measured fundamental.
    Stream2 {
        run: String,
        mean_over: Option<Vec<String>>,
    },
    /// The first-harmonic height 2E₁ of Fenton's stream-function wave of the target height H:
    /// what a steady nonlinear wave of height H carries in its fundamental (2E₁ < H by the odd
    /// harmonics, 2.3 % at H 0.06 m, T 2 s, h 0.4 m).
    Stream1 { run: String },
    /// Variance of the wavemaker target's bound long wave at `at` \[m²\].
    BoundLongWave { run: String, at: String },
}

/// A tolerance of one tier, bounds resolved to numbers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tol {
    /// Relative: |value − ref| ≤ rel·|ref|.
    pub rel: Option<f64>,
    /// Absolute: |value − ref| ≤ abs.
    pub abs: Option<f64>,
    /// value ≥ min.
    pub min: Option<f64>,
    /// value ≤ max.
    pub max: Option<f64>,
}

impl Tol {
    /// Whether the tolerance compares with a reference (`rel` or `abs`).
    pub fn needs_reference(&self) -> bool {
        self.rel.is_some() || self.abs.is_some()
    }
}

impl Quantity {
    /// The (unexpanded) runs it reads, in order, without repeats.
    pub fn runs(&self) -> Vec<String> {
        let mut v = Vec::new();
        self.collect_runs(&mut v);
        v
    }

    fn collect_runs(&self, v: &mut Vec<String>) {
        match self {
            Quantity::Hm0 { run, .. }
            | Quantity::Hm0Realised { run, .. }
            | Quantity::Tp { run, .. }
            | Quantity::Hrms { run, .. }
            | Quantity::H13 { run, .. }
            | Quantity::Kr { run, .. }
            | Quantity::LowFreqVariance { run, .. }
            | Quantity::FreeLongWaveVariance { run, .. }
            | Quantity::IncidentFreeLongWaveVariance { run, .. }
            | Quantity::Harmonic1 { run, .. }
            | Quantity::Harmonic2 { run, .. }
            | Quantity::Harmonic2Spread { run, .. } => push_new(v, run),
            Quantity::DecayBeta { run, normalise, .. }
            | Quantity::Attenuation { run, normalise, .. } => {
                push_new(v, run);
                if let Some(n) = normalise {
                    push_new(v, n);
                }
            }
            Quantity::Ratio { num, den } => {
                num.collect_runs(v);
                den.collect_runs(v);
            }
            Quantity::RmsRelError { of, reference, .. } => {
                of.collect_runs(v);
                reference.collect_runs(v);
            }
        }
    }

    /// Whether it aggregates over the series rows (evaluated once per case).
    pub fn is_aggregate(&self) -> bool {
        matches!(self, Quantity::RmsRelError { .. })
    }

    /// What the quantity is, with its unit: the axis it is drawn on. Checks of one case with
    /// the same axis share a panel of `predicted_vs_reference.png`.
    pub fn axis(&self) -> &'static str {
        match self {
            Quantity::Hm0 { .. } => "Hm0 [m]",
            Quantity::Hm0Realised { .. } => "Hm0 x Hs / Hm0 of the target over the window [m]",
            Quantity::Tp { .. } => "Tp [s]",
            Quantity::Hrms { .. } => "Hrms [m]",
            Quantity::H13 { .. } => "H1/3 [m]",
            Quantity::Kr { .. } => "Kr [-]",
            Quantity::DecayBeta { .. } => "decay coefficient beta [1/m]",
            Quantity::Attenuation { .. } => "attenuation 1 - H/H0 [-]",
            Quantity::LowFreqVariance { .. }
            | Quantity::FreeLongWaveVariance { .. }
            | Quantity::IncidentFreeLongWaveVariance { .. } => "long-wave variance [m²]",
            Quantity::Harmonic1 { .. } => "first-harmonic height H1 = 2a1 [m]",
            Quantity::Harmonic2 { .. } => "second-harmonic amplitude a2 [m]",
            Quantity::Harmonic2Spread { .. } => "a2 spread (max - min)/mean [-]",
            Quantity::Ratio { .. } => "ratio [-]",
            Quantity::RmsRelError { .. } => "RMS relative error [-]",
        }
    }

    /// A short label, e.g. `Hm0 order2@g3+g5`.
    pub fn label(&self) -> String {
        let at = |g: &Gauges| g.names().join("+");
        match self {
            Quantity::Hm0 { run, at: g } => format!("Hm0 {run}@{}", at(g)),
            Quantity::Hm0Realised { run, at: g } => format!("Hm0 realised {run}@{}", at(g)),
            Quantity::Tp { run, at: g } => format!("Tp {run}@{}", at(g)),
            Quantity::Hrms { run, at: g } => format!("Hrms {run}@{}", at(g)),
            Quantity::H13 { run, at: g } => format!("H1/3 {run}@{}", at(g)),
            Quantity::Kr { run, .. } => format!("Kr {run}"),
            Quantity::DecayBeta { run, normalise, .. } => match normalise {
                Some(n) => format!("beta {run}/{n}"),
                None => format!("beta {run}"),
            },
            Quantity::Attenuation { run, from, to, .. } => {
                format!("attenuation {run} {from}->{to}")
            }
            Quantity::LowFreqVariance { run, at: g, .. } => {
                format!("low-f variance {run}@{}", at(g))
            }
            Quantity::FreeLongWaveVariance { run, at: g, .. } => {
                format!("free long-wave variance {run}@{}", at(g))
            }
            Quantity::IncidentFreeLongWaveVariance { run, gauges, .. } => {
                format!(
                    "incident free long-wave variance {run}@{}",
                    gauges.join("+")
                )
            }
            Quantity::Harmonic1 { run, at: g } => format!("H1 = 2a1 {run}@{}", at(g)),
            Quantity::Harmonic2 { run, at: g } => format!("a2 {run}@{}", at(g)),
            Quantity::Harmonic2Spread { run, .. } => format!("a2 spread {run}"),
            Quantity::Ratio { num, den } => format!("({}) / ({})", num.label(), den.label()),
            Quantity::RmsRelError { of, .. } => format!("RMS rel. error of {}", of.label()),
        }
    }
}

fn push_new(v: &mut Vec<String>, run: &str) {
    if !v.iter().any(|r| r == run) {
        v.push(run.to_string());
    }
}

impl Reference {
    /// The (unexpanded) runs it reads.
    pub fn runs(&self) -> Vec<String> {
        let mut v = Vec::new();
        self.collect_runs(&mut v);
        v
    }

    fn collect_runs(&self, v: &mut Vec<String>) {
        match self {
            Reference::Measured(q) => q.collect_runs(v),
            Reference::Theory(t) => push_new(v, t.run()),
            _ => {}
        }
    }
}

impl Theory {
    /// The run it reads.
    pub fn run(&self) -> &str {
        match self {
            Theory::TargetHeight { run }
            | Theory::TargetPeriod { run }
            | Theory::Dalrymple { run, .. }
            | Theory::DalrympleStream { run, .. }
            | Theory::MendezLosada { run, .. }
            | Theory::Stokes2 { run, .. }
            | Theory::Stream2 { run, .. }
            | Theory::Stream1 { run }
            | Theory::BoundLongWave { run, .. } => run,
        }
    }

    /// The name the decay figure gives the curve.
    pub fn display_name(&self) -> &'static str {
        match self {
            Theory::Dalrymple { .. } => "Dalrymple et al. (1984)",
            Theory::DalrympleStream { .. } => "Dalrymple energy balance, stream-function wave",
            Theory::MendezLosada { .. } => "Mendez & Losada (2004)",
            Theory::Stokes2 { .. } => "Stokes second order",
            Theory::Stream2 { .. } | Theory::Stream1 { .. } => "stream-function wave (Fenton 1988)",
            Theory::BoundLongWave { .. } => "bound long wave (Schäffer 1996)",
            Theory::TargetHeight { .. } | Theory::TargetPeriod { .. } => "wavemaker target",
        }
    }
}

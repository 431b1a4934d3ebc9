//! `meadow dambreak [--check speed|lead|resolution|dualsphysics|all]… [--threads N] [--out DIR]`:
//! the dam-break checks, none of them fitted to meadow's own run (references in
//! `data/dam_break/`, see [`crate::sph::dam_break`]):
//!
//! * **(a) speed** — the front speed dZ*/dT* fitted over Z* ∈ [1.44, 3.0]
//!   ([`crate::analysis::front::front_speed`]) within ±10 % of the same fit to the Martin & Moyce
//!   (1952) points (series `MM1952`, their Fig. 3);
//! * **(b) lead** — without any time shift, the front leads those points by 0 to +20 % at every
//!   one of them with T* ≤ 2.5 (the experiment's gate opens in finite time, so an instantaneous
//!   release must lead it; it must never lag);
//! * **(c) resolution** — the front at T* = 2 changes by at most 2 % from dp = a/30 to a/60;
//! * **(d) dualsphysics** — meadow on DualSPHysics 5.4's own 2D example (1 m × 2 m column, 4 m
//!   tank, dp 0.01 m) with that example's numerics ([`dam_break::dualsphysics_numerics`], 3
//!   boundary layers) is within 3 % of DualSPHysics' front at every sample of its record with
//!   0.8 < T* ≤ 2.5, both measured the same way: the largest x of the fluid particles less than
//!   0.05 m above the bed, in DualSPHysics' frame ([`dam_break::FrontRecord::tip`]).
//!
//! (a)–(c) run at Martin & Moyce's geometry (a = 0.146 m, tank 4a) with meadow's default
//! numerics and again with DualSPHysics' numerics; their front is the half-mass leading edge
//! ([`crate::sph::gauges::front`]). Rows marked `info` carry no bound: the other experimental
//! series (`MM1952_table`, `KO1996`), the foremost fluid particle as the front in (a)–(c) (a
//! tongue one or two particles thick can run ahead of the half-mass edge when the kernel is
//! wide), and the half-mass edge in (d). Writes `front.csv` (every run's record),
//! `summary.json` (each check's value, bound and pass; each run's size, wall time and
//! resolved numerics, `resolved_numerics`, with its pair precision) and
//! `dam_break.png`.
use crate::analysis::front::{front_speed, interpolate, leads, worst_lead};
use crate::case::flume::{Numerics, ViscosityForm};
use crate::plot::dam_break as fig;
use crate::sph::dam_break::{self, DamBreak, FrontRecord, Series};
use plotters::style::RGBColor;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Which check to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Which {
    /// (a) front speed against Martin & Moyce.
    Speed,
    /// (b) lead over Martin & Moyce at T* ≤ 2.5.
    Lead,
    /// (c) the front at T* = 2 from dp = a/30 to a/60.
    Resolution,
    /// (d) side by side with DualSPHysics 5.4's own example.
    Dualsphysics,
    /// All four.
    All,
}

/// Arguments of `meadow dambreak`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Checks to run (repeat or separate by commas).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    pub check: Vec<Which>,
    /// Worker threads of each solver run.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Output folder.
    #[arg(long, default_value = "reports/dam_break")]
    pub out: PathBuf,
    /// Sampling interval of the front records in T*.
    #[arg(long, default_value_t = 0.02)]
    pub dt_star: f64,
    /// Re-evaluate the checks and redraw the figure from the records of an earlier run's output
    /// folder (its `front.csv` and `summary.json`) instead of running the solver.
    #[arg(long)]
    pub replay: Option<PathBuf>,
    /// The artificial viscosity's form (`[numerics] viscosity_form`) of the default-numerics
    /// runs (checks a–c); the runs with DualSPHysics' numerics keep Monaghan's form, as that
    /// example computes. Recorded in `summary.json`'s `resolved_numerics`.
    #[arg(long, value_enum, default_value_t = ViscosityForm::default())]
    pub viscosity_form: ViscosityForm,
}

/// Z* range of the front-speed fit.
const SPEED_RANGE: (f64, f64) = (1.44, 3.0);
/// T* up to which the lead over Martin & Moyce is checked.
const LEAD_T_MAX: f64 = 2.5;
/// T* at which the resolution check compares.
const RESOLUTION_T: f64 = 2.0;
/// T* window of the DualSPHysics comparison.
const DSPH_WINDOW: (f64, f64) = (0.8, 2.5);

/// One solver run of the plan.
struct Spec {
    name: &'static str,
    numerics: &'static str,
    geometry: DamBreak,
    /// dp = a / per_a.
    per_a: f64,
    t_star_end: f64,
}

/// A finished run.
struct Done {
    name: &'static str,
    numerics: &'static str,
    rec: FrontRecord,
    threads: usize,
    /// The numerics the run was made with, every field resolved (`summary.json`'s
    /// `resolved_numerics`: pair precision, wall model, slip, ...); a replay carries over the
    /// earlier record (null where that record had none) rather than this build's defaults.
    resolved: serde_json::Value,
}

/// The runs [`plan`] can make: name and numerics.
const RUNS: [(&str, &str); 5] = [
    ("mm_default_a30", "default"),
    ("mm_default_a60", "default"),
    ("mm_dsph_a30", "dualsphysics"),
    ("mm_dsph_a60", "dualsphysics"),
    ("dsph_dsph_a100", "dualsphysics"),
];

/// One row of the result table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// `a`, `b`, `c`, `d`.
    pub check: &'static str,
    /// `default` or `dualsphysics`.
    pub numerics: &'static str,
    /// What the value is.
    pub quantity: String,
    /// The value (relative values as fractions).
    pub value: f64,
    /// The bound `[lo, hi]` (None: informational).
    pub bound: Option<[f64; 2]>,
    /// Whether the value is within the bound (None: informational).
    pub pass: Option<bool>,
    /// The values behind it, in words.
    pub detail: String,
}

fn wanted(args: &Args, w: Which) -> bool {
    args.check.iter().any(|&c| c == w || c == Which::All)
}

/// The runs the chosen checks need.
fn plan(args: &Args) -> Vec<Spec> {
    let mm = DamBreak::martin_moyce();
    let mut v = Vec::new();
    let need_mm = wanted(args, Which::Speed) || wanted(args, Which::Lead);
    let need_res = wanted(args, Which::Resolution);
    for numerics in ["default", "dualsphysics"] {
        if need_mm || need_res {
            v.push(Spec {
                name: if numerics == "default" {
                    "mm_default_a30"
                } else {
                    "mm_dsph_a30"
                },
                numerics,
                geometry: mm,
                per_a: 30.0,
                t_star_end: 3.0,
            });
        }
        if need_res {
            v.push(Spec {
                name: if numerics == "default" {
                    "mm_default_a60"
                } else {
                    "mm_dsph_a60"
                },
                numerics,
                geometry: mm,
                per_a: 60.0,
                t_star_end: 2.2,
            });
        }
    }
    if wanted(args, Which::Dualsphysics) {
        v.push(Spec {
            name: "dsph_dsph_a100",
            numerics: "dualsphysics",
            geometry: DamBreak::dualsphysics(),
            per_a: 100.0,
            t_star_end: 3.0,
        });
    }
    v
}

/// The numerics of a run of the plan: the case defaults with `form`'s viscosity, or
/// DualSPHysics' example numerics; and the number of boundary layers.
fn numerics_of(name: &str, form: ViscosityForm) -> (Numerics, usize) {
    if name == "default" {
        let n = Numerics {
            viscosity_form: form,
            ..Numerics::default()
        };
        let layers = n.default_boundary_layers();
        (n, layers)
    } else {
        (dam_break::dualsphysics_numerics(), 3)
    }
}

/// Run one spec on a pool of `threads`, reporting progress on stderr.
fn execute(spec: &Spec, threads: usize, dt_star: f64, form: ViscosityForm) -> anyhow::Result<Done> {
    let (num, layers) = numerics_of(spec.numerics, form);
    let dp = spec.geometry.a / spec.per_a;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    eprintln!(
        "{}: a = {} m, dp = a/{}, {} numerics, {layers} boundary layers, to T* = {}",
        spec.name, spec.geometry.a, spec.per_a, spec.numerics, spec.t_star_end
    );
    let mut next = 0.5;
    let rec = pool.install(|| {
        dam_break::run_front(
            &spec.geometry,
            dp,
            &num,
            layers,
            spec.t_star_end,
            dt_star,
            |ts| {
                if ts >= next {
                    eprintln!("  {}: T* = {ts:.2}", spec.name);
                    next += 0.5;
                }
            },
        )
    });
    let rec = rec.map_err(|b| {
        anyhow::anyhow!(
            "{}: blew up at t = {} s (particle {} at x = {}, z = {}): {}",
            spec.name,
            b.t,
            b.particle,
            b.x,
            b.z,
            b.cause
        )
    })?;
    eprintln!(
        "  {}: {} particles, {} steps, {:.1} s wall",
        spec.name, rec.particles, rec.steps, rec.wall_seconds
    );
    Ok(Done {
        name: spec.name,
        numerics: spec.numerics,
        rec,
        threads,
        resolved: serde_json::to_value(&num)?,
    })
}

fn pct(v: f64) -> String {
    format!("{:+.1} %", 100.0 * v)
}

fn row(check: &'static str, numerics: &'static str, quantity: &str, value: f64) -> Row {
    Row {
        check,
        numerics,
        quantity: quantity.to_string(),
        value,
        bound: None,
        pass: None,
        detail: String::new(),
    }
}

fn bounded(mut r: Row, lo: f64, hi: f64, detail: String) -> Row {
    r.bound = Some([lo, hi]);
    r.pass = Some(r.value >= lo && r.value <= hi);
    r.detail = detail;
    r
}

/// The front measures of the Martin & Moyce checks: the checked one (the half-mass edge) and,
/// for information, the foremost particle's material edge.
fn measures(d: &Done) -> [(&'static str, &[f64], bool); 2] {
    [
        ("half-mass edge", &d.rec.edge, true),
        ("foremost particle", &d.rec.nose, false),
    ]
}

/// (a): the front speed against MM1952 (checked for the half-mass edge) and, for information,
/// the edge against MM1952_table and KO1996 and the foremost particle against MM1952.
fn check_speed(d: &Done, refs: &[Series]) -> anyhow::Result<Vec<Row>> {
    let (lo, hi) = SPEED_RANGE;
    let mut out = Vec::new();
    for (measure, z, checked) in measures(d) {
        let s = front_speed(&d.rec.t_star, z, lo, hi)?;
        for r in refs.iter().filter(|r| checked || r.name == "MM1952") {
            let sr = front_speed(&r.t_star, &r.z_star, lo, hi)?;
            let q = format!("front speed ({measure}) / {} − 1", r.name);
            let detail = format!("dZ*/dT* over Z* ∈ [{lo}, {hi}]: {s:.4} vs {sr:.4}");
            let base = row("a", d.numerics, &q, s / sr - 1.0);
            out.push(if checked && r.name == "MM1952" {
                bounded(base, -0.10, 0.10, detail)
            } else {
                Row { detail, ..base }
            });
        }
    }
    Ok(out)
}

/// (b): the smallest and largest lead over MM1952's points with T* ≤ 2.5 (checked for the
/// half-mass edge), and for information as in [`check_speed`].
fn check_lead(d: &Done, refs: &[Series]) -> anyhow::Result<Vec<Row>> {
    let mut out = Vec::new();
    for (measure, z, checked) in measures(d) {
        for r in refs.iter().filter(|r| checked || r.name == "MM1952") {
            let l = leads(&d.rec.t_star, z, &r.t_star, &r.z_star, 0.0, LEAD_T_MAX)?;
            let detail = l
                .iter()
                .map(|x| format!("T* {:.3}: {}", x.t_star, pct(x.lead)))
                .collect::<Vec<_>>()
                .join(", ");
            let min = l.iter().map(|x| x.lead).fold(f64::INFINITY, f64::min);
            let max = l.iter().map(|x| x.lead).fold(f64::NEG_INFINITY, f64::max);
            for (what, v) in [("smallest", min), ("largest", max)] {
                let q = format!(
                    "{what} lead ({measure}) over {} at T* ≤ {LEAD_T_MAX}",
                    r.name
                );
                let base = row("b", d.numerics, &q, v);
                let detail = detail.clone();
                out.push(if checked && r.name == "MM1952" {
                    bounded(base, 0.0, 0.20, detail)
                } else {
                    Row { detail, ..base }
                });
            }
        }
    }
    Ok(out)
}

/// (c): Z*(T* = 2) at dp = a/60 against a/30 (checked for the half-mass edge, information for
/// the foremost particle).
fn check_resolution(coarse: &Done, fine: &Done) -> anyhow::Result<Vec<Row>> {
    let mut out = Vec::new();
    for ((measure, zc, checked), (_, zf, _)) in measures(coarse).into_iter().zip(measures(fine)) {
        let vc = interpolate(&coarse.rec.t_star, zc, RESOLUTION_T)?;
        let vf = interpolate(&fine.rec.t_star, zf, RESOLUTION_T)?;
        let q = format!("Z*(T* = {RESOLUTION_T}) ({measure}) at dp = a/60 / at a/30 − 1");
        let detail = format!("{vf:.4} vs {vc:.4}");
        let base = row("c", coarse.numerics, &q, vf / vc - 1.0);
        out.push(if checked {
            bounded(base, -0.02, 0.02, detail)
        } else {
            Row { detail, ..base }
        });
    }
    Ok(out)
}

/// (d): meadow's bed front against DualSPHysics' record over its samples in the window
/// (checked), and meadow's half-mass edge against the same record (information).
fn check_dualsphysics(d: &Done, dsph: &Series) -> anyhow::Result<Vec<Row>> {
    let (lo, hi) = DSPH_WINDOW;
    let mut out = Vec::new();
    for (measure, z) in [("bed front", &d.rec.tip), ("half-mass edge", &d.rec.edge)] {
        // The lead of meadow over DualSPHysics: interpolate meadow at DualSPHysics' samples.
        let w = worst_lead(&d.rec.t_star, z, &dsph.t_star, &dsph.z_star, lo, hi)?
            .ok_or_else(|| anyhow::anyhow!("no DualSPHysics sample in ({lo}, {hi}]"))?;
        let all = leads(&d.rec.t_star, z, &dsph.t_star, &dsph.z_star, lo, hi)?;
        let (mn, mx) = all
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| {
                (a.min(l.lead), b.max(l.lead))
            });
        let q = format!("worst {measure} / DualSPHysics − 1 at {lo} < T* ≤ {hi}");
        let detail = format!(
            "{} samples, {} … {}; worst at T* {:.3}: {:.4} vs {:.4}",
            all.len(),
            pct(mn),
            pct(mx),
            w.t_star,
            w.z,
            w.z_ref
        );
        let base = row("d", d.numerics, &q, w.lead);
        out.push(if measure == "bed front" {
            bounded(base, -0.03, 0.03, detail)
        } else {
            Row { detail, ..base }
        });
    }
    Ok(out)
}

fn find<'a>(done: &'a [Done], name: &str) -> Option<&'a Done> {
    done.iter().find(|d| d.name == name)
}

/// Every row of the chosen checks.
fn evaluate(args: &Args, done: &[Done]) -> anyhow::Result<Vec<Row>> {
    let refs: Vec<Series> = ["MM1952", "MM1952_table", "KO1996"]
        .iter()
        .map(|n| dam_break::reference(n))
        .collect();
    let dsph = dam_break::parse_dualsphysics(dam_break::DUALSPHYSICS_FRONT_CSV)
        .map_err(anyhow::Error::msg)?;
    let mut rows = Vec::new();
    for (coarse, fine) in [
        ("mm_default_a30", "mm_default_a60"),
        ("mm_dsph_a30", "mm_dsph_a60"),
    ] {
        let Some(c) = find(done, coarse) else {
            continue;
        };
        if wanted(args, Which::Speed) {
            rows.extend(check_speed(c, &refs)?);
        }
        if wanted(args, Which::Lead) {
            rows.extend(check_lead(c, &refs)?);
        }
        if let Some(f) = find(done, fine) {
            rows.extend(check_resolution(c, f)?);
        }
    }
    if let Some(d) = find(done, "dsph_dsph_a100") {
        rows.extend(check_dualsphysics(d, &dsph)?);
    }
    Ok(rows)
}

/// `front.csv`: every run's record, one line per sample.
fn write_front_csv(path: &Path, done: &[Done]) -> anyhow::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        f,
        "# meadow dambreak: surge-front records (meadow::sph::dam_break::FrontRecord), Z* = x / a. \
         z_edge: half-mass leading edge, from the back wall's surface; z_tip: largest x of fluid \
         particles less than 0.05 a above the bed, in DualSPHysics' frame (meadow's x and z + \
         dp/2); z_nose: largest x of any fluid particle + dp/2."
    )?;
    writeln!(f, "run,numerics,a,dp,t,t_star,z_edge,z_tip,z_nose")?;
    for d in done {
        let r = &d.rec;
        for k in 0..r.t.len() {
            // Shortest round-trip decimals: `--replay` re-evaluates the very values.
            writeln!(
                f,
                "{},{},{},{},{},{},{},{},{}",
                d.name, d.numerics, r.a, r.dp, r.t[k], r.t_star[k], r.edge[k], r.tip[k], r.nose[k]
            )?;
        }
    }
    f.flush()?;
    Ok(())
}

/// `summary.json`: the rows and the runs.
fn write_summary(path: &Path, rows: &[Row], done: &[Done]) -> anyhow::Result<()> {
    let runs: Vec<serde_json::Value> = done
        .iter()
        .map(|d| {
            serde_json::json!({
                "run": d.name, "numerics": d.numerics, "a": d.rec.a, "dp": d.rec.dp,
                "particles": d.rec.particles, "steps": d.rec.steps,
                "wall_seconds": d.rec.wall_seconds, "threads": d.threads,
                "resolved_numerics": d.resolved,
            })
        })
        .collect();
    let v = serde_json::json!({
        "front_measures": {
            "a_b_c": "half-mass leading edge (meadow::sph::gauges::front); information: the foremost fluid particle's x + dp/2",
            "d": "largest x of fluid particles less than 0.05 a above the bed, DualSPHysics' frame",
        },
        "checks": rows,
        "runs": runs,
    });
    std::fs::write(path, serde_json::to_string_pretty(&v)? + "\n")?;
    Ok(())
}

fn print_table(rows: &[Row]) {
    println!("check  numerics      value     bound            pass  quantity");
    for r in rows {
        let bound = r
            .bound
            .map(|[a, b]| format!("[{}, {}]", pct(a), pct(b)))
            .unwrap_or_else(|| "info".into());
        let pass = match r.pass {
            Some(true) => "yes",
            Some(false) => "NO",
            None => "-",
        };
        println!(
            "{:<6} {:<13} {:>8}  {:<16} {:<5} {}\n{:>30}{}",
            r.check,
            r.numerics,
            pct(r.value),
            bound,
            pass,
            r.quantity,
            "",
            r.detail
        );
    }
}

/// Run `meadow dambreak`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.threads == 0 {
        anyhow::bail!("option --threads = 0: must be ≥ 1");
    }
    if !(args.dt_star.is_finite() && args.dt_star > 0.0 && args.dt_star <= 0.1) {
        anyhow::bail!("option --dt-star = {}: must lie in (0, 0.1]", args.dt_star);
    }
    let done = match &args.replay {
        Some(dir) => replay(dir)?,
        None => {
            let mut done = Vec::new();
            for spec in plan(&args) {
                done.push(execute(
                    &spec,
                    args.threads,
                    args.dt_star,
                    args.viscosity_form,
                )?);
            }
            done
        }
    };
    let rows = evaluate(&args, &done)?;
    std::fs::create_dir_all(&args.out)?;
    write_front_csv(&args.out.join("front.csv"), &done)?;
    write_summary(&args.out.join("summary.json"), &rows, &done)?;
    draw(&args.out.join("dam_break.png"), &done)?;
    print_table(&rows);
    println!("wrote {}", args.out.display());
    let failed = rows.iter().any(|r| r.pass == Some(false));
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// The records of an earlier output folder: `front.csv` for the samples, `summary.json` for
/// each run's size, steps, wall time, threads and resolved numerics.
fn replay(dir: &Path) -> anyhow::Result<Vec<Done>> {
    let text = std::fs::read_to_string(dir.join("front.csv"))?;
    let mut done: Vec<Done> = Vec::new();
    for (n, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#'))
        .skip(1)
    {
        let f: Vec<&str> = line.split(',').collect();
        let bad = || anyhow::anyhow!("{}: line {}: not a front record", dir.display(), n + 1);
        let &(name, numerics) = RUNS
            .iter()
            .find(|r| f.first() == Some(&r.0))
            .ok_or_else(bad)?;
        let v: Vec<f64> = f[2..]
            .iter()
            .map(|x| x.parse::<f64>())
            .collect::<Result<_, _>>()?;
        if v.len() != 7 {
            return Err(bad());
        }
        if !done.iter().any(|d| d.name == name) {
            let rec = FrontRecord {
                a: v[0],
                dp: v[1],
                t: vec![],
                t_star: vec![],
                edge: vec![],
                tip: vec![],
                nose: vec![],
                particles: 0,
                steps: 0,
                wall_seconds: 0.0,
            };
            done.push(Done {
                name,
                numerics,
                rec,
                threads: 0,
                resolved: serde_json::Value::Null,
            });
        }
        let r = &mut done
            .iter_mut()
            .find(|d| d.name == name)
            .ok_or_else(bad)?
            .rec;
        r.t.push(v[2]);
        r.t_star.push(v[3]);
        r.edge.push(v[4]);
        r.tip.push(v[5]);
        r.nose.push(v[6]);
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json"))?)?;
    for run in summary["runs"].as_array().into_iter().flatten() {
        if let Some(d) = done.iter_mut().find(|d| run["run"] == d.name) {
            d.rec.particles = run["particles"].as_u64().unwrap_or(0) as usize;
            d.rec.steps = run["steps"].as_u64().unwrap_or(0);
            d.rec.wall_seconds = run["wall_seconds"].as_f64().unwrap_or(f64::NAN);
            d.threads = run["threads"].as_u64().unwrap_or(0) as usize;
            d.resolved = run
                .get("resolved_numerics")
                .cloned()
                .unwrap_or(serde_json::Value::Null);
        }
    }
    Ok(done)
}

/// Legend text, colour and dash of a run's curve, and whether it goes in the upper panel.
fn style(name: &str) -> (&'static str, RGBColor, bool, bool) {
    let blue = RGBColor(0, 90, 200);
    let green = RGBColor(0, 150, 60);
    let magenta = RGBColor(200, 0, 160);
    match name {
        "mm_default_a30" => (
            "meadow, default numerics, a = 0.146 m, dp = a/30, half-mass edge",
            blue,
            false,
            true,
        ),
        "mm_default_a60" => ("meadow, default numerics, dp = a/60", blue, true, false),
        "mm_dsph_a30" => (
            "meadow, DualSPHysics' numerics, a = 0.146 m, dp = a/30, half-mass edge",
            green,
            false,
            true,
        ),
        "mm_dsph_a60" => (
            "meadow, DualSPHysics' numerics, dp = a/60",
            green,
            true,
            false,
        ),
        _ => (
            "meadow, DualSPHysics' numerics on its example (dp = 0.01 m), bed front",
            magenta,
            false,
            true,
        ),
    }
}

/// The figure: Z*(T*) of the runs at a/30 and on DualSPHysics' geometry with the references,
/// and every run's front relative to DualSPHysics' record.
fn draw(path: &Path, done: &[Done]) -> anyhow::Result<()> {
    let dsph = dam_break::parse_dualsphysics(dam_break::DUALSPHYSICS_FRONT_CSV)
        .map_err(anyhow::Error::msg)?;
    let curve = |d: &Done| {
        let (label, colour, dashed, _) = style(d.name);
        // A run with the reconstructed viscosity says so (the labels name the defaults).
        let label =
            if d.resolved.get("viscosity_form").and_then(|v| v.as_str()) == Some("reconstructed") {
                label.replace("numerics", "numerics with the reconstructed viscosity")
            } else {
                label.to_string()
            };
        let z = if d.name == "dsph_dsph_a100" {
            &d.rec.tip
        } else {
            &d.rec.edge
        };
        fig::Curve {
            label,
            t: d.rec.t_star.clone(),
            z: z.clone(),
            colour,
            dashed,
        }
    };
    let upper: Vec<fig::Curve> = done.iter().filter(|d| style(d.name).3).map(curve).collect();
    let lower: Vec<fig::Curve> = done.iter().map(curve).collect();
    let points = ["MM1952", "MM1952_table", "KO1996"]
        .iter()
        .map(|n| dam_break::reference(n))
        .collect::<Vec<_>>();
    fig::draw(path, &upper, &lower, &dsph, &points)
}

//! The built-in throughput cases of `meadow bench`: the standard case and the validation-numerics
//! preset, each at a given particle spacing.
use crate::case::{Case, CaseFile};

/// The built-in case text of the standard throughput case (10 m × 0.5 m, damping 7–10 m); `DP`
/// is replaced by the spacing.
pub const BENCH_CASE: &str = r#"
name = "bench"
[flume]
length = 10.0
depth = 0.5
damping = { x_start = 7.0, x_end = 10.0 }
[particles]
dp = DP
[numerics]
boundary = "dbc"
coefh = 1.0
coefsound = 20.0
cfl = 0.2
viscosity = 0.01
diffusion = "fourtakas"
delta = 0.1
shifting = 0.0
diffusion_surface = 0.0
[wavemaker]
kind = "irregular"
order = 2
spectrum = "jonswap"
hs = 0.05
tp = 1.5
gamma = 3.3
f_min = 0.33
f_max = 2.0
components = 100
seed = 1
ramp = 1.5
[[gauges]]
name = "g2"
x = 2.0
[[gauges]]
name = "g4"
x = 4.0
[output]
gauge_interval = 0.02
[run]
duration = 2.0
"#;

/// The standard throughput case at spacing `dp` (10 m flume, 0.5 m depth, JONSWAP Hs 0.05 m,
/// Tp 1.5 s, damping 7–10 m, 2 s).
pub fn bench_case(dp: f64) -> Result<Case, String> {
    let text = BENCH_CASE.replace("DP", &format!("{dp:?}"));
    let file = CaseFile::from_toml(&text).map_err(|e| e.to_string())?;
    file.validate("bench").map_err(|e| e.to_string())
}

/// The validation-numerics throughput case (`meadow bench --preset validation`): what the
/// validation runs cost per particle-step. The numerics of `validation/regular_generation`
/// (mDBC walls with free slip, coefh 2.0, Fourtakas diffusion, coefsound 10); second-order
/// regular waves H 0.06 m, T 2 s in 0.4 m of water at h/dp 12 (regular_generation's first run)
/// on a 14 m flume with damping from 10 m: about 8,000 particles. `DP` is replaced by the
/// spacing.
pub const VALIDATION_BENCH_CASE: &str = r#"
name = "bench_validation"
[flume]
length = 14.0
depth = 0.4
damping = { x_start = 10.0 }
[particles]
dp = DP
[numerics]
coefsound = 10.0
boundary = "mdbc"
slip = "free-slip"
coefh = 2.0
[wavemaker]
kind = "regular"
order = 2
height = 0.06
period = 2.0
ramp = 1.0
[[gauges]]
name = "c2"
x = 2.0
[[gauges]]
name = "c4"
x = 4.0
[output]
gauge_interval = 0.02
[run]
duration = 2.0
"#;

/// The spacing of [`VALIDATION_BENCH_CASE`] (h/dp = 12) \[m\].
pub const VALIDATION_BENCH_DP: f64 = 0.4 / 12.0;

/// The validation-numerics throughput case at spacing `dp` ([`VALIDATION_BENCH_CASE`]).
pub fn validation_bench_case(dp: f64) -> Result<Case, String> {
    let text = VALIDATION_BENCH_CASE.replace("DP", &format!("{dp:?}"));
    let file = CaseFile::from_toml(&text).map_err(|e| e.to_string())?;
    file.validate("bench_validation").map_err(|e| e.to_string())
}

//! The stability indices of the report (sections 2.3–2.5, Table 7), defined as in
//! `shared/spec/calspan-model.md`.
//!
//! Speeds where stability changes are found on a grid from [`IndexSettings::min_speed`] to
//! [`IndexSettings::max_speed`] and then refined by bisection to
//! [`IndexSettings::tolerance`] (1e-7 mph by default, so every crossing is good to better
//! than 1e-6 mph). A stability window narrower than the grid step (0.05 mph by default)
//! can be missed; nothing else is read off the grid.

use crate::calspan::{equations_of_motion, CalspanBicycle};
use crate::gains;
use crate::model::{check_speed, AnalysisError, Model, ModelId};
use crate::modes::{modal_roots, Mode};

const MPH: f64 = 0.447_04;

/// Where and how the indices are evaluated. Speeds in m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndexSettings {
    /// Speed of the oscillatory-mode evaluation (the report uses 12 mph).
    pub eval_speed: f64,
    /// Speed of the capsize time constant (the report uses 20 mph).
    pub capsize_speed: f64,
    /// Lowest speed searched ("near zero"; the models are singular at zero).
    pub min_speed: f64,
    /// Highest speed searched.
    pub max_speed: f64,
    /// Grid step of the search.
    pub grid_step: f64,
    /// Width to which every crossing speed is bisected.
    pub tolerance: f64,
}

/// Most grid points a search may use; a longer range coarsens the step instead.
pub const MAX_GRID_POINTS: usize = 200_000;
/// Bound on bisection steps.
pub const MAX_BISECTIONS: usize = 200;

impl Default for IndexSettings {
    fn default() -> Self {
        IndexSettings {
            eval_speed: 12.0 * MPH,
            capsize_speed: 20.0 * MPH,
            min_speed: 0.1 * MPH,
            max_speed: 100.0 * MPH,
            grid_step: 0.05 * MPH,
            tolerance: 1e-7 * MPH,
        }
    }
}

impl IndexSettings {
    fn validate(&self) -> Result<(), AnalysisError> {
        for (name, v) in [
            ("evaluation speed", self.eval_speed),
            ("capsize speed", self.capsize_speed),
            ("minimum search speed", self.min_speed),
            ("maximum search speed", self.max_speed),
        ] {
            check_speed(v).map_err(|_| {
                AnalysisError::InvalidArgument(format!(
                    "{name} {v} m/s is not allowed: give a finite speed greater than zero"
                ))
            })?;
        }
        if self.max_speed <= self.min_speed {
            return Err(AnalysisError::InvalidArgument(format!(
                "maximum search speed {} m/s must be above the minimum search speed {} m/s",
                self.max_speed, self.min_speed
            )));
        }
        if !(self.grid_step > 0.0 && self.grid_step.is_finite()) {
            return Err(AnalysisError::InvalidArgument(format!(
                "grid step {} m/s must be finite and greater than zero",
                self.grid_step
            )));
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(AnalysisError::InvalidArgument(format!(
                "tolerance {} m/s must be finite and greater than zero",
                self.tolerance
            )));
        }
        Ok(())
    }

    fn grid(&self) -> Vec<f64> {
        let span = self.max_speed - self.min_speed;
        let n = ((span / self.grid_step).ceil() as usize).clamp(1, MAX_GRID_POINTS - 1);
        (0..=n)
            .map(|k| self.min_speed + span * k as f64 / n as f64)
            .collect()
    }
}

/// One end of a speed interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// A speed where a root crosses the imaginary axis (m/s).
    Crossing(f64),
    /// The end of the searched range: the property holds at least this far (m/s).
    SearchBound(f64),
}

impl Limit {
    /// The speed (m/s).
    pub fn speed(self) -> f64 {
        match self {
            Limit::Crossing(v) | Limit::SearchBound(v) => v,
        }
    }
}

/// A range of speeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedInterval {
    /// Lower end.
    pub lo: Limit,
    /// Upper end.
    pub hi: Limit,
}

impl SpeedInterval {
    /// Width (m/s).
    pub fn width(&self) -> f64 {
        self.hi.speed() - self.lo.speed()
    }
}

/// The oscillatory mode at an evaluation speed: the complex pair of lowest natural
/// frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OscillatoryMode {
    /// The root with Im > 0 (1/s).
    pub root: num_complex::Complex64,
    /// Its mode by continuity (normally [`Mode::Oscillatory`]).
    pub mode: Mode,
    /// |λ|/2π (Hz).
    pub natural_frequency_hz: f64,
    /// −Re λ/|λ| (Table 7's "% of critical" holds this ratio: .34 means 34 %).
    pub damping_ratio: f64,
}

/// The first loss of oscillatory stability above the stable range's lower limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OscillatoryOnset {
    /// Speed at which a complex pair reaches Re λ = 0 (m/s).
    pub speed: f64,
    /// Im λ/2π there (Hz).
    pub frequency_hz: f64,
    /// Which pair, by continuity.
    pub mode: Mode,
}

/// Minimum free-control speeds: where the steady-state roll response to a control input
/// changes sign ("the speed at which the steer and roll responses are compatible"). The
/// report takes this index from its earlier steady-state study (its Reference 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeControlSpeeds {
    /// Steer-torque / position control, closed form `V_Φ² = A l/(M h cos σ)` (m/s).
    pub torque_closed_form: Option<f64>,
    /// Steer-torque / position control, lowest zero of the full model's exact φ/δ (m/s).
    pub torque_exact: Option<f64>,
    /// Rider-lean control, the printed Table 3 form as decoded (m/s).
    pub lean_table3: Option<f64>,
    /// Rider-lean control, lowest zero of the full model's exact φ/φ_R numerator (m/s).
    pub lean_exact: Option<f64>,
}

/// Every index for one bicycle and model.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityIndices {
    /// Model used for the root-based indices.
    pub model: ModelId,
    /// Settings used.
    pub settings: IndexSettings,
    /// Every speed interval in which all roots have negative real parts.
    pub stable_intervals: Vec<SpeedInterval>,
    /// The widest of them: the report's "speed range for unconditional stability".
    pub stable_range: Option<SpeedInterval>,
    /// `V_i = √(A l R / (i_F cos σ))` (m/s), where G_Δ changes sign.
    pub inversion_speed: Option<f64>,
    /// `V_G² = (I_3 l cos²σ + I_z t) g R / (i_F (l cos²σ + 2t))` (m/s), section 2.4.
    pub vg_speed: Option<f64>,
    /// Onset of oscillatory instability above the stable range.
    pub oscillatory_onset: Option<OscillatoryOnset>,
    /// The oscillatory mode at [`IndexSettings::eval_speed`].
    pub oscillatory_at_eval: Option<OscillatoryMode>,
    /// 1/λ of the positive real root at [`IndexSettings::capsize_speed`] (s); `None` when
    /// no real root is positive there.
    pub capsize_time_constant: Option<f64>,
    /// Minimum free-control speeds.
    pub free_control: FreeControlSpeeds,
}

/// `V_i = √(A l R / (i_F cos σ))`.
pub fn inversion_speed(bike: &CalspanBicycle) -> Option<f64> {
    let v2 = bike.a_fork() * bike.wheelbase * bike.wheel_radius
        / (bike.front_spin_inertia * bike.steer_axis_tilt.cos());
    (v2.is_finite() && v2 > 0.0).then(|| v2.sqrt())
}

/// `V_G² = (I_3 l cos²σ + I_z t) g R / (i_F (l cos²σ + 2t))` (section 2.4, with i_T = 2 i_F).
pub fn vg_speed(bike: &CalspanBicycle) -> Option<f64> {
    let c2 = bike.steer_axis_tilt.cos().powi(2);
    let l = bike.wheelbase;
    let t = bike.trail;
    let v2 =
        (bike.steer_inertia * l * c2 + bike.yaw_inertia * t) * bike.gravity * bike.wheel_radius
            / (bike.front_spin_inertia * (l * c2 + 2.0 * t));
    (v2.is_finite() && v2 > 0.0).then(|| v2.sqrt())
}

/// Bisects `[lo, hi]` where `positive(lo) != positive(hi)` down to `tol`; returns the
/// bracket.
fn bisect(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut positive: impl FnMut(f64) -> Result<bool, AnalysisError>,
) -> Result<(f64, f64), AnalysisError> {
    let p_lo = positive(lo)?;
    for _ in 0..MAX_BISECTIONS {
        if hi - lo <= tol {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if positive(mid)? == p_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// Computes every index.
pub fn stability_indices(
    model: &Model,
    settings: &IndexSettings,
) -> Result<StabilityIndices, AnalysisError> {
    settings.validate()?;
    let grid = settings.grid();
    let tol = settings.tolerance;

    // Max real part, and max real part among complex roots, on the grid (warm-started).
    let mut max_re = Vec::with_capacity(grid.len());
    let mut max_re_complex = Vec::with_capacity(grid.len());
    let mut prev = model.roots(grid[0])?;
    for &v in &grid {
        let r = model.roots_near(v, &prev)?;
        max_re.push(r.max_real());
        max_re_complex.push(max_real_complex(r.as_slice()));
        prev = r;
    }

    // Stable intervals.
    let unstable =
        |v: f64| -> Result<bool, AnalysisError> { Ok(model.roots(v)?.max_real() >= 0.0) };
    let mut stable_intervals = Vec::new();
    let mut start: Option<Limit> = (max_re[0] < 0.0).then_some(Limit::SearchBound(grid[0]));
    for k in 1..grid.len() {
        let (was, is) = (max_re[k - 1] < 0.0, max_re[k] < 0.0);
        if was != is {
            let (lo, hi) = bisect(grid[k - 1], grid[k], tol, unstable)?;
            let v = 0.5 * (lo + hi);
            if is {
                start = Some(Limit::Crossing(v));
            } else if let Some(s) = start.take() {
                stable_intervals.push(SpeedInterval {
                    lo: s,
                    hi: Limit::Crossing(v),
                });
            }
        }
    }
    if let Some(s) = start {
        stable_intervals.push(SpeedInterval {
            lo: s,
            hi: Limit::SearchBound(settings.max_speed),
        });
    }
    let stable_range = stable_intervals
        .iter()
        .copied()
        .max_by(|a, b| a.width().total_cmp(&b.width()));

    // Oscillatory onset: first upward crossing of a complex pair above the lower limit.
    let mut oscillatory_onset = None;
    if let Some(range) = stable_range {
        let lo_speed = range.lo.speed();
        let pair_unstable = |v: f64| -> Result<bool, AnalysisError> {
            Ok(max_real_complex(model.roots(v)?.as_slice()) >= 0.0)
        };
        for k in 1..grid.len() {
            if grid[k - 1] <= lo_speed {
                continue;
            }
            if max_re_complex[k - 1] < 0.0 && max_re_complex[k] >= 0.0 {
                let (lo, hi) = bisect(grid[k - 1], grid[k], tol, pair_unstable)?;
                let v = 0.5 * (lo + hi);
                let at = modal_roots(model, hi)?;
                let root = at
                    .roots
                    .iter()
                    .filter(|r| r.value.im > 0.0)
                    .max_by(|a, b| a.value.re.total_cmp(&b.value.re));
                if let Some(root) = root {
                    oscillatory_onset = Some(OscillatoryOnset {
                        speed: v,
                        frequency_hz: root.value.im / std::f64::consts::TAU,
                        mode: root.mode,
                    });
                }
                break;
            }
        }
    }

    // The oscillatory mode at the evaluation speed.
    let at_eval = modal_roots(model, settings.eval_speed)?;
    let oscillatory_at_eval = at_eval.lowest_frequency_pair().map(|r| OscillatoryMode {
        root: r.value,
        mode: r.mode,
        natural_frequency_hz: r.natural_frequency_hz().unwrap_or(0.0),
        damping_ratio: r.damping_ratio().unwrap_or(0.0),
    });

    // Capsize time constant.
    let at_capsize = modal_roots(model, settings.capsize_speed)?;
    let positive_real: Vec<_> = at_capsize
        .roots
        .iter()
        .filter(|r| r.value.im == 0.0 && r.value.re > 0.0)
        .collect();
    let capsize_root = positive_real
        .iter()
        .find(|r| r.mode == Mode::Capsize)
        .or_else(|| {
            positive_real
                .iter()
                .min_by(|a, b| a.value.re.total_cmp(&b.value.re))
        });
    let capsize_time_constant = capsize_root.map(|r| 1.0 / r.value.re);

    let free_control = free_control_speeds(&model.bike, &grid, tol)?;

    Ok(StabilityIndices {
        model: model.id,
        settings: *settings,
        stable_intervals,
        stable_range,
        inversion_speed: inversion_speed(&model.bike),
        vg_speed: vg_speed(&model.bike),
        oscillatory_onset,
        oscillatory_at_eval,
        capsize_time_constant,
        free_control,
    })
}

fn max_real_complex(z: &[num_complex::Complex64]) -> f64 {
    z.iter()
        .filter(|z| z.im != 0.0)
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Lowest zero of `f` on the grid, bisected; `None` when `f` keeps its sign.
fn lowest_zero(
    grid: &[f64],
    tol: f64,
    f: impl Fn(f64) -> Option<f64>,
) -> Result<Option<f64>, AnalysisError> {
    let mut prev: Option<(f64, f64)> = None;
    for &v in grid {
        let Some(y) = f(v) else {
            prev = None;
            continue;
        };
        if let Some((v0, y0)) = prev {
            if (y0 < 0.0) != (y < 0.0) {
                let (lo, hi) = bisect(v0, v, tol, |x| Ok(f(x).is_some_and(|y| y >= 0.0)))?;
                return Ok(Some(0.5 * (lo + hi)));
            }
        }
        prev = Some((v, y));
    }
    Ok(None)
}

/// The minimum free-control speeds of a bicycle (they do not depend on the root model).
pub fn free_control_speeds(
    bike: &CalspanBicycle,
    grid: &[f64],
    tol: f64,
) -> Result<FreeControlSpeeds, AnalysisError> {
    let torque_exact = lowest_zero(grid, tol, |v| {
        gains::position_control_exact(bike, v).map(|x| x[2])
    })?;
    let lean_exact = match bike.rider_lean {
        None => None,
        // Numerator of φ/φ_R at s = 0: the cofactor of the roll row and roll column. The
        // ratio itself also changes sign at its pole, so the numerator is what is searched.
        Some(_) => lowest_zero(grid, tol, |v| {
            Some(equations_of_motion(bike, v).cofactor(2, 2).eval(0.0))
        })?,
    };
    Ok(FreeControlSpeeds {
        torque_closed_form: gains::torque_free_control_speed_closed_form(bike),
        torque_exact,
        lean_table3: bike
            .rider_lean
            .and_then(|_| gains::lean_free_control_speed_table3(bike)),
        lean_exact,
    })
}

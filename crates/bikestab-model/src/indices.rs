//! The stability indices of the report (sections 2.3–2.5, Table 7), defined as in
//! `shared/spec/calspan-model.md`.
//!
//! Speeds where stability changes are bracketed on a grid from [`IndexSettings::min_speed`]
//! to [`IndexSettings::max_speed`] (roots followed by continuity, so each crossing is known
//! to be a real root or a complex pair), then solved on the polynomial criterion of that
//! crossing (the constant coefficient, or the Hurwitz determinant Δ_{n−1}) by bisection to
//! machine precision. Where the criterion does not change sign across the bracket, the
//! crossing is bisected on the roots themselves to [`IndexSettings::tolerance`] (1e-7 mph)
//! instead. A stability window narrower than the grid step (0.05 mph) can be missed;
//! nothing else is read off the grid.

use crate::calspan::{equations_of_motion, CalspanBicycle};
use crate::criteria;
use crate::gains;
use crate::model::{check_speed, AnalysisError, Model, ModelId};
use crate::modes::{modal_roots, ModalRoots, Mode, Tracker};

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
    /// Weave speed (m/s): the lowest speed at which the oscillatory (weave) pair becomes
    /// stable. Meijaard et al.'s v_w for the Whipple model.
    pub weave_speed: Option<f64>,
    /// Capsize speed (m/s): the lowest speed at which a real root becomes unstable (the
    /// divergent capsize instability). Meijaard et al.'s v_c for the Whipple model.
    pub capsize_speed: Option<f64>,
    /// The mode, by continuity, of the root that crosses at the capsize speed (normally
    /// [`Mode::Capsize`]).
    pub capsize_crossing_mode: Option<Mode>,
    /// Where the two real roots that form the oscillatory pair meet (Meijaard et al.'s v_d).
    pub oscillatory_bifurcation: Option<Bifurcation>,
    /// `V_i = √(A l R / (i_F cos σ))` (m/s), where G_Δ changes sign (Calspan models).
    pub inversion_speed: Option<f64>,
    /// `V_G² = (I_3 l cos²σ + I_z t) g R / (i_F (l cos²σ + 2t))` (m/s), section 2.4
    /// (Calspan models).
    pub vg_speed: Option<f64>,
    /// Onset of oscillatory instability above the stable range.
    pub oscillatory_onset: Option<OscillatoryOnset>,
    /// The oscillatory mode at [`IndexSettings::eval_speed`].
    pub oscillatory_at_eval: Option<OscillatoryMode>,
    /// 1/λ of the positive real root at [`IndexSettings::capsize_speed`] (s); `None` when
    /// no real root is positive there.
    pub capsize_time_constant: Option<f64>,
    /// Minimum free-control speeds (Calspan models).
    pub free_control: Option<FreeControlSpeeds>,
}

/// A double real root: where two real roots meet and become a complex pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bifurcation {
    /// Speed (m/s).
    pub speed: f64,
    /// The double root (1/s).
    pub double_root: f64,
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

/// Which criterion a crossing satisfies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Crossing {
    Real,
    Complex,
}

fn criterion(model: &Model, v: f64, kind: Crossing) -> Result<Option<f64>, AnalysisError> {
    let p = model.characteristic(v)?;
    Ok(match kind {
        Crossing::Real => criteria::real_crossing(&p),
        Crossing::Complex => criteria::complex_crossing(&p),
    })
}

/// Solves a crossing in `[lo, hi]` on its polynomial criterion to machine precision, or,
/// when the criterion does not change sign there, by bisection on `fallback` (a predicate
/// that is false at `lo` and true at `hi`, or the reverse) to `tol`.
fn solve_crossing(
    model: &Model,
    lo: f64,
    hi: f64,
    kind: Crossing,
    tol: f64,
    fallback: impl FnMut(f64) -> Result<bool, AnalysisError>,
) -> Result<f64, AnalysisError> {
    let (c_lo, c_hi) = (criterion(model, lo, kind)?, criterion(model, hi, kind)?);
    if let (Some(a), Some(b)) = (c_lo, c_hi) {
        if a != 0.0 && b != 0.0 && (a < 0.0) != (b < 0.0) {
            let negative_at_lo = a < 0.0;
            let (mut l, mut h) = (lo, hi);
            for _ in 0..MAX_BISECTIONS {
                let mid = 0.5 * (l + h);
                if mid <= l || mid >= h {
                    break; // adjacent doubles: done
                }
                let Some(c) = criterion(model, mid, kind)? else {
                    break;
                };
                if c == 0.0 {
                    return Ok(mid);
                }
                if (c < 0.0) == negative_at_lo {
                    l = mid;
                } else {
                    h = mid;
                }
            }
            return Ok(0.5 * (l + h));
        }
    }
    let (l, h) = bisect(lo, hi, tol, fallback)?;
    Ok(0.5 * (l + h))
}

/// The first grid interval where a tracked root accepted by `which` changes the sign of
/// its real part in the direction `to_unstable`, with the crossing's kind and the root's
/// mode.
fn first_crossing(
    tracked: &[ModalRoots],
    which: impl Fn(&crate::modes::ModalRoot) -> bool,
    to_unstable: bool,
) -> Option<(usize, Crossing, Mode)> {
    for k in 1..tracked.len() {
        for r0 in tracked[k - 1]
            .roots
            .iter()
            .filter(|x| which(x) && x.value.im >= 0.0)
        {
            let Some(r1) = tracked[k].roots.iter().find(|x| x.track == r0.track) else {
                continue;
            };
            if !which(r1) {
                continue;
            }
            let (a, b) = (r0.value.re, r1.value.re);
            let crossed = if to_unstable {
                a < 0.0 && b >= 0.0
            } else {
                a >= 0.0 && b < 0.0
            };
            if crossed {
                let kind = if r0.value.im != 0.0 && r1.value.im != 0.0 {
                    Crossing::Complex
                } else {
                    Crossing::Real
                };
                return Some((k, kind, r1.mode));
            }
        }
    }
    None
}

/// Computes every index.
pub fn stability_indices(
    model: &Model,
    settings: &IndexSettings,
) -> Result<StabilityIndices, AnalysisError> {
    settings.validate()?;
    let grid = settings.grid();
    let tol = settings.tolerance;

    // Every root on the grid, followed by continuity.
    let mut tracker = Tracker::new(model)?;
    let tracked: Vec<ModalRoots> = grid
        .iter()
        .map(|&v| tracker.advance_to(v))
        .collect::<Result<_, _>>()?;

    // Stable intervals (the fast path, shared with design-space maps).
    let stable_intervals = stable_intervals_on(model, &grid, settings)?;
    let stable_range = stable_intervals
        .iter()
        .copied()
        .max_by(|a, b| a.width().total_cmp(&b.width()));

    // Weave speed: the oscillatory pair becomes stable. Capsize speed: a real root becomes
    // unstable (the report's divergent capsize instability). Usually that root is the
    // capsize root; where the oscillatory pair has split into two real roots, one of those
    // can be the one that crosses (configuration 6), so the crossing is found on every real
    // root and its mode reported.
    let weave_speed = match first_crossing(&tracked, |x| x.mode == Mode::Oscillatory, false) {
        Some((k, kind, _)) => {
            let osc_unstable = |v: f64| -> Result<bool, AnalysisError> {
                let r = modal_roots(model, v)?;
                let unstable = r.of_mode(Mode::Oscillatory).any(|x| x.value.re >= 0.0);
                Ok(unstable)
            };
            Some(solve_crossing(
                model,
                grid[k - 1],
                grid[k],
                kind,
                tol,
                osc_unstable,
            )?)
        }
        None => None,
    };
    let (capsize_speed, capsize_crossing_mode) =
        match first_crossing(&tracked, |x| x.value.im == 0.0, true) {
            Some((k, _, mode)) => {
                let real_unstable = |v: f64| -> Result<bool, AnalysisError> {
                    Ok(model
                        .roots(v)?
                        .as_slice()
                        .iter()
                        .any(|z| z.im == 0.0 && z.re >= 0.0))
                };
                let v = solve_crossing(
                    model,
                    grid[k - 1],
                    grid[k],
                    Crossing::Real,
                    tol,
                    real_unstable,
                )?;
                (Some(v), Some(mode))
            }
            None => (None, None),
        };
    let oscillatory_bifurcation = bifurcation(model, &grid, &tracked)?;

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
            let (a, b) = (max_complex(&tracked[k - 1]), max_complex(&tracked[k]));
            if a < 0.0 && b >= 0.0 {
                let v = solve_crossing(
                    model,
                    grid[k - 1],
                    grid[k],
                    Crossing::Complex,
                    tol,
                    pair_unstable,
                )?;
                let at = modal_roots(model, v)?;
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

    let calspan = model.calspan_bicycle();
    let free_control = match calspan {
        Some(b) => Some(free_control_speeds(b, &grid, tol)?),
        None => None,
    };

    Ok(StabilityIndices {
        model: model.id(),
        settings: *settings,
        stable_intervals,
        stable_range,
        weave_speed,
        capsize_speed,
        capsize_crossing_mode,
        oscillatory_bifurcation,
        inversion_speed: calspan.and_then(inversion_speed),
        vg_speed: calspan.and_then(vg_speed),
        oscillatory_onset,
        oscillatory_at_eval,
        capsize_time_constant,
        free_control,
    })
}

fn max_complex(r: &ModalRoots) -> f64 {
    r.roots
        .iter()
        .filter(|x| x.value.im != 0.0)
        .map(|x| x.value.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Where the two real roots of the oscillatory lineage meet, solved by Newton's method on
/// `p(s; v) = 0, ∂p/∂s(s; v) = 0` from the grid bracket (bounded; `None` if it does not
/// converge).
fn bifurcation(
    model: &Model,
    grid: &[f64],
    tracked: &[ModalRoots],
) -> Result<Option<Bifurcation>, AnalysisError> {
    for k in 1..grid.len() {
        let before: Vec<f64> = tracked[k - 1]
            .of_mode(Mode::OscillatoryReal)
            .map(|x| x.value.re)
            .collect();
        let after = tracked[k].of_mode(Mode::Oscillatory).count();
        if before.len() != 2 || after != 2 {
            continue;
        }
        let mut v = grid[k - 1];
        let mut s = 0.5 * (before[0] + before[1]);
        for _ in 0..60 {
            let p = model.characteristic(v)?;
            let pv = model.characteristic_dv(v)?;
            let ps = p.derivative();
            let (f1, f2) = (p.eval(s), ps.eval(s));
            // Jacobian [[p_s, p_v], [p_ss, p_sv]].
            let (j11, j12) = (ps.eval(s), pv.eval(s));
            let (j21, j22) = (ps.derivative().eval(s), pv.derivative().eval(s));
            let det = j11 * j22 - j12 * j21;
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let ds = (f1 * j22 - j12 * f2) / det;
            let dv = (j11 * f2 - j21 * f1) / det;
            s -= ds;
            v -= dv;
            if !(v.is_finite() && s.is_finite()) || v <= 0.0 {
                break;
            }
            if dv.abs() <= 4.0 * f64::EPSILON * v.abs()
                && ds.abs() <= 4.0 * f64::EPSILON * s.abs().max(1e-300)
            {
                return Ok(Some(Bifurcation {
                    speed: v,
                    double_root: s,
                }));
            }
        }
        // A converged pair of iterates at the rounding floor also counts.
        if v.is_finite()
            && v > grid[k - 1] - (grid[k] - grid[k - 1])
            && v < grid[k] + (grid[k] - grid[k - 1])
        {
            let p = model.characteristic(v)?;
            let scale = p
                .coeffs()
                .iter()
                .rev()
                .fold(0.0, |acc: f64, &a| acc * s.abs() + a.abs());
            if p.eval(s).abs() <= 1e-12 * scale {
                return Ok(Some(Bifurcation {
                    speed: v,
                    double_root: s,
                }));
            }
        }
        return Ok(None);
    }
    Ok(None)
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

/// The speed intervals in which every root has a negative real part, found on `grid` with
/// warm-started roots (no mode labels: the fast path, also used for design-space maps) and
/// each end solved on its polynomial criterion. A crossing is a real root's when the number
/// of real roots with Re λ ≥ 0 changes across the bracket, a pair's otherwise.
pub fn stable_intervals_on(
    model: &Model,
    grid: &[f64],
    settings: &IndexSettings,
) -> Result<Vec<SpeedInterval>, AnalysisError> {
    if grid.is_empty() {
        return Ok(Vec::new());
    }
    let mut follow = crate::model::RootFollower::new(model);
    let mut roots = Vec::with_capacity(grid.len());
    for &v in grid {
        roots.push(follow.next(v)?);
    }
    let unstable_reals = |r: &crate::roots::Roots| {
        r.as_slice()
            .iter()
            .filter(|z| z.im == 0.0 && z.re >= 0.0)
            .count()
    };
    let unstable =
        |v: f64| -> Result<bool, AnalysisError> { Ok(model.roots(v)?.max_real() >= 0.0) };
    let mut out = Vec::new();
    let mut start: Option<Limit> =
        (roots[0].max_real() < 0.0).then_some(Limit::SearchBound(grid[0]));
    for k in 1..grid.len() {
        let (was, is) = (roots[k - 1].max_real() < 0.0, roots[k].max_real() < 0.0);
        if was != is {
            let kind = if unstable_reals(&roots[k - 1]) != unstable_reals(&roots[k]) {
                Crossing::Real
            } else {
                Crossing::Complex
            };
            let v = solve_crossing(
                model,
                grid[k - 1],
                grid[k],
                kind,
                settings.tolerance,
                unstable,
            )?;
            if is {
                start = Some(Limit::Crossing(v));
            } else if let Some(s) = start.take() {
                out.push(SpeedInterval {
                    lo: s,
                    hi: Limit::Crossing(v),
                });
            }
        }
    }
    if let Some(s) = start {
        out.push(SpeedInterval {
            lo: s,
            hi: Limit::SearchBound(settings.max_speed),
        });
    }
    Ok(out)
}

/// The widest stable interval on the settings' grid (the fast path of
/// [`stability_indices`]'s `stable_range`: the same grid gives the same value).
pub fn stable_range(
    model: &Model,
    settings: &IndexSettings,
) -> Result<Option<SpeedInterval>, AnalysisError> {
    settings.validate()?;
    let grid = settings.grid();
    Ok(stable_intervals_on(model, &grid, settings)?
        .into_iter()
        .max_by(|a, b| a.width().total_cmp(&b.width())))
}

/// An index a design-space map can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IndexKind {
    /// Width of the stable speed range (m/s); 0 when there is none.
    StableRangeWidth,
    /// Its lower limit (m/s).
    StableRangeLow,
    /// Its upper limit (m/s).
    StableRangeHigh,
    /// The weave speed (m/s).
    WeaveSpeed,
    /// The capsize speed (m/s).
    CapsizeSpeed,
    /// The inversion speed (m/s).
    InversionSpeed,
    /// V_G (m/s).
    VgSpeed,
    /// Onset of oscillatory instability (m/s).
    OnsetSpeed,
    /// Frequency at the onset (Hz).
    OnsetFrequency,
    /// Oscillatory natural frequency at the evaluation speed (Hz).
    OscillatoryFrequency,
    /// Oscillatory damping ratio at the evaluation speed.
    OscillatoryDamping,
    /// Capsize time constant at its evaluation speed (s).
    CapsizeTimeConstant,
}

impl IndexKind {
    /// Every kind.
    pub const ALL: [IndexKind; 12] = [
        IndexKind::StableRangeWidth,
        IndexKind::StableRangeLow,
        IndexKind::StableRangeHigh,
        IndexKind::WeaveSpeed,
        IndexKind::CapsizeSpeed,
        IndexKind::InversionSpeed,
        IndexKind::VgSpeed,
        IndexKind::OnsetSpeed,
        IndexKind::OnsetFrequency,
        IndexKind::OscillatoryFrequency,
        IndexKind::OscillatoryDamping,
        IndexKind::CapsizeTimeConstant,
    ];

    /// Name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            IndexKind::StableRangeWidth => "stable-range-width",
            IndexKind::StableRangeLow => "stable-range-low",
            IndexKind::StableRangeHigh => "stable-range-high",
            IndexKind::WeaveSpeed => "weave-speed",
            IndexKind::CapsizeSpeed => "capsize-speed",
            IndexKind::InversionSpeed => "inversion-speed",
            IndexKind::VgSpeed => "vg-speed",
            IndexKind::OnsetSpeed => "onset-speed",
            IndexKind::OnsetFrequency => "onset-frequency",
            IndexKind::OscillatoryFrequency => "oscillatory-frequency",
            IndexKind::OscillatoryDamping => "oscillatory-damping",
            IndexKind::CapsizeTimeConstant => "capsize-time-constant",
        }
    }

    /// `true` for the kinds that are speeds (m/s).
    pub fn is_speed(self) -> bool {
        !matches!(
            self,
            IndexKind::OnsetFrequency
                | IndexKind::OscillatoryFrequency
                | IndexKind::OscillatoryDamping
                | IndexKind::CapsizeTimeConstant
        )
    }

    /// The index's value in a full set of indices.
    pub fn of(self, ix: &StabilityIndices) -> Option<f64> {
        match self {
            IndexKind::StableRangeWidth => Some(ix.stable_range.map(|r| r.width()).unwrap_or(0.0)),
            IndexKind::StableRangeLow => ix.stable_range.map(|r| r.lo.speed()),
            IndexKind::StableRangeHigh => ix.stable_range.map(|r| r.hi.speed()),
            IndexKind::WeaveSpeed => ix.weave_speed,
            IndexKind::CapsizeSpeed => ix.capsize_speed,
            IndexKind::InversionSpeed => ix.inversion_speed,
            IndexKind::VgSpeed => ix.vg_speed,
            IndexKind::OnsetSpeed => ix.oscillatory_onset.map(|o| o.speed),
            IndexKind::OnsetFrequency => ix.oscillatory_onset.map(|o| o.frequency_hz),
            IndexKind::OscillatoryFrequency => {
                ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz)
            }
            IndexKind::OscillatoryDamping => ix.oscillatory_at_eval.map(|o| o.damping_ratio),
            IndexKind::CapsizeTimeConstant => ix.capsize_time_constant,
        }
    }
}

/// One index for one model, by the cheapest route that gives the same value as
/// [`stability_indices`]: closed forms, the fast stable-range search, or the full set.
pub fn index_value(
    model: &Model,
    kind: IndexKind,
    settings: &IndexSettings,
) -> Result<Option<f64>, AnalysisError> {
    match kind {
        IndexKind::InversionSpeed => Ok(model.calspan_bicycle().and_then(inversion_speed)),
        IndexKind::VgSpeed => Ok(model.calspan_bicycle().and_then(vg_speed)),
        IndexKind::StableRangeWidth => Ok(Some(
            stable_range(model, settings)?
                .map(|r| r.width())
                .unwrap_or(0.0),
        )),
        IndexKind::StableRangeLow => Ok(stable_range(model, settings)?.map(|r| r.lo.speed())),
        IndexKind::StableRangeHigh => Ok(stable_range(model, settings)?.map(|r| r.hi.speed())),
        _ => Ok(kind.of(&stability_indices(model, settings)?)),
    }
}

/// One cell of a design-space map: `base` with two parameters set, analysed by model `id`
/// for index `kind`. `None` where the bicycle is not allowed (e.g. a c.g. outside the
/// wheelbase) or the index is undefined there.
#[allow(clippy::too_many_arguments)]
pub fn map_cell(
    base: &crate::calspan::CalspanBicycle,
    id: ModelId,
    x: (crate::calspan::CalspanParameter, f64),
    y: (crate::calspan::CalspanParameter, f64),
    kind: IndexKind,
    settings: &IndexSettings,
) -> Option<f64> {
    let b = y.0.set(&x.0.set(base, x.1), y.1);
    let model = Model::new(id, b).ok()?;
    index_value(&model, kind, settings)
        .ok()
        .flatten()
        .filter(|v| v.is_finite())
}

/// The settings a design-space map uses: the default ones with a 0.1 mph search grid up to
/// `max_speed`. Crossings are solved exactly whatever the grid; the grid only bounds the
/// narrowest stability window that can be seen.
pub fn map_settings(max_speed: f64) -> IndexSettings {
    IndexSettings {
        max_speed,
        grid_step: 0.1 * MPH,
        ..IndexSettings::default()
    }
}

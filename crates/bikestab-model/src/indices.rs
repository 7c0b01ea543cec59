//! The stability indices of the report (sections 2.3–2.5, Table 7), defined as in
//! `shared/spec/calspan-model.md`.
//!
//! [`stability_indices`] takes every speed where stability changes from the exact
//! boundaries of [`crate::boundaries`]: the zeros of the constant coefficient and of the
//! Hurwitz determinant Δ_{n−1} as polynomials in V, all of them isolated with certainty in
//! `[min_speed, max_speed]` and refined to adjacent doubles, so a stability window of any
//! width is found. Modes come from following the roots by continuity ([`Tracker`]).
//!
//! [`stability_indices_grid`] is the earlier method, kept for the benchmarks and the
//! agreement tests: crossings bracketed on a grid ([`IndexSettings::grid_step`], 0.05 mph)
//! and solved on their criterion, where a window narrower than the grid step can be
//! missed.

use crate::boundaries::{
    lowest_numerator_zero, stability_boundaries, stable_windows, BoundaryError, Criterion,
    Crossing, CrossingKind, Direction, NonCrossing, SpeedCharacteristic, StableWindow,
};
use crate::calspan::{compact, equations_of_motion, CalspanBicycle};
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
    /// Grid step of the search by [`stability_indices_grid`] (the exact method does not
    /// use it).
    pub grid_step: f64,
    /// Width to which [`stability_indices_grid`] bisects a crossing that its criterion
    /// does not bracket (the exact method refines every crossing to adjacent doubles).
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
                    "{name} {} m/s is not allowed: give a finite speed greater than zero",
                    compact(v)
                ))
            })?;
        }
        if self.max_speed <= self.min_speed {
            return Err(AnalysisError::InvalidArgument(format!(
                "maximum search speed {} m/s must be above the minimum search speed {} m/s",
                compact(self.max_speed),
                compact(self.min_speed)
            )));
        }
        if !(self.grid_step > 0.0 && self.grid_step.is_finite()) {
            return Err(AnalysisError::InvalidArgument(format!(
                "grid step {} m/s must be finite and greater than zero",
                compact(self.grid_step)
            )));
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(AnalysisError::InvalidArgument(format!(
                "tolerance {} m/s must be finite and greater than zero",
                compact(self.tolerance)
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
    /// Every speed interval in which all roots have negative real parts, in increasing
    /// speed (the same windows as [`StabilityIndices::stable_speed_windows`], an open upper
    /// end shown as [`Limit::SearchBound`] at the top of the range).
    pub stable_intervals: Vec<SpeedInterval>,
    /// Every window of unconditional stability in the searched range, in increasing speed;
    /// `hi` is `None` when the window is still open at the top of the range.
    pub stable_speed_windows: Vec<StableWindow>,
    /// The report's "speed range for unconditional stability": the widest window (of equal
    /// widths, the higher). The report's bicycles have one window; where there are several,
    /// the others are in [`StabilityIndices::stable_speed_windows`].
    pub stable_range: Option<SpeedInterval>,
    /// Every imaginary-axis crossing in the searched range, with the mode of the crossing
    /// root by continuity. Empty from [`stability_indices_grid`], which does not enumerate
    /// them.
    pub crossings: Vec<LabelledCrossing>,
    /// Zeros of the Hurwitz determinant that are not crossings (two roots summing to zero
    /// off the axis). Empty from [`stability_indices_grid`].
    pub non_crossings: Vec<NonCrossing>,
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

/// An imaginary-axis crossing with the mode, by continuity, of the root that crosses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LabelledCrossing {
    /// Where, which kind, which way.
    pub crossing: Crossing,
    /// The mode of the crossing root (for a real root, the tracked real root nearest
    /// zero; for a pair, the tracked root nearest iω).
    pub mode: Mode,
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
/// bracket. A bracket whose ends agree holds no change to find: that is an error (it
/// used to return the upper end as if it were the answer).
fn bisect(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    mut positive: impl FnMut(f64) -> Result<bool, AnalysisError>,
) -> Result<(f64, f64), AnalysisError> {
    let p_lo = positive(lo)?;
    if positive(hi)? == p_lo {
        return Err(BoundaryError::NoChangeInBracket { lo, hi }.into());
    }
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
enum GridCrossing {
    Real,
    Complex,
}

fn criterion(model: &Model, v: f64, kind: GridCrossing) -> Result<Option<f64>, AnalysisError> {
    let p = model.characteristic(v)?;
    Ok(match kind {
        GridCrossing::Real => criteria::real_crossing(&p),
        GridCrossing::Complex => criteria::complex_crossing(&p),
    })
}

/// Solves a crossing in `[lo, hi]` on its polynomial criterion to machine precision, or,
/// when the criterion does not change sign there, by bisection on `fallback` (a predicate
/// that is false at `lo` and true at `hi`, or the reverse) to `tol`.
fn solve_crossing(
    model: &Model,
    lo: f64,
    hi: f64,
    kind: GridCrossing,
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
) -> Option<(usize, GridCrossing, Mode)> {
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
                    GridCrossing::Complex
                } else {
                    GridCrossing::Real
                };
                return Some((k, kind, r1.mode));
            }
        }
    }
    None
}

/// Computes every index on a speed grid (the method before [`stability_indices`]): every
/// root tracked at each grid point, each crossing bracketed where the grid sees a change
/// and solved on its criterion. A stability window narrower than
/// [`IndexSettings::grid_step`] can be missed. Kept for the benchmarks and the agreement
/// tests; [`stability_indices`] is exact.
pub fn stability_indices_grid(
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
                    GridCrossing::Real,
                    tol,
                    real_unstable,
                )?;
                (Some(v), Some(mode))
            }
            None => (None, None),
        };
    let oscillatory_bifurcation = bifurcation(&SpeedCharacteristic::new(model)?, &grid, &tracked)?;

    // Oscillatory onset: first upward crossing of a complex pair above the lower limit.
    let mut oscillatory_onset = None;
    if let Some(range) = stable_range {
        let lo_speed = range.lo.speed();
        let pair_unstable = |v: f64| -> Result<bool, AnalysisError> {
            Ok(max_real_complex(model.roots(v)?.as_slice()) >= 0.0)
        };
        if let Some(k) = onset_bracket(&tracked, &grid, lo_speed) {
            {
                let v = solve_crossing(
                    model,
                    grid[k - 1],
                    grid[k],
                    GridCrossing::Complex,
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
            }
        }
    }

    let (oscillatory_at_eval, capsize_time_constant) = at_evaluation_speeds(model, settings)?;

    let calspan = model.calspan_bicycle();
    let free_control = match calspan {
        Some(b) => Some(free_control_speeds(b, &grid, tol)?),
        None => None,
    };

    let stable_speed_windows = stable_intervals
        .iter()
        .map(|i| StableWindow {
            lo: i.lo,
            hi: match i.hi {
                Limit::Crossing(v) => Some(v),
                Limit::SearchBound(_) => None,
            },
        })
        .collect();
    Ok(StabilityIndices {
        model: model.id(),
        settings: *settings,
        stable_intervals,
        stable_speed_windows,
        stable_range,
        crossings: Vec::new(),
        non_crossings: Vec::new(),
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

/// Computes every index from the exact stability boundaries
/// ([`crate::boundaries::stability_boundaries`]): every crossing in
/// `[min_speed, max_speed]` is a certified zero of `a_0(V)` or `Δ_{n−1}(V)` refined to
/// adjacent doubles, whatever its distance from the next (no grid: a window of any width is
/// found). Modes are then read off one [`Tracker`] pass from the anchor speed through the
/// range in steps of at most [`crate::modes::MAX_STEP_RATIO`], which also brackets the
/// oscillatory bifurcation; the free-control speeds are the lowest zeros of their
/// numerators, exact in V. [`IndexSettings::grid_step`] and [`IndexSettings::tolerance`]
/// are not used.
pub fn stability_indices(
    model: &Model,
    settings: &IndexSettings,
) -> Result<StabilityIndices, AnalysisError> {
    settings.validate()?;
    let (lo, hi) = (settings.min_speed, settings.max_speed);
    let bd = stability_boundaries(model, lo, hi)?;
    let stable_intervals: Vec<SpeedInterval> = bd.windows.iter().map(|w| w.interval(hi)).collect();
    let stable_range = stable_intervals
        .iter()
        .copied()
        .max_by(|a, b| a.width().total_cmp(&b.width()));

    // One tracked pass: geometric steps of the tracker's own ratio through the range, with
    // every crossing speed among them.
    let mut speeds: Vec<f64> = Vec::new();
    let mut v = lo;
    while v < hi && speeds.len() < MAX_GRID_POINTS {
        speeds.push(v);
        v *= crate::modes::MAX_STEP_RATIO;
    }
    speeds.push(hi);
    speeds.extend(bd.crossings.iter().map(|c| c.speed));
    // The evaluation speeds too, when they are in the range (their labels are then read
    // off the same pass).
    speeds.extend(
        [settings.eval_speed, settings.capsize_speed]
            .into_iter()
            .filter(|&v| v >= lo && v <= hi),
    );
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let mut tracker = Tracker::new(model)?;
    let tracked: Vec<ModalRoots> = speeds
        .iter()
        .map(|&v| tracker.advance_to(v))
        .collect::<Result<_, _>>()?;
    let mut crossings = Vec::with_capacity(bd.crossings.len());
    for c in &bd.crossings {
        let k = speeds
            .binary_search_by(|x| x.total_cmp(&c.speed))
            .map_err(|_| AnalysisError::Undefined {
                what: "mode of a crossing",
                speed: c.speed,
                why: "the crossing speed is missing from the tracked speeds",
            })?;
        let mode = tracked[k]
            .roots
            .iter()
            .filter(|r| match c.kind {
                CrossingKind::RealRoot => r.value.im == 0.0,
                CrossingKind::ComplexPair => r.value.im > 0.0,
            })
            .min_by(|a, b| {
                (a.value - c.root)
                    .norm()
                    .total_cmp(&(b.value - c.root).norm())
            })
            .map(|r| r.mode)
            .ok_or(AnalysisError::Undefined {
                what: "mode of a crossing",
                speed: c.speed,
                why: "no tracked root of the crossing's kind there",
            })?;
        crossings.push(LabelledCrossing { crossing: *c, mode });
    }
    let first = |kind: CrossingKind, dir: Direction, ok: &dyn Fn(&LabelledCrossing) -> bool| {
        crossings
            .iter()
            .find(|c| c.crossing.kind == kind && c.crossing.direction == dir && ok(c))
            .copied()
    };
    // Weave speed: the oscillatory pair becomes stable. Capsize speed: a real root becomes
    // unstable (whichever root it is: see `stability_indices_grid`).
    let weave_speed = first(CrossingKind::ComplexPair, Direction::ToStable, &|c| {
        c.mode == Mode::Oscillatory
    })
    .map(|c| c.crossing.speed);
    let capsize = first(CrossingKind::RealRoot, Direction::ToUnstable, &|_| true);
    // Onset: the first pair crossing into the right half-plane above the stable range's
    // lower limit (a pair born there from two unstable real roots does not cross the axis,
    // so it is not an onset).
    let oscillatory_onset = stable_range.and_then(|r| {
        first(CrossingKind::ComplexPair, Direction::ToUnstable, &|c| {
            c.crossing.speed > r.lo.speed()
        })
        .map(|c| OscillatoryOnset {
            speed: c.crossing.speed,
            frequency_hz: c.crossing.frequency_hz().unwrap_or(0.0),
            mode: c.mode,
        })
    });
    let characteristic = SpeedCharacteristic::new(model)?;
    let oscillatory_bifurcation = bifurcation(&characteristic, &speeds, &tracked)?;
    let at = |v: f64| -> Result<ModalRoots, AnalysisError> {
        match speeds.binary_search_by(|x| x.total_cmp(&v)) {
            Ok(k) => Ok(tracked[k].clone()),
            Err(_) => modal_roots(model, v),
        }
    };
    let (oscillatory_at_eval, capsize_time_constant) =
        evaluation_indices(&at(settings.eval_speed)?, &at(settings.capsize_speed)?);
    let calspan = model.calspan_bicycle();
    let free_control = match calspan {
        Some(b) => Some(free_control_speeds_exact(b, lo, hi)?),
        None => None,
    };
    Ok(StabilityIndices {
        model: model.id(),
        settings: *settings,
        stable_intervals,
        stable_speed_windows: bd.windows.clone(),
        stable_range,
        crossings,
        non_crossings: bd.non_crossings.clone(),
        weave_speed,
        capsize_speed: capsize.map(|c| c.crossing.speed),
        capsize_crossing_mode: capsize.map(|c| c.mode),
        oscillatory_bifurcation,
        inversion_speed: calspan.and_then(inversion_speed),
        vg_speed: calspan.and_then(vg_speed),
        oscillatory_onset,
        oscillatory_at_eval,
        capsize_time_constant,
        free_control,
    })
}

/// The oscillatory mode at the evaluation speed and the capsize time constant at its
/// speed (each by [`modal_roots`], tracked from the anchor speed).
fn at_evaluation_speeds(
    model: &Model,
    settings: &IndexSettings,
) -> Result<(Option<OscillatoryMode>, Option<f64>), AnalysisError> {
    Ok(evaluation_indices(
        &modal_roots(model, settings.eval_speed)?,
        &modal_roots(model, settings.capsize_speed)?,
    ))
}

/// The oscillatory mode (the lowest-frequency pair) in `at_eval` and the capsize time
/// constant (1/λ of the capsize root, or of the slowest positive real root) in
/// `at_capsize`.
fn evaluation_indices(
    at_eval: &ModalRoots,
    at_capsize: &ModalRoots,
) -> (Option<OscillatoryMode>, Option<f64>) {
    let oscillatory_at_eval = at_eval.lowest_frequency_pair().map(|r| OscillatoryMode {
        root: r.value,
        mode: r.mode,
        natural_frequency_hz: r.natural_frequency_hz().unwrap_or(0.0),
        damping_ratio: r.damping_ratio().unwrap_or(0.0),
    });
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
    (oscillatory_at_eval, capsize_root.map(|r| 1.0 / r.value.re))
}

/// The first grid step above `lo_speed` where the largest real part among the complex
/// roots goes from negative to non-negative. A pair must exist on both sides: one born in
/// the right half-plane (two unstable real roots meeting) does not cross the axis, so it
/// is no onset (it used to count, "no pair" standing for −∞, with a frequency near zero).
fn onset_bracket(tracked: &[ModalRoots], grid: &[f64], lo_speed: f64) -> Option<usize> {
    (1..grid.len().min(tracked.len())).find(|&k| {
        let (a, b) = (max_complex(&tracked[k - 1]), max_complex(&tracked[k]));
        grid[k - 1] > lo_speed && a.is_finite() && a < 0.0 && b >= 0.0
    })
}

fn max_complex(r: &ModalRoots) -> f64 {
    r.roots
        .iter()
        .filter(|x| x.value.im != 0.0)
        .map(|x| x.value.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Where the two real roots of the oscillatory lineage meet: every tracked step where the
/// two real roots of [`Mode::OscillatoryReal`] (and no pair of that lineage) become the
/// pair of [`Mode::Oscillatory`] (and no real root of it) is a candidate bracket, and the double root is solved there by Newton's method on
/// `p(s; v) = 0, ∂p/∂s(s; v) = 0` (with ∂p/∂v exact from the coefficients in V), from
/// three starts. A solution is accepted only when it lies inside its bracket and both
/// `p` and `∂p/∂s` vanish to 1e-11 of their magnitudes (a hundred times the rounding floor
/// of the Horner sums); the first accepted candidate is returned. Candidates exist but none
/// converges: [`BoundaryError::NoConvergence`].
fn bifurcation(
    ch: &SpeedCharacteristic,
    speeds: &[f64],
    tracked: &[ModalRoots],
) -> Result<Option<Bifurcation>, AnalysisError> {
    let mut failed: Option<(f64, f64)> = None;
    for k in 1..speeds.len().min(tracked.len()) {
        let before: Vec<f64> = tracked[k - 1]
            .of_mode(Mode::OscillatoryReal)
            .map(|x| x.value.re)
            .collect();
        let after: Vec<f64> = tracked[k]
            .of_mode(Mode::Oscillatory)
            .map(|x| x.value.re)
            .collect();
        // The event: the lineage is two real roots before and one pair after (not a
        // relabelling among roots of which some already form a pair).
        let pair_before = tracked[k - 1].of_mode(Mode::Oscillatory).count();
        let real_after = tracked[k].of_mode(Mode::OscillatoryReal).count();
        if before.len() != 2 || after.len() != 2 || pair_before != 0 || real_after != 0 {
            continue;
        }
        let (v0, v1) = (speeds[k - 1], speeds[k]);
        let s0 = 0.5 * (before[0] + before[1]);
        let starts = [
            (v0, s0),
            (v1, after[0]),
            (0.5 * (v0 + v1), 0.5 * (s0 + after[0])),
        ];
        if let Some(b) = starts
            .iter()
            .find_map(|&(v, s)| double_root(ch, v0, v1, v, s))
        {
            return Ok(Some(b));
        }
        failed = failed.or(Some((v0, v1)));
    }
    match failed {
        Some((lo, hi)) => Err(BoundaryError::NoConvergence {
            what: "the oscillatory bifurcation (double real root)",
            lo,
            hi,
        }
        .into()),
        None => Ok(None),
    }
}

/// Newton's method on `p = 0, ∂p/∂s = 0` from `(v, s)`; `Some` only for a verified double
/// root with speed in `[lo, hi]`.
fn double_root(ch: &SpeedCharacteristic, lo: f64, hi: f64, v: f64, s: f64) -> Option<Bifurcation> {
    let n = ch.degree();
    let (mut v, mut s) = (v, s);
    let eval = |v: f64, s: f64| {
        // p, p_s, p_ss, p_v, p_sv and the magnitudes of p and p_s.
        let (mut p, mut ps, mut pss, mut pv, mut psv, mut mp, mut mps) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in (0..=n).rev() {
            let a = ch.coefficient(k);
            let (ak, dak) = (a.eval(v), a.derivative().eval(v));
            pss = pss * s + 2.0 * ps;
            ps = ps * s + p;
            p = p * s + ak;
            psv = psv * s + pv;
            pv = pv * s + dak;
            mps = mps * s.abs() + mp;
            mp = mp * s.abs() + ak.abs();
        }
        (p, ps, pss, pv, psv, mp, mps)
    };
    // Iterate to the rounding floor: until the step is at the last bits, or stops
    // shrinking (bounded).
    let mut last_step = f64::INFINITY;
    let mut stalled = 0;
    for _ in 0..60 {
        let (p, ps, pss, pv, psv, ..) = eval(v, s);
        // Jacobian [[p_s, p_v], [p_ss, p_sv]].
        let det = ps * psv - pv * pss;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let ds = (p * psv - pv * ps) / det;
        let dv = (ps * ps - pss * p) / det;
        s -= ds;
        v -= dv;
        if !(v.is_finite() && s.is_finite()) || v <= 0.0 {
            return None;
        }
        let step = (dv / v)
            .abs()
            .max((ds / s.abs().max(f64::MIN_POSITIVE)).abs());
        if step <= 4.0 * f64::EPSILON {
            break;
        }
        if step >= 0.5 * last_step {
            stalled += 1;
            if stalled >= 3 {
                break;
            }
        }
        last_step = last_step.min(step);
    }
    let (p, ps, _, _, _, mp, mps) = eval(v, s);
    let vanish = p.abs() <= 1e-11 * mp && ps.abs() <= 1e-11 * mps.max(f64::MIN_POSITIVE);
    (vanish && v >= lo && v <= hi).then_some(Bifurcation {
        speed: v,
        double_root: s,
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

/// The minimum free-control speeds of a bicycle (they do not depend on the root model),
/// exact: the lowest certified zero in `[lo, hi]` (m/s) of each numerator as a polynomial
/// in V ([`crate::boundaries::lowest_numerator_zero`]).
pub fn free_control_speeds_exact(
    bike: &CalspanBicycle,
    lo: f64,
    hi: f64,
) -> Result<FreeControlSpeeds, AnalysisError> {
    let torque_exact = lowest_numerator_zero(bike, Criterion::TorqueRollNumerator, lo, hi)?;
    let lean_exact = match bike.rider_lean {
        None => None,
        Some(_) => lowest_numerator_zero(bike, Criterion::LeanRollNumerator, lo, hi)?,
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

/// The minimum free-control speeds of a bicycle on a speed grid (the method of
/// [`stability_indices_grid`]): each numerator's lowest sign change on `grid`, bisected to
/// `tol`.
pub fn free_control_speeds(
    bike: &CalspanBicycle,
    grid: &[f64],
    tol: f64,
) -> Result<FreeControlSpeeds, AnalysisError> {
    // Numerator of φ/T (and of φ/δ): the cofactor of the steer row and roll column at
    // s = 0. The ratio φ/δ also changes sign at its pole, where δ/T's numerator vanishes;
    // that is not a zero of the roll response, so the numerator is what is searched.
    let torque_exact = lowest_zero(grid, tol, |v| {
        Some(equations_of_motion(bike, v).cofactor(3, 2).eval(0.0))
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
                GridCrossing::Real
            } else {
                GridCrossing::Complex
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

/// The widest stable window, exact (the fast path of [`stability_indices`]'s
/// `stable_range`: the same windows, from [`crate::boundaries::stable_windows`], without
/// classifying the crossings or tracking modes).
pub fn stable_range(
    model: &Model,
    settings: &IndexSettings,
) -> Result<Option<SpeedInterval>, AnalysisError> {
    settings.validate()?;
    Ok(
        stable_windows(model, settings.min_speed, settings.max_speed)?
            .into_iter()
            .map(|w| w.interval(settings.max_speed))
            .max_by(|a, b| a.width().total_cmp(&b.width())),
    )
}

/// The widest stable interval on the settings' grid (the fast path of
/// [`stability_indices_grid`]'s `stable_range`: the same grid gives the same value).
pub fn stable_range_grid(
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
/// [`stability_indices`]: closed forms, the exact stable windows, or the full set.
pub fn index_value(
    model: &Model,
    kind: IndexKind,
    settings: &IndexSettings,
) -> Result<Option<f64>, AnalysisError> {
    index_value_by(model, kind, settings, Method::Exact)
}

/// [`index_value`] by the grid method ([`stability_indices_grid`], [`stable_range_grid`]),
/// for the benchmarks and the agreement tests.
pub fn index_value_grid(
    model: &Model,
    kind: IndexKind,
    settings: &IndexSettings,
) -> Result<Option<f64>, AnalysisError> {
    index_value_by(model, kind, settings, Method::Grid)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Method {
    Exact,
    Grid,
}

fn index_value_by(
    model: &Model,
    kind: IndexKind,
    settings: &IndexSettings,
    method: Method,
) -> Result<Option<f64>, AnalysisError> {
    let range = |m: &Model| match method {
        Method::Exact => stable_range(m, settings),
        Method::Grid => stable_range_grid(m, settings),
    };
    match kind {
        IndexKind::InversionSpeed => Ok(model.calspan_bicycle().and_then(inversion_speed)),
        IndexKind::VgSpeed => Ok(model.calspan_bicycle().and_then(vg_speed)),
        IndexKind::StableRangeWidth => Ok(Some(range(model)?.map(|r| r.width()).unwrap_or(0.0))),
        IndexKind::StableRangeLow => Ok(range(model)?.map(|r| r.lo.speed())),
        IndexKind::StableRangeHigh => Ok(range(model)?.map(|r| r.hi.speed())),
        _ => Ok(kind.of(&match method {
            Method::Exact => stability_indices(model, settings)?,
            Method::Grid => stability_indices_grid(model, settings)?,
        })),
    }
}

/// One cell of a design-space map: `base` with two parameters set, analysed by model `id`
/// for index `kind` with the exact boundaries ([`index_value`]). `None` where the bicycle
/// is not allowed (e.g. a c.g. outside the wheelbase) or the index is undefined there
/// (including where the boundaries cannot be certified).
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

/// [`map_cell`] by the grid method ([`index_value_grid`]), for the benchmark.
#[allow(clippy::too_many_arguments)]
pub fn map_cell_grid(
    base: &crate::calspan::CalspanBicycle,
    id: ModelId,
    x: (crate::calspan::CalspanParameter, f64),
    y: (crate::calspan::CalspanParameter, f64),
    kind: IndexKind,
    settings: &IndexSettings,
) -> Option<f64> {
    let b = y.0.set(&x.0.set(base, x.1), y.1);
    let model = Model::new(id, b).ok()?;
    index_value_grid(&model, kind, settings)
        .ok()
        .flatten()
        .filter(|v| v.is_finite())
}

/// The settings a design-space map uses: the default ones up to `max_speed`, with a
/// 0.1 mph search grid for the grid method ([`map_cell_grid`]; there the grid bounds the
/// narrowest stability window that can be seen). [`map_cell`] is exact and ignores it.
pub fn map_settings(max_speed: f64) -> IndexSettings {
    IndexSettings {
        max_speed,
        grid_step: 0.1 * MPH,
        ..IndexSettings::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::{modal_roots, ModalRoot};
    use crate::whipple::WhippleBicycle;
    use num_complex::Complex64;

    #[test]
    fn bisect_refuses_a_bracket_whose_ends_agree() {
        // Both ends "positive": there is no change to find (the old code returned the
        // upper end as if it were one).
        let r = bisect(1.0, 2.0, 1e-9, |_| Ok(true));
        assert!(
            matches!(
                r,
                Err(AnalysisError::Boundary(
                    BoundaryError::NoChangeInBracket { .. }
                ))
            ),
            "{r:?}"
        );
        let (lo, hi) = bisect(1.0, 2.0, 1e-12, |v| Ok(v > 1.3)).unwrap();
        assert!(lo <= 1.3 && 1.3 <= hi && hi - lo <= 1e-12);
    }

    fn benchmark() -> (Model, SpeedCharacteristic) {
        let m = Model::whipple(WhippleBicycle::BENCHMARK).unwrap();
        let ch = SpeedCharacteristic::new(&m).unwrap();
        (m, ch)
    }

    #[test]
    fn bifurcation_stays_in_its_bracket_and_errs_when_it_finds_nothing() {
        // The benchmark's weave roots meet at v_d = 0.6843 m/s. A candidate bracket at
        // 2.0–2.1 m/s (labels borrowed from either side of v_d) holds no double root:
        // Newton's method from there reaches v_d, outside the bracket, which the old code
        // accepted; now the candidate fails, and with no other candidate that is an error,
        // not "no bifurcation".
        let (m, ch) = benchmark();
        let tracked = [
            modal_roots(&m, 0.67).unwrap(),
            modal_roots(&m, 0.70).unwrap(),
        ];
        let r = bifurcation(&ch, &[2.0, 2.1], &tracked);
        assert!(
            matches!(
                r,
                Err(AnalysisError::Boundary(BoundaryError::NoConvergence { .. }))
            ),
            "{r:?}"
        );
        // Every candidate is tried: the same bogus bracket first, then the true one.
        let tracked4 = [
            tracked[0].clone(),
            tracked[1].clone(),
            tracked[0].clone(),
            tracked[1].clone(),
        ];
        let b = bifurcation(&ch, &[2.0, 2.1, 0.67, 0.70], &tracked4)
            .unwrap()
            .unwrap();
        // Meijaard et al. Table 2: v_d = 0.684283078892 m/s; Newton on the exact
        // polynomial system reaches rounding level.
        assert!((b.speed - 0.68428307889246).abs() <= 1e-11, "{}", b.speed);
    }

    #[test]
    fn a_point_on_the_root_locus_is_not_a_double_root() {
        // At 0.69 m/s (inside a bracket around v_d) a simple real root satisfies p = 0 but
        // not ∂p/∂s = 0; started there with a bracket too narrow to reach v_d, the double
        // root solver must refuse rather than accept p ≈ 0 alone.
        let (m, ch) = benchmark();
        let v = 0.69;
        let simple = m
            .roots(v)
            .unwrap()
            .as_slice()
            .iter()
            .filter(|z| z.im == 0.0)
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(double_root(&ch, 0.689, 0.691, v, simple).is_none());
        // The true double root is accepted from a start near it.
        let b = double_root(&ch, 0.68, 0.69, 0.684, 3.78).unwrap();
        assert!((b.double_root - 3.78290405129320).abs() <= 1e-10);
    }

    #[test]
    fn a_pair_born_unstable_is_not_an_onset() {
        // Two unstable real roots meeting above the stable range make a pair with
        // Re λ > 0 that never crossed the axis. Labels are irrelevant to the rule.
        let real = |x: f64, track| ModalRoot {
            value: Complex64::new(x, 0.0),
            mode: Mode::FastReal,
            track,
        };
        let pair = |re: f64, im: f64| {
            [
                ModalRoot {
                    value: Complex64::new(re, im),
                    mode: Mode::SecondOscillatory,
                    track: 0,
                },
                ModalRoot {
                    value: Complex64::new(re, -im),
                    mode: Mode::SecondOscillatory,
                    track: 1,
                },
            ]
        };
        let at = |speed, roots: Vec<ModalRoot>| ModalRoots { speed, roots };
        let tracked = vec![
            at(10.0, vec![real(0.3, 0), real(0.35, 1), real(-5.0, 2)]),
            at(
                10.1,
                pair(0.33, 0.01)
                    .into_iter()
                    .chain([real(-5.0, 2)])
                    .collect(),
            ),
            at(
                10.2,
                pair(0.34, 0.05)
                    .into_iter()
                    .chain([real(-5.0, 2)])
                    .collect(),
            ),
        ];
        assert_eq!(onset_bracket(&tracked, &[10.0, 10.1, 10.2], 5.0), None);
        // A pair that does cross is one.
        let crossing = vec![
            at(10.0, pair(-0.1, 2.0).to_vec()),
            at(10.1, pair(0.1, 2.0).to_vec()),
        ];
        assert_eq!(onset_bracket(&crossing, &[10.0, 10.1], 5.0), Some(1));
    }
}

//! Simulation of the nonlinear Whipple bicycle: Dormand–Prince 8(5,3) with error control and
//! dense output of order 7 (Hairer, Nørsett & Wanner, *Solving Ordinary Differential
//! Equations I*, §II.5 and II.6, as implemented by the `ode_solvers` crate), on the state
//! `(x, y, ψ, φ, δ, θ_R, θ_F, φ̇, δ̇, θ̇_R)`. The pitch is not a state: every evaluation
//! solves the holonomic constraint for it ([`NonlinearWhipple::pitch`]), so the front wheel
//! touches the ground to machine precision at every sample.
//!
//! Discontinuities of the inputs (a step or pulse edge, an impulse) are integration
//! boundaries: the integrator stops there and restarts, so no step straddles one. The fall
//! event (`|φ|` reaching the stated angle) is located by the Illinois variant of regula
//! falsi on re-integrations from the last accepted step, to 1e-10 s; a state where the
//! equations have no solution (the front wheel flat, the constraints singular) ends the
//! run as an event too, never silently.

use super::{Loads, NonlinearError, NonlinearWhipple, SpeedMode, State};
use ode_solvers::dop853::Dop853;
use ode_solvers::dop_shared::{IntegrationError, OutputType};
use ode_solvers::SVector;
use std::cell::Cell;

type Vector = SVector<f64, 10>;

/// One integration's outputs: states, their times, and (accepted, rejected) steps.
type Piece = (Vec<Vector>, Vec<f64>, (u64, u64));

/// The steer torque against time (N·m).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum TorqueHistory {
    /// No torque.
    #[default]
    None,
    /// `amplitude` from `start` on.
    Step {
        /// N·m.
        amplitude: f64,
        /// s.
        start: f64,
    },
    /// `amplitude` from `start` for `length`.
    Pulse {
        /// N·m.
        amplitude: f64,
        /// s.
        start: f64,
        /// s.
        length: f64,
    },
    /// An impulse of `area` (N·m·s) at `at`: an instant change of the speeds.
    Impulse {
        /// N·m·s.
        area: f64,
        /// s.
        at: f64,
    },
    /// Linear interpolation in a table of (time s, torque N·m), times strictly increasing;
    /// zero outside the table.
    Table(Vec<(f64, f64)>),
}

impl TorqueHistory {
    /// The torque at `t` (impulses excluded).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            TorqueHistory::None | TorqueHistory::Impulse { .. } => 0.0,
            TorqueHistory::Step { amplitude, start } => {
                if t >= *start {
                    *amplitude
                } else {
                    0.0
                }
            }
            TorqueHistory::Pulse {
                amplitude,
                start,
                length,
            } => {
                if t >= *start && t < start + length {
                    *amplitude
                } else {
                    0.0
                }
            }
            TorqueHistory::Table(rows) => {
                let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
                    return 0.0;
                };
                if t < first.0 || t > last.0 {
                    return 0.0;
                }
                let i = rows.partition_point(|r| r.0 <= t).clamp(1, rows.len() - 1);
                let (a, b) = (rows[i - 1], rows[i]);
                if b.0 == a.0 {
                    return b.1;
                }
                a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
            }
        }
    }

    /// Times where the torque jumps (integration boundaries).
    fn breaks(&self) -> Vec<f64> {
        match self {
            TorqueHistory::Step { start, .. } => vec![*start],
            TorqueHistory::Pulse { start, length, .. } => vec![*start, start + length],
            TorqueHistory::Impulse { at, .. } => vec![*at],
            TorqueHistory::Table(rows) => match (rows.first(), rows.last()) {
                (Some(a), Some(b)) => vec![a.0, b.0],
                _ => vec![],
            },
            TorqueHistory::None => vec![],
        }
    }
}

/// A lateral impulse on the rear frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Push {
    /// N·s, positive to the right.
    pub impulse: f64,
    /// Height above the ground of the point pushed (m), at the rear frame's mass centre.
    pub height: f64,
    /// When (s).
    pub at: f64,
}

/// What to simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// The state at t = 0.
    pub initial: State,
    /// Length of the run (s), > 0.
    pub duration: f64,
    /// Evenly spaced output samples from 0 to `duration`, ≥ 2.
    pub samples: usize,
    /// The steer torque.
    pub steer_torque: TorqueHistory,
    /// A push, if any.
    pub push: Option<Push>,
    /// Free rolling or the rear wheel's rate held.
    pub mode: SpeedMode,
    /// Relative and absolute error tolerances per step.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The bicycle has fallen when |lean| reaches this (rad).
    pub fall_lean: f64,
    /// … or when |steer| reaches this (rad): the front wheel turned across the frame, where
    /// the rolling constraints approach their singularity at 90°.
    pub fall_steer: f64,
    /// Most accepted and rejected steps in all.
    pub max_steps: u32,
    /// The nonlinear equations, or the benchmark's linearisation about upright.
    pub dynamics: Dynamics,
}

/// Which equations a simulation integrates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Dynamics {
    /// The nonlinear Whipple bicycle.
    #[default]
    Nonlinear,
    /// The benchmark's linear equations `M q̈ + v C1 q̇ + (g K0 + v² K2) q = (0, T)` at the
    /// initial speed (held: θ̈_R = 0), with the heading `ψ̇ = (v δ + c δ̇) cos λ / w` of the
    /// linear theory and the rear contact moving at v along it (`ẋ = v cos ψ`,
    /// `ẏ = v sin ψ`, so the track can be drawn); pushes and torque impulses change the
    /// speeds as in the nonlinear model (the same to first order at upright).
    Linear,
}

/// The linear equations at one speed.
#[derive(Clone, Copy, Debug)]
struct Linearised {
    minv: [[f64; 2]; 2],
    c1: [[f64; 2]; 2],
    k: [[f64; 2]; 2],
    v: f64,
    heading: f64,
    c: f64,
    r_f: f64,
}

impl Linearised {
    fn new(b: &bikestab_model::whipple::WhippleBicycle, v: f64) -> Option<Linearised> {
        let m = bikestab_model::whipple::BenchmarkMatrices::from_bicycle(b);
        let det = m.m[0][0] * m.m[1][1] - m.m[0][1] * m.m[1][0];
        if !super::above(det, 0.0) {
            return None;
        }
        let minv = [
            [m.m[1][1] / det, -m.m[0][1] / det],
            [-m.m[1][0] / det, m.m[0][0] / det],
        ];
        let k =
            std::array::from_fn(|i| std::array::from_fn(|j| b.g * m.k0[i][j] + v * v * m.k2[i][j]));
        Some(Linearised {
            minv,
            c1: m.c1,
            k,
            v,
            heading: b.lambda.cos() / b.w,
            c: b.c,
            r_f: b.r_f,
        })
    }

    /// `(ẋ, ẏ, ψ̇, φ̇, δ̇, θ̇_R, θ̇_F, φ̈, δ̈, 0)`.
    fn derivative(&self, y: &[f64; 10], torque: f64) -> [f64; 10] {
        let (q, qd) = ([y[3], y[4]], [y[7], y[8]]);
        let f: [f64; 2] = std::array::from_fn(|i| {
            let t = if i == 1 { torque } else { 0.0 };
            t - self.v * (self.c1[i][0] * qd[0] + self.c1[i][1] * qd[1])
                - (self.k[i][0] * q[0] + self.k[i][1] * q[1])
        });
        let acc: [f64; 2] =
            std::array::from_fn(|i| self.minv[i][0] * f[0] + self.minv[i][1] * f[1]);
        let (sy, cy) = y[2].sin_cos();
        [
            self.v * cy,
            self.v * sy,
            (self.v * y[4] + self.c * y[8]) * self.heading,
            y[7],
            y[8],
            y[9],
            -self.v / self.r_f,
            acc[0],
            acc[1],
            0.0,
        ]
    }
}

impl Simulation {
    /// Defaults: 10 s, 1001 samples, no input, free rolling, tolerances 1e-10, fallen at
    /// 45° of lean or 80° of steer, at most 1,000,000 steps.
    pub fn new(initial: State) -> Simulation {
        Simulation {
            initial,
            duration: 10.0,
            samples: 1001,
            steer_torque: TorqueHistory::None,
            push: None,
            mode: SpeedMode::FreeRolling,
            rtol: 1e-10,
            atol: 1e-10,
            fall_lean: std::f64::consts::FRAC_PI_4,
            fall_steer: 80f64.to_radians(),
            max_steps: 1_000_000,
            dynamics: Dynamics::Nonlinear,
        }
    }
}

/// Why a run ended before its duration.
#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// |lean| reached the fall angle.
    Fell,
    /// |steer| reached the steer limit: the front wheel turned across the frame.
    SteerLimit,
    /// The equations have no solution beyond this state.
    NoSolution(NonlinearError),
}

/// The event that ended a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// When (s).
    pub time: f64,
    /// The state then.
    pub state: State,
}

/// Integrator statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Statistics {
    /// Derivative evaluations.
    pub evaluations: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
}

/// A simulated run.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times (s), up to the event if there was one.
    pub time: Vec<f64>,
    /// The state at each sample.
    pub states: Vec<State>,
    /// The event that ended the run early.
    pub event: Option<Event>,
    /// Integrator work.
    pub statistics: Statistics,
}

/// A simulation that could not be run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// A setting outside what is allowed.
    #[error("{field} = {value} is not allowed: {allowed}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The initial state has no solution.
    #[error("the initial state: {0}")]
    Initial(NonlinearError),
    /// The step bound was reached.
    #[error("the integrator needed more than {steps} steps (at t = {time} s); raise the tolerance or shorten the run")]
    TooManySteps {
        /// The bound.
        steps: u32,
        /// Where.
        time: f64,
    },
    /// The step size fell below rounding.
    #[error("the integrator's step size fell below rounding at t = {time} s")]
    StepSizeUnderflow {
        /// Where.
        time: f64,
    },
}

/// Most samples of one run.
pub const MAX_SAMPLES: usize = 1_000_000;
/// Longest run (s).
pub const MAX_DURATION: f64 = 3600.0;

/// The integrator's view of the bicycle: the derivative, the first failure (the crate's
/// derivative cannot return one), and the fall watch.
struct Rhs<'a> {
    model: &'a NonlinearWhipple,
    torque: &'a TorqueHistory,
    mode: SpeedMode,
    /// The linear equations, when those are integrated.
    linear: Option<Linearised>,
    /// The segment's torque is evaluated at `t` clamped into the segment, so an edge
    /// evaluated from either side takes the segment's own value.
    segment: (f64, f64),
    failure: Cell<Option<(f64, NonlinearError)>>,
    /// The integration stopped on a step size at rounding with a failure recorded: the
    /// trajectory itself reached a state without a solution.
    stalled: bool,
    fall_lean: f64,
    fall_steer: f64,
    /// Stop at the fall angle (off while the fall is being located).
    watch: bool,
    evaluations: Cell<u64>,
}

impl Rhs<'_> {
    fn torque_at(&self, t: f64) -> f64 {
        let mid = 0.5 * (self.segment.0 + self.segment.1);
        // Inside the open segment the history's own value; at its ends the value just inside.
        let t = if t <= self.segment.0 {
            (self.segment.0 + (mid - self.segment.0) * 1e-9).min(mid)
        } else if t >= self.segment.1 {
            (self.segment.1 - (self.segment.1 - mid) * 1e-9).max(mid)
        } else {
            t
        };
        self.torque.at(t)
    }
}

/// The crate's solver takes its system by value: this lends it the run's `Rhs`.
struct Lent<'r, 'a>(&'r mut Rhs<'a>);

impl ode_solvers::System<f64, Vector> for Lent<'_, '_> {
    fn system(&self, t: f64, y: &Vector, dy: &mut Vector) {
        self.0.system(t, y, dy)
    }

    fn solout(&mut self, t: f64, y: &Vector, dy: &Vector) -> bool {
        self.0.solout(t, y, dy)
    }
}

impl Rhs<'_> {
    fn system(&self, t: f64, y: &Vector, dy: &mut Vector) {
        self.evaluations.set(self.evaluations.get() + 1);
        let arr: [f64; 10] = std::array::from_fn(|i| y[i]);
        let loads = Loads {
            steer_torque: self.torque_at(t),
            ..Loads::default()
        };
        if let Some(lin) = &self.linear {
            let d = lin.derivative(&arr, loads.steer_torque);
            for i in 0..10 {
                dy[i] = d[i];
            }
            return;
        }
        match self.model.derivative(&arr, &loads, self.mode) {
            Ok(d) => {
                for i in 0..10 {
                    dy[i] = d[i];
                }
            }
            Err(e) => {
                // A trial state of a step may have no solution (a stage far off the
                // trajectory): NaN rejects the step (its error estimate is NaN) and the
                // integrator retries it shorter. Only when that cannot help — the step
                // size reaches rounding — is the failure the trajectory's (see `run`).
                let first = self.failure.take();
                self.failure.set(first.or(Some((t, e))));
                for i in 0..10 {
                    dy[i] = f64::NAN;
                }
            }
        }
    }

    fn solout(&mut self, _t: f64, y: &Vector, _dy: &Vector) -> bool {
        // `y` is the latest output (in dense mode the latest sample, not the step's end):
        // enough to stop; the event is located from the outputs afterwards.
        self.watch && fallen(y, self.fall_lean, self.fall_steer) >= 0.0
    }
}

/// The fall function: ≥ 0 once |lean| or |steer| has reached its limit.
fn fallen(y: &Vector, lean: f64, steer: f64) -> f64 {
    (y[3].abs() / lean).max(y[4].abs() / steer) - 1.0
}

fn to_state(y: &Vector) -> State {
    State::from_array(&std::array::from_fn(|i| y[i]))
}

impl NonlinearWhipple {
    /// Runs a simulation.
    pub fn simulate(&self, sim: &Simulation) -> Result<Trajectory, SimulationError> {
        let setting = |field, value, allowed| {
            Err(SimulationError::Setting {
                field,
                value,
                allowed,
            })
        };
        if !(sim.duration > 0.0 && sim.duration <= MAX_DURATION) {
            return setting(
                "duration",
                sim.duration,
                "greater than 0 s and at most 3600 s",
            );
        }
        if !(2..=MAX_SAMPLES).contains(&sim.samples) {
            return setting("samples", sim.samples as f64, "from 2 to 1,000,000 samples");
        }
        if !(sim.rtol >= 1e-14 && sim.rtol <= 1e-2) {
            return setting("rtol", sim.rtol, "from 1e-14 to 1e-2");
        }
        if !(sim.atol >= 1e-16 && sim.atol <= 1e-2) {
            return setting("atol", sim.atol, "from 1e-16 to 1e-2");
        }
        if !(sim.fall_lean > 0.0 && sim.fall_lean < std::f64::consts::FRAC_PI_2) {
            return setting(
                "fall_lean",
                sim.fall_lean,
                "greater than 0 and below 90 deg",
            );
        }
        if !(sim.fall_steer > 0.0 && sim.fall_steer < std::f64::consts::FRAC_PI_2) {
            return setting(
                "fall_steer",
                sim.fall_steer,
                "greater than 0 and below 90 deg",
            );
        }
        if let TorqueHistory::Table(rows) = &sim.steer_torque {
            if rows.windows(2).any(|w| !super::above(w[1].0, w[0].0)) {
                return setting("steer_torque table", f64::NAN, "times strictly increasing");
            }
        }
        self.evaluate(&sim.initial, &Loads::default(), sim.mode)
            .map_err(SimulationError::Initial)?;

        let linear = match sim.dynamics {
            Dynamics::Nonlinear => None,
            Dynamics::Linear => {
                let v = -self.bicycle().r_r * sim.initial.rear_wheel_rate;
                Some(
                    Linearised::new(self.bicycle(), v)
                        .ok_or(SimulationError::Initial(NonlinearError::SingularMass))?,
                )
            }
        };
        let dt = sim.duration / (sim.samples - 1) as f64;
        let grid = |k: usize| {
            if k + 1 == sim.samples {
                sim.duration
            } else {
                k as f64 * dt
            }
        };
        // Boundaries: the input's edges and the push, inside (0, duration).
        let mut bounds: Vec<f64> = sim.steer_torque.breaks();
        if let Some(p) = &sim.push {
            bounds.push(p.at);
        }
        bounds.retain(|t| t.is_finite() && *t >= 0.0 && *t < sim.duration);
        bounds.push(0.0);
        bounds.push(sim.duration);
        bounds.sort_by(f64::total_cmp);
        bounds.dedup();

        let mut out = Trajectory {
            time: Vec::with_capacity(sim.samples),
            states: Vec::with_capacity(sim.samples),
            event: None,
            statistics: Statistics::default(),
        };
        let mut y = Vector::from_row_slice(&sim.initial.to_array());
        let mut next_sample = 0usize;
        let mut steps_left = sim.max_steps;
        for seg in bounds.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            // Instant changes at the segment's start.
            y = self.apply_impulses(sim, a, y)?;
            let mut rhs = Rhs {
                model: self,
                torque: &sim.steer_torque,
                mode: sim.mode,
                linear,
                segment: (a, b),
                failure: Cell::new(None),
                stalled: false,
                fall_lean: sim.fall_lean,
                fall_steer: sim.fall_steer,
                watch: true,
                evaluations: Cell::new(0),
            };
            // Samples inside [a, b): a stretch to the first, a dense run across the rest,
            // a stretch to b.
            let first = next_sample;
            let mut last = first;
            while last < sim.samples && grid(last) < b {
                last += 1;
            }
            let ends_run = (b - sim.duration).abs() == 0.0;
            if ends_run {
                last = sim.samples;
            }
            let mut pieces: Vec<(f64, f64, bool)> = Vec::new();
            if first < last {
                let g0 = grid(first);
                if g0 > a {
                    pieces.push((a, g0, false));
                }
                let g1 = grid(last - 1);
                pieces.push((g0.max(a), g1, true));
                if g1 < b {
                    pieces.push((g1, b, false));
                }
            } else {
                pieces.push((a, b, false));
            }
            for (p0, p1, dense) in pieces {
                if p1 <= p0 {
                    if dense {
                        out.time.push(grid(next_sample));
                        out.states.push(to_state(&y));
                        next_sample += 1;
                    }
                    continue;
                }
                let (ys, ts, stats) =
                    self.run(&mut rhs, p0, p1, y, dense, dt, sim, &mut steps_left)?;
                out.statistics.accepted_steps += stats.0;
                out.statistics.rejected_steps += stats.1;
                if let Some(ev) = self.event_of(&mut rhs, sim, &ts, &ys, &mut out.statistics)? {
                    if dense {
                        for (ti, yi) in ts.iter().zip(&ys) {
                            if *ti <= ev.time && next_sample < sim.samples {
                                out.time.push(grid(next_sample));
                                out.states.push(to_state(yi));
                                next_sample += 1;
                            }
                        }
                    }
                    out.statistics.evaluations += rhs.evaluations.get();
                    out.event = Some(ev);
                    return Ok(out);
                }
                if dense {
                    for yi in &ys {
                        if next_sample < last {
                            out.time.push(grid(next_sample));
                            out.states.push(to_state(yi));
                            next_sample += 1;
                        }
                    }
                }
                y = *ys.last().expect("an integration returns its end state");
            }
            out.statistics.evaluations += rhs.evaluations.get();
        }
        Ok(out)
    }

    /// The push and the torque impulse that act at `t`.
    fn apply_impulses(
        &self,
        sim: &Simulation,
        t: f64,
        mut y: Vector,
    ) -> Result<Vector, SimulationError> {
        let state = |y: &Vector| to_state(y);
        if let Some(p) = &sim.push {
            if p.at == t {
                let du = self
                    .push(&state(&y), p.impulse, p.height, sim.mode)
                    .map_err(SimulationError::Initial)?;
                for k in 0..3 {
                    y[7 + k] += du[k];
                }
            }
        }
        if let TorqueHistory::Impulse { area, at } = &sim.steer_torque {
            if *at == t {
                let s = state(&y);
                let base = self
                    .evaluate(&s, &Loads::default(), sim.mode)
                    .map_err(SimulationError::Initial)?;
                let kicked = self
                    .evaluate(
                        &s,
                        &Loads {
                            steer_torque: 1.0,
                            ..Loads::default()
                        },
                        sim.mode,
                    )
                    .map_err(SimulationError::Initial)?;
                let (a0, a1) = (base.accelerations, kicked.accelerations);
                y[7] += area * (a1.lean - a0.lean);
                y[8] += area * (a1.steer - a0.steer);
                y[9] += area * (a1.rear_wheel - a0.rear_wheel);
            }
        }
        Ok(y)
    }

    /// One integration from `t0` to `t1`: dense samples every `dt` from `t0`, or only the
    /// end state. Returns the states, their times, and (accepted, rejected) steps.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        rhs: &mut Rhs<'_>,
        t0: f64,
        t1: f64,
        y0: Vector,
        dense: bool,
        dt: f64,
        sim: &Simulation,
        steps_left: &mut u32,
    ) -> Result<Piece, SimulationError> {
        let span = t1 - t0;
        let mut solver = Dop853::from_param(
            Lent(rhs),
            t0,
            t1,
            if dense { dt } else { span },
            y0,
            sim.rtol,
            sim.atol,
            0.9,
            0.0,
            0.333,
            6.0,
            span,
            0.0,
            (*steps_left).max(1),
            u32::MAX,
            if dense {
                OutputType::Dense
            } else {
                OutputType::Sparse
            },
        );
        let outcome = solver.integrate();
        let (ts, ys) = {
            let (t, y) = solver.results().get();
            (t.clone(), y.clone())
        };
        drop(solver);
        let stats = match outcome {
            Ok(s) => (s.accepted_steps as u64, s.rejected_steps as u64),
            Err(IntegrationError::MaxNumStepReached { x, .. }) => {
                return Err(SimulationError::TooManySteps {
                    steps: sim.max_steps,
                    time: x,
                })
            }
            Err(
                IntegrationError::StepSizeUnderflow { x }
                | IntegrationError::StiffnessDetected { x },
            ) => {
                if rhs.failure.get_mut().is_none() {
                    return Err(SimulationError::StepSizeUnderflow { time: x });
                }
                // The trajectory reached a state without a solution: the outputs so far
                // stand, and the event is made from them (the crate reports no step
                // counts for a failed run; the outputs stand for the accepted steps).
                rhs.stalled = true;
                (ts.len() as u64, 0)
            }
        };
        *steps_left = steps_left.saturating_sub((stats.0 + stats.1) as u32);
        Ok((ys, ts, stats))
    }

    /// After an integration: the event among its outputs, located.
    fn event_of(
        &self,
        rhs: &mut Rhs<'_>,
        sim: &Simulation,
        ts: &[f64],
        ys: &[Vector],
        stats: &mut Statistics,
    ) -> Result<Option<Event>, SimulationError> {
        // Failures at trial states of rejected steps are not the trajectory's.
        let failure = rhs.failure.take().filter(|_| rhs.stalled);
        rhs.stalled = false;
        let g = |y: &Vector| fallen(y, sim.fall_lean, sim.fall_steer);
        let kind = |y: &Vector| {
            if y[3].abs() / sim.fall_lean >= y[4].abs() / sim.fall_steer {
                EventKind::Fell
            } else {
                EventKind::SteerLimit
            }
        };
        let Some(i) = ys.iter().position(|y| g(y) >= 0.0) else {
            return Ok(failure.map(|(_, e)| {
                let (t, y) = (ts.last().copied().unwrap_or(0.0), ys.last().copied());
                Event {
                    kind: EventKind::NoSolution(e),
                    time: t,
                    state: y.map(|y| to_state(&y)).unwrap_or_default(),
                }
            }));
        };
        if i == 0 {
            return Ok(Some(Event {
                kind: kind(&ys[0]),
                time: ts[0],
                state: to_state(&ys[0]),
            }));
        }
        let tc = ts[i];
        let (ta, ya) = (ts[i - 1], ys[i - 1]);
        // Illinois regula falsi on g(t) = |φ(t)| − φ_fall over [t_a, t_c] (the outputs
        // either side of the crossing), each φ(t) from an integration that starts at t_a.
        rhs.watch = false;
        let at = |t: f64,
                  rhs: &mut Rhs<'_>,
                  stats: &mut Statistics|
         -> Result<Result<Vector, NonlinearError>, SimulationError> {
            if t <= ta {
                return Ok(Ok(ya));
            }
            let mut left = 100_000u32;
            let (ys, _, s) = self.run(rhs, ta, t, ya, false, t - ta, sim, &mut left)?;
            stats.accepted_steps += s.0;
            stats.rejected_steps += s.1;
            if let Some((_, e)) = rhs.failure.take().filter(|_| rhs.stalled) {
                return Ok(Err(e));
            }
            Ok(Ok(*ys
                .last()
                .expect("an integration returns its end state")))
        };
        let no_solution = |e| {
            Ok(Some(Event {
                kind: EventKind::NoSolution(e),
                time: ta,
                state: to_state(&ya),
            }))
        };
        let (mut a, mut b) = (ta, tc);
        let yb = match at(b, rhs, stats)? {
            Ok(y) => y,
            Err(e) => return no_solution(e),
        };
        let (mut ga, mut gb) = (g(&ya), g(&yb));
        let mut ybest = yb;
        let mut side = 0i8;
        for _ in 0..100 {
            if b - a <= 1e-10 || gb == 0.0 {
                break;
            }
            let mut c = b - gb * (b - a) / (gb - ga);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let yc = match at(c, rhs, stats)? {
                Ok(y) => y,
                Err(e) => return no_solution(e),
            };
            let gc = g(&yc);
            if gc >= 0.0 {
                b = c;
                gb = gc;
                ybest = yc;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            } else {
                a = c;
                ga = gc;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            }
        }
        Ok(Some(Event {
            kind: kind(&ybest),
            time: b,
            state: to_state(&ybest),
        }))
    }
}

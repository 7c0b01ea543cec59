//! Steady turns of the nonlinear Whipple bicycle and their stability.
//!
//! # Equations
//!
//! A steady turn holds lean φ, steer δ and pitch θ constant (`φ̇ = δ̇ = 0`) while the bicycle
//! yaws at a constant rate and both wheels spin at constant rates. With `u̇ = 0`, Kane's
//! equations `M u̇ = F + Q` of the crate root reduce to `F + Q = 0`:
//!
//! ```text
//! F_φ(φ, δ, v) = 0                 (lean: no applied load enters it)
//! T_δ = −F_δ(φ, δ, v)              (steer: the torque that holds the turn)
//! F_θR(φ, δ, v) = 0  identically   (rear wheel)
//! ```
//!
//! The last holds for every steady turn: there the speeds are `u = (0, 0, θ̇_R)`, so the
//! partial velocities of the rear wheel's rate are the bodies' own velocities over θ̇_R;
//! each mass centre moves on a horizontal circle at constant speed (acceleration ⟂
//! velocity, gravity ⟂ velocity) and each body's kinetic energy is constant
//! (`ω · (I α + ω × I ω) = d/dt ½ ω·Iω = 0`). So a steady turn needs no drive torque, and
//! is the same turn whether the rear wheel rolls freely or its rate is held; the two
//! assumptions differ only in the stability of the turn. With v = −r_R θ̇_R the forward
//! speed (the pitch rate is zero), one more condition picks the turn of a family: a lean, a
//! steer angle, or a path curvature κ = ψ̇ / v (a radius 1/κ, a lateral acceleration v² κ).
//!
//! The two equations in (φ, δ) are solved by Newton's method (forward-difference
//! Jacobian), continued from upright straight running (the turn of every family at zero
//! lean, steer or curvature) in steps that halve when the corrector strays from the
//! predictor, so the branch through upright is followed and not jumped.
//!
//! # Stability
//!
//! The equations linearised about the turn, with the steer torque held at its turn value:
//! the state `(φ, δ, φ̇, δ̇, θ̇_R)` (free rolling) or `(φ, δ, φ̇, δ̇)` (rate held), yaw and
//! position being cyclic. The Jacobian is taken by central differences (h = 1e-5, error
//! ≈ 1e-10 relative), its characteristic polynomial by the Faddeev–LeVerrier
//! recursion, and its roots by `bikestab_model::roots::solve`. Free rolling, the turns form a
//! one-parameter family at constant torque (the speed along it), and energy less `T_δ δ`
//! is conserved: one eigenvalue is structurally zero. It is divided out of the polynomial
//! and reported apart.

use super::{Evaluation, Loads, Lu3, NonlinearError, NonlinearWhipple, SpeedMode, State};
use bikestab_model::poly::Poly;
use bikestab_model::roots;
use num_complex::Complex64;

/// Which turn of the family at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TurnTarget {
    /// Lean φ (rad), positive to the right.
    Lean(f64),
    /// Steer δ (rad), positive to the right.
    Steer(f64),
    /// Radius of the rear contact's path (m), positive turning right.
    Radius(f64),
    /// Lateral acceleration of the rear contact `v ψ̇` (m/s²), positive to the right.
    LateralAcceleration(f64),
}

impl TurnTarget {
    /// The value of the target and what it is.
    pub fn describe(&self) -> (&'static str, f64) {
        match *self {
            TurnTarget::Lean(x) => ("lean", x),
            TurnTarget::Steer(x) => ("steer", x),
            TurnTarget::Radius(x) => ("radius", x),
            TurnTarget::LateralAcceleration(x) => ("lateral acceleration", x),
        }
    }
}

/// A steady turn (SI, Meijaard's axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyTurn {
    /// Forward speed of the rear contact (m/s).
    pub speed: f64,
    /// Lean (rad).
    pub lean: f64,
    /// Steer (rad).
    pub steer: f64,
    /// Pitch (rad).
    pub pitch: f64,
    /// The steer torque that holds the turn (N·m); positive steers right.
    pub steer_torque: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate: f64,
    /// Radius of the rear contact's path (m); infinite running straight.
    pub rear_radius: f64,
    /// Radius of the front contact's path (m).
    pub front_radius: f64,
    /// Lateral (centripetal) acceleration of the rear contact `v ψ̇` (m/s²).
    pub lateral_acceleration: f64,
    /// Rear wheel rate (rad/s).
    pub rear_wheel_rate: f64,
    /// Front wheel rate (rad/s).
    pub front_wheel_rate: f64,
    /// `max(|φ̈|, |δ̈|, |θ̈_R|)` at the turn with its torque applied (rad/s²).
    pub residual: f64,
    /// Continuation steps taken from upright.
    pub steps: usize,
}

/// Why there is no turn.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TurnError {
    /// A speed that is not positive and finite.
    #[error(
        "speed = {0} m/s is not allowed: a steady turn needs a forward speed greater than zero"
    )]
    Speed(f64),
    /// A target outside what is meaningful.
    #[error("{what} = {value} is not allowed: {allowed}")]
    Target {
        /// The target.
        what: &'static str,
        /// Its value (SI).
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The branch from upright does not reach the target.
    #[error("no steady turn with {what} = {} at {} m/s on the branch from upright: it stops at {what} = {} ({why})", with_unit(what, *value), bikestab_model::calspan::compact(*speed), with_unit(what, *reached))]
    NoTurn {
        /// The target.
        what: &'static str,
        /// Its value (SI).
        value: f64,
        /// The speed (m/s).
        speed: f64,
        /// How far the continuation got.
        reached: f64,
        /// Why it stopped.
        why: &'static str,
    },
    /// The equations have no solution on the way.
    #[error(transparent)]
    Nonlinear(#[from] NonlinearError),
}

/// A target's value with its unit (angles also in degrees).
fn with_unit(what: &str, x: f64) -> String {
    match what {
        "lean" | "steer" => format!("{x:.5} rad ({:.3} deg)", x.to_degrees()),
        "radius" => format!("{x:.5} m"),
        _ => format!("{x:.5} m/s^2"),
    }
}

/// The eigenvalues of a steady turn.
#[derive(Clone, Debug, PartialEq)]
pub struct TurnStability {
    /// The speed assumption.
    pub mode: SpeedMode,
    /// The eigenvalues (1/s), the neutral one removed.
    pub eigenvalues: Vec<Complex64>,
    /// Free rolling: the structurally zero eigenvalue of the family's direction, as
    /// computed (its size measures the linearisation's error).
    pub neutral: Option<f64>,
    /// Coefficients of the characteristic polynomial, ascending, the neutral root divided
    /// out: `a_0 + a_1 s + … + s⁴`.
    pub characteristic: [f64; 5],
}

impl TurnStability {
    /// Every eigenvalue in the open left half-plane.
    pub fn is_stable(&self) -> bool {
        self.eigenvalues.iter().all(|z| z.re < 0.0)
    }
}

/// The Newton corrector's bound.
const NEWTON_ITERATIONS: usize = 16;
/// The continuation's bound.
const CONTINUATION_STEPS: usize = 400;
/// Largest move of (φ, δ) in one continuation step (rad).
const MAX_TURN_STEP: f64 = 0.2;

#[derive(Clone, Copy)]
enum Goal {
    Lean,
    Steer,
    Curvature,
}

struct Point {
    x: [f64; 2],
    eval: Evaluation,
    jac: [[f64; 2]; 2],
}

fn solve2(a: &[[f64; 2]; 2], b: [f64; 2]) -> Option<[f64; 2]> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    if !super::above(det.abs(), 1e-14 * scale * scale) {
        return None;
    }
    Some([
        (b[0] * a[1][1] - a[0][1] * b[1]) / det,
        (a[0][0] * b[1] - b[0] * a[1][0]) / det,
    ])
}

impl NonlinearWhipple {
    /// A weight of the equations: total weight times wheelbase plus rear radius (N·m).
    fn moment_scale(&self) -> f64 {
        let b = self.bicycle();
        (b.m_r + b.m_b + b.m_h + b.m_f) * b.g * (b.w + b.r_r)
    }

    fn turn_state(&self, v: f64, x: [f64; 2]) -> State {
        State {
            lean: x[0],
            steer: x[1],
            rear_wheel_rate: -v / self.bicycle().r_r,
            ..State::default()
        }
    }

    /// `(F_φ / scale, goal − t)` at (φ, δ).
    fn turn_residual(
        &self,
        v: f64,
        goal: Goal,
        t: f64,
        x: [f64; 2],
    ) -> Result<([f64; 2], Evaluation), NonlinearError> {
        let e = self.evaluate(
            &self.turn_state(v, x),
            &Loads::default(),
            SpeedMode::FreeRolling,
        )?;
        let g = match goal {
            Goal::Lean => x[0],
            Goal::Steer => x[1],
            Goal::Curvature => e.yaw_rate / v,
        };
        Ok(([e.generalized_forces[0] / self.moment_scale(), g - t], e))
    }

    /// Newton's method from `x0`; `None` when it does not converge within the bound.
    fn turn_newton(
        &self,
        v: f64,
        goal: Goal,
        t: f64,
        x0: [f64; 2],
    ) -> Result<Option<Point>, NonlinearError> {
        let mut x = x0;
        let tol = 1e-13 * t.abs().max(1.0);
        for _ in 0..NEWTON_ITERATIONS {
            let (r, e) = self.turn_residual(v, goal, t, x)?;
            let h = 1e-7;
            let (r0, _) = self.turn_residual(v, goal, t, [x[0] + h, x[1]])?;
            let (r1, _) = self.turn_residual(v, goal, t, [x[0], x[1] + h])?;
            let jac = [
                [(r0[0] - r[0]) / h, (r1[0] - r[0]) / h],
                [(r0[1] - r[1]) / h, (r1[1] - r[1]) / h],
            ];
            if r[0].abs() <= 1e-14 && r[1].abs() <= tol {
                return Ok(Some(Point { x, eval: e, jac }));
            }
            let Some(dx) = solve2(&jac, [-r[0], -r[1]]) else {
                return Ok(None);
            };
            if !(dx[0].is_finite() && dx[1].is_finite()) || dx[0].abs().max(dx[1].abs()) > 0.3 {
                return Ok(None);
            }
            x = [x[0] + dx[0], x[1] + dx[1]];
            if dx[0].abs().max(dx[1].abs()) <= 1e-15 * x[0].abs().max(x[1].abs()).max(1.0) {
                let (r, e) = self.turn_residual(v, goal, t, x)?;
                if r[0].abs() <= 1e-12 && r[1].abs() <= 1e3 * tol {
                    return Ok(Some(Point { x, eval: e, jac }));
                }
                return Ok(None);
            }
        }
        Ok(None)
    }

    /// The steady turn at speed `v` picked by `target`, on the branch through upright.
    pub fn steady_turn(&self, v: f64, target: TurnTarget) -> Result<SteadyTurn, TurnError> {
        if !(v > 0.0 && v.is_finite()) {
            return Err(TurnError::Speed(v));
        }
        let (what, value) = target.describe();
        let (goal, t_end) = match target {
            TurnTarget::Lean(p) if p.abs() < std::f64::consts::FRAC_PI_2 => (Goal::Lean, p),
            TurnTarget::Steer(d) if d.abs() < std::f64::consts::PI => (Goal::Steer, d),
            TurnTarget::Radius(r) if r.is_finite() && r != 0.0 => (Goal::Curvature, 1.0 / r),
            TurnTarget::LateralAcceleration(a) if a.is_finite() => (Goal::Curvature, a / (v * v)),
            _ => {
                return Err(TurnError::Target {
                    what,
                    value,
                    allowed: match target {
                        TurnTarget::Lean(_) => "|lean| < 90 deg",
                        TurnTarget::Steer(_) => "|steer| < 180 deg",
                        TurnTarget::Radius(_) => "a finite radius other than zero",
                        TurnTarget::LateralAcceleration(_) => "a finite acceleration",
                    },
                })
            }
        };
        let to_target = |t: f64| match target {
            TurnTarget::Radius(_) => 1.0 / t,
            TurnTarget::LateralAcceleration(_) => t * v * v,
            _ => t,
        };
        // Upright straight running solves every family at t = 0.
        let mut cur = self
            .turn_newton(v, goal, 0.0, [0.0, 0.0])?
            .ok_or(TurnError::NoTurn {
                what,
                value,
                speed: v,
                reached: 0.0,
                why: "the upright equations are singular at this speed",
            })?;
        let mut t_cur = 0.0;
        let mut dt = t_end;
        let mut steps = 0;
        for _ in 0..CONTINUATION_STEPS {
            if t_cur == t_end {
                break;
            }
            // Tangent dx/dt from J dx/dt = (0, 1); a step moves (φ, δ) by at most 0.2 rad.
            let tangent = solve2(&cur.jac, [0.0, 1.0]).unwrap_or([0.0, 0.0]);
            let speed_along = tangent[0].hypot(tangent[1]);
            if speed_along * dt.abs() > MAX_TURN_STEP {
                dt = dt.signum() * MAX_TURN_STEP / speed_along;
            }
            let t_next = if (t_end - t_cur).abs() <= dt.abs() {
                t_end
            } else {
                t_cur + dt
            };
            let step = t_next - t_cur;
            let pred = [cur.x[0] + tangent[0] * step, cur.x[1] + tangent[1] * step];
            let moved = (tangent[0] * step).hypot(tangent[1] * step);
            let accepted = match self.turn_newton(v, goal, t_next, pred) {
                // A turn leans less than 90° (beyond, the bicycle would lie through the
                // ground), and the branch from upright does not carry the front wheel across
                // the frame: at ±90° of steer the rolling constraints are singular, and a step
                // over it lands on another branch.
                Ok(Some(p))
                    if p.x[0].abs() < std::f64::consts::FRAC_PI_2
                        && (p.x[1].abs() < std::f64::consts::FRAC_PI_2)
                            == (cur.x[1].abs() < std::f64::consts::FRAC_PI_2) =>
                {
                    let stray = (p.x[0] - pred[0]).hypot(p.x[1] - pred[1]);
                    (stray <= 0.25 * moved + 1e-9).then_some(p)
                }
                Ok(Some(_)) => None,
                Ok(None) | Err(_) => None,
            };
            match accepted {
                Some(p) => {
                    cur = p;
                    t_cur = t_next;
                    steps += 1;
                    dt *= 1.5;
                }
                None => {
                    dt *= 0.5;
                    if dt.abs() < 1e-7 * t_end.abs() {
                        return Err(TurnError::NoTurn {
                            what,
                            value,
                            speed: v,
                            reached: to_target(t_cur),
                            why: "the family of turns folds back or leaves the ground there; a larger target has no turn on this branch",
                        });
                    }
                }
            }
        }
        if t_cur != t_end {
            return Err(TurnError::NoTurn {
                what,
                value,
                speed: v,
                reached: to_target(t_cur),
                why: "the continuation took its 400 steps without arriving",
            });
        }
        Ok(self.turn_of(v, &cur, steps)?)
    }

    fn turn_of(&self, v: f64, p: &Point, steps: usize) -> Result<SteadyTurn, NonlinearError> {
        let e = &p.eval;
        let torque = -e.generalized_forces[1];
        let held = self.evaluate(
            &self.turn_state(v, p.x),
            &Loads {
                steer_torque: torque,
                ..Loads::default()
            },
            SpeedMode::FreeRolling,
        )?;
        let a = held.accelerations;
        let residual = a.lean.abs().max(a.steer.abs()).max(a.rear_wheel.abs());
        let kappa = e.yaw_rate / v;
        // The turn's centre is 1/κ to the side of the rear contact (heading along x at ψ = 0).
        let front_radius = if kappa != 0.0 {
            let centre = [0.0, 1.0 / kappa];
            (e.front_contact[0] - centre[0]).hypot(e.front_contact[1] - centre[1])
        } else {
            f64::INFINITY
        };
        Ok(SteadyTurn {
            speed: v,
            lean: p.x[0],
            steer: p.x[1],
            pitch: e.pitch,
            steer_torque: torque,
            yaw_rate: e.yaw_rate,
            rear_radius: if kappa != 0.0 {
                1.0 / kappa.abs()
            } else {
                f64::INFINITY
            },
            front_radius,
            lateral_acceleration: v * e.yaw_rate,
            rear_wheel_rate: e.state.rear_wheel_rate,
            front_wheel_rate: e.front_wheel_rate,
            residual,
            steps,
        })
    }

    /// The eigenvalues of the equations linearised about a steady turn, its steer torque
    /// held (module docs).
    pub fn turn_stability(
        &self,
        turn: &SteadyTurn,
        mode: SpeedMode,
    ) -> Result<TurnStability, TurnError> {
        let n = match mode {
            SpeedMode::FreeRolling => 5,
            SpeedMode::HeldRearWheelRate => 4,
        };
        let x0 = [turn.lean, turn.steer, 0.0, 0.0, turn.rear_wheel_rate];
        let loads = Loads {
            steer_torque: turn.steer_torque,
            ..Loads::default()
        };
        let f = |x: &[f64; 5]| -> Result<[f64; 5], NonlinearError> {
            let s = State {
                lean: x[0],
                steer: x[1],
                lean_rate: x[2],
                steer_rate: x[3],
                rear_wheel_rate: x[4],
                ..State::default()
            };
            let e = self.evaluate(&s, &loads, mode)?;
            Ok([
                x[2],
                x[3],
                e.accelerations.lean,
                e.accelerations.steer,
                e.accelerations.rear_wheel,
            ])
        };
        // Central differences, h = 1e-5 (scaled for the wheel rate): truncation h² ≈ 1e-10
        // and rounding 1e-16 / h ≈ 1e-11, relative.
        let mut jac = [[0.0; 5]; 5];
        for j in 0..n {
            let h = 1e-5 * if j == 4 { x0[4].abs().max(1.0) } else { 1.0 };
            let at = |d: f64| -> Result<[f64; 5], NonlinearError> {
                let mut x = x0;
                x[j] += d;
                f(&x)
            };
            let (p1, m1) = (at(h)?, at(-h)?);
            for i in 0..n {
                jac[i][j] = (p1[i] - m1[i]) / (2.0 * h);
            }
        }
        let c = characteristic(&jac, n);
        let (coeffs, neutral) = if n == 5 {
            // s q(s) + c_0: divide out the structurally zero root.
            (
                [c[1], c[2], c[3], c[4], c[5]],
                Some(if c[1] != 0.0 { -c[0] / c[1] } else { 0.0 }),
            )
        } else {
            ([c[0], c[1], c[2], c[3], c[4]], None)
        };
        let p = Poly::from_ascending(&coeffs)
            .ok_or(TurnError::Nonlinear(NonlinearError::SingularMass))?;
        let r = roots::solve(&p).map_err(|_| TurnError::Nonlinear(NonlinearError::SingularMass))?;
        Ok(TurnStability {
            mode,
            eigenvalues: r.as_slice().to_vec(),
            neutral,
            characteristic: coeffs,
        })
    }
}

/// `det(s I − A)` of the leading `n × n` block, ascending coefficients (Faddeev–LeVerrier:
/// `M_k = A M_{k−1} + c_{n−k+1} I`, `c_{n−k} = −tr(A M_k) / k`).
fn characteristic(a: &[[f64; 5]; 5], n: usize) -> [f64; 6] {
    let mut c = [0.0; 6];
    c[n] = 1.0;
    let mut m = [[0.0; 5]; 5];
    for k in 1..=n {
        let mut next = [[0.0; 5]; 5];
        for i in 0..n {
            for j in 0..n {
                next[i][j] = (0..n).map(|l| a[i][l] * m[l][j]).sum::<f64>()
                    + if i == j { c[n - k + 1] } else { 0.0 };
            }
        }
        m = next;
        let tr: f64 = (0..n)
            .map(|i| (0..n).map(|l| a[i][l] * m[l][i]).sum::<f64>())
            .sum();
        c[n - k] = -tr / k as f64;
    }
    c
}

// ---------------------------------------------------------------------------------------
// The region of stable turns.

/// Which boundary of the region of stable turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BoundaryKind {
    /// A complex pair crosses the imaginary axis: the Hurwitz determinant
    /// `Δ₃ = a₁a₂a₃ − a₁²a₄ − a₀a₃²` of the turn's quartic is zero (a Hopf point).
    Weave,
    /// A real root crosses zero: `a₀ = 0`, where the family of turns at constant torque
    /// folds.
    Capsize,
}

/// A point of the region's boundary, with the turn there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPoint {
    /// Speed (m/s).
    pub speed: f64,
    /// Lean (rad).
    pub lean: f64,
    /// The turn at this point.
    pub turn: SteadyTurn,
}

/// Why a traced boundary ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundaryEnd {
    /// It meets the other boundary (the region's tip).
    MeetsOther,
    /// It returns to upright (zero lean).
    Upright,
    /// It closes on itself.
    Closed,
    /// It stops bounding stable turns without meeting the other boundary (another Hurwitz
    /// condition fails there).
    StopsBounding,
    /// It leaves the traced lean range.
    LeanLimit,
    /// It leaves the traced speed range.
    SpeedLimit,
    /// The turns stop existing (no turn on the branch from upright).
    NoTurn,
    /// The point bound was reached.
    PointLimit,
}

/// One traced boundary curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Boundary {
    /// Which boundary.
    pub kind: BoundaryKind,
    /// Its points from the speed axis (zero lean) on.
    pub points: Vec<BoundaryPoint>,
    /// Why the trace ended.
    pub end: BoundaryEnd,
}

/// What to trace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionSettings {
    /// The speed assumption of the turns' stability.
    pub mode: SpeedMode,
    /// Speeds traced (m/s).
    pub speeds: (f64, f64),
    /// Largest lean traced (rad).
    pub max_lean: f64,
    /// Largest arclength step in (speed / (1 m/s), lean / rad).
    pub max_step: f64,
    /// Boundary points solved to this (m/s and rad).
    pub tolerance: f64,
    /// Most points per boundary.
    pub max_points: usize,
}

impl Default for RegionSettings {
    fn default() -> Self {
        RegionSettings {
            mode: SpeedMode::FreeRolling,
            speeds: (0.5, 15.0),
            max_lean: 70f64.to_radians(),
            max_step: 0.05,
            tolerance: 1e-8,
            max_points: 4000,
        }
    }
}

/// The region of stable turns under constant steer torque.
#[derive(Clone, Debug, PartialEq)]
pub struct TurnRegion {
    /// The settings used.
    pub settings: RegionSettings,
    /// The boundaries of the stable turns: first those that start on the speed axis (the
    /// upright weave and capsize speeds), then those of other parts of the region, found by
    /// scanning lines of constant lean for the criteria changing sign. Each is a curve
    /// along which the turns on one side are stable (parts of a criterion's zero set that
    /// separate two unstable sides are left out).
    pub boundaries: Vec<Boundary>,
    /// Where the weave and capsize boundaries that leave the speed axis meet, if they do:
    /// the tip of the region of stable turns that contains upright running.
    pub tip: Option<BoundaryPoint>,
    /// Every point where a weave and a capsize boundary meet, in every part of the region
    /// (the benchmark bicycle also has stable turns at large lean and high speed, an island
    /// not connected to upright running).
    pub tips: Vec<BoundaryPoint>,
    /// The boundary point of largest lean, in any part (it may be the traced range's limit:
    /// the benchmark bicycle's island of stable turns reaches 70° at 12 m/s).
    pub max_lean: Option<BoundaryPoint>,
    /// The boundary point of largest lateral acceleration.
    pub max_lateral_acceleration: Option<BoundaryPoint>,
    /// The largest stable lean of the part containing upright running (the turns reached
    /// from upright through stable turns), and its speed.
    pub upright_max_lean: Option<BoundaryPoint>,
    /// The largest stable lateral acceleration of that part.
    pub upright_max_lateral_acceleration: Option<BoundaryPoint>,
    /// Stability evaluations (each a turn and its eigenvalues).
    pub evaluations: usize,
}

/// Hurwitz quantities of a monic quartic `a₀ + a₁s + a₂s² + a₃s³ + s⁴`.
fn criterion(kind: BoundaryKind, a: &[f64; 5]) -> f64 {
    match kind {
        BoundaryKind::Capsize => a[0],
        BoundaryKind::Weave => a[1] * a[2] * a[3] - a[1] * a[1] * a[4] - a[0] * a[3] * a[3],
    }
}

/// A corrected boundary point and the criterion's gradient there.
type Corrected = ([f64; 2], [f64; 2]);

struct Tracer<'a> {
    nl: &'a NonlinearWhipple,
    settings: RegionSettings,
    evaluations: usize,
    /// The last turn solved, a warm start for the next nearby one.
    last: Option<SteadyTurn>,
}

impl Tracer<'_> {
    /// The turn at (v, φ): Newton from the last nearby turn, or the continuation from
    /// upright when that fails or strays.
    fn turn(&mut self, v: f64, lean: f64) -> Result<SteadyTurn, TurnError> {
        if let Some(prev) = self.last {
            // Near enough that Newton cannot reach another branch of turns (several turns
            // can share a speed and lean at large lean); otherwise from upright.
            if (prev.speed - v).abs() < 0.1 && (prev.lean - lean).abs() < 0.03 {
                if let Ok(Some(p)) = self.nl.turn_newton(v, Goal::Lean, lean, [lean, prev.steer]) {
                    if (p.x[1] - prev.steer).abs() < 0.05 {
                        let t = self.nl.turn_of(v, &p, 0)?;
                        self.last = Some(t);
                        return Ok(t);
                    }
                }
            }
        }
        let t = self.nl.steady_turn(v, TurnTarget::Lean(lean))?;
        self.last = Some(t);
        Ok(t)
    }

    /// Both criteria at (v, φ).
    fn criteria(&mut self, v: f64, lean: f64) -> Result<([f64; 2], SteadyTurn), TurnError> {
        self.evaluations += 1;
        let t = self.turn(v, lean)?;
        let s = self.nl.turn_stability(&t, self.settings.mode)?;
        Ok((
            [
                criterion(BoundaryKind::Weave, &s.characteristic),
                criterion(BoundaryKind::Capsize, &s.characteristic),
            ],
            t,
        ))
    }

    /// The turn's quartic `a₀ … a₄` at (v, φ).
    fn coefficients(&mut self, v: f64, lean: f64) -> Result<[f64; 5], TurnError> {
        self.evaluations += 1;
        let t = self.turn(v, lean)?;
        Ok(self
            .nl
            .turn_stability(&t, self.settings.mode)?
            .characteristic)
    }

    /// Whether a zero of `kind`'s criterion at (v, φ) bounds stable turns: the other
    /// Hurwitz conditions of the quartic hold there (weave: a₀, a₁, a₃ > 0; capsize:
    /// Δ₃, a₁, a₃ > 0), so the turns on one side are stable.
    fn bounds(&mut self, kind: BoundaryKind, v: f64, lean: f64) -> Result<bool, TurnError> {
        let a = self.coefficients(v, lean)?;
        let other = match kind {
            BoundaryKind::Weave => a[0],
            BoundaryKind::Capsize => criterion(BoundaryKind::Weave, &a),
        };
        Ok(other > 0.0 && a[1] > 0.0 && a[3] > 0.0)
    }

    fn g(&mut self, kind: BoundaryKind, p: [f64; 2]) -> Result<f64, TurnError> {
        let (c, _) = self.criteria(p[0], p[1])?;
        Ok(c[kind as usize])
    }

    /// ∇G by forward differences (steps 1e-6: G is smooth and good to ~1e-10 relative,
    /// so the gradient is good to ~1e-4 relative — it steers Newton, it is not the answer).
    fn gradient(&mut self, kind: BoundaryKind, p: [f64; 2]) -> Result<[f64; 2], TurnError> {
        let h = 1e-6;
        let g0 = self.g(kind, p)?;
        let gv = (self.g(kind, [p[0] + h, p[1]])? - g0) / h;
        let gl = (self.g(kind, [p[0], p[1] + h])? - g0) / h;
        Ok([gv, gl])
    }

    /// Newton on `G(q) = 0`, `(q − pred) · t = 0` (pseudo-arclength corrector).
    fn correct(
        &mut self,
        kind: BoundaryKind,
        pred: [f64; 2],
        t: [f64; 2],
    ) -> Result<Option<Corrected>, TurnError> {
        // A chord method: the gradient from the predictor serves every iteration (the
        // corrector starts within a fraction of a step of the curve).
        let mut q = pred;
        let grad = self.gradient(kind, q)?;
        for _ in 0..16 {
            let g = self.g(kind, q)?;
            let r = [-g, -((q[0] - pred[0]) * t[0] + (q[1] - pred[1]) * t[1])];
            let Some(dq) = solve2(&[[grad[0], grad[1]], [t[0], t[1]]], r) else {
                return Ok(None);
            };
            q = [q[0] + dq[0], q[1] + dq[1]];
            if dq[0].hypot(dq[1]) <= 0.01 * self.settings.tolerance {
                return Ok(Some((q, grad)));
            }
        }
        Ok(None)
    }

    /// The speed on the axis (zero lean) where G changes sign in (a, b), by bisection on
    /// the sign and a final secant polish (the axis values are the linear model's).
    fn on_axis(&mut self, kind: BoundaryKind, a: f64, b: f64) -> Result<Option<f64>, TurnError> {
        self.on_line(kind, a, b, 0.0)
    }

    /// The speed in (a, b) at lean φ where G changes sign, by bisection on the sign.
    fn on_line(
        &mut self,
        kind: BoundaryKind,
        a: f64,
        b: f64,
        lean: f64,
    ) -> Result<Option<f64>, TurnError> {
        let (mut lo, mut hi) = (a, b);
        let (mut glo, ghi) = (self.g(kind, [lo, lean])?, self.g(kind, [hi, lean])?);
        if glo == 0.0 {
            return Ok(Some(lo));
        }
        if glo.signum() == ghi.signum() {
            return Ok(None);
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            let gm = self.g(kind, [mid, lean])?;
            if gm.signum() == glo.signum() {
                lo = mid;
                glo = gm;
            } else {
                hi = mid;
            }
            if hi - lo <= 0.01 * self.settings.tolerance {
                break;
            }
        }
        Ok(Some(0.5 * (lo + hi)))
    }

    fn trace(&mut self, kind: BoundaryKind, v0: f64) -> Result<Boundary, TurnError> {
        let (_, t0) = self.criteria(v0, 0.0)?;
        let mut points = vec![BoundaryPoint {
            speed: v0,
            lean: 0.0,
            turn: t0,
        }];
        // The boundary is symmetric in lean; leave the axis along +φ.
        let grad = self.gradient(kind, [v0, 0.0])?;
        let mut t = normalise([-grad[1], grad[0]]);
        if t[1] < 0.0 {
            t = [-t[0], -t[1]];
        }
        let end = self.trace_from(kind, [v0, 0.0], t, &mut points)?;
        Ok(Boundary { kind, points, end })
    }

    /// The whole curve of `kind`'s zero set through `q`, traced both ways: its points in
    /// order and the ends of both directions.
    fn full_curve(
        &mut self,
        kind: BoundaryKind,
        q: [f64; 2],
    ) -> Result<(Vec<BoundaryPoint>, BoundaryEnd, BoundaryEnd), TurnError> {
        let grad = self.gradient(kind, q)?;
        let t = normalise([-grad[1], grad[0]]);
        let (_, turn) = self.criteria(q[0], q[1])?;
        let mut back = Vec::new();
        let end0 = self.trace_from(kind, q, [-t[0], -t[1]], &mut back)?;
        back.reverse();
        back.push(BoundaryPoint {
            speed: q[0],
            lean: q[1],
            turn,
        });
        let end1 = self.trace_from(kind, q, t, &mut back)?;
        Ok((back, end0, end1))
    }

    /// Where between `a` (not bounding) and `z` (bounding) the curve starts bounding stable
    /// turns: bisection on the flag at points of the curve itself (each chord point is
    /// projected onto `kind`'s zero set along the chord's normal), to the tolerance. The
    /// point is a tip when the other criterion (a₀ on a weave curve, Δ₃ on a capsize curve)
    /// vanishes there too, and otherwise a point where another Hurwitz condition fails. (Newton on both criteria at once was
    /// used before; near the benchmark island's tip the two curves are almost tangent, the
    /// 2 × 2 system nearly singular, and whether it converged depended on rounding.)
    fn transition(
        &mut self,
        kind: BoundaryKind,
        a: BoundaryPoint,
        z: BoundaryPoint,
    ) -> Result<(BoundaryPoint, bool), TurnError> {
        let other = match kind {
            BoundaryKind::Weave => BoundaryKind::Capsize,
            BoundaryKind::Capsize => BoundaryKind::Weave,
        };
        let t = normalise([z.speed - a.speed, z.lean - a.lean]);
        let len = (z.speed - a.speed).hypot(z.lean - a.lean);
        let chord = |m: f64| {
            [
                a.speed + m * (z.speed - a.speed),
                a.lean + m * (z.lean - a.lean),
            ]
        };
        // The curve's point across from chord parameter m (the chord point itself if the
        // corrector fails, which only loosens the answer by the chord's sag).
        let on_curve = |tr: &mut Self, m: f64| -> [f64; 2] {
            let q = chord(m);
            match tr.correct(kind, q, t) {
                Ok(Some((p, _))) if (p[0] - q[0]).hypot(p[1] - q[1]) < len => p,
                _ => q,
            }
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut p_hi = [z.speed, z.lean];
        for _ in 0..60 {
            if (hi - lo) * len <= self.settings.tolerance {
                break;
            }
            let m = 0.5 * (lo + hi);
            let q = on_curve(self, m);
            if self.bounds(kind, q[0], q[1]).unwrap_or(false) {
                hi = m;
                p_hi = q;
            } else {
                lo = m;
            }
        }
        // A tip when the other criterion's zero set passes through the bracket: its distance
        // |G| / |∇G| from the point is within 1e-6 (the bracket is 1e-8 wide; where another
        // Hurwitz condition ends the part instead, that distance is of order the curves').
        let tip = match (self.g(other, p_hi), self.gradient(other, p_hi)) {
            (Ok(g), Ok(d)) => {
                let n = d[0].hypot(d[1]);
                n > 0.0 && g.abs() / n <= 1e-6
            }
            _ => false,
        };
        let (_, turn) = self.criteria(p_hi[0], p_hi[1])?;
        Ok((
            BoundaryPoint {
                speed: p_hi[0],
                lean: p_hi[1],
                turn,
            },
            tip,
        ))
    }

    /// The parts of a curve that bound stable turns, each ended at its transitions.
    fn bounding_parts(
        &mut self,
        kind: BoundaryKind,
        curve: (Vec<BoundaryPoint>, BoundaryEnd, BoundaryEnd),
        tips: &mut Vec<BoundaryPoint>,
    ) -> Result<Vec<Boundary>, TurnError> {
        let (points, _, end1) = curve;
        let mut flags = Vec::with_capacity(points.len());
        for p in &points {
            flags.push(self.bounds(kind, p.speed, p.lean).unwrap_or(false));
        }
        let mut parts = Vec::new();
        let mut i = 0;
        while i < points.len() {
            if !flags[i] {
                i += 1;
                continue;
            }
            let mut j = i;
            while j + 1 < points.len() && flags[j + 1] {
                j += 1;
            }
            let mut part: Vec<BoundaryPoint> = Vec::new();
            if i > 0 {
                let (p, tip) = self.transition(kind, points[i - 1], points[i])?;
                if tip {
                    tips.push(p);
                }
                part.push(p);
            }
            part.extend_from_slice(&points[i..=j]);
            let end = if j + 1 < points.len() {
                let (p, tip) = self.transition(kind, points[j + 1], points[j])?;
                if tip {
                    tips.push(p);
                }
                part.push(p);
                if tip {
                    BoundaryEnd::MeetsOther
                } else {
                    BoundaryEnd::StopsBounding
                }
            } else {
                end1
            };
            if part.len() >= 2 {
                parts.push(Boundary {
                    kind,
                    points: part,
                    end,
                });
            }
            i = j + 1;
        }
        Ok(parts)
    }

    /// Follows `kind`'s zero set from `start` along `t`, appending the points.
    fn trace_from(
        &mut self,
        kind: BoundaryKind,
        start: [f64; 2],
        mut t: [f64; 2],
        points: &mut Vec<BoundaryPoint>,
    ) -> Result<BoundaryEnd, TurnError> {
        let s = self.settings;
        let mut p = start;
        let mut h = 0.25 * s.max_step;
        let first = points.len();
        let end = loop {
            if points.len() >= s.max_points {
                break BoundaryEnd::PointLimit;
            }
            let pred = [p[0] + h * t[0], p[1] + h * t[1]];
            let step = match self.correct(kind, pred, t) {
                Ok(Some((q, grad))) => {
                    let stray = (q[0] - pred[0]).hypot(q[1] - pred[1]);
                    (stray <= 0.3 * h).then_some((q, grad))
                }
                // A trial point without a turn (or off the speeds) is a failed step.
                Ok(None) | Err(_) => None,
            };
            let Some((q, grad)) = step else {
                h *= 0.5;
                if h < 1e-6 {
                    break BoundaryEnd::NoTurn;
                }
                continue;
            };
            let mut tn = normalise([-grad[1], grad[0]]);
            if tn[0] * t[0] + tn[1] * t[1] < 0.0 {
                tn = [-tn[0], -tn[1]];
            }
            if q[1] <= 0.0 {
                break BoundaryEnd::Upright;
            }
            if q[1] > s.max_lean {
                break BoundaryEnd::LeanLimit;
            }
            if q[0] < s.speeds.0 || q[0] > s.speeds.1 {
                break BoundaryEnd::SpeedLimit;
            }
            if points.len() > first + 10 {
                let p0 = points[first];
                if (q[0] - p0.speed).hypot(q[1] - p0.lean) < 0.5 * h {
                    break BoundaryEnd::Closed;
                }
            }
            let (_, turn) = self.criteria(q[0], q[1])?;
            points.push(BoundaryPoint {
                speed: q[0],
                lean: q[1],
                turn,
            });
            p = q;
            t = tn;
            h = (h * 1.4).min(s.max_step);
        };
        Ok(end)
    }
}

fn normalise(v: [f64; 2]) -> [f64; 2] {
    let n = v[0].hypot(v[1]);
    if n > 0.0 {
        [v[0] / n, v[1] / n]
    } else {
        [0.0, 1.0]
    }
}

impl NonlinearWhipple {
    /// The region of stable turns under constant steer torque over speed × lean: its weave
    /// and capsize boundaries traced by pseudo-arclength continuation from where they
    /// leave the speed axis (the upright weave and capsize speeds, found as sign changes
    /// of the criteria along the axis), their meeting point, and the boundary points of
    /// largest lean and lateral acceleration.
    pub fn turn_region(&self, settings: &RegionSettings) -> Result<TurnRegion, TurnError> {
        let s = *settings;
        if !(s.speeds.0 > 0.0 && s.speeds.1 > s.speeds.0 && s.speeds.1.is_finite()) {
            return Err(TurnError::Target {
                what: "speed range",
                value: s.speeds.0,
                allowed: "0 < from < to",
            });
        }
        let mut tr = Tracer {
            nl: self,
            settings: s,
            evaluations: 0,
            last: None,
        };
        // Sign changes of each criterion on the axis, on a coarse scan refined by bisection.
        let n = 60;
        let speeds: Vec<f64> = (0..=n)
            .map(|k| s.speeds.0 + (s.speeds.1 - s.speeds.0) * k as f64 / n as f64)
            .collect();
        let mut starts = Vec::new();
        for kind in [BoundaryKind::Weave, BoundaryKind::Capsize] {
            let mut prev: Option<(f64, f64)> = None;
            for &v in &speeds {
                let g = tr.g(kind, [v, 0.0])?;
                if let Some((pv, pg)) = prev {
                    if pg.signum() != g.signum() {
                        if let Some(v0) = tr.on_axis(kind, pv, v)? {
                            starts.push((kind, v0));
                        }
                    }
                }
                prev = Some((v, g));
            }
        }
        let mut boundaries = Vec::new();
        for (kind, v0) in starts {
            tr.last = None;
            boundaries.push(tr.trace(kind, v0)?);
        }
        // Every point of the curves traced from the axis, before they are cut at the tip:
        // a later seed on any of them adds nothing.
        let mut traced: Vec<(BoundaryKind, [f64; 2])> = boundaries
            .iter()
            .flat_map(|b| b.points.iter().map(|p| (b.kind, [p.speed, p.lean])))
            .collect();
        // The tip: where the weave and capsize boundaries meet. Each boundary is followed
        // until the other criterion changes sign along it; the crossing is refined by
        // bisection on that segment, and the boundary is cut there (beyond it the curve no
        // longer bounds the stable region: it separates two unstable ones).
        let mut tip = None;
        for b in &mut boundaries {
            let other = match b.kind {
                BoundaryKind::Weave => BoundaryKind::Capsize,
                BoundaryKind::Capsize => BoundaryKind::Weave,
            } as usize;
            let mut prev: Option<f64> = None;
            let mut cut = None;
            for i in 0..b.points.len() {
                let p = b.points[i];
                if p.lean == 0.0 {
                    continue;
                }
                let (c, _) = tr.criteria(p.speed, p.lean)?;
                if let Some(pc) = prev {
                    if pc.signum() != c[other].signum() {
                        let (a, z) = (b.points[i - 1], p);
                        let (mut lo, mut hi) = (0.0, 1.0);
                        let mut best = z;
                        let len = (z.speed - a.speed).hypot(z.lean - a.lean);
                        for _ in 0..60 {
                            let m = 0.5 * (lo + hi);
                            let q = [
                                a.speed + m * (z.speed - a.speed),
                                a.lean + m * (z.lean - a.lean),
                            ];
                            let (cm, turn) = tr.criteria(q[0], q[1])?;
                            best = BoundaryPoint {
                                speed: q[0],
                                lean: q[1],
                                turn,
                            };
                            if cm[other].signum() == pc.signum() {
                                lo = m;
                            } else {
                                hi = m;
                            }
                            if (hi - lo) * len <= s.tolerance {
                                break;
                            }
                        }
                        cut = Some((i, best));
                        break;
                    }
                }
                prev = Some(c[other]);
            }
            if let Some((i, best)) = cut {
                b.points.truncate(i);
                b.points.push(best);
                b.end = BoundaryEnd::MeetsOther;
                if b.kind == BoundaryKind::Weave || tip.is_none() {
                    tip = Some(best);
                }
            }
        }
        // Refine the tip on both criteria at once (Newton in (v, φ) from the chord's
        // estimate), and end both boundaries there.
        if let Some(t0) = tip {
            let mut q = [t0.speed, t0.lean];
            let mut done = false;
            for _ in 0..20 {
                let gw = tr.g(BoundaryKind::Weave, q)?;
                let gc = tr.g(BoundaryKind::Capsize, q)?;
                let dw = tr.gradient(BoundaryKind::Weave, q)?;
                let dc = tr.gradient(BoundaryKind::Capsize, q)?;
                let Some(dq) = solve2(&[dw, dc], [-gw, -gc]) else {
                    break;
                };
                q = [q[0] + dq[0], q[1] + dq[1]];
                if dq[0].hypot(dq[1]) <= 0.01 * s.tolerance {
                    done = true;
                    break;
                }
            }
            if done {
                let (_, turn) = tr.criteria(q[0], q[1])?;
                let refined = BoundaryPoint {
                    speed: q[0],
                    lean: q[1],
                    turn,
                };
                for b in &mut boundaries {
                    if b.end == BoundaryEnd::MeetsOther {
                        if let Some(last) = b.points.last_mut() {
                            *last = refined;
                        }
                    }
                }
                tip = Some(refined);
            }
        }
        // Other parts of the region: lines of constant lean scanned for either criterion
        // changing sign away from the curves already traced; each such curve is traced
        // both ways and its parts that bound stable turns are kept.
        let mut tips: Vec<BoundaryPoint> = tip.into_iter().collect();
        let scan_step = 10f64.to_radians();
        let mut lean = scan_step;
        while lean < s.max_lean {
            let mut prev: Option<(f64, Option<[f64; 2]>)> = None;
            for &v in &speeds {
                tr.last = tr.last.filter(|t| (t.lean - lean).abs() < 1e-12);
                let c = tr.criteria(v, lean).ok().map(|(c, _)| c);
                if let (Some((pv, Some(pc))), Some(c)) = (prev, c) {
                    for kind in [BoundaryKind::Weave, BoundaryKind::Capsize] {
                        let k = kind as usize;
                        if pc[k].signum() == c[k].signum() {
                            continue;
                        }
                        let Ok(Some(v0)) = tr.on_line(kind, pv, v, lean) else {
                            continue;
                        };
                        let q = [v0, lean];
                        let near = traced.iter().any(|(tk, p)| {
                            *tk == kind && (p[0] - q[0]).hypot(p[1] - q[1]) < 0.6 * s.max_step
                        });
                        if !near {
                            tr.last = None;
                            let curve = tr.full_curve(kind, q)?;
                            traced.extend(curve.0.iter().map(|p| (kind, [p.speed, p.lean])));
                            let parts = tr.bounding_parts(kind, curve, &mut tips)?;
                            boundaries.extend(parts);
                        }
                    }
                }
                prev = Some((v, c));
            }
            lean += scan_step;
        }
        // Over every part of the region, or (`upright_only`) over the part containing
        // upright running (the boundaries that leave the speed axis).
        let max_by = |f: &dyn Fn(&BoundaryPoint) -> f64, upright_only: bool| {
            boundaries
                .iter()
                .filter(|b| !upright_only || b.points[0].lean == 0.0)
                .flat_map(|b| b.points.iter())
                .copied()
                .fold(None, |m: Option<BoundaryPoint>, p| match m {
                    Some(q) if f(&q) >= f(&p) => Some(q),
                    _ => Some(p),
                })
        };
        // Each extreme is refined on its boundary: the lean on the curve as a function of
        // speed, φ(v) from G(v, φ) = 0, maximised by golden-section search between the
        // neighbours of the best point.
        let mut refine = |best: Option<BoundaryPoint>,
                          f: &dyn Fn(&BoundaryPoint) -> f64|
         -> Result<Option<BoundaryPoint>, TurnError> {
            let Some(best) = best else { return Ok(None) };
            let Some((b, i)) = boundaries
                .iter()
                .find_map(|b| b.points.iter().position(|p| p == &best).map(|i| (b, i)))
            else {
                return Ok(Some(best));
            };
            if i == 0 || i + 1 >= b.points.len() {
                return Ok(Some(best));
            }
            let (lo, hi) = (b.points[i - 1], b.points[i + 1]);
            let kind = b.kind;
            let mut at = |v: f64, guess: f64| -> Result<Option<BoundaryPoint>, TurnError> {
                let mut lean = guess;
                for _ in 0..20 {
                    let g = tr.g(kind, [v, lean])?;
                    let h = 1e-6;
                    let d = (tr.g(kind, [v, lean + h])? - tr.g(kind, [v, lean - h])?) / (2.0 * h);
                    if d == 0.0 || !d.is_finite() {
                        return Ok(None);
                    }
                    let step = g / d;
                    lean -= step;
                    if step.abs() <= 0.01 * s.tolerance {
                        let (_, turn) = tr.criteria(v, lean)?;
                        return Ok(Some(BoundaryPoint {
                            speed: v,
                            lean,
                            turn,
                        }));
                    }
                }
                Ok(None)
            };
            let r = 0.5 * (5f64.sqrt() - 1.0);
            let (mut a, mut z) = (lo.speed.min(hi.speed), lo.speed.max(hi.speed));
            let mut out = best;
            for _ in 0..80 {
                if z - a <= s.tolerance {
                    break;
                }
                let (m1, m2) = (z - r * (z - a), a + r * (z - a));
                let (Some(p1), Some(p2)) = (at(m1, out.lean)?, at(m2, out.lean)?) else {
                    return Ok(Some(best));
                };
                if f(&p1) >= f(&p2) {
                    z = m2;
                    if f(&p1) > f(&out) {
                        out = p1;
                    }
                } else {
                    a = m1;
                    if f(&p2) > f(&out) {
                        out = p2;
                    }
                }
            }
            Ok(Some(out))
        };
        let lean = |p: &BoundaryPoint| p.lean;
        let lateral = |p: &BoundaryPoint| p.turn.lateral_acceleration.abs();
        let max_lean = refine(max_by(&lean, false), &lean)?;
        let max_lateral_acceleration = refine(max_by(&lateral, false), &lateral)?;
        let upright_max_lean = refine(max_by(&lean, true), &lean)?;
        let upright_max_lateral_acceleration = refine(max_by(&lateral, true), &lateral)?;
        Ok(TurnRegion {
            settings: s,
            boundaries,
            tip,
            tips,
            max_lean,
            max_lateral_acceleration,
            upright_max_lean,
            upright_max_lateral_acceleration,
            evaluations: tr.evaluations,
        })
    }
}

// ---------------------------------------------------------------------------------------
// Hands-free turns.

/// A steady turn that needs no steer torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandsFreePoint {
    /// Speed (m/s).
    pub speed: f64,
    /// Lean (rad).
    pub lean: f64,
    /// Steer (rad); beyond ±90° the front wheel is turned back.
    pub steer: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate: f64,
    /// Radius of the rear contact's path (m).
    pub rear_radius: f64,
    /// Pitch (rad).
    pub pitch: f64,
}

/// Why a traced family ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FamilyEnd {
    /// It leaves the traced speed range.
    SpeedLimit,
    /// It leaves the traced lean range.
    LeanLimit,
    /// It returns to upright running (zero lean).
    Upright,
    /// The equations become singular (a wheel flat, the front wheel across the frame).
    Singular,
    /// The point bound was reached.
    PointLimit,
    /// It closes on itself.
    Closed,
}

/// One family of hands-free turns, a curve through (speed, lean, steer), right turns
/// (the left turns are its mirror image).
#[derive(Clone, Debug, PartialEq)]
pub struct HandsFreeFamily {
    /// Its points in order along the curve.
    pub points: Vec<HandsFreePoint>,
    /// Why each end of the trace ended (start side, end side).
    pub ends: (FamilyEnd, FamilyEnd),
    /// `true` for the family that branches from upright at the capsize speed.
    pub from_upright: bool,
}

/// What to search and trace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandsFreeSettings {
    /// Speeds (m/s).
    pub speeds: (f64, f64),
    /// Largest lean (rad).
    pub max_lean: f64,
    /// Speeds at which the (lean, steer) plane is scanned for families not connected to
    /// upright.
    pub scan_speeds: [f64; 4],
    /// Scan spacing (rad).
    pub scan_step: f64,
    /// Arclength step in (speed / (1 m/s), lean / rad, steer / rad).
    pub step: f64,
    /// Most points per family.
    pub max_points: usize,
}

impl Default for HandsFreeSettings {
    fn default() -> Self {
        HandsFreeSettings {
            speeds: (0.2, 20.0),
            max_lean: 85f64.to_radians(),
            scan_speeds: [1.0, 3.0, 6.0, 12.0],
            scan_step: 5f64.to_radians(),
            step: 0.05,
            max_points: 3000,
        }
    }
}

impl NonlinearWhipple {
    /// `(F_φ, F_δ) / scale` at (v, φ, δ) with no applied load.
    fn hands_free_residual(&self, x: [f64; 3]) -> Result<([f64; 2], Evaluation), NonlinearError> {
        let e = self.evaluate(
            &self.turn_state(x[0], [x[1], x[2]]),
            &Loads::default(),
            SpeedMode::FreeRolling,
        )?;
        let k = self.moment_scale();
        Ok((
            [e.generalized_forces[0] / k, e.generalized_forces[1] / k],
            e,
        ))
    }

    /// The 2 × 3 Jacobian by forward differences.
    fn hands_free_jacobian(
        &self,
        x: [f64; 3],
        r: [f64; 2],
    ) -> Result<[[f64; 3]; 2], NonlinearError> {
        let mut j = [[0.0; 3]; 2];
        for k in 0..3 {
            let h = 1e-7 * if k == 0 { x[0].abs().max(1.0) } else { 1.0 };
            let mut y = x;
            y[k] += h;
            let (ry, _) = self.hands_free_residual(y)?;
            j[0][k] = (ry[0] - r[0]) / h;
            j[1][k] = (ry[1] - r[1]) / h;
        }
        Ok(j)
    }

    /// Newton on the two equations with one linear side condition `c · (x − x0) = 0`.
    fn hands_free_correct(&self, x0: [f64; 3], c: [f64; 3]) -> Option<([f64; 3], [[f64; 3]; 2])> {
        let mut x = x0;
        for _ in 0..NEWTON_ITERATIONS {
            let (r, _) = self.hands_free_residual(x).ok()?;
            let j = self.hands_free_jacobian(x, r).ok()?;
            let side = c[0] * (x[0] - x0[0]) + c[1] * (x[1] - x0[1]) + c[2] * (x[2] - x0[2]);
            let a = [j[0], j[1], c];
            let dx = Lu3::new(a).map(|lu| lu.solve([-r[0], -r[1], -side]))?;
            if dx.iter().any(|d| d.abs() > 0.3) {
                return None;
            }
            x = [x[0] + dx[0], x[1] + dx[1], x[2] + dx[2]];
            if dx.iter().fold(0.0f64, |m, d| m.max(d.abs())) <= 1e-12 {
                return Some((x, j));
            }
        }
        None
    }

    fn hands_free_point(&self, x: [f64; 3]) -> Option<HandsFreePoint> {
        let (_, e) = self.hands_free_residual(x).ok()?;
        let kappa = e.yaw_rate / x[0];
        Some(HandsFreePoint {
            speed: x[0],
            lean: x[1],
            steer: x[2],
            yaw_rate: e.yaw_rate,
            rear_radius: if kappa != 0.0 {
                1.0 / kappa.abs()
            } else {
                f64::INFINITY
            },
            pitch: e.pitch,
        })
    }

    /// Traces one direction of a family from `x` along `t` (pseudo-arclength).
    fn hands_free_trace(
        &self,
        s: &HandsFreeSettings,
        start: [f64; 3],
        mut t: [f64; 3],
        points: &mut Vec<[f64; 3]>,
    ) -> FamilyEnd {
        let mut x = start;
        let mut h = s.step;
        loop {
            if points.len() >= s.max_points {
                return FamilyEnd::PointLimit;
            }
            let pred = [x[0] + h * t[0], x[1] + h * t[1], x[2] + h * t[2]];
            match self.hands_free_correct(pred, t) {
                Some((y, j)) if dist3(y, pred) <= 0.3 * h => {
                    let mut tn = null_vector(&j);
                    if dot3(tn, t) < 0.0 {
                        tn = [-tn[0], -tn[1], -tn[2]];
                    }
                    // Upright running (φ = 0, δ = 0 or ±180°) solves the equations at every
                    // speed: a family that reaches it ends there.
                    if y[1] <= 1e-6 {
                        return FamilyEnd::Upright;
                    }
                    if y[1] > s.max_lean {
                        return FamilyEnd::LeanLimit;
                    }
                    if y[0] < s.speeds.0 || y[0] > s.speeds.1 {
                        return FamilyEnd::SpeedLimit;
                    }
                    if points.len() > 10 && dist3(y, points[0]) < 0.5 * h {
                        return FamilyEnd::Closed;
                    }
                    points.push(y);
                    x = y;
                    t = tn;
                    h = (h * 1.3).min(s.step);
                }
                _ => {
                    h *= 0.5;
                    if h < 1e-6 {
                        return FamilyEnd::Singular;
                    }
                }
            }
        }
    }

    /// The families of hands-free steady turns (right turns; left ones mirror them): the
    /// one that branches from upright running at the capsize speed (where the static
    /// stiffness `g K0 + v² K2` is singular), and any others found by scanning the
    /// (lean, steer) plane at a few speeds for both equations changing sign (steer over
    /// ±180°, so reversed front wheels are included), each traced both ways by
    /// pseudo-arclength continuation.
    pub fn hands_free_turns(
        &self,
        s: &HandsFreeSettings,
    ) -> Result<Vec<HandsFreeFamily>, TurnError> {
        let mut families: Vec<HandsFreeFamily> = Vec::new();
        let mut seeds: Vec<([f64; 3], bool)> = Vec::new();
        // The branch from upright: near the capsize speed at a small lean.
        let mats = bikestab_model::whipple::BenchmarkMatrices::from_bicycle(self.bicycle());
        if let Some(vc) = mats.capsize_speed(self.bicycle().g) {
            let k = |i: usize, j: usize| self.bicycle().g * mats.k0[i][j] + vc * vc * mats.k2[i][j];
            let eps = 1e-3;
            let guess = [vc, eps, -k(0, 0) / k(0, 1) * eps];
            if let Some((x, _)) = self.hands_free_correct(guess, [0.0, 1.0, 0.0]) {
                seeds.push((x, true));
            }
        }
        // Scan for other families.
        let n_lean = (s.max_lean / s.scan_step).floor() as usize;
        let n_steer = (std::f64::consts::PI / s.scan_step).floor() as usize;
        for &v in &s.scan_speeds {
            if v < s.speeds.0 || v > s.speeds.1 {
                continue;
            }
            let grid: Vec<Vec<Option<[f64; 2]>>> = (1..=n_lean)
                .map(|i| {
                    (0..=2 * n_steer)
                        .map(|j| {
                            let x = [
                                v,
                                i as f64 * s.scan_step,
                                (j as f64 - n_steer as f64) * s.scan_step,
                            ];
                            self.hands_free_residual(x).ok().map(|(r, _)| r)
                        })
                        .collect()
                })
                .collect();
            for i in 0..grid.len().saturating_sub(1) {
                for j in 0..grid[i].len() - 1 {
                    let cell = [
                        grid[i][j],
                        grid[i + 1][j],
                        grid[i][j + 1],
                        grid[i + 1][j + 1],
                    ];
                    let Some(c) = cell.iter().copied().collect::<Option<Vec<_>>>() else {
                        continue;
                    };
                    let changes =
                        |k: usize| c.iter().any(|r| r[k] > 0.0) && c.iter().any(|r| r[k] < 0.0);
                    if changes(0) && changes(1) {
                        let x0 = [
                            v,
                            (i as f64 + 1.5) * s.scan_step,
                            (j as f64 + 0.5 - n_steer as f64) * s.scan_step,
                        ];
                        if let Some((x, _)) = self.hands_free_correct(x0, [1.0, 0.0, 0.0]) {
                            if x[1] > 1e-6 && x[1] < s.max_lean {
                                seeds.push((x, false));
                            }
                        }
                    }
                }
            }
        }
        for (seed, from_upright) in seeds {
            // A seed on a family already traced adds nothing.
            let known = families.iter().any(|f| {
                f.points.windows(2).any(|w| {
                    let a = [w[0].speed, w[0].lean, w[0].steer];
                    let b = [w[1].speed, w[1].lean, w[1].steer];
                    dist_to_segment(seed, a, b) < 0.5 * s.step
                })
            });
            if known {
                continue;
            }
            let Ok((r, _)) = self.hands_free_residual(seed) else {
                continue;
            };
            let Ok(j) = self.hands_free_jacobian(seed, r) else {
                continue;
            };
            let t = null_vector(&j);
            let mut back = Vec::new();
            let end0 = self.hands_free_trace(s, seed, [-t[0], -t[1], -t[2]], &mut back);
            let mut fwd = vec![seed];
            let end1 = self.hands_free_trace(s, seed, t, &mut fwd);
            back.reverse();
            back.extend(fwd);
            let points: Vec<HandsFreePoint> = back
                .iter()
                .filter_map(|&x| self.hands_free_point(x))
                .collect();
            families.push(HandsFreeFamily {
                points,
                ends: (end0, end1),
                from_upright,
            });
        }
        Ok(families)
    }
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn dist3(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn dist_to_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let l2 = dot3(ab, ab);
    let t = if l2 > 0.0 {
        (dot3(ap, ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist3(p, [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]])
}

/// The unit null vector of a 2 × 3 matrix (the cross product of its rows).
fn null_vector(j: &[[f64; 3]; 2]) -> [f64; 3] {
    let (a, b) = (j[0], j[1]);
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let n = dot3(c, c).sqrt();
    if n > 0.0 {
        [c[0] / n, c[1] / n, c[2] / n]
    } else {
        [1.0, 0.0, 0.0]
    }
}

// ---------------------------------------------------------------------------------------
// Mode names of a turn's eigenvalues.

/// An eigenvalue of a turn with the upright mode it continues.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurnMode {
    /// The eigenvalue (1/s).
    pub value: Complex64,
    /// The mode, named as upright (Whipple vocabulary: weave, capsize, castering), by
    /// continuity in lean from the upright turn at the same speed.
    pub mode: bikestab_model::modes::Mode,
}

/// Families of roots followed from upright.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Lineage {
    Weave,
    Capsize,
    Castor,
}

impl NonlinearWhipple {
    /// The eigenvalues of the turn at (v, φ) named by continuity from upright: the upright
    /// roots at v are named as the linear model names them (`bikestab_model::modes`), and followed
    /// through turns at leans 0, Δ, 2Δ, … φ (Δ ≤ 0.01 rad, at most 400 steps), each step's
    /// roots matched to the last step's by the assignment of least total distance.
    pub fn turn_modes(
        &self,
        v: f64,
        lean: f64,
        mode: SpeedMode,
    ) -> Result<(SteadyTurn, TurnStability, Vec<TurnMode>), TurnError> {
        use bikestab_model::modes::Mode;
        let model = bikestab_model::model::Model::whipple(*self.bicycle())
            .map_err(|_| TurnError::Nonlinear(NonlinearError::SingularMass))?;
        let upright = bikestab_model::modes::modal_roots(&model, v)
            .map_err(|_| TurnError::Nonlinear(NonlinearError::SingularMass))?;
        let steps = ((lean.abs() / 0.01).ceil() as usize).clamp(1, 400);
        let mut prev: Vec<(Complex64, Lineage)> = Vec::new();
        let mut last = None;
        for k in 0..=steps {
            let phi = lean * k as f64 / steps as f64;
            let t = self.steady_turn(v, TurnTarget::Lean(phi))?;
            let s = self.turn_stability(&t, mode)?;
            let zs = s.eigenvalues.clone();
            let reference: Vec<(Complex64, Lineage)> = if k == 0 {
                upright
                    .roots
                    .iter()
                    .map(|r| {
                        let l = match r.mode {
                            Mode::Oscillatory | Mode::OscillatoryReal => Lineage::Weave,
                            Mode::Capsize => Lineage::Capsize,
                            _ => Lineage::Castor,
                        };
                        (r.value, l)
                    })
                    .collect()
            } else {
                prev.clone()
            };
            prev = assign(&zs, &reference);
            last = Some((t, s));
        }
        let (t, s) = last.expect("at least one step");
        // A conjugate pair born of two real roots of different lineages (say capsize and
        // castering merging at an extreme turn) is one mode: both members take the lineage
        // first in weave, capsize, castering order.
        let rank = |l: Lineage| match l {
            Lineage::Weave => 0,
            Lineage::Capsize => 1,
            Lineage::Castor => 2,
        };
        let mut lineages: Vec<Lineage> = prev.iter().map(|&(_, l)| l).collect();
        for i in 0..prev.len() {
            let zi = prev[i].0;
            if zi.im == 0.0 {
                continue;
            }
            if let Some(j) = (0..prev.len()).find(|&j| j != i && prev[j].0 == zi.conj()) {
                let l = if rank(lineages[i]) <= rank(lineages[j]) {
                    lineages[i]
                } else {
                    lineages[j]
                };
                lineages[i] = l;
                lineages[j] = l;
            }
        }
        let named = prev
            .iter()
            .zip(&lineages)
            .map(|(&(z, _), &l)| TurnMode {
                value: z,
                mode: match (l, z.im != 0.0) {
                    (Lineage::Weave, true) => Mode::Oscillatory,
                    (Lineage::Weave, false) => Mode::OscillatoryReal,
                    (_, true) => Mode::SecondOscillatory,
                    (Lineage::Capsize, false) => Mode::Capsize,
                    (Lineage::Castor, false) => Mode::FastReal,
                },
            })
            .collect();
        Ok((t, s, named))
    }
}

/// Each of `zs` takes the lineage of a member of `reference`, one each, minimising the
/// total distance (all permutations: four roots at most).
fn assign(zs: &[Complex64], reference: &[(Complex64, Lineage)]) -> Vec<(Complex64, Lineage)> {
    let n = zs.len().min(reference.len());
    let mut best: Option<(f64, Vec<usize>)> = None;
    let mut perm: Vec<usize> = (0..reference.len()).collect();
    permute(&mut perm, 0, &mut |p| {
        let cost: f64 = (0..n).map(|i| (zs[i] - reference[p[i]].0).norm()).sum();
        if best.as_ref().is_none_or(|(c, _)| cost < *c) {
            best = Some((cost, p[..n].to_vec()));
        }
    });
    let p = best.map(|(_, p)| p).unwrap_or_default();
    (0..n).map(|i| (zs[i], reference[p[i]].1)).collect()
}

fn permute(a: &mut Vec<usize>, k: usize, f: &mut dyn FnMut(&[usize])) {
    if k == a.len() {
        f(a);
        return;
    }
    for i in k..a.len() {
        a.swap(k, i);
        permute(a, k + 1, f);
        a.swap(k, i);
    }
}

//! Steady turns of the nonlinear Whipple bicycle and their stability.
//!
//! # Equations
//!
//! A steady turn holds lean φ, steer δ and pitch θ constant (`φ̇ = δ̇ = 0`) while the bicycle
//! yaws at a constant rate and both wheels spin at constant rates. With `u̇ = 0`, Kane's
//! equations `M u̇ = F + Q` of [`super`] reduce to `F + Q = 0`:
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
//! position being cyclic. The Jacobian is taken by central differences extrapolated once
//! (Richardson, error O(h⁴)), its characteristic polynomial by the Faddeev–LeVerrier
//! recursion, and its roots by [`crate::roots::solve`]. Free rolling, the turns form a
//! one-parameter family at constant torque (the speed along it), and energy less `T_δ δ`
//! is conserved: one eigenvalue is structurally zero. It is divided out of the polynomial
//! and reported apart.

use super::{Evaluation, Loads, NonlinearError, NonlinearWhipple, SpeedMode, State};
use crate::poly::Poly;
use crate::roots;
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
    #[error("no steady turn with {what} = {value} at {speed} m/s on the branch from upright: it stops at {what} = {reached} ({why})")]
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
            let t_next = if (t_end - t_cur).abs() <= dt.abs() {
                t_end
            } else {
                t_cur + dt
            };
            // Tangent dx/dt from J dx/dt = (0, 1).
            let tangent = solve2(&cur.jac, [0.0, 1.0]).unwrap_or([0.0, 0.0]);
            let step = t_next - t_cur;
            let pred = [cur.x[0] + tangent[0] * step, cur.x[1] + tangent[1] * step];
            let moved = (tangent[0] * step).hypot(tangent[1] * step);
            let accepted = match self.turn_newton(v, goal, t_next, pred) {
                Ok(Some(p)) => {
                    let stray = (p.x[0] - pred[0]).hypot(p.x[1] - pred[1]);
                    (stray <= 0.25 * moved + 1e-9).then_some(p)
                }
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
        let mut jac = [[0.0; 5]; 5];
        for j in 0..n {
            let h = 1e-3 * if j == 4 { x0[4].abs().max(1.0) } else { 1.0 };
            let at = |d: f64| -> Result<[f64; 5], NonlinearError> {
                let mut x = x0;
                x[j] += d;
                f(&x)
            };
            let (p1, m1, p2, m2) = (at(h)?, at(-h)?, at(0.5 * h)?, at(-0.5 * h)?);
            for i in 0..n {
                let d1 = (p1[i] - m1[i]) / (2.0 * h);
                let d2 = (p2[i] - m2[i]) / h;
                jac[i][j] = (4.0 * d2 - d1) / 3.0;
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

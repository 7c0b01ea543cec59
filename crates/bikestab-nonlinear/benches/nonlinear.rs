//! `cargo bench -p bikestab-model --bench nonlinear`: the nonlinear Whipple bicycle.
//!
//! 1. The state derivative on 10⁶ random states (one core): the closed-form kinematics
//!    (`evaluate`, the path simulations use) beside the straightforward derivation that
//!    differentiates the positions with jets (`evaluate_reference`), in the same run.
//!    Target ≤ 1 µs per evaluation.
//! 2. Ten seconds of the benchmark bicycle at 5 m/s after a 20 N·s push at 1 m, relative
//!    tolerance 1e-10 (Dormand–Prince 8(5,3)): wall time (target ≤ 10 ms), steps and
//!    evaluations per simulated second, beside a fixed-step RK4 run with the fewest steps
//!    (doubling) that reaches the same accuracy against a 1e-13 reference run.
//!
//! Rounds are interleaved over both CPUs and the best of each is kept (this virtual machine
//! runs the same binary up to 1.5× slower on one CPU for seconds at a time; see
//! `benches/sweep.rs`).
use bikestab_model::whipple::WhippleBicycle;
use bikestab_nonlinear::simulate::{Push, Simulation, Trajectory};
use bikestab_nonlinear::{Loads, NonlinearWhipple, SpeedMode, State};
use std::time::Duration;

#[path = "../../bikestab-model/benches/common/cpus.rs"]
mod cpus;

const STATES: usize = 1_000_000;

/// Random states over the ranges a ride visits (lean ±45°, steer ±60°, rates a few rad/s,
/// 1–10 m/s), from a fixed seed.
fn states() -> Vec<State> {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut u = |lo: f64, hi: f64| {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        let r = (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * r
    };
    (0..STATES)
        .map(|_| State {
            yaw: u(-3.0, 3.0),
            lean: u(-0.78, 0.78),
            steer: u(-1.0, 1.0),
            lean_rate: u(-2.0, 2.0),
            steer_rate: u(-4.0, 4.0),
            rear_wheel_rate: u(-33.0, -3.0),
            ..State::default()
        })
        .collect()
}

/// Fixed-step classical Runge–Kutta on the same derivative, sampled where the adaptive run
/// is.
fn rk4(nl: &NonlinearWhipple, y0: [f64; 10], duration: f64, steps: usize) -> [f64; 10] {
    let h = duration / steps as f64;
    let f = |y: &[f64; 10]| {
        nl.derivative(y, &Loads::default(), SpeedMode::FreeRolling)
            .expect("the benchmark ride stays upright")
    };
    let mut y = y0;
    for _ in 0..steps {
        let k1 = f(&y);
        let a: [f64; 10] = std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]);
        let k2 = f(&a);
        let b: [f64; 10] = std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]);
        let k3 = f(&b);
        let c: [f64; 10] = std::array::from_fn(|i| y[i] + h * k3[i]);
        let k4 = f(&c);
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y
}

/// Largest difference in lean, steer and their rates (rad, rad/s) between two end states.
fn gap(a: &[f64; 10], b: &[f64; 10]) -> f64 {
    [3, 4, 7, 8]
        .iter()
        .fold(0.0f64, |m, &i| m.max((a[i] - b[i]).abs()))
}

fn main() {
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    let states = states();
    let arrays: Vec<[f64; 10]> = states.iter().map(State::to_array).collect();
    let loads = Loads::default();
    let mut fast = || {
        let mut acc = 0.0;
        for y in &arrays {
            if let Ok(d) = nl.derivative(y, &loads, SpeedMode::FreeRolling) {
                acc += d[7];
            }
        }
        acc
    };
    let mut reference = || {
        let mut acc = 0.0;
        for s in &states {
            if let Ok(e) = nl.evaluate_reference(s, &loads, SpeedMode::FreeRolling) {
                acc += e.accelerations.lean;
            }
        }
        acc
    };
    let solved = states
        .iter()
        .filter(|s| nl.evaluate(s, &loads, SpeedMode::FreeRolling).is_ok())
        .count();
    let t = cpus::best_of(4, Duration::from_secs(8), &mut [&mut fast, &mut reference]);
    let per = |s: f64| s * 1e9 / STATES as f64;
    println!(
        "nonlinear state derivative, 10^6 random states ({solved} with a solution), one core:"
    );
    println!(
        "  closed-form kinematics (evaluate)     {:8.0} ns per evaluation",
        per(t[0])
    );
    println!(
        "  jet derivation (evaluate_reference)   {:8.0} ns per evaluation   ({:.1}x)",
        per(t[1]),
        t[1] / t[0]
    );

    let ride = |rtol: f64| Simulation {
        duration: 10.0,
        samples: 1001,
        push: Some(Push {
            impulse: 20.0,
            height: 1.0,
            at: 0.0,
        }),
        rtol,
        atol: rtol,
        ..Simulation::new(State::upright(5.0, WhippleBicycle::BENCHMARK.r_r))
    };
    let sim = ride(1e-10);
    let run: Trajectory = nl.simulate(&sim).expect("the benchmark ride runs");
    let truth = nl.simulate(&ride(1e-13)).expect("the reference ride runs");
    let end = |r: &Trajectory| r.states.last().expect("samples").to_array();
    let err = gap(&end(&run), &end(&truth));
    // RK4 from the pushed state (the push is an instant change at t = 0).
    let y0 = {
        let du = nl
            .push(&sim.initial, 20.0, 1.0, SpeedMode::FreeRolling)
            .expect("the push applies");
        let mut y = sim.initial.to_array();
        for k in 0..3 {
            y[7 + k] += du[k];
        }
        y
    };
    let mut steps = 250;
    let rk_err = loop {
        let e = gap(&rk4(&nl, y0, 10.0, steps), &end(&truth));
        if e <= err || steps >= 1 << 22 {
            break e;
        }
        steps *= 2;
    };
    let mut adaptive = || {
        nl.simulate(&sim)
            .map(|r| r.states.len() as f64)
            .unwrap_or(0.0)
    };
    let mut fixed = || rk4(&nl, y0, 10.0, steps)[3];
    let t = cpus::best_of(10, Duration::from_secs(6), &mut [&mut adaptive, &mut fixed]);
    let s = &run.statistics;
    println!("10 s of the benchmark bicycle at 5 m/s after a 20 N*s push (end-state error against a 1e-13 run):");
    println!(
        "  Dormand-Prince 8(5,3), rtol 1e-10   {:7.2} ms   {:5.1} steps/s  {:6.1} evaluations/s   error {err:.1e}",
        t[0] * 1e3,
        (s.accepted_steps + s.rejected_steps) as f64 / 10.0,
        s.evaluations as f64 / 10.0
    );
    println!(
        "  fixed-step RK4, same accuracy       {:7.2} ms   {:5.1} steps/s  {:6.1} evaluations/s   error {rk_err:.1e}",
        t[1] * 1e3,
        steps as f64 / 10.0,
        4.0 * steps as f64 / 10.0
    );
}

//! The nonlinear equations against a published state and against invariants.

use super::*;
use bikestab_model::whipple::{BenchmarkMatrices, WhippleBicycle};

/// Basu-Mandal, Chatterjee & Papadopoulos (2007), Table 1, in Meijaard's axes (the mapping
/// from the paper's axes: lean = π/2 − ψ, steer = −ψ_f, pitch = π − φ; rates and
/// accelerations change sign except y's). Values as printed (13–14 significant figures).
fn table1_state() -> State {
    State {
        lean: 0.6206670416476966,
        steer: -0.2311385135743,
        lean_rate: -0.6068425835418,
        steer_rate: -0.4859824687093,
        rear_wheel_rate: -8.912989661489,
        ..State::default()
    }
}

#[test]
fn basu_mandal_table_1_to_1e_10() {
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    let e = nl
        .evaluate(&table1_state(), &Loads::default(), SpeedMode::FreeRolling)
        .unwrap();
    let a = &e.accelerations;
    // The paper prints 13 significant figures of quantities of order 1–10, so its rounding
    // is below 5e-13; 1e-10 is the agreement and leaves room for the paper's own
    // integration of its equations, not for any term of ours being wrong (a wrong term
    // moves these by 1e-3 or more).
    let cases = [
        ("pitch", e.pitch, 0.015885352100393213),
        ("yaw rate", e.yaw_rate, -0.7830033527065),
        ("pitch rate", e.pitch_rate, 0.0119185528069),
        ("front wheel rate", e.front_wheel_rate, -8.0133620584155),
        (
            "rear wheel centre height",
            -e.rear_wheel_centre[2],
            0.2440472102925,
        ),
        ("x''", a.rear_wheel_centre[0], 0.5041626315047),
        ("y''", a.rear_wheel_centre[1], -0.3449706619454),
        ("z''", a.rear_wheel_centre[2], 1.460452833298),
        ("yaw''", a.yaw, -0.8353281706379),
        ("lean''", a.lean, 7.8555281128244),
        ("pitch''", a.pitch, -0.1205543897884),
        ("steer''", a.steer, 4.6198904039403),
        ("rear wheel''", a.rear_wheel, -1.8472554144217),
        ("front wheel''", a.front_wheel, -2.454807290455),
    ];
    for (what, got, want) in cases {
        assert!(
            (got - want).abs() <= 1e-10,
            "{what}: {got:.15} vs published {want:.13} (diff {:.2e})",
            got - want
        );
    }
}

/// Three bicycles: the benchmark, BicycleParameters' Browser (rounded), and a benchmark
/// with every body moved and reshaped (negative trail, forward-leaning frame products), so
/// no term can hide behind a zero of the benchmark's own numbers.
fn bicycles() -> Vec<WhippleBicycle> {
    let b = WhippleBicycle::BENCHMARK;
    let browser = WhippleBicycle {
        w: 1.121,
        c: 0.0686,
        lambda: 0.3997,
        r_r: 0.3404,
        m_r: 3.121,
        i_rxx: 0.0884,
        i_ryy: 0.1581,
        x_b: 0.3353,
        z_b: -0.7533,
        m_b: 9.86 + 72.0,
        i_bxx: 7.2,
        i_byy: 8.5,
        i_bzz: 2.5,
        i_bxz: 1.9,
        x_h: 0.9,
        z_h: -0.73,
        m_h: 2.27,
        i_hxx: 0.25,
        i_hyy: 0.24,
        i_hzz: 0.06,
        i_hxz: -0.047,
        r_f: 0.3404,
        m_f: 2.02,
        i_fxx: 0.0904,
        i_fyy: 0.1528,
        ..b
    };
    let odd = WhippleBicycle {
        c: -0.03,
        lambda: 0.2,
        x_b: 0.45,
        z_b: -1.1,
        i_bxz: -1.3,
        x_h: 0.95,
        z_h: -0.55,
        i_hxz: 0.02,
        r_f: 0.28,
        ..b
    };
    vec![b, browser, odd]
}

/// `f'(0)` by central differences extrapolated once (Richardson): error O(h⁴) ≈ 1e-12 at
/// h = 1e-3 for these smooth functions, rounding ≈ 1e-16 / h = 1e-13.
fn richardson(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    let d1 = (f(h) - f(-h)) / (2.0 * h);
    let d2 = (f(h / 2.0) - f(-h / 2.0)) / h;
    (4.0 * d2 - d1) / 3.0
}

/// `f'(0)` extrapolated twice (central differences at h, h/2, h/4): error O(h⁶) ≈ 1e-12 at
/// h = 1e-2, rounding ≈ 1e-16 / h ≈ 1e-14 — what the 1e-10 agreement with Appendix A needs.
fn richardson2(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    let d = |h: f64| (f(h) - f(-h)) / (2.0 * h);
    let (a, b, c) = (d(h), d(h / 2.0), d(h / 4.0));
    let (r1, r2) = ((4.0 * b - a) / 3.0, (4.0 * c - b) / 3.0);
    (16.0 * r2 - r1) / 15.0
}

/// About upright straight running at speed v the nonlinear equations linearise to the
/// benchmark's `M q̈ + v C1 q̇ + (g K0 + v² K2) q = f` of Appendix A (an independent
/// derivation in closed form): M from the nonlinear mass matrix, `v C1` and
/// `g K0 + v² K2` from the Jacobian of the accelerations times M, K0 and K2 separated from
/// two speeds. Tolerance 1e-10 (the issue's) relative to each matrix's largest entry: the
/// twice-extrapolated derivatives are good to about 1e-12 relative, multiplied by M
/// (entries up to 30) and, for K2, divided by the difference of two squared speeds.
#[test]
fn jacobian_about_upright_is_the_benchmark_linear_model() {
    for bike in bicycles() {
        let nl = NonlinearWhipple::new(&bike);
        let lin = BenchmarkMatrices::from_bicycle(&bike);
        let close = |what: &str, got: [[f64; 2]; 2], want: [[f64; 2]; 2]| {
            let scale = want.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..2 {
                for j in 0..2 {
                    assert!(
                        (got[i][j] - want[i][j]).abs() <= 1e-10 * scale,
                        "{what}[{i}][{j}]: {} vs {} (bike {bike:?})",
                        got[i][j],
                        want[i][j]
                    );
                }
            }
        };
        let mut stiffness = Vec::new();
        for v in [2.0, 6.0] {
            let up = State::upright(v, bike.r_r);
            let e = nl
                .evaluate(&up, &Loads::default(), SpeedMode::FreeRolling)
                .unwrap();
            let m = [
                [e.mass_matrix[0][0], e.mass_matrix[0][1]],
                [e.mass_matrix[1][0], e.mass_matrix[1][1]],
            ];
            close("M", m, lin.m);
            // Upright symmetry: the rear wheel's speed decouples from lean and steer.
            assert!(e.mass_matrix[0][2].abs() < 1e-12 && e.mass_matrix[1][2].abs() < 1e-12);
            // ∂(φ̈, δ̈)/∂x for x = φ, δ, φ̇, δ̇ (state indices 3, 4, 7, 8).
            let jac = |index: usize| {
                let acc = |h: f64, which: usize| {
                    let mut y = up.to_array();
                    y[index] += h;
                    let d = nl
                        .derivative(&y, &Loads::default(), SpeedMode::FreeRolling)
                        .unwrap();
                    d[7 + which]
                };
                [
                    richardson2(|h| acc(h, 0), 1e-2),
                    richardson2(|h| acc(h, 1), 1e-2),
                ]
            };
            let (jl, js, jlr, jsr) = (jac(3), jac(4), jac(7), jac(8));
            // −M J gives the stiffness (columns φ, δ) and damping (φ̇, δ̇) matrices.
            let times_m = |a: [f64; 2], b: [f64; 2]| {
                let mut out = [[0.0; 2]; 2];
                for i in 0..2 {
                    for (j, col) in [a, b].iter().enumerate() {
                        out[i][j] = -(m[i][0] * col[0] + m[i][1] * col[1]);
                    }
                }
                out
            };
            let damping = times_m(jlr, jsr);
            let mut vc1 = lin.c1;
            for row in &mut vc1 {
                for x in row {
                    *x *= v;
                }
            }
            close("v C1", damping, vc1);
            stiffness.push((v, times_m(jl, js)));
        }
        let ((v1, s1), (v2, s2)) = (stiffness[0], stiffness[1]);
        let mut k0 = [[0.0; 2]; 2];
        let mut k2 = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                k2[i][j] = (s2[i][j] - s1[i][j]) / (v2 * v2 - v1 * v1);
                k0[i][j] = (s1[i][j] - v1 * v1 * k2[i][j]) / bike.g;
            }
        }
        close("K0", k0, lin.k0);
        close("K2", k2, lin.k2);
    }
}

/// A small deterministic generator (xorshift64*), so the random states are the same on
/// every run.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn random_state(rng: &mut Rng) -> State {
    State {
        x: rng.uniform(-5.0, 5.0),
        y: rng.uniform(-5.0, 5.0),
        yaw: rng.uniform(-3.0, 3.0),
        lean: rng.uniform(-0.9, 0.9),
        steer: rng.uniform(-1.2, 1.2),
        rear_wheel_angle: rng.uniform(-3.0, 3.0),
        front_wheel_angle: rng.uniform(-3.0, 3.0),
        lean_rate: rng.uniform(-2.0, 2.0),
        steer_rate: rng.uniform(-3.0, 3.0),
        rear_wheel_rate: rng.uniform(-30.0, 5.0),
    }
}

/// Power balance, an independent check of Kane's equations: the energy (computed from the
/// positions and velocities alone) changes along the motion at the rate the applied loads
/// do work, `dE/dt = T_δ δ̇ + T_R θ̇_R + F ŷ_ψ · v_p`. dE/dt is the Richardson derivative
/// of E along the state derivative. Tolerance 1e-10 relative to the largest power that
/// flows between the bodies (Σ |m v · a|, hundreds of watts), which the difference
/// derivative reaches to about 1e-12.
#[test]
fn power_balance_at_random_states() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for bike in bicycles() {
        let nl = NonlinearWhipple::new(&bike);
        for trial in 0..40 {
            let s = random_state(&mut rng);
            let loads = if trial % 2 == 0 {
                Loads::default()
            } else {
                Loads {
                    steer_torque: rng.uniform(-20.0, 20.0),
                    drive_torque: rng.uniform(-20.0, 20.0),
                    lateral_force: rng.uniform(-100.0, 100.0),
                    lateral_force_height: rng.uniform(0.2, 1.5),
                }
            };
            let Ok(e) = nl.evaluate(&s, &loads, SpeedMode::FreeRolling) else {
                continue; // a state whose front wheel cannot reach the ground
            };
            let y0 = s.to_array();
            let f = nl.derivative(&y0, &loads, SpeedMode::FreeRolling).unwrap();
            let energy = |h: f64| {
                let y: [f64; 10] = std::array::from_fn(|i| y0[i] + h * f[i]);
                nl.evaluate(&State::from_array(&y), &loads, SpeedMode::FreeRolling)
                    .unwrap()
                    .energy
            };
            let de_dt = richardson(energy, 1e-4);
            // The push point's velocity: the difference quotient of the work of a unit
            // force is not needed; its power is F ŷ_ψ · v_p, which the model gives as the
            // generalised force times u. Computed here from positions instead: the point
            // p = C_R + R_B p_B moves with the rear frame.
            let push_power = if loads.lateral_force != 0.0 {
                let p = |h: f64| {
                    let y: [f64; 10] = std::array::from_fn(|i| y0[i] + h * f[i]);
                    let st = State::from_array(&y);
                    let pitch = nl.pitch(st.lean, st.steer).unwrap();
                    let q = kinematics::Coords {
                        x: Jet::c(st.x),
                        y: Jet::c(st.y),
                        yaw: Jet::c(st.yaw),
                        lean: Jet::c(st.lean),
                        pitch: Jet::c(pitch),
                        steer: Jet::c(st.steer),
                    };
                    let k = kinematics::kinematics(&nl.geo, &q);
                    let arm = matvec(
                        &values(&k.rot_b),
                        [bike.x_b, 0.0, bike.r_r - loads.lateral_force_height],
                    );
                    add(val(&k.c_r), arm)
                };
                let dir = [-s.yaw.sin(), s.yaw.cos(), 0.0];
                let v: [f64; 3] = std::array::from_fn(|i| richardson(|h| p(h)[i], 1e-4));
                loads.lateral_force * dot(dir, v)
            } else {
                0.0
            };
            let power = loads.steer_torque * s.steer_rate
                + loads.drive_torque * s.rear_wheel_rate
                + push_power;
            let scale = e.energy.abs().max(100.0);
            assert!(
                (de_dt - power).abs() <= 1e-10 * scale,
                "trial {trial}: dE/dt = {de_dt} W, loads deliver {power} W (state {s:?})"
            );
        }
    }
}

/// Mirror symmetry: the bicycle is symmetric about its plane, so a state with lean, steer
/// and their rates (and y, yaw) negated has negated lean, steer and yaw accelerations and
/// the same pitch and wheel accelerations. Rounding only (1e-12).
#[test]
fn mirror_image_states_have_mirrored_accelerations() {
    let mut rng = Rng(7);
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    for _ in 0..100 {
        let s = random_state(&mut rng);
        let m = State {
            y: -s.y,
            yaw: -s.yaw,
            lean: -s.lean,
            steer: -s.steer,
            lean_rate: -s.lean_rate,
            steer_rate: -s.steer_rate,
            ..s
        };
        let (Ok(a), Ok(b)) = (
            nl.evaluate(&s, &Loads::default(), SpeedMode::FreeRolling),
            nl.evaluate(&m, &Loads::default(), SpeedMode::FreeRolling),
        ) else {
            continue;
        };
        let (p, q) = (a.accelerations, b.accelerations);
        for (what, x, y) in [
            ("lean", p.lean, -q.lean),
            ("steer", p.steer, -q.steer),
            ("yaw", p.yaw, -q.yaw),
            ("pitch", p.pitch, q.pitch),
            ("rear", p.rear_wheel, q.rear_wheel),
            ("front", p.front_wheel, q.front_wheel),
            ("pitch angle", a.pitch, b.pitch),
        ] {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                "{what}: {x} vs {y}"
            );
        }
    }
}

/// With the rear wheel's rate held, the lean and steer accelerations are those of the free
/// bicycle driven by the torque the held mode reports (the two modes are one set of
/// equations).
#[test]
fn held_rate_torque_reproduces_the_free_equations() {
    let mut rng = Rng(99);
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    for _ in 0..50 {
        let s = random_state(&mut rng);
        let Ok(held) = nl.evaluate(&s, &Loads::default(), SpeedMode::HeldRearWheelRate) else {
            continue;
        };
        let free = nl
            .evaluate(
                &s,
                &Loads {
                    drive_torque: held.drive_torque,
                    ..Loads::default()
                },
                SpeedMode::FreeRolling,
            )
            .unwrap();
        let (h, f) = (held.accelerations, free.accelerations);
        assert!(f.rear_wheel.abs() < 1e-9, "{}", f.rear_wheel);
        assert!((h.lean - f.lean).abs() < 1e-9 && (h.steer - f.steer).abs() < 1e-9);
    }
}

/// The two derivations agree: the closed-form kinematics (the fast path) against forward-mode
/// differentiation of the positions, at random states of three bicycles. They share only
/// the positions' formulas and Kane's sums, so a wrong axis, pivot or turning term in either
/// shows here. Tolerance: rounding of sums of terms up to ~10³ (1e-11 relative to the
/// largest acceleration).
#[test]
fn analytic_kinematics_equal_the_jet_derivation() {
    let mut rng = Rng(4242);
    for bike in bicycles() {
        let nl = NonlinearWhipple::new(&bike);
        let mut compared = 0;
        for _ in 0..200 {
            let s = random_state(&mut rng);
            let loads = Loads {
                steer_torque: 3.0,
                drive_torque: -2.0,
                lateral_force: 40.0,
                lateral_force_height: 1.1,
            };
            let (Ok(a), Ok(b)) = (
                nl.evaluate(&s, &loads, SpeedMode::FreeRolling),
                nl.evaluate_reference(&s, &loads, SpeedMode::FreeRolling),
            ) else {
                continue;
            };
            compared += 1;
            let (p, q) = (a.accelerations, b.accelerations);
            let scale = [p.lean, p.steer, p.yaw, p.pitch, p.rear_wheel, p.front_wheel]
                .iter()
                .fold(1.0f64, |m, x| m.max(x.abs()));
            let pairs = [
                (p.lean, q.lean),
                (p.steer, q.steer),
                (p.yaw, q.yaw),
                (p.pitch, q.pitch),
                (p.rear_wheel, q.rear_wheel),
                (p.front_wheel, q.front_wheel),
                (p.rear_wheel_centre[0], q.rear_wheel_centre[0]),
                (p.rear_wheel_centre[1], q.rear_wheel_centre[1]),
                (p.rear_wheel_centre[2], q.rear_wheel_centre[2]),
                (a.yaw_rate, b.yaw_rate),
                (a.pitch_rate, b.pitch_rate),
                (a.front_wheel_rate, b.front_wheel_rate),
            ];
            for (k, (x, y)) in pairs.iter().enumerate() {
                assert!(
                    (x - y).abs() <= 1e-11 * scale,
                    "quantity {k}: {x} vs {y} at {s:?}"
                );
            }
            assert!((a.energy - b.energy).abs() <= 1e-12 * a.energy.abs().max(1.0));
        }
        assert!(compared > 150, "only {compared} states had a solution");
    }
}

/// The closed-form contact height and its pitch derivative against the jet evaluation of
/// the full kinematics (rounding: 1e-14 m).
#[test]
fn closed_form_contact_height_equals_the_kinematics() {
    let mut rng = Rng(5);
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    for _ in 0..200 {
        let (l, p, d) = (
            rng.uniform(-1.0, 1.0),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-1.3, 1.3),
        );
        let (z, dz, _) = analytic::contact_z(&nl.geo, l, p, d);
        let (j, _) = kinematics::front_contact_z(&nl.geo, l, Jet::new(p, 1.0, 0.0), d);
        assert!(
            (z - j.v).abs() < 1e-14 && (dz - j.d).abs() < 1e-13,
            "{z} {} / {dz} {}",
            j.v,
            j.d
        );
    }
}

mod simulation {
    use super::super::simulate::*;
    use super::*;
    use bikestab_model::model::Model;
    use bikestab_model::response::{Excitation, ModalResponse};
    use bikestab_model::transfer::{transfer_function, Input, Output};

    fn benchmark() -> NonlinearWhipple {
        NonlinearWhipple::new(&WhippleBicycle::BENCHMARK)
    }

    fn pushed(speed: f64, impulse: f64, duration: f64) -> Simulation {
        Simulation {
            duration,
            samples: 501,
            push: Some(Push {
                impulse,
                height: 1.0,
                at: 0.0,
            }),
            ..Simulation::new(State::upright(speed, WhippleBicycle::BENCHMARK.r_r))
        }
    }

    /// The samples are the requested grid, the front wheel is on the ground at every one
    /// (the pitch is solved, not integrated: 1e-12 m is the constraint's own tolerance),
    /// and with no torque the energy stays constant to the integrator's tolerance
    /// (rtol 1e-10 per step over ~10³ steps: 1e-8 relative is its bound).
    #[test]
    fn free_run_keeps_the_grid_the_contact_and_the_energy() {
        let nl = benchmark();
        let sim = pushed(5.0, 20.0, 10.0);
        let run = nl.simulate(&sim).unwrap();
        assert!(run.event.is_none());
        assert_eq!(run.time.len(), sim.samples);
        for (k, t) in run.time.iter().enumerate() {
            assert!((t - k as f64 * 0.02).abs() < 1e-12, "sample {k} at {t}");
        }
        let energy = |s: &State| {
            nl.evaluate(s, &Loads::default(), SpeedMode::FreeRolling)
                .unwrap()
                .energy
        };
        let e0 = energy(&run.states[0]);
        for s in &run.states {
            let e = nl
                .evaluate(s, &Loads::default(), SpeedMode::FreeRolling)
                .unwrap();
            assert!(e.front_contact[2].abs() < 1e-12, "{}", e.front_contact[2]);
            assert!(
                (e.energy - e0).abs() <= 1e-8 * e0.abs(),
                "{} vs {e0}",
                e.energy
            );
        }
    }

    /// Above the weave speed (benchmark: stable from 4.29 to 6.02 m/s) a push dies out;
    /// below it the weave grows into a fall, which is reported with its time and a lean of
    /// exactly the fall angle (the event is located to 1e-10 s, so to ~1e-10 rad).
    #[test]
    fn push_dies_out_above_the_weave_speed_and_falls_below_it() {
        let nl = benchmark();
        let stable = nl.simulate(&pushed(5.0, 20.0, 10.0)).unwrap();
        assert!(stable.event.is_none());
        let peak = stable
            .states
            .iter()
            .map(|s| s.lean.abs())
            .fold(0.0, f64::max);
        let end = stable.states.last().unwrap().lean.abs();
        assert!(peak > 0.01 && end < peak / 20.0, "peak {peak}, end {end}");

        let falling = nl.simulate(&pushed(3.0, 20.0, 30.0)).unwrap();
        let ev = falling.event.expect("the bicycle falls at 3 m/s");
        assert!(ev.time > 1.0 && ev.time < 30.0, "fell at {}", ev.time);
        // It falls steering into the fall: the steer reaches its limit (80°) as the lean
        // nears 45°; whichever comes first is exactly at its limit.
        let (l, d) = (ev.state.lean.abs(), ev.state.steer.abs());
        match ev.kind {
            EventKind::Fell => assert!((l - std::f64::consts::FRAC_PI_4).abs() < 1e-8, "{ev:?}"),
            EventKind::SteerLimit => assert!((d - 80f64.to_radians()).abs() < 1e-8, "{ev:?}"),
            _ => panic!("{ev:?}"),
        }
        assert!(l > 0.5, "{ev:?}");
        assert!(*falling.time.last().unwrap() <= ev.time);
    }

    /// Small motions: a steer-torque pulse of amplitude a gives the linear model's exact
    /// response (partial fractions of the benchmark transfer functions) plus terms of
    /// order a³ (the motion is odd in a by mirror symmetry), so the relative difference
    /// shrinks with a²: halving a divides it by 4 (3.5–4.5 allows the a⁵ terms; the
    /// integrator's 1e-12 tolerance is far below the differences, ~1e-6 relative).
    #[test]
    fn small_motions_approach_the_linear_response_with_the_square_of_the_amplitude() {
        let nl = benchmark();
        let model = Model::whipple(WhippleBicycle::BENCHMARK).unwrap();
        let v = 5.0;
        let rel_diff = |a: f64| {
            let sim = Simulation {
                duration: 4.0,
                samples: 201,
                steer_torque: TorqueHistory::Pulse {
                    amplitude: a,
                    start: 0.0,
                    length: 0.5,
                },
                mode: SpeedMode::HeldRearWheelRate,
                rtol: 1e-12,
                atol: 1e-14,
                ..Simulation::new(State::upright(v, WhippleBicycle::BENCHMARK.r_r))
            };
            let run = nl.simulate(&sim).unwrap();
            let mut worst = 0.0f64;
            for (output, get) in [
                (Output::Roll, (|s: &State| s.lean) as fn(&State) -> f64),
                (Output::Steer, |s: &State| s.steer),
            ] {
                let h = transfer_function(&model, v, Input::SteerTorque, output).unwrap();
                let lin = ModalResponse::new(&h)
                    .unwrap()
                    .evaluate(Excitation::Pulse(0.5), &run.time)
                    .unwrap();
                let scale = lin.iter().fold(0.0f64, |m, x| m.max(x.abs())) * a;
                for (s, l) in run.states.iter().zip(&lin) {
                    worst = worst.max((get(s) - a * l).abs() / scale);
                }
            }
            worst
        };
        let (d1, d2) = (rel_diff(0.1), rel_diff(0.05));
        assert!(d1 < 1e-2, "the linear response is not approached: {d1}");
        let ratio = d1 / d2;
        assert!((3.5..4.5).contains(&ratio), "ratio {ratio} ({d1} / {d2})");
    }

    /// The linear ride is the benchmark's linear model: its lean after a small steer-torque
    /// pulse equals the exact (partial-fraction) linear response to the integrator's
    /// tolerance (1e-12 relative per step: 1e-9 of the peak over the run), and it keeps
    /// close to the nonlinear ride for a small push (relative difference below 1 %).
    #[test]
    fn the_linear_ride_is_the_linear_model() {
        let nl = benchmark();
        let model = Model::whipple(WhippleBicycle::BENCHMARK).unwrap();
        let v = 5.0;
        let sim = Simulation {
            duration: 4.0,
            samples: 201,
            steer_torque: TorqueHistory::Pulse {
                amplitude: 1.0,
                start: 0.0,
                length: 0.5,
            },
            dynamics: Dynamics::Linear,
            rtol: 1e-12,
            atol: 1e-14,
            ..Simulation::new(State::upright(v, WhippleBicycle::BENCHMARK.r_r))
        };
        let run = nl.simulate(&sim).unwrap();
        let h = transfer_function(&model, v, Input::SteerTorque, Output::Roll).unwrap();
        let lin = ModalResponse::new(&h)
            .unwrap()
            .evaluate(Excitation::Pulse(0.5), &run.time)
            .unwrap();
        let peak = lin.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (s, l) in run.states.iter().zip(&lin) {
            assert!((s.lean - l).abs() <= 1e-9 * peak, "{} vs {l}", s.lean);
        }
        let small = |dynamics| Simulation {
            dynamics,
            ..pushed(v, 2.0, 5.0)
        };
        let a = nl.simulate(&small(Dynamics::Nonlinear)).unwrap();
        let b = nl.simulate(&small(Dynamics::Linear)).unwrap();
        let peak = a.states.iter().fold(0.0f64, |m, s| m.max(s.lean.abs()));
        for (x, y) in a.states.iter().zip(&b.states) {
            assert!(
                (x.lean - y.lean).abs() < 0.01 * peak,
                "{} vs {}",
                x.lean,
                y.lean
            );
        }
    }

    /// A trial state of a rejected step without a solution is not the trajectory's: at
    /// 3 m/s after a 20 N·s push, sampled every 0.1 s, a long trial step once reached a
    /// state with no positive-definite mass matrix and the run ended there ("no solution
    /// at 1.9 s", lean −37°) — the integrator now retries the step shorter and the run
    /// ends where the bicycle falls or steers across.
    #[test]
    fn a_failed_trial_step_does_not_end_the_run() {
        let nl = benchmark();
        let sim = Simulation {
            samples: 101,
            ..pushed(3.0, 20.0, 10.0)
        };
        let run = nl.simulate(&sim).unwrap();
        let ev = run.event.expect("the bicycle falls at 3 m/s");
        assert!(
            matches!(ev.kind, EventKind::Fell | EventKind::SteerLimit),
            "{ev:?}"
        );
    }

    #[test]
    fn bad_settings_are_refused_by_name() {
        let nl = benchmark();
        let base = pushed(5.0, 1.0, 1.0);
        for (sim, field) in [
            (
                Simulation {
                    duration: 0.0,
                    ..base.clone()
                },
                "duration",
            ),
            (
                Simulation {
                    samples: 1,
                    ..base.clone()
                },
                "samples",
            ),
            (
                Simulation {
                    rtol: 0.5,
                    ..base.clone()
                },
                "rtol",
            ),
            (
                Simulation {
                    fall_lean: 2.0,
                    ..base.clone()
                },
                "fall_lean",
            ),
        ] {
            match nl.simulate(&sim) {
                Err(SimulationError::Setting { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
    }
}

mod turns {
    use super::super::simulate::{Simulation, TorqueHistory};
    use super::super::turns::*;
    use super::*;

    fn benchmark() -> NonlinearWhipple {
        NonlinearWhipple::new(&WhippleBicycle::BENCHMARK)
    }

    /// Every way of asking for a turn gives the same turn, each converged to the issue's
    /// residual (1e-10 rad/s²), and the rear wheel needs no drive torque (its equation holds
    /// identically at a steady turn: the residual includes θ̈_R).
    #[test]
    fn one_turn_four_ways_each_converged() {
        let nl = benchmark();
        let v = 5.0;
        let t = nl
            .steady_turn(v, TurnTarget::Lean(15f64.to_radians()))
            .unwrap();
        assert!(t.residual <= 1e-10, "{t:?}");
        for target in [
            TurnTarget::Steer(t.steer),
            TurnTarget::Radius(t.rear_radius),
            TurnTarget::LateralAcceleration(t.lateral_acceleration),
        ] {
            let u = nl.steady_turn(v, target).unwrap();
            assert!(u.residual <= 1e-10, "{target:?}: {u:?}");
            // The same point of one smooth family: the targets fix it to ~1e-12.
            assert!(
                (u.lean - t.lean).abs() < 1e-9 && (u.steer - t.steer).abs() < 1e-9,
                "{target:?}: {u:?} vs {t:?}"
            );
            assert!((u.steer_torque - t.steer_torque).abs() < 1e-8);
        }
        // Right lean turns right.
        assert!(t.yaw_rate > 0.0 && t.lateral_acceleration > 0.0 && t.steer > 0.0);
        assert!((t.lateral_acceleration - v * v / t.rear_radius).abs() < 1e-9);
    }

    /// At vanishing lean a turn is the linear model's steady state: from the lean row of
    /// `(g K0 + v² K2) (φ, δ) = (0, T)`, δ/φ = −K₀₀/K₀₁ and T/φ = K₁₀ + K₁₁ δ/φ. The turn is
    /// odd in φ, so the ratios differ from the linear ones by O(φ²): halving φ divides the
    /// difference by 4 (3.5–4.5 leaves room for rounding, ~1e-12 here).
    #[test]
    fn small_lean_turns_are_the_linear_steady_state() {
        let nl = benchmark();
        let b = WhippleBicycle::BENCHMARK;
        let lin = BenchmarkMatrices::from_bicycle(&b);
        for v in [2.0, 5.0, 8.0] {
            let k = |i: usize, j: usize| b.g * lin.k0[i][j] + v * v * lin.k2[i][j];
            let steer_per_lean = -k(0, 0) / k(0, 1);
            let torque_per_lean = k(1, 0) + k(1, 1) * steer_per_lean;
            let gap = |phi: f64| {
                let t = nl.steady_turn(v, TurnTarget::Lean(phi)).unwrap();
                (
                    (t.steer / phi - steer_per_lean) / steer_per_lean,
                    (t.steer_torque / phi - torque_per_lean) / torque_per_lean,
                )
            };
            let (a, b2) = (gap(0.004), gap(0.002));
            for (x, y) in [(a.0, b2.0), (a.1, b2.1)] {
                assert!(x.abs() < 1e-3, "v {v}: {x}");
                let r = x / y;
                assert!((3.5..4.5).contains(&r), "v {v}: ratio {r} ({x} / {y})");
            }
        }
    }

    /// Turns to the left are the mirror image of turns to the right (rounding only).
    #[test]
    fn left_turns_mirror_right_turns() {
        let nl = benchmark();
        for (v, phi) in [(3.0, 0.3), (5.0, 0.2), (7.0, 0.5)] {
            let r = nl.steady_turn(v, TurnTarget::Lean(phi)).unwrap();
            let l = nl.steady_turn(v, TurnTarget::Lean(-phi)).unwrap();
            for (x, y) in [
                (r.steer, -l.steer),
                (r.steer_torque, -l.steer_torque),
                (r.yaw_rate, -l.yaw_rate),
                (r.pitch, l.pitch),
                (r.rear_radius, l.rear_radius),
            ] {
                assert!((x - y).abs() <= 1e-10 * x.abs().max(1.0), "{x} vs {y}");
            }
        }
    }

    /// At zero lean the turn's eigenvalues are the upright linear model's (the roots of
    /// the benchmark's quartic), and free rolling adds only the neutral zero. Tolerance
    /// 1e-7: the Jacobian is a Richardson difference (~1e-10) whose error the roots
    /// amplify by their conditioning.
    #[test]
    fn the_upright_turn_has_the_linear_eigenvalues() {
        let nl = benchmark();
        let lin = BenchmarkMatrices::from_bicycle(&WhippleBicycle::BENCHMARK);
        for v in [1.0, 3.0, 5.0, 8.0] {
            let t = nl.steady_turn(v, TurnTarget::Lean(0.0)).unwrap();
            let want = bikestab_model::roots::solve(&lin.characteristic(9.81, v)).unwrap();
            for mode in [SpeedMode::FreeRolling, SpeedMode::HeldRearWheelRate] {
                let s = nl.turn_stability(&t, mode).unwrap();
                assert_eq!(s.eigenvalues.len(), 4);
                for z in &s.eigenvalues {
                    let d = distance_to_nearest(want.as_slice(), *z);
                    assert!(d < 1e-7 * z.norm().max(1.0), "v {v} {mode:?}: {z} ({d})");
                }
                if let Some(n) = s.neutral {
                    assert!(n.abs() < 1e-7, "neutral {n}");
                }
            }
        }
    }

    /// A simulation started on a stable turn (5 m/s, 10° of lean, inside the upright
    /// stable window 4.3–6.0 m/s) stays on it; one started on an unstable turn (3 m/s,
    /// weave unstable) leaves it. Both start 1e-6 rad/s off the turn; the stable one ends
    /// closer, the unstable one 100 times farther.
    #[test]
    fn simulations_stay_on_stable_turns_and_leave_unstable_ones() {
        let nl = benchmark();
        for (v, stable) in [(5.0, true), (3.0, false)] {
            let t = nl
                .steady_turn(v, TurnTarget::Lean(10f64.to_radians()))
                .unwrap();
            let s = nl.turn_stability(&t, SpeedMode::FreeRolling).unwrap();
            assert_eq!(s.is_stable(), stable, "v {v}: {:?}", s.eigenvalues);
            let sim = Simulation {
                duration: 20.0,
                samples: 201,
                steer_torque: TorqueHistory::Step {
                    amplitude: t.steer_torque,
                    start: 0.0,
                },
                rtol: 1e-12,
                atol: 1e-14,
                ..Simulation::new(State {
                    lean: t.lean,
                    steer: t.steer,
                    lean_rate: 1e-6,
                    rear_wheel_rate: t.rear_wheel_rate,
                    ..State::default()
                })
            };
            let run = nl.simulate(&sim).unwrap();
            let end = run.states.last().unwrap();
            let off = (end.lean - t.lean).abs()
                + (end.steer - t.steer).abs()
                + end.lean_rate.abs()
                + end.steer_rate.abs();
            if stable {
                assert!(off < 1e-6, "v {v}: {off}");
            } else {
                assert!(run.event.is_some() || off > 1e-4, "v {v}: {off}");
            }
        }
    }
}

mod region {
    use super::super::turns::*;
    use super::*;
    use bikestab_model::indices::{stability_indices, IndexSettings};
    use bikestab_model::model::Model;

    fn region() -> TurnRegion {
        NonlinearWhipple::new(&WhippleBicycle::BENCHMARK)
            .turn_region(&RegionSettings::default())
            .unwrap()
    }

    /// The boundaries meet the speed axis where the linear model's are (the exact weave
    /// and capsize speeds of the upright bicycle, 4.2924 and 6.0243 m/s): the turn at zero
    /// lean is upright running, and its criteria are the linear quartic's up to the
    /// Richardson Jacobian's error (~1e-10), which moves a simple root by ~1e-9.
    #[test]
    fn boundaries_leave_the_axis_at_the_linear_speeds() {
        let r = region();
        let model = Model::whipple(WhippleBicycle::BENCHMARK).unwrap();
        let ix = stability_indices(&model, &IndexSettings::default()).unwrap();
        let range = ix.stable_range.unwrap();
        let start = |k: BoundaryKind| {
            r.boundaries
                .iter()
                .find(|b| b.kind == k)
                .map(|b| b.points[0])
                .unwrap()
        };
        let (w, c) = (start(BoundaryKind::Weave), start(BoundaryKind::Capsize));
        assert!(
            (w.speed - range.lo.speed()).abs() < 1e-7,
            "{} vs {}",
            w.speed,
            range.lo.speed()
        );
        assert!(
            (c.speed - range.hi.speed()).abs() < 1e-7,
            "{} vs {}",
            c.speed,
            range.hi.speed()
        );
        assert_eq!((w.lean, c.lean), (0.0, 0.0));
    }

    /// Across each traced boundary its criterion changes sign (a₀ for capsize, the Hurwitz
    /// Δ₃ for weave, recomputed here from the turn's quartic): two turns 0.002 (m/s, rad)
    /// to either side of a point along the curve's normal have opposite signs. Away from
    /// the tip (farther than 0.3) the turns' stability changes there too; nearer, the
    /// region narrows to a sliver whose width the offset exceeds. Near the axis the stable
    /// side is the upright stable window's (weave: faster; capsize: slower). Both
    /// boundaries end at the tip.
    #[test]
    fn stability_changes_across_the_boundaries_and_they_meet_at_the_tip() {
        let r = region();
        let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
        let of = |v: f64, lean: f64| {
            let t = nl.steady_turn(v, TurnTarget::Lean(lean)).unwrap();
            nl.turn_stability(&t, SpeedMode::FreeRolling).unwrap()
        };
        let stable = |v: f64, lean: f64| of(v, lean).is_stable();
        let criterion = |k: BoundaryKind, v: f64, lean: f64| {
            let a = of(v, lean).characteristic;
            match k {
                BoundaryKind::Capsize => a[0],
                BoundaryKind::Weave => a[1] * a[2] * a[3] - a[1] * a[1] - a[0] * a[3] * a[3],
            }
        };
        let tip = r.tip.expect("the benchmark's region has a tip");
        // The boundaries from the axis meet at the tip; the island's (stable turns at large
        // lean and speed, not connected to upright) end where they leave the traced range.
        let from_axis = r
            .boundaries
            .iter()
            .filter(|b| b.points[0].lean == 0.0)
            .count();
        assert_eq!(from_axis, 2);
        assert!(r.boundaries.len() > 2, "the island at large lean is found");
        for b in &r.boundaries {
            if b.points[0].lean == 0.0 {
                assert_eq!(b.end, BoundaryEnd::MeetsOther, "{:?}", b.kind);
            }
            let n = b.points.len();
            for i in (2..n - 1).step_by(4) {
                let (a, p, z) = (b.points[i - 1], b.points[i], b.points[i + 1]);
                let t = [z.speed - a.speed, z.lean - a.lean];
                let len = t[0].hypot(t[1]);
                let nrm = [-t[1] / len * 0.002, t[0] / len * 0.002];
                let (p1, p2) = (
                    (p.speed + nrm[0], p.lean + nrm[1]),
                    (p.speed - nrm[0], p.lean - nrm[1]),
                );
                let (c1, c2) = (criterion(b.kind, p1.0, p1.1), criterion(b.kind, p2.0, p2.1));
                assert!(c1 * c2 < 0.0, "{:?} at {p:?}: {c1} {c2}", b.kind);
                // (The island's band of stable turns is a sliver narrower than the offset
                // over much of its length: its criteria are checked, not its sides.)
                if b.points[0].lean == 0.0 && (p.speed - tip.speed).hypot(p.lean - tip.lean) > 0.3 {
                    assert_ne!(
                        stable(p1.0, p1.1),
                        stable(p2.0, p2.1),
                        "{:?} at {p:?}",
                        b.kind
                    );
                }
            }
            if b.points[0].lean != 0.0 {
                continue;
            }
            let p = b.points[1];
            let (slow, fast) = (
                stable(p.speed - 0.002, p.lean),
                stable(p.speed + 0.002, p.lean),
            );
            match b.kind {
                BoundaryKind::Weave => assert!(!slow && fast, "weave at {p:?}"),
                BoundaryKind::Capsize => assert!(slow && !fast, "capsize at {p:?}"),
            }
        }
        assert!(
            tip.lean > 0.1 && tip.speed > 1.0 && tip.speed < 4.3,
            "{tip:?}"
        );
        for b in r.boundaries.iter().filter(|b| b.points[0].lean == 0.0) {
            let last = b.points.last().unwrap();
            assert!((last.speed - tip.speed).abs() < 1e-8 && (last.lean - tip.lean).abs() < 1e-8);
        }
        // The part containing upright tops out at 12.47° near 4.5 m/s (found on the capsize
        // boundary, refined by golden section); the island reaches the traced limit.
        let u = r.upright_max_lean.unwrap();
        assert!(
            (u.lean.to_degrees() - 12.47).abs() < 0.01 && (u.speed - 4.54).abs() < 0.05,
            "{u:?}"
        );
        let m = r.max_lean.unwrap();
        assert!(
            m.lean >= tip.lean
                && r.boundaries
                    .iter()
                    .flat_map(|b| &b.points)
                    .all(|p| p.lean <= m.lean + 1e-12)
        );
    }
}

mod hands_free {
    use super::super::turns::*;
    use super::*;

    /// The hands-free families of the benchmark bicycle: every point needs no steer torque
    /// (residual accelerations below 1e-10 rad/s² with no load, relative to max(1, ψ̇²),
    /// the scale of the accelerations the turn holds — a family with the wheel reversed
    /// spins at 200 rad/s at 20 m/s; the corrector stops at steps of 1e-12), one family branches from upright at the capsize speed (6.0243 m/s,
    /// where g K0 + v² K2 is singular; it starts at 1e-3 rad of lean, so within 1e-3 m/s),
    /// and one has the front wheel turned beyond 90°. Along the upright family near its
    /// start (above 4 m/s, below 0.3 rad), the steady turn asked by lean at the same speed
    /// is the same turn with zero torque (at lower speeds the family is no longer the
    /// branch that a turn at fixed speed reaches from upright).
    #[test]
    fn hands_free_families_need_no_torque() {
        let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
        let fams = nl.hands_free_turns(&HandsFreeSettings::default()).unwrap();
        let up = fams
            .iter()
            .find(|f| f.from_upright)
            .expect("the branch from upright");
        let first = up
            .points
            .iter()
            .min_by(|a, b| a.lean.total_cmp(&b.lean))
            .unwrap();
        assert!((first.speed - 6.0243).abs() < 1e-3, "{first:?}");
        assert!(fams.iter().any(|f| f
            .points
            .iter()
            .any(|p| p.steer.abs() > std::f64::consts::FRAC_PI_2)));
        for f in &fams {
            assert!(f.points.iter().all(|p| p.lean > 0.0), "{:?}", f.ends);
            for p in f.points.iter().step_by(7) {
                let s = State {
                    lean: p.lean,
                    steer: p.steer,
                    rear_wheel_rate: -p.speed / WhippleBicycle::BENCHMARK.r_r,
                    ..State::default()
                };
                let a = nl
                    .evaluate(&s, &Loads::default(), SpeedMode::FreeRolling)
                    .unwrap()
                    .accelerations;
                let scale = (p.yaw_rate * p.yaw_rate).max(1.0);
                assert!(
                    a.lean.abs().max(a.steer.abs()) < 1e-10 * scale,
                    "{p:?}: {a:?}"
                );
            }
        }
        for p in up
            .points
            .iter()
            .filter(|p| p.lean < 0.3 && p.speed > 4.0)
            .step_by(3)
        {
            let t = nl.steady_turn(p.speed, TurnTarget::Lean(p.lean)).unwrap();
            assert!(t.steer_torque.abs() < 1e-8, "{p:?}: {}", t.steer_torque);
            assert!((t.steer - p.steer).abs() < 1e-8);
        }
    }
}

mod turn_modes {
    use super::*;
    use bikestab_model::modes::Mode;

    /// Names follow continuity from upright: at 5 m/s (upright: a stable weave pair, a
    /// capsize root just below zero, a fast castering root) a 10° turn keeps one weave
    /// pair, one capsize and one castering root, and the named roots are the turn's own.
    #[test]
    fn turn_roots_keep_their_upright_names() {
        let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
        let (_, s, named) = nl
            .turn_modes(5.0, 10f64.to_radians(), SpeedMode::FreeRolling)
            .unwrap();
        let count = |m: Mode| named.iter().filter(|r| r.mode == m).count();
        assert_eq!(
            (
                count(Mode::Oscillatory),
                count(Mode::Capsize),
                count(Mode::FastReal)
            ),
            (2, 1, 1),
            "{named:?}"
        );
        for r in &named {
            assert!(s.eigenvalues.contains(&r.value));
        }
        let cast = named.iter().find(|r| r.mode == Mode::FastReal).unwrap();
        assert!(
            named.iter().all(|r| r.value.re >= cast.value.re),
            "castering is the fastest"
        );
    }

    /// Both members of a conjugate pair carry one name, also where the pair is born of two
    /// real roots of different lineages: at 1 m/s and 30 m/s² (steer 90°, radius 3 cm)
    /// capsize and castering have merged into a pair, once named "capsize" for one member
    /// and "castering" for the other.
    #[test]
    fn a_conjugate_pair_has_one_name() {
        let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
        for (v, a) in [(1.0, 30.0), (5.0, 2.0), (3.0, 5.0)] {
            let t = nl
                .steady_turn(v, super::super::turns::TurnTarget::LateralAcceleration(a))
                .unwrap();
            let (_, _, named) = nl.turn_modes(v, t.lean, SpeedMode::FreeRolling).unwrap();
            for r in named.iter().filter(|r| r.value.im != 0.0) {
                let mate = named.iter().find(|m| m.value == r.value.conj()).unwrap();
                assert_eq!(r.mode, mate.mode, "{v} m/s {a} m/s^2: {named:?}");
            }
        }
    }
}

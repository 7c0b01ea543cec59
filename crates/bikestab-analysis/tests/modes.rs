//! Mode shapes: each shape, rebuilt from its printed amplitude and phase, is a null vector of
//! the equations of motion at its root — checked here with the model's own matrices,
//! multiplied out in this test (not through the code under test).

use bikestab_analysis::modes::{modes, ModesRequest, State};
use bikestab_analysis::options::Speed;
use bikestab_analysis::roots::Target;
use bikestab_model::model::ModelId;
use num_complex::Complex64 as C;

fn vector(m: &bikestab_analysis::modes::ModeShape, order: &[State]) -> Vec<C> {
    order
        .iter()
        .map(|s| {
            let c = m.components.iter().find(|c| c.state == *s).unwrap();
            C::from_polar(c.amplitude, c.phase_deg.to_radians())
        })
        .collect()
}

#[test]
fn whipple_shapes_are_null_vectors_of_the_benchmark_equations() {
    let mut t = Target::new("benchmark");
    t.model = Some(ModelId::Whipple);
    let b = bikestab_input::load_any("benchmark").unwrap();
    let bikestab_input::AnyBicycle::Benchmark(b) = b else {
        panic!()
    };
    let mats = bikestab_model::whipple::BenchmarkMatrices::from_bicycle(&b.bike);
    for v in [0.5, 4.0, 5.0, 8.0] {
        let r = modes(&ModesRequest {
            target: t.clone(),
            speed: Speed::si(v),
        })
        .unwrap();
        assert_eq!(
            r.modes.len(),
            if v < 0.68 { 4 } else { 3 },
            "{v}: {:?}",
            r.modes.iter().map(|m| &m.mode).collect::<Vec<_>>()
        );
        for m in &r.modes {
            let s = C::new(m.eigenvalue.re, m.eigenvalue.im);
            let x = vector(m, &[State::Roll, State::Steer]);
            let a = |i: usize, j: usize| {
                mats.m[i][j] * s * s
                    + v * mats.c1[i][j] * s
                    + b.bike.g * mats.k0[i][j]
                    + v * v * mats.k2[i][j]
            };
            let scale: f64 = (0..2)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| a(i, j).norm())
                .fold(0.0, f64::max);
            for i in 0..2 {
                let r = a(i, 0) * x[0] + a(i, 1) * x[1];
                let xn = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
                // The printed amplitudes and phases are full doubles; the roots have backward
                // error below 1e-10: a relative residual of 1e-8 is an eigenvector.
                assert!(
                    r.norm() <= 1e-8 * scale * xn,
                    "{v} m/s {}: residual {}",
                    m.mode,
                    r.norm() / (scale * xn)
                );
            }
            // Yaw rate follows the kinematic relation of eq. 5.2.
            let yaw = vector(m, &[State::YawRate])[0];
            let want = x[1] * (v + b.bike.c * s) * b.bike.lambda.cos() / b.bike.w;
            assert!(
                (yaw - want).norm() <= 1e-12 * want.norm().max(1e-300),
                "{}",
                m.mode
            );
        }
    }
}

#[test]
fn calspan_shapes_are_null_vectors_of_figure_2() {
    let mut t = Target::new("baseline");
    t.model = Some(ModelId::CalspanFull);
    let bike = bikestab_model::calspan::CalspanBicycle::TABLE6;
    for v in [3.0, 6.26, 12.0] {
        let r = modes(&ModesRequest {
            target: t.clone(),
            speed: Speed::si(v),
        })
        .unwrap();
        let m4 = bikestab_model::calspan::equations_of_motion(&bike, v);
        for m in &r.modes {
            assert_eq!(m.normalised_to, State::Roll);
            let s = C::new(m.eigenvalue.re, m.eigenvalue.im);
            // x = (β, r, φ, δ).
            let x = vector(
                m,
                &[State::Sideslip, State::YawRate, State::Roll, State::Steer],
            );
            let mut scale = 0.0f64;
            let mut worst = 0.0f64;
            for i in 0..4 {
                let mut acc = C::new(0.0, 0.0);
                for (j, xj) in x.iter().enumerate() {
                    let e = m4.m[i][j].eval_complex(s);
                    scale = scale.max(e.norm());
                    acc += e * xj;
                }
                worst = worst.max(acc.norm());
            }
            let xn = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
            assert!(
                worst <= 1e-7 * scale * xn,
                "{v} m/s {}: residual {}",
                m.mode,
                worst / (scale * xn)
            );
        }
    }
    // The reduced expression has no equations of motion: an error that says so.
    let mut red = Target::new("baseline");
    red.model = Some(ModelId::CalspanReduced);
    let e = modes(&ModesRequest {
        target: red,
        speed: Speed::si(5.0),
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("--model calspan-full"), "{e}");
}

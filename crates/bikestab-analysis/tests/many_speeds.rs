//! `roots::eigenvalues_at` (roots by track) against `roots::sweep_at` (the labelled rows):
//! the same roots in the same tracks, bit for bit, on every preset in every model it has,
//! for sorted, reversed, shuffled and sparse speeds and speeds through rest;
//! `roots::eigenvalues_par` against it; and the speed checks.

use bikestab_analysis::roots::{
    check_speeds, eigenvalues_at, eigenvalues_par, sweep_at, MAX_SPEEDS, MIN_SPEEDS_PER_THREAD,
};
use bikestab_analysis::Subject;
use bikestab_model::model::{Model, ModelId};
use num_complex::Complex64;

fn by_track(model: &Model, speeds: &[f64]) -> Vec<Complex64> {
    let n = model.order();
    let mut out = vec![Complex64::new(f64::NAN, f64::NAN); speeds.len() * n];
    for (i, r) in sweep_at(model, speeds).unwrap().iter().enumerate() {
        assert_eq!(r.roots.len(), n);
        for root in &r.roots {
            out[i * n + root.track] = root.value;
        }
    }
    assert!(
        out.iter().all(|z| z.re.is_finite()),
        "every track filled once"
    );
    out
}

fn models() -> Vec<(String, Model)> {
    let mut v = Vec::new();
    for preset in [
        "baseline",
        "short-trail",
        "low-spin-inertia",
        "benchmark",
        "benchmark-geometry",
    ] {
        let s = Subject::load(preset).unwrap();
        for id in [
            ModelId::CalspanReduced,
            ModelId::CalspanFull,
            ModelId::Whipple,
        ] {
            if let Ok(b) = s.build(id) {
                v.push((format!("{preset} {}", id.name()), b.model));
            }
        }
    }
    v
}

/// A fixed pseudo-random permutation (no dependency on a random crate).
fn shuffled(v: &[f64]) -> Vec<f64> {
    let mut out = v.to_vec();
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in (1..out.len()).rev() {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        out.swap(i, (x % (i as u64 + 1)) as usize);
    }
    out
}

#[test]
fn columns_are_the_trackers_tracks_bit_for_bit() {
    // 0.025 to 15 m/s: below about 1.2 m/s the steps exceed the tracker's 2 % and it
    // inserts its own, above it every speed is one step.
    let fine: Vec<f64> = (1..=600).map(|k| 0.025 * k as f64).collect();
    let sparse = vec![0.3, 25.0, 1.0, 8.0, 0.05, 40.0];
    let mut reversed = fine.clone();
    reversed.reverse();
    let grids = [fine.clone(), reversed, shuffled(&fine), sparse];
    for (name, m) in models() {
        for g in &grids {
            let fast = eigenvalues_at(&m, g).unwrap();
            let slow = by_track(&m, g);
            // Bit for bit: the same tracker, only the layout differs.
            assert!(
                fast.iter().zip(&slow).all(|(a, b)| a == b),
                "{name}: eigenvalues_at differs from sweep_at"
            );
        }
    }
}

#[test]
fn through_rest_for_whipple() {
    let m = Subject::load("benchmark")
        .unwrap()
        .build(ModelId::Whipple)
        .unwrap()
        .model;
    let v = [0.0, 3.0, 0.0, 0.0, 10.0, 0.0];
    assert_eq!(eigenvalues_at(&m, &v).unwrap(), by_track(&m, &v));
}

#[test]
fn speeds_are_checked_by_element() {
    let m = Subject::load("baseline")
        .unwrap()
        .build(ModelId::CalspanReduced)
        .unwrap()
        .model;
    let e = eigenvalues_at(&m, &[1.0, f64::NAN])
        .unwrap_err()
        .to_string();
    assert!(e.contains("speeds[1]"), "{e}");
    let e = eigenvalues_at(&m, &[1.0, 2.0, -1.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("speeds[2]"), "{e}");
    // Zero is refused by the Calspan models (singular at rest), in their words.
    assert!(eigenvalues_at(&m, &[0.0]).is_err());
    assert!(eigenvalues_at(&m, &[]).unwrap().is_empty());
    assert!(check_speeds(&vec![1.0; MAX_SPEEDS + 1]).is_err());
    assert!(check_speeds(&[0.0, 1000.0]).is_ok());
}

#[test]
fn threads_give_the_same_roots_in_continuous_columns() {
    // Four chunks of the same rising speeds, each followed from the anchor by its own
    // tracker and renamed at the cuts. Every row is the sequential row as a set, to 1e-12
    // relative to max(|λ|, 1) (the same roots polished from other warm starts: rounding,
    // with room for the solver's backward-error bound); and no column jumps by more than
    // the roots move in one step of 12/4096 m/s (0.3 here, far below their separation).
    let k = 4 * MIN_SPEEDS_PER_THREAD;
    let fine: Vec<f64> = (1..=k).map(|i| 12.0 * i as f64 / k as f64).collect();
    for (name, m) in models() {
        let n = m.order();
        let one = eigenvalues_at(&m, &fine).unwrap();
        let four = eigenvalues_par(&m, &fine, 4).unwrap();
        assert_eq!(one.len(), four.len());
        for (a, b) in one.chunks(n).zip(four.chunks(n)) {
            for z in b {
                let err = a
                    .iter()
                    .map(|w| (w - z).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    err <= 1e-12 * z.norm().max(1.0),
                    "{name}: {z} off by {err:e}"
                );
            }
        }
        let seq_jump = one
            .chunks(n)
            .zip(one.chunks(n).skip(1))
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).norm()))
            .fold(0.0, f64::max);
        let par_jump = four
            .chunks(n)
            .zip(four.chunks(n).skip(1))
            .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).norm()))
            .fold(0.0, f64::max);
        assert!(
            par_jump <= seq_jump * (1.0 + 1e-9) + 1e-9,
            "{name}: jump {par_jump} against {seq_jump}"
        );
    }
    // Falling speeds and too few speeds are not cut: the sequential answer bit for bit.
    let m = &models()[0].1;
    let mut falling = fine.clone();
    falling.reverse();
    assert_eq!(
        eigenvalues_par(m, &falling, 4).unwrap(),
        eigenvalues_at(m, &falling).unwrap()
    );
    let few: Vec<f64> = (1..100).map(|i| 0.1 * i as f64).collect();
    assert_eq!(
        eigenvalues_par(m, &few, 4).unwrap(),
        eigenvalues_at(m, &few).unwrap()
    );
}

//! `cargo bench -p bikestab-model --bench turns`: steady turns of the nonlinear Whipple
//! bicycle (the benchmark bicycle).
//!
//! 1. One steady turn (5 m/s, by lean, radius and lateral acceleration), continued from
//!    upright: target ≤ 50 µs.
//! 2. The region of stable turns (speed 0.5–15 m/s × lean 0–70°), boundaries traced to
//!    1e-8: target ≤ 0.5 s on one core — beside the same region from a 200 × 200 grid of
//!    turns and their eigenvalues in the same run, and the share of grid cells whose
//!    stability agrees with inside-the-traced-region (the cells the boundaries cross can
//!    differ).
//!
//! Best of interleaved rounds over both CPUs (see `benches/sweep.rs`).
use bikestab_model::whipple::WhippleBicycle;
use bikestab_nonlinear::turns::{BoundaryKind, RegionSettings, TurnTarget};
use bikestab_nonlinear::{NonlinearWhipple, SpeedMode};
use std::hint::black_box;
use std::time::{Duration, Instant};

#[path = "../../bikestab-model/benches/common/cpus.rs"]
mod cpus;

/// Even–odd rule for a closed polygon.
fn inside(poly: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + n - 1) % n]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            c = !c;
        }
    }
    c
}

fn main() {
    let nl = NonlinearWhipple::new(&WhippleBicycle::BENCHMARK);
    let targets = [
        TurnTarget::Lean(15f64.to_radians()),
        TurnTarget::Radius(10.0),
        TurnTarget::LateralAcceleration(2.0),
    ];
    let mut jobs: Vec<Box<dyn FnMut() -> f64>> = targets
        .iter()
        .map(|&t| {
            let nl = &nl;
            Box::new(move || {
                let mut acc = 0.0;
                for _ in 0..200 {
                    acc += nl.steady_turn(5.0, t).map(|t| t.steer).unwrap_or(0.0);
                }
                acc
            }) as Box<dyn FnMut() -> f64>
        })
        .collect();
    let mut refs: Vec<&mut dyn FnMut() -> f64> = jobs
        .iter_mut()
        .map(|j| j.as_mut() as &mut dyn FnMut() -> f64)
        .collect();
    let t = cpus::best_of(10, Duration::from_secs(3), &mut refs);
    println!("one steady turn of the benchmark bicycle at 5 m/s, continued from upright:");
    for (target, s) in targets.iter().zip(&t) {
        let (what, value) = target.describe();
        println!(
            "  by {what} {value:<8.4}             {:7.1} us",
            s * 1e6 / 200.0
        );
    }

    let settings = RegionSettings::default();
    let region = nl.turn_region(&settings).expect("the benchmark's region");
    let n = 200;
    let (v0, v1) = settings.speeds;
    let cell = |i: usize, j: usize| {
        (
            v0 + (v1 - v0) * (i as f64 + 0.5) / n as f64,
            settings.max_lean * (j as f64 + 0.5) / n as f64,
        )
    };
    let mut grid = vec![false; n * n];
    let mut traced = || {
        nl.turn_region(&settings)
            .map(|r| r.evaluations as f64)
            .unwrap_or(0.0)
    };
    let mut gridded = || {
        let mut stable = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (v, lean) = cell(i, j);
                let s = nl
                    .steady_turn(v, TurnTarget::Lean(lean))
                    .and_then(|t| nl.turn_stability(&t, SpeedMode::FreeRolling))
                    .map(|s| s.is_stable())
                    .unwrap_or(false);
                grid[i * n + j] = s;
                stable += s as u8 as f64;
            }
        }
        stable
    };
    let t_traced = cpus::best_of(5, Duration::from_secs(2), &mut [&mut traced])[0];
    // The grid once: it takes seconds.
    let start = Instant::now();
    black_box(gridded());
    let t = [t_traced, start.elapsed().as_secs_f64()];
    // The traced region as a polygon: up the weave boundary to the tip, back down the
    // capsize boundary, along the axis.
    let mut poly: Vec<(f64, f64)> = Vec::new();
    for kind in [BoundaryKind::Weave, BoundaryKind::Capsize] {
        // The part containing upright running: the boundaries that start on the axis.
        if let Some(b) = region
            .boundaries
            .iter()
            .find(|b| b.kind == kind && b.points[0].lean == 0.0)
        {
            let pts = b.points.iter().map(|p| (p.speed, p.lean));
            if kind == BoundaryKind::Weave {
                poly.extend(pts);
            } else {
                poly.extend(pts.rev());
            }
        }
    }
    // Agreement in the lower part of the plane (below the island of stable turns at large
    // lean, lean < 25 deg), where the part containing upright running is the whole region.
    let low: Vec<usize> = (0..n * n)
        .filter(|&k| cell(k / n, k % n).1 < 25f64.to_radians())
        .collect();
    let agree = low
        .iter()
        .filter(|&&k| inside(&poly, cell(k / n, k % n)) == grid[k])
        .count();
    let island_boundaries = region
        .boundaries
        .iter()
        .filter(|b| b.points[0].lean != 0.0)
        .count();
    let island_cells = (0..n * n)
        .filter(|&k| grid[k] && cell(k / n, k % n).1 >= 25f64.to_radians())
        .count();
    println!("the region of stable turns (0.5-15 m/s x 0-70 deg of lean):");
    println!(
        "  boundaries traced by continuation   {:8.1} ms  ({} turn evaluations)",
        t[0] * 1e3,
        region.evaluations
    );
    println!(
        "  200 x 200 grid of turns             {:8.1} ms  ({:.0}x); below 25 deg {:.2} % of its cells agree with the traced part",
        t[1] * 1e3,
        t[1] / t[0],
        100.0 * agree as f64 / low.len() as f64
    );
    println!(
        "  above 25 deg: {island_cells} stable grid cells; the trace found {island_boundaries} boundaries there"
    );
    if let (Some(tip), Some(m)) = (region.tip, region.max_lean) {
        println!(
            "  tip {:.4} m/s at {:.3} deg; largest stable lean {:.3} deg at {:.4} m/s",
            tip.speed,
            tip.lean.to_degrees(),
            m.lean.to_degrees(),
            m.speed
        );
    }
}

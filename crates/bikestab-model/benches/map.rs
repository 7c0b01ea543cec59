//! `cargo bench -p bikestab-model --bench map`: a 200 × 200 design-space map of the width of
//! the stable speed range over trail × head angle (the Table 6 baseline, reduced model),
//! computed as `bikestab plot map` does (the same `map_cell`, rows in parallel with rayon on
//! every core), by the exact boundaries and by the grid method they replaced, in the same
//! run; then the exact map on one thread, and the cost of one cold degree-6 root solve, so
//! that the work per design can be stated in root solves.

use bikestab_model::calspan::{CalspanBicycle, CalspanParameter};
use bikestab_model::indices::{map_cell, map_cell_grid, map_settings, IndexKind};
use bikestab_model::model::{Model, ModelId};
use rayon::prelude::*;
use std::hint::black_box;
use std::time::Instant;

type Cell = fn(
    &CalspanBicycle,
    ModelId,
    (CalspanParameter, f64),
    (CalspanParameter, f64),
    IndexKind,
    &bikestab_model::indices::IndexSettings,
) -> Option<f64>;

fn main() {
    let n = 200;
    let base = CalspanBicycle::TABLE6;
    let settings = map_settings(60.0 * 0.447_04);
    let trail: Vec<f64> = (0..n)
        .map(|k| 0.0254 * (0.5 + 4.5 * k as f64 / (n - 1) as f64))
        .collect();
    let head: Vec<f64> = (0..n)
        .map(|k| (60.0 + 20.0 * k as f64 / (n - 1) as f64).to_radians())
        .collect();
    let run = |f: Cell, rows: &[f64]| -> (Vec<Option<f64>>, f64) {
        let t = Instant::now();
        let out: Vec<Option<f64>> = rows
            .par_iter()
            .flat_map_iter(|&y| {
                trail.iter().map(move |&x| {
                    f(
                        &base,
                        ModelId::CalspanReduced,
                        (CalspanParameter::Trail, x),
                        (CalspanParameter::HeadAngle, y),
                        IndexKind::StableRangeWidth,
                        &settings,
                    )
                })
            })
            .collect();
        (out, t.elapsed().as_secs_f64())
    };
    let (exact, t_exact) = run(map_cell, &head);
    let (grid, t_grid) = run(map_cell_grid, &head);

    // One thread, exact, on a tenth of the rows (the cost is even across rows), scaled.
    let rows = n / 10;
    let t = Instant::now();
    let serial: Vec<Option<f64>> = head[..rows]
        .iter()
        .flat_map(|&y| {
            trail.iter().map(move |&x| {
                map_cell(
                    &base,
                    ModelId::CalspanReduced,
                    (CalspanParameter::Trail, x),
                    (CalspanParameter::HeadAngle, y),
                    IndexKind::StableRangeWidth,
                    &settings,
                )
            })
        })
        .collect();
    let one = t.elapsed().as_secs_f64() * (n / rows) as f64;
    assert_eq!(
        serial[..],
        exact[..serial.len()],
        "parallel and serial maps differ"
    );

    // A cold degree-6 root solve of the same model, for the unit of work.
    let model = Model::new(ModelId::CalspanReduced, base).expect("Table 6");
    let reps = 20_000;
    let t = Instant::now();
    for k in 0..reps {
        let v = 0.447_04 * (1.0 + 59.0 * k as f64 / reps as f64);
        black_box(model.roots(black_box(v)).expect("roots").max_real());
    }
    let solve = t.elapsed().as_secs_f64() / reps as f64;

    // Agreement: where the grid sees a window the widths agree; where they differ, the
    // exact map found a window the grid missed (narrower than its 0.1 mph step) or could
    // not certify a cell (None).
    let (mut same, mut narrow, mut uncertified, mut other) = (0, 0, 0, 0);
    for (e, g) in exact.iter().zip(&grid) {
        match (e, g) {
            (Some(a), Some(b)) if (a - b).abs() <= 1e-9 * b.abs().max(1e-300) => same += 1,
            (Some(a), Some(b)) if *b == 0.0 && *a > 0.0 && *a < 0.1 * 0.447_04 => narrow += 1,
            (None, Some(_)) => uncertified += 1,
            _ => other += 1,
        }
    }
    let cells = (n * n) as f64;
    let threads = rayon::current_num_threads();
    println!("bikestab map benchmark: {n} x {n} cells, stable-range width over trail x head angle, reduced model, {threads} threads");
    println!(
        "  exact boundaries: {t_exact:.2} s ({:.1} us per cell; {:.1} cold root solves' worth per design at {:.2} us each, on one thread)",
        1e6 * t_exact / cells,
        one / cells / solve,
        1e6 * solve
    );
    println!(
        "  grid method (0.1 mph): {t_grid:.2} s ({:.1} us per cell); exact is {:.1}x faster",
        1e6 * t_grid / cells,
        t_grid / t_exact
    );
    println!("  exact on one thread (estimated from {rows} rows): {one:.2} s");
    println!(
        "  cells: {same} agree to 1e-9, {narrow} windows narrower than the grid found only by the exact method, {uncertified} not certified, {other} other differences"
    );
}

//! `cargo bench -p bikestab-model --bench map`: a 200 × 200 design-space map of the width of
//! the stable speed range over trail × head angle (the Table 6 baseline, reduced model),
//! computed as `bikestab plot map` does (the same `map_cell`, rows in parallel with rayon on
//! every core), against the same map on one thread measured in the same run.

use bikestab_model::calspan::{CalspanBicycle, CalspanParameter};
use bikestab_model::indices::{map_cell, map_settings, IndexKind};
use bikestab_model::model::ModelId;
use rayon::prelude::*;
use std::time::Instant;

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
    let cell = |x: f64, y: f64| {
        map_cell(
            &base,
            ModelId::CalspanReduced,
            (CalspanParameter::Trail, x),
            (CalspanParameter::HeadAngle, y),
            IndexKind::StableRangeWidth,
            &settings,
        )
    };
    let t = Instant::now();
    let parallel: Vec<Option<f64>> = head
        .par_iter()
        .flat_map_iter(|&y| trail.iter().map(move |&x| cell(x, y)))
        .collect();
    let par = t.elapsed().as_secs_f64();
    // The one-thread baseline on a tenth of the rows (the cost is even across rows), scaled.
    let t = Instant::now();
    let rows = n / 10;
    let serial: Vec<Option<f64>> = head[..rows]
        .iter()
        .flat_map(|&y| trail.iter().map(move |&x| cell(x, y)))
        .collect();
    let one = t.elapsed().as_secs_f64() * (n / rows) as f64;
    assert_eq!(
        serial[..],
        parallel[..serial.len()],
        "parallel and serial maps differ"
    );
    let defined = parallel.iter().filter(|v| v.is_some()).count();
    println!("bikestab map benchmark: {n} x {n} cells, stable-range width over trail x head angle, reduced model");
    println!("  {} threads: {par:.2} s  ({:.1} us per cell); one thread (estimated from {rows} rows): {one:.2} s; speed-up {:.2}x; {defined} cells defined",
        rayon::current_num_threads(), 1e6 * par / (n * n) as f64, one / par);
}

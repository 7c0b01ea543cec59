//! `cargo bench -p bikestab-model --bench indices`: the compute of `bikestab indices` for one
//! bicycle — every index by the exact boundaries (`stability_indices`) beside the grid
//! method it replaced (`stability_indices_grid`), in the same run, for the three models;
//! and the exact boundaries alone (`stability_boundaries`: crossings and windows, no mode
//! labels). Each figure is the best of several repetitions.

use bikestab_model::boundaries::stability_boundaries;
use bikestab_model::calspan::CalspanBicycle;
use bikestab_model::indices::{stability_indices, stability_indices_grid, IndexSettings};
use bikestab_model::model::{Model, ModelId};
use bikestab_model::whipple::WhippleBicycle;
use std::hint::black_box;
use std::time::Instant;

fn best_us(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64() * 1e6);
    }
    best
}

fn main() {
    let settings = IndexSettings::default();
    let whipple_settings = IndexSettings {
        max_speed: 10.0,
        ..IndexSettings::default()
    };
    let cases = [
        (
            Model::new(ModelId::CalspanReduced, CalspanBicycle::TABLE6).expect("Table 6"),
            settings,
        ),
        (
            Model::new(ModelId::CalspanFull, CalspanBicycle::TABLE6).expect("Table 6"),
            settings,
        ),
        (
            Model::whipple(WhippleBicycle::BENCHMARK).expect("benchmark"),
            whipple_settings,
        ),
    ];
    println!("bikestab indices benchmark: one bicycle, best of repetitions (us)");
    for (model, s) in cases {
        let exact = best_us(50, || {
            black_box(stability_indices(black_box(&model), &s).expect("indices"));
        });
        let bounds = best_us(50, || {
            black_box(
                stability_boundaries(black_box(&model), s.min_speed, s.max_speed)
                    .expect("boundaries"),
            );
        });
        let grid = best_us(5, || {
            black_box(stability_indices_grid(black_box(&model), &s).expect("indices"));
        });
        println!(
            "  {:<16} exact indices {exact:8.1} us (boundaries alone {bounds:6.1} us); grid method {grid:9.1} us; {:.0}x",
            model.id().name(),
            grid / exact
        );
    }
}

//! `cargo bench -p bikestab-model --bench sweep`: nanoseconds per root solve over a sweep
//! of 10⁵ speeds, for the two Calspan models and the Whipple benchmark bicycle, against a
//! cold-start baseline measured in the same run.
//!
//! A sweep is the inner loop of every later feature (plots, maps, the web page), so this
//! is the figure the README states. Each figure is the best of many repetitions (the
//! minimum is the least noisy estimate of the cost on an otherwise idle core). On this
//! shared virtual machine both CPUs at times run the same binary 1.5x slower for seconds
//! (measured: the cold column at 2.8 and 3.9 us in two runs a minute apart), so the
//! repetitions are interleaved: each round measures every figure once, on one CPU, the
//! next round on the next CPU, for at least [`MIN_ROUNDS`] rounds and [`MIN_TIME`]. Every
//! column gets the same treatment, so the ratios stand either way.
use bikestab_model::calspan::CalspanBicycle;
use bikestab_model::model::{Model, ModelId, RootFollower};
use bikestab_model::roots::{self, Roots};
use std::hint::black_box;
use std::time::Instant;

const N: usize = 100_000;

fn speeds() -> Vec<f64> {
    // 1 to 40 mph.
    (0..N)
        .map(|k| 0.447_04 * (1.0 + 39.0 * k as f64 / (N - 1) as f64))
        .collect()
}

/// Fewest rounds of the interleaved measurement.
const MIN_ROUNDS: usize = 14;
/// Least time spent measuring.
const MIN_TIME: std::time::Duration = std::time::Duration::from_secs(20);
/// Most rounds.
const MAX_ROUNDS: usize = 400;

/// One figure: a name and what it times (N speeds per call).
type Job<'a> = Box<dyn FnMut() -> f64 + 'a>;

/// The best ns per speed of each job, over interleaved rounds on each CPU in turn.
fn best_ns_per_speed(jobs: &mut [Job<'_>]) -> Vec<f64> {
    let cpus = cpus::available();
    let mut best = vec![f64::INFINITY; jobs.len()];
    let start = Instant::now();
    let mut round = 0;
    while round < MAX_ROUNDS && (round < MIN_ROUNDS || start.elapsed() < MIN_TIME) {
        cpus::pin(cpus[round % cpus.len()]);
        for (job, b) in jobs.iter_mut().zip(&mut best) {
            let t = Instant::now();
            black_box(job());
            *b = b.min(t.elapsed().as_nanos() as f64 / N as f64);
        }
        round += 1;
    }
    cpus::unpin(&cpus);
    best
}

#[path = "common/cpus.rs"]
mod cpus;

fn warm_sweep(model: &Model, v: &[f64]) -> f64 {
    // What every sweep of the tool does: each solve starts from the extrapolation of the
    // previous two (RootFollower).
    let mut follow = RootFollower::new(model);
    let mut acc = 0.0;
    for &s in v {
        let r: &Roots = follow.advance(s).expect("roots");
        acc += r.max_real();
    }
    acc
}

fn cold_sweep(model: &Model, v: &[f64]) -> f64 {
    v.iter()
        .map(|&s| model.roots(s).expect("roots").max_real())
        .sum()
}

fn polynomial_only(model: &Model, v: &[f64]) -> f64 {
    v.iter()
        .map(|&s| model.characteristic(s).expect("poly").coeff(0))
        .sum()
}

fn main() {
    use bikestab_model::whipple::WhippleBicycle;
    let v = speeds();
    let bike = CalspanBicycle::TABLE6;
    let models = [
        Model::new(ModelId::CalspanReduced, bike).expect("valid preset"),
        Model::new(ModelId::CalspanFull, bike).expect("valid preset"),
        // 0.45 to 17.9 m/s, the same range as the Calspan sweeps.
        Model::whipple(WhippleBicycle::BENCHMARK).expect("benchmark is valid"),
    ];
    // Reference point: one cold Aberth solve of a fixed polynomial.
    let p = models[0].characteristic(12.0 * 0.447_04).expect("poly");
    let mut jobs: Vec<Job<'_>> = Vec::new();
    for m in &models {
        let v = &v;
        jobs.push(Box::new(move || polynomial_only(m, v)));
        jobs.push(Box::new(move || cold_sweep(m, v)));
        jobs.push(Box::new(move || warm_sweep(m, v)));
    }
    jobs.push(Box::new(|| {
        (0..N)
            .map(|_| roots::solve(black_box(&p)).expect("roots").max_real())
            .sum()
    }));
    println!(
        "bikestab sweep benchmark: {N} speeds from 1 to 40 mph, best of >= {MIN_ROUNDS} interleaved rounds (>= {} s) over {} CPUs, one thread",
        MIN_TIME.as_secs(),
        cpus::available().len()
    );
    let best = best_ns_per_speed(&mut jobs);
    println!(
        "{:<18} {:>14} {:>14} {:>16} {:>10}",
        "model", "poly only ns", "cold ns/speed", "sweep ns/speed", "speed-up"
    );
    for (m, b) in models.iter().zip(best.chunks_exact(3)) {
        let (poly, cold, warm) = (b[0], b[1], b[2]);
        println!(
            "{:<18} {:>14.1} {:>14.1} {:>16.1} {:>9.1}x",
            m.id().name(),
            poly,
            cold,
            warm,
            cold / warm
        );
    }
    println!(
        "cold solve of one fixed degree-6 polynomial: {:.1} ns",
        best[best.len() - 1]
    );
}

//! `cargo bench -p bikestab-model --bench sweep`: nanoseconds per root solve over a sweep
//! of 10⁵ speeds, for the two Calspan models and the Whipple benchmark bicycle, against a
//! cold-start baseline measured in the same run.
//!
//! A sweep is the inner loop of every later feature (plots, maps, the web page), so this
//! is the figure the README states. Each measurement is the best of several repetitions
//! (the minimum is the least noisy estimate of the cost on an otherwise idle core), taken
//! on each CPU the process may use in turn: on a shared virtual machine one virtual CPU
//! can run at a fraction of the other's speed for seconds at a time (measured here: the
//! same binary at 66 and 100 ns per speed, by CPU), and every column gets the same
//! treatment, so the ratios stand either way.

use bikestab_model::calspan::CalspanBicycle;
use bikestab_model::model::{Model, ModelId, RootFollower};
use bikestab_model::roots::{self, Roots};
use std::hint::black_box;
use std::time::Instant;

const N: usize = 100_000;
const REPS: usize = 7;

fn speeds() -> Vec<f64> {
    // 1 to 40 mph.
    (0..N)
        .map(|k| 0.447_04 * (1.0 + 39.0 * k as f64 / (N - 1) as f64))
        .collect()
}

fn best_ns_per_speed(mut f: impl FnMut() -> f64) -> f64 {
    let cpus = cpus::available();
    let mut best = f64::INFINITY;
    for &cpu in &cpus {
        cpus::pin(cpu);
        for _ in 0..REPS {
            let t = Instant::now();
            black_box(f());
            best = best.min(t.elapsed().as_nanos() as f64 / N as f64);
        }
    }
    cpus::unpin(&cpus);
    best
}

/// The CPUs this process may run on, and pinning it to one (Linux; elsewhere a single
/// "CPU" and no pinning).
#[cfg(target_os = "linux")]
mod cpus {
    fn set_of(cpus: &[usize]) -> libc::cpu_set_t {
        // SAFETY: cpu_set_t is plain data (a bit array); all zeros is the empty set, and
        // CPU_SET writes inside it for indices below CPU_SETSIZE (checked).
        unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            for &c in cpus {
                if c < libc::CPU_SETSIZE as usize {
                    libc::CPU_SET(c, &mut set);
                }
            }
            set
        }
    }

    pub fn available() -> Vec<usize> {
        // SAFETY: sched_getaffinity writes at most size_of::<cpu_set_t>() bytes into the
        // set it is given; CPU_ISSET reads inside it.
        unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) != 0 {
                return vec![0];
            }
            let all: Vec<usize> = (0..libc::CPU_SETSIZE as usize)
                .filter(|&c| libc::CPU_ISSET(c, &set))
                .collect();
            if all.is_empty() {
                vec![0]
            } else {
                all
            }
        }
    }

    pub fn pin(cpu: usize) {
        restrict(&[cpu]);
    }

    pub fn unpin(all: &[usize]) {
        restrict(all);
    }

    fn restrict(cpus: &[usize]) {
        let set = set_of(cpus);
        // SAFETY: the set is a valid cpu_set_t of the size given; a failure (say, a CPU
        // taken offline) leaves the affinity as it was, which only makes the measurement
        // less selective.
        unsafe {
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set);
        }
    }
}

#[cfg(not(target_os = "linux"))]
mod cpus {
    pub fn available() -> Vec<usize> {
        vec![0]
    }
    pub fn pin(_: usize) {}
    pub fn unpin(_: &[usize]) {}
}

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
    let v = speeds();
    let bike = CalspanBicycle::TABLE6;
    println!(
        "bikestab sweep benchmark: {N} speeds from 1 to 40 mph, best of {REPS} on each of {} CPUs, one thread",
        cpus::available().len()
    );
    println!(
        "{:<18} {:>14} {:>14} {:>16} {:>10}",
        "model", "poly only ns", "cold ns/speed", "sweep ns/speed", "speed-up"
    );
    for id in ModelId::CALSPAN {
        let model = Model::new(id, bike).expect("valid preset");
        let poly = best_ns_per_speed(|| polynomial_only(&model, &v));
        let cold = best_ns_per_speed(|| cold_sweep(&model, &v));
        let warm = best_ns_per_speed(|| warm_sweep(&model, &v));
        println!(
            "{:<18} {:>14.1} {:>14.1} {:>16.1} {:>9.1}x",
            id.name(),
            poly,
            cold,
            warm,
            cold / warm
        );
    }
    {
        use bikestab_model::whipple::WhippleBicycle;
        let model = Model::whipple(WhippleBicycle::BENCHMARK).expect("benchmark is valid");
        // 0.45 to 17.9 m/s, the same range as the Calspan sweeps.
        let poly = best_ns_per_speed(|| polynomial_only(&model, &v));
        let cold = best_ns_per_speed(|| cold_sweep(&model, &v));
        let warm = best_ns_per_speed(|| warm_sweep(&model, &v));
        println!(
            "{:<18} {:>14.1} {:>14.1} {:>16.1} {:>9.1}x",
            "whipple",
            poly,
            cold,
            warm,
            cold / warm
        );
    }
    // Reference point: one cold Aberth solve of a fixed polynomial.
    let p = Model::new(ModelId::CalspanReduced, bike)
        .expect("valid")
        .characteristic(12.0 * 0.447_04)
        .expect("poly");
    let fixed = best_ns_per_speed(|| {
        (0..N)
            .map(|_| roots::solve(black_box(&p)).expect("roots").max_real())
            .sum()
    });
    println!("cold solve of one fixed degree-6 polynomial: {fixed:.1} ns");
}

//! The CPUs this process may run on, and pinning it to one (Linux; elsewhere a single
//! "CPU" and no pinning). Shared by the benchmarks that interleave their rounds over CPUs.
#![allow(dead_code)]

#[cfg(target_os = "linux")]
mod imp {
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
mod imp {
    pub fn available() -> Vec<usize> {
        vec![0]
    }
    pub fn pin(_: usize) {}
    pub fn unpin(_: &[usize]) {}
}

pub use imp::{available, pin, unpin};

/// The best time (s) of each job over interleaved rounds, each round on the next CPU: at
/// least `rounds` rounds and `min` of time, at most 200 rounds.
pub fn best_of(
    rounds: usize,
    min: std::time::Duration,
    jobs: &mut [&mut dyn FnMut() -> f64],
) -> Vec<f64> {
    let cpus = available();
    let mut best = vec![f64::INFINITY; jobs.len()];
    let start = std::time::Instant::now();
    let mut round = 0;
    while round < 200 && (round < rounds || start.elapsed() < min) {
        pin(cpus[round % cpus.len()]);
        for (job, b) in jobs.iter_mut().zip(&mut best) {
            let t = std::time::Instant::now();
            std::hint::black_box(job());
            *b = b.min(t.elapsed().as_secs_f64());
        }
        round += 1;
    }
    unpin(&cpus);
    best
}

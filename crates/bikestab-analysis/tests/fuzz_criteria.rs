//! The criteria-file parser under the seeded mutator of the input crate's fuzz harness
//! (issue 13: a fuzz target for every parser). The property: `parse_criteria` returns
//! criteria or a typed error, never panics, in bounded time, with a bounded message. The
//! budget is `BIKESTAB_FUZZ_SECONDS` (default 3 s; a third of it here).

#[path = "../../bikestab-input/tests/common/mutator.rs"]
mod mutator;

use bikestab_analysis::check::{parse_criteria, DEFAULT_CRITERIA};
use mutator::{mutate, Rng};
use std::time::{Duration, Instant};

#[test]
fn criteria_files_parse_or_fail_with_a_typed_error() {
    let budget = std::env::var("BIKESTAB_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(3.0)
        .min(600.0)
        / 3.0;
    let budget = Duration::from_secs_f64(budget);
    let mut rng = Rng(0x0c41_7e41_a000_0013);
    let start = Instant::now();
    let mut cases = 0usize;
    // Bounded by cases and by time.
    while cases < 1_000_000 && start.elapsed() < budget {
        let text = mutate(&mut rng, DEFAULT_CRITERIA);
        let t0 = Instant::now();
        let r = std::panic::catch_unwind(|| {
            parse_criteria(&text, "fuzz.toml").map_err(|e| e.to_string())
        });
        match r {
            Ok(Ok(_)) => {}
            Ok(Err(msg)) => assert!(msg.len() < 8_000, "a {}-byte message", msg.len()),
            Err(_) => panic!("parse_criteria panicked on:\n{text}"),
        }
        assert!(
            t0.elapsed() < Duration::from_secs(2),
            "{:?} to parse:\n{text}",
            t0.elapsed()
        );
        cases += 1;
    }
    assert!(cases > 0);
}

//! The criteria-file parser and the rule-file reader under the seeded mutator of the input
//! crate's fuzz harness (issue 13: a fuzz target for every parser). The property: each
//! returns its value or a typed error, never panics, in bounded time, with a bounded
//! message. The budget is `BIKESTAB_FUZZ_SECONDS` (default 3 s; a third and a sixth of it).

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
            Ok(Err(msg)) => assert!(
                msg.len() < 3_000,
                "a {}-byte message: {}",
                msg.len(),
                msg.chars().take(600).collect::<String>()
            ),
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

#[test]
fn rule_files_read_or_fail_with_a_typed_error() {
    // `plot design-chart --rule FILE`: the polygon file, read from disk as a user gives it.
    const RULE: &str = "name = \"wide rule\"\ntrail = \"mechanical\"\npoints = [[\"60 deg\", \"2 in\"], [\"80 deg\", \"2 in\"], [\"80 deg\", \"5 in\"], [\"60 deg\", \"5 in\"]]\n";
    let budget = std::env::var("BIKESTAB_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(3.0)
        .min(600.0)
        / 6.0;
    let budget = Duration::from_secs_f64(budget);
    let dir = std::env::temp_dir().join(format!("bikestab-fuzz-rule-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rule.toml");
    let mut rng = Rng(0x0001_0e00_0013);
    let start = Instant::now();
    let mut cases = 0usize;
    while cases < 1_000_000 && start.elapsed() < budget {
        std::fs::write(&path, mutate(&mut rng, RULE)).unwrap();
        let r = std::panic::catch_unwind(|| {
            bikestab_analysis::plots::read_rule(&path).map_err(|e| e.to_string())
        });
        match r {
            Ok(Ok(_)) => {}
            Ok(Err(msg)) => assert!(
                msg.len() < 3_000,
                "a {}-byte message: {}",
                msg.len(),
                msg.chars().take(600).collect::<String>()
            ),
            Err(_) => panic!(
                "read_rule panicked on:\n{}",
                std::fs::read_to_string(&path).unwrap_or_default()
            ),
        }
        cases += 1;
    }
    assert!(cases > 0);
}

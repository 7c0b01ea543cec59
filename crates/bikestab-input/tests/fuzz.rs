//! A stable-toolchain fuzz harness for every parser of this crate (quantities with units,
//! Calspan TOML, benchmark TOML, the geometry form, BicycleParameters text and YAML, JBike6
//! files): seeded mutations of the committed corpus (`tests/corpus/`, the reproducers of
//! issue 13, plus the presets and templates) are fed to each parser. The property: a parser
//! returns `Ok` or a typed error — it never panics — within bounded time, and a bicycle it
//! accepts is valid (every parameter finite and passing the model's `validate`).
//!
//! The seed is fixed (`BIKESTAB_FUZZ_SEED` overrides it) so a failure reproduces; the run
//! is bounded by a number of cases and a time budget (`BIKESTAB_FUZZ_SECONDS`, default 3 s
//! for `cargo test`; `.ci/run` gives it 40 s).

use bikestab_input::{parse_any, units, AnyBicycle};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[path = "common/mutator.rs"]
mod mutator;
use mutator::{mutate, Rng};

/// The corpus: committed reproducers, the shared example files, presets and templates,
/// each with the origin (its extension picks the parser).
fn corpus() -> Vec<(String, String)> {
    let mut out = Vec::new();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/corpus")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for p in entries {
        if let Ok(t) = std::fs::read_to_string(&p) {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            out.push((name, t.trim_start_matches('\u{feff}').to_string()));
        }
    }
    for p in bikestab_input::PRESETS {
        out.push((format!("{}.toml", p.name), p.text.to_string()));
    }
    for (name, text) in bikestab_input::presets::OTHER_PRESETS {
        out.push((format!("{name}.toml"), text.to_string()));
    }
    for t in [
        bikestab_input::Template::Road,
        bikestab_input::Template::Cargo,
        bikestab_input::Template::Kids,
    ] {
        out.push((
            format!("{t:?}.toml"),
            bikestab_input::template(t).to_string(),
        ));
    }
    // A JBike6 file in the shape of JBike6's own.
    let b = bikestab_model::whipple::WhippleBicycle::BENCHMARK;
    out.push(("JBini_fuzz.m".into(), bikestab_input::to_jbike6(&b, "fuzz")));
    out
}

/// An accepted bicycle is a valid one: every parameter finite and the model's checks pass.
fn check_accepted(b: &AnyBicycle, origin: &str, text: &str) {
    match b {
        AnyBicycle::Calspan(c) => {
            assert!(
                c.bike.validate().is_ok(),
                "{origin}: accepted an invalid bicycle: {:?}\n{text}",
                c.bike
            );
        }
        AnyBicycle::Benchmark(w) => {
            assert!(
                w.bike.validate().is_ok(),
                "{origin}: accepted an invalid bicycle: {:?}\n{text}",
                w.bike
            );
            for (k, v) in w.bike.named() {
                assert!(v.is_finite(), "{origin}: {k} = {v}\n{text}");
            }
        }
    }
}

fn budget() -> Duration {
    let s = std::env::var("BIKESTAB_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(3.0)
        .min(600.0);
    Duration::from_secs_f64(s)
}

fn seed() -> u64 {
    std::env::var("BIKESTAB_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x0b1c_ec1e_5eed_0013)
        | 1
}

/// The most cases a run tries, whatever its budget (every loop has a bound).
const MAX_CASES: usize = 2_000_000;

/// The longest one parse may take: a file of the corpus parses in well under a
/// millisecond; a mutation that takes this long is unbounded work.
const SLOW_PARSE: Duration = Duration::from_secs(2);

#[test]
fn every_parser_returns_ok_or_a_typed_error_on_mutated_files() {
    let corpus = corpus();
    assert!(corpus.len() >= 20, "corpus of {} files", corpus.len());
    // The unmutated corpus first: every file parses or fails, each deterministically.
    for (origin, text) in &corpus {
        if let Ok(b) = parse_any(text, origin) {
            check_accepted(&b, origin, text);
        }
    }
    let mut rng = Rng(seed());
    let start = Instant::now();
    let budget = budget();
    let mut cases = 0;
    while cases < MAX_CASES && start.elapsed() < budget {
        let (origin, text) = &corpus[rng.below(corpus.len())];
        let m = mutate(&mut rng, text);
        // The same text under another format's name: each parser sees every shape.
        let origin = match rng.below(8) {
            0 => "fuzz.txt".to_string(),
            1 => "fuzz.yml".to_string(),
            2 => "JBini_fuzz.m".to_string(),
            3 => "fuzz.toml".to_string(),
            _ => origin.clone(),
        };
        let t0 = Instant::now();
        let r = std::panic::catch_unwind(|| parse_any(&m, &origin).map_err(|e| e.to_string()));
        let took = t0.elapsed();
        match r {
            Ok(Ok(b)) => check_accepted(&b, &origin, &m),
            Ok(Err(msg)) => {
                // One problem per line (a file with several gets them all, at most
                // `problems::MAX_LISTED` and a count), each under 3,000 bytes: every echo
                // of the input is shortened.
                let lines = msg.lines().count();
                assert!(
                    lines <= bikestab_input::problems::MAX_LISTED + 3,
                    "{origin}: a {lines}-line message"
                );
                for line in msg.lines() {
                    assert!(
                        line.len() < 3_000,
                        "{origin}: a {}-byte line (echoes are shortened)",
                        line.len()
                    );
                }
            }
            Err(_) => panic!("{origin}: the parser panicked on:\n{m}"),
        }
        assert!(took < SLOW_PARSE, "{origin}: {took:?} to parse:\n{m}");
        cases += 1;
    }
    assert!(cases > 0);
    eprintln!("fuzz: {cases} mutated files in {:?}", start.elapsed());
}

#[test]
fn quantities_parse_or_fail_and_are_finite() {
    let kinds = [
        units::Kind::Length,
        units::Kind::Angle,
        units::Kind::Mass,
        units::Kind::Force,
        units::Kind::Inertia,
        units::Kind::Speed,
        units::Kind::CorneringStiffness,
        units::Kind::Damping,
        units::Kind::Acceleration,
        units::Kind::Torque,
    ];
    let seeds = [
        "12 mph",
        "41.5 in",
        "1.86 lbf*in*s^2",
        "-14.19 lbf/deg",
        "9.80665 m/s^2",
        "0 N*m*s",
        "21 deg",
        "91 kg",
    ];
    let mut rng = Rng(seed() ^ 0x5eed);
    let start = Instant::now();
    let budget = budget() / 3;
    let mut cases = 0;
    while cases < MAX_CASES && start.elapsed() < budget {
        let seed_text = seeds[rng.below(seeds.len())];
        let text = mutate(&mut rng, seed_text);
        let kind = kinds[rng.below(kinds.len())];
        match std::panic::catch_unwind(|| units::parse_quantity(&text, kind)) {
            Ok(Ok(v)) => assert!(v.is_finite(), "{text:?} -> {v}"),
            Ok(Err(_)) => {}
            Err(_) => panic!("parse_quantity panicked on {text:?}"),
        }
        cases += 1;
    }
    assert!(cases > 0);
}

#[test]
fn the_mutator_is_deterministic() {
    // Same seed, same sequence: a failure found in CI reproduces locally.
    let (mut a, mut b) = (Rng(7), Rng(7));
    let t = "w = \"1.02 m\"\n";
    for _ in 0..100 {
        assert_eq!(mutate(&mut a, t), mutate(&mut b, t));
    }
}

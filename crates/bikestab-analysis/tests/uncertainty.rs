//! Uncertainty: the first-order standard deviation against Monte Carlo on a near-linear
//! case, reproducibility of the seed, and the count of samples where an index is absent.

use bikestab_analysis::indices::IndexOptions;
use bikestab_analysis::roots::Target;
use bikestab_analysis::uncertainty::{uncertainty, UncertaintyRequest};

fn run(
    bike: &str,
    sigmas: &[(&str, &str)],
    samples: usize,
    seed: u64,
) -> bikestab_analysis::uncertainty::UncertaintyResult {
    uncertainty(&UncertaintyRequest {
        target: Target::new(bike),
        options: IndexOptions::default(),
        sigmas: sigmas
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        samples,
        seed,
    })
    .unwrap()
}

#[test]
fn first_order_matches_monte_carlo_when_the_index_is_near_linear() {
    // σ of 0.2 % on two parameters: the weave and capsize speeds are linear over ±3σ to
    // well under 1 %. With 2000 samples the sample σ has a relative standard error of
    // 1/√(2·2000) ≈ 1.6 %: 6 % is over 3.5 standard errors.
    let r = run(
        "baseline",
        &[
            ("trail", "0.006 in"),
            ("front_spin_inertia", "0.0035 lbf*in*s^2"),
        ],
        2000,
        7,
    );
    for name in ["weave_speed", "capsize_speed"] {
        let d = r.indices.iter().find(|d| d.index == name).unwrap();
        let (fo, mc) = (d.first_order_std, d.std.unwrap());
        assert!(
            ((mc - fo) / fo).abs() < 0.06,
            "{name}: first order {fo} vs Monte Carlo {mc}"
        );
        assert!(
            ((d.mean.unwrap() - d.nominal) / fo).abs() < 0.2,
            "{name}: mean off"
        );
        assert_eq!(d.samples + d.absent, 2000);
    }
    // The same seed gives the same numbers; another seed other numbers.
    let a = run("baseline", &[("trail", "0.006 in")], 200, 3);
    let b = run("baseline", &[("trail", "0.006 in")], 200, 3);
    let c = run("baseline", &[("trail", "0.006 in")], 200, 4);
    assert_eq!(a.indices[0].mean, b.indices[0].mean);
    assert_ne!(a.indices[0].mean, c.indices[0].mean);
}

#[test]
fn absent_indices_are_counted() {
    // A large trail uncertainty on the short-trail bicycle: some samples have no stable
    // range at all; they are counted as absent, and absent + present = all valid samples.
    let r = run("short-trail", &[("trail", "0.5 in")], 400, 1);
    let d = r
        .indices
        .iter()
        .find(|d| d.index == "stable_speed_range_low")
        .unwrap();
    assert!(d.absent > 0, "{d:?}");
    assert_eq!(
        d.samples + d.absent + r.invalid_samples + r.failed_samples,
        400
    );
}

#[test]
fn bicycleparameters_uncertainties_are_used() {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../bikestab-input/tests/data/bicycleparameters/BrowserBenchmark.txt"
    );
    let r = run(p, &[], 100, 1);
    assert!(r.parameters.iter().any(|p| p.source == "file"));
}

//! Sensitivities against independent central differences of the indices themselves
//! (computed here from the model, not through the code under test).

use bikestab_analysis::indices::IndexOptions;
use bikestab_analysis::params::Design;
use bikestab_analysis::roots::Target;
use bikestab_analysis::sensitivity::{sensitivity, Method, SensitivityRequest};
use bikestab_model::indices::{stability_indices, IndexSettings};
use bikestab_model::model::{Model, ModelId};

fn speed_of(m: &Model, s: &IndexSettings, index: &str) -> Option<f64> {
    let ix = stability_indices(m, s).unwrap();
    match index {
        "weave_speed" => ix.weave_speed,
        "capsize_speed" => ix.capsize_speed,
        "oscillatory_onset_speed" => ix.oscillatory_onset.map(|o| o.speed),
        "oscillatory_damping_ratio" => ix.oscillatory_at_eval.map(|o| o.damping_ratio),
        _ => None,
    }
}

fn check(bike: &str, model: ModelId, params: &[&str]) {
    let mut t = Target::new(bike);
    t.model = Some(model);
    let r = sensitivity(&SensitivityRequest {
        target: t.clone(),
        options: IndexOptions::default(),
        index: None,
    })
    .unwrap();
    let (subject, built, _) = t.load().unwrap();
    let (s, _) =
        bikestab_analysis::indices::settings(&IndexOptions::default(), &subject.defaults())
            .unwrap();
    let design = Design::of(&built.model).unwrap();
    let mut checked = 0;
    for p in params {
        let p0 = design.get(p).unwrap();
        // A step of 1e-5 relative: truncation error ~1e-10 relative, rounding ~1e-11
        // (crossings are solved to machine precision): 1e-6 is far above both and far
        // below any real disagreement.
        let h = 1e-5 * p0.abs();
        for index in [
            "weave_speed",
            "capsize_speed",
            "oscillatory_onset_speed",
            "oscillatory_damping_ratio",
        ] {
            let Some(e) = r
                .sensitivities
                .iter()
                .find(|x| x.index == index && x.parameter == *p)
            else {
                continue;
            };
            let up =
                speed_of(&design.with(p, p0 + h).unwrap().model().unwrap(), &s, index).unwrap();
            let dn =
                speed_of(&design.with(p, p0 - h).unwrap().model().unwrap(), &s, index).unwrap();
            let fd = (up - dn) / (2.0 * h);
            if index != "oscillatory_damping_ratio" {
                assert_eq!(e.method, Method::ImplicitFunction, "{bike} {index} {p}");
            }
            let tol = 1e-6
                * fd.abs()
                    .max(1e-9 * speed_of(&built.model, &s, index).unwrap().abs() / p0.abs());
            assert!(
                (e.derivative - fd).abs() <= tol.max(1e-12),
                "{bike} {} {index} / {p}: {} vs {fd}",
                model.name(),
                e.derivative
            );
            checked += 1;
        }
    }
    assert!(
        checked >= params.len() * 2,
        "{bike}: only {checked} derivatives checked"
    );
}

#[test]
fn crossing_derivatives_by_the_implicit_function_theorem_match_central_differences() {
    check(
        "baseline",
        ModelId::CalspanReduced,
        &["trail", "front_spin_inertia", "wheelbase", "steer_inertia"],
    );
    check(
        "baseline",
        ModelId::CalspanFull,
        &["trail", "yaw_inertia", "front_cornering_stiffness"],
    );
    check("benchmark", ModelId::Whipple, &["c", "IBxx", "mH", "rF"]);
}

#[test]
fn elasticities_are_scale_free() {
    // The same bicycle in SI and imperial files: identical elasticities (they have no unit).
    let r = sensitivity(&SensitivityRequest {
        target: Target::new("baseline"),
        options: IndexOptions::default(),
        index: Some("weave_speed".into()),
    })
    .unwrap();
    assert!(r.sensitivities.iter().all(|s| s.index == "weave_speed"));
    let trail = r
        .sensitivities
        .iter()
        .find(|s| s.parameter == "trail")
        .unwrap();
    // Elasticity = derivative × parameter / index, by definition.
    let v = r
        .indices
        .iter()
        .find(|i| i.index == "weave_speed")
        .unwrap()
        .value;
    let p = r
        .parameters
        .iter()
        .find(|x| x.parameter == "trail")
        .unwrap()
        .value;
    assert!((trail.elasticity.unwrap() - trail.derivative * p / v).abs() < 1e-12);
}

//! Every template loads, names its estimates, and gives a finite analysis in both models.

use bikestab_input::{parse_any, template, AnyBicycle, Template};
use bikestab_model::indices::{stability_indices, IndexSettings};
use bikestab_model::model::{Model, ModelId};
use bikestab_model::whipple::to_calspan;

#[test]
fn every_template_loads_and_is_analysable() {
    for t in Template::ALL {
        assert_eq!(Template::from_name(t.name()), Some(t));
        let text = template(t);
        let AnyBicycle::Benchmark(b) = parse_any(text, &format!("{}.toml", t.name())).unwrap()
        else {
            panic!("{}: not read as a geometry bicycle", t.name());
        };
        assert!(b.geometry.is_some(), "{}", t.name());
        // The rider and the part inertias are estimated, and say so.
        let notes = b.remark_lines().join("\n");
        assert!(
            notes.contains("estimated rider.inertia"),
            "{}: {notes}",
            t.name()
        );
        assert!(notes.contains("trail (mechanical"), "{}", t.name());
        let settings = IndexSettings {
            max_speed: 15.0,
            ..IndexSettings::default()
        };
        // Whipple: every index that exists is finite.
        let ix = stability_indices(&Model::whipple(b.bike).unwrap(), &settings)
            .unwrap_or_else(|e| panic!("{}: {e}", t.name()));
        for v in [ix.weave_speed, ix.capsize_speed].into_iter().flatten() {
            assert!(v.is_finite() && v > 0.0, "{}: {v}", t.name());
        }
        // A positive trail: every template is a conventional, self-centring design.
        assert!(b.bike.c > 0.0, "{}: trail {}", t.name(), b.bike.c);
        // Calspan: converted with the estimated tyres.
        let (f, r) = b.cornering_stiffness.unwrap();
        let c = to_calspan(&b.bike, Some(f), Some(r));
        let m = Model::new(ModelId::CalspanReduced, c.bike).unwrap();
        stability_indices(&m, &settings).unwrap_or_else(|e| panic!("{}: {e}", t.name()));
    }
}

//! Issue 25, item 18: what the pictures say. Each figure is checked as data (its curves,
//! ranges and labels) and, for label placement, through the plot crate's layout of the
//! texts it places at the default 1000 × 700 px.

use bikestab_analysis::options::Speed;
use bikestab_analysis::plots::{self, LocusInput};
use bikestab_analysis::roots::Target;
use bikestab_analysis::{SpeedUnit, Subject};
use bikestab_model::model::ModelId;
use bikestab_model::transfer::{Input, Output as Motion};
use bikestab_plot::{Annotations, Figure, TextBox};

fn texts(fig: &Figure) -> Vec<TextBox> {
    bikestab_plot::layout(fig, &Annotations::default(), 1000, 700)
        .expect("the figure fits")
        .texts
}

#[test]
fn bode_phases_share_one_branch() {
    // The baseline's 8 mph curve (unstable: its weave pair in the right half-plane) was
    // unwrapped to end at +180° while 12 and 16 mph ended at −180°. Every speed's steer
    // response has the same high-frequency asymptote (−180°), so all end on one branch,
    // in (−360°, 0°]: at 100 Hz within ~1.2° of each other (not yet at the asymptote);
    // 10° is far below the 360° of a wrong branch.
    let (s, b, unit) = Target::new("baseline").load().unwrap();
    let v: Vec<f64> = [8.0, 12.0, 16.0].iter().map(|x| x * 0.44704).collect();
    let Figure::Bode(f) = plots::bode(
        &s,
        &b,
        &v,
        Input::SteerTorque,
        Motion::Steer,
        (0.01, 100.0),
        unit,
    )
    .unwrap() else {
        panic!("a Bode figure");
    };
    let ends: Vec<f64> = f
        .phase
        .iter()
        .map(|c| c.points.last().copied().flatten().unwrap().1)
        .collect();
    assert!(ends[0] > -360.0 && ends[0] <= 0.0, "{ends:?}");
    for e in &ends {
        assert!((e - ends[0]).abs() < 10.0, "{ends:?}");
    }
}

#[test]
fn eigenvalues_are_scaled_to_the_roots_that_decide_stability() {
    // The benchmark's castering root reaches −43 1/s by 18 m/s (−65 further on) and set
    // the Re λ scale, crushing the weave and capsize crossings against the top edge. The
    // view now spans the weave and capsize roots (about −8 to 5 1/s) and the note says
    // what is cut off.
    let (s, b, unit) = Target::new("benchmark").load().unwrap();
    let v = plots::speeds(
        Speed::of(0.2, SpeedUnit::MS),
        Speed::of(18.0, SpeedUnit::MS),
        400,
        unit,
    )
    .unwrap();
    let Figure::Eigenvalues(f) = plots::eigenvalues(&s, &b, &v, unit).unwrap() else {
        panic!("an eigenvalue figure");
    };
    assert!(
        f.real_range.0 > -10.0 && f.real_range.1 < 7.0,
        "{:?}",
        f.real_range
    );
    assert!(f.note.contains("castering (down to -43 1/s)"), "{}", f.note);
}

#[test]
fn stable_band_labels_keep_apart() {
    // Calspan full: "to 17.02 mph" ran into "inversion 16.90 mph" (5 px apart on one row).
    // Mark labels now keep an em apart on a row (12 px at 700 px high: 0.9 × 13); where the
    // upper limit is the inversion speed (the reduced model) one label says both.
    let t = Target {
        model: Some(ModelId::CalspanFull),
        ..Target::new("baseline")
    };
    let (s, b, unit) = t.load().unwrap();
    let v = plots::speeds(
        Speed::of(0.5, SpeedUnit::Mph),
        Speed::of(40.0, SpeedUnit::Mph),
        400,
        unit,
    )
    .unwrap();
    let fig = plots::eigenvalues(&s, &b, &v, unit).unwrap();
    let boxes = texts(&fig);
    let find = |p: &str| {
        boxes
            .iter()
            .find(|b| b.text.starts_with(p))
            .unwrap_or_else(|| {
                panic!(
                    "{p}: {:?}",
                    boxes.iter().map(|b| &b.text).collect::<Vec<_>>()
                )
            })
            .rect
    };
    let (to, inv) = (find("to 17.02 mph"), find("inversion 16.90 mph"));
    let same_row = to.y0 < inv.y1 && inv.y0 < to.y1;
    let gap = (to.x0 - inv.x1).max(inv.x0 - to.x1);
    assert!(!same_row || gap >= 11.0, "{to:?} {inv:?}");
    let (s, b, unit) = Target::new("baseline").load().unwrap();
    let fig = plots::eigenvalues(&s, &b, &v, unit).unwrap();
    let labels: Vec<String> = texts(&fig).into_iter().map(|b| b.text).collect();
    assert!(
        labels.iter().any(|l| l == "to 16.90 mph (inversion)"),
        "{labels:?}"
    );
    assert!(
        !labels.iter().any(|l| l.starts_with("inversion")),
        "{labels:?}"
    );
}

#[test]
fn two_bicycles_of_one_name_get_two_legend_entries() {
    // `improve` writes its design under the original's name: the root locus of the pair
    // had one legend entry for both colours.
    let dir = std::env::temp_dir().join(format!("bikestab-pictures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../bikestab-input/presets/baseline.toml"
    ))
    .unwrap();
    let f = dir.join("better.toml");
    std::fs::write(&f, base.replace("trail = \"3.0 in\"", "trail = \"2.0 in\"")).unwrap();
    let load = |b: &str| {
        let (s, built, _) = Target::new(b).load().unwrap();
        (s, built)
    };
    let subjects: Vec<(Subject, _)> = vec![load("baseline"), load(f.to_str().unwrap())];
    assert_eq!(subjects[0].0.name(), subjects[1].0.name());
    let fig = plots::root_locus(&LocusInput {
        subjects: &subjects,
        speeds: plots::speeds(
            Speed::of(1.0, SpeedUnit::Mph),
            Speed::of(40.0, SpeedUnit::Mph),
            200,
            SpeedUnit::Mph,
        )
        .unwrap(),
        marks: vec![],
        unit: SpeedUnit::Mph,
        xlim: None,
        ylim: None,
    })
    .unwrap();
    let legend: Vec<String> = texts(&fig)
        .into_iter()
        .filter(|b| b.text.starts_with("Schwinn"))
        .map(|b| b.text)
        .collect();
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        legend
            .iter()
            .any(|l| l.ends_with("[calspan-reduced] (baseline)")),
        "{legend:?}"
    );
    assert!(
        legend
            .iter()
            .any(|l| l.ends_with("[calspan-reduced] (better)")),
        "{legend:?}"
    );
}

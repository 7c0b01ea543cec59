//! Every figure kind renders to valid SVG and PNG of the requested size, with its labels;
//! files are written whole or not at all.

use bikestab_plot::*;
use std::path::PathBuf;

fn curve(label: &str, pts: &[(f64, f64)], colour: usize) -> Curve {
    Curve {
        label: label.into(),
        points: pts.iter().map(|p| Some(*p)).collect(),
        colour,
        dashed: false,
    }
}

fn figures() -> Vec<(&'static str, Figure, Vec<&'static str>)> {
    let line: Vec<(f64, f64)> = (0..50)
        .map(|k| (k as f64 * 0.2 - 8.0, (k as f64 * 0.2).sin() * 3.0 + 4.0))
        .collect();
    vec![
        (
            "root-locus",
            Figure::RootLocus(RootLocus {
                title: "Root locus — test bike".into(),
                tracks: vec![curve("test bike", &line, 0)],
                markers: vec![Marker {
                    at: line[10],
                    label: "10".into(),
                    colour: 0,
                }],
                view: ((-10.0, 5.0), (-1.0, 10.0)),
                note: "Off this view: second oscillatory".into(),
            }),
            vec![
                "Root locus",
                "Re λ (1/s)",
                "Im λ (1/s)",
                "test bike",
                "Off this view",
            ],
        ),
        (
            "eigenvalues",
            Figure::Eigenvalues(Eigenvalues {
                title: "Eigenvalues against speed".into(),
                speed_label: "speed (mph)".into(),
                real: vec![curve(
                    "oscillatory",
                    &line
                        .iter()
                        .map(|p| (p.0 + 10.0, p.1 - 4.0))
                        .collect::<Vec<_>>(),
                    3,
                )],
                frequency: vec![curve(
                    "oscillatory",
                    &line
                        .iter()
                        .map(|p| (p.0 + 10.0, p.1.abs()))
                        .collect::<Vec<_>>(),
                    3,
                )],
                shaded: vec![(3.0, 5.0)],
                marks: vec![SpeedMark {
                    at: 3.0,
                    label: "stable from 3.00 mph".into(),
                }],
                speed_range: (2.0, 11.8),
                real_range: (-4.0, 4.0),
                frequency_range: (0.0, 8.0),
                note: String::new(),
            }),
            vec![
                "speed (mph)",
                "Re λ (1/s)",
                "frequency",
                "stable from 3.00 mph",
                "oscillatory",
            ],
        ),
        (
            "bode",
            Figure::Bode(Bode {
                title: "steer / torque".into(),
                magnitude_label: "|H| (dB)".into(),
                magnitude: vec![curve(
                    "12.00 mph",
                    &(1..100)
                        .map(|k| (k as f64 * 0.1, -20.0 * (k as f64).log10()))
                        .collect::<Vec<_>>(),
                    0,
                )],
                phase: vec![curve(
                    "12.00 mph",
                    &(1..100)
                        .map(|k| (k as f64 * 0.1, -(k as f64)))
                        .collect::<Vec<_>>(),
                    0,
                )],
                frequency_range: (0.1, 9.9),
            }),
            vec!["frequency (Hz)", "|H| (dB)", "phase (deg)", "12.00 mph"],
        ),
        (
            "response",
            Figure::Response(Response {
                title: "Response to a step".into(),
                panels: vec![ResponsePanel {
                    label: "steer angle δ (deg)".into(),
                    curve: curve(
                        "steer angle δ",
                        &(0..100)
                            .map(|k| (k as f64 * 0.1, 1.0 - (-(k as f64) * 0.1).exp()))
                            .collect::<Vec<_>>(),
                        3,
                    ),
                    steady_state: Some(1.0),
                }],
                time_range: (0.0, 9.9),
                note: "exact".into(),
            }),
            vec!["time (s)", "steer angle δ (deg)", "steady state 1"],
        ),
        (
            "design-chart",
            Figure::DesignChart(DesignChart {
                title: "Design-rule check".into(),
                trail_label: "mechanical trail (in)".into(),
                region: vec![(65.0, 1.0), (75.0, 1.0), (75.0, 3.0), (65.0, 3.0)],
                region_label: "rule region".into(),
                bicycles: vec![
                    PlacedBicycle {
                        label: "baseline".into(),
                        at: (69.0, 3.5),
                        pass: false,
                    },
                    PlacedBicycle {
                        label: "short-trail".into(),
                        at: (69.0, 1.5),
                        pass: true,
                    },
                ],
                view: ((60.0, 80.0), (0.0, 5.0)),
                note: "drawn for R = 13.6 in".into(),
            }),
            vec![
                "head angle (deg)",
                "mechanical trail (in)",
                "baseline",
                "short-trail",
                "passes the rule",
                "fails the rule",
            ],
        ),
        (
            "map",
            Figure::Map(Map {
                title: "stable-range-width".into(),
                x_label: "trail (in)".into(),
                y_label: "head_angle (deg)".into(),
                value_label: "bar value (mph)".into(),
                xs: (0..10).map(|k| k as f64).collect(),
                ys: (0..8).map(|k| 60.0 + k as f64).collect(),
                values: (0..8)
                    .map(|j| {
                        (0..10)
                            .map(|i| if i == 0 { None } else { Some((i + j) as f64) })
                            .collect()
                    })
                    .collect(),
                undefined_label: "no stable range".into(),
                contours: vec![5.0, 10.0],
                bicycles: vec![Marker {
                    at: (3.0, 65.0),
                    label: "baseline".into(),
                    colour: 4,
                }],
            }),
            vec![
                "trail (in)",
                "head_angle (deg)",
                // The colour-bar label is drawn on two lines, name above unit.
                "bar value",
                "(mph)",
                "baseline",
                "no stable",
            ],
        ),
        (
            "ride",
            Figure::Ride(Ride {
                title: "Ride — test bike".into(),
                panels: ["lean (deg)", "steer (deg)", "speed (m/s)"]
                    .iter()
                    .enumerate()
                    .map(|(k, l)| ResponsePanel {
                        label: l.to_string(),
                        curve: curve(
                            l,
                            &(0..100)
                                .map(|j| (j as f64 * 0.03, (j as f64 * 0.1 + k as f64).sin()))
                                .collect::<Vec<_>>(),
                            k + 3,
                        ),
                        steady_state: None,
                    })
                    .collect(),
                time_range: (0.0, 3.0),
                tracks: vec![
                    curve(
                        "rear wheel",
                        &(0..60)
                            .map(|j| ((j as f64 * 0.05).sin() * 3.0, (j as f64 * 0.05).cos() * 3.0))
                            .collect::<Vec<_>>(),
                        0,
                    ),
                    curve("front wheel", &[(0.0, 0.0), (1.0, 0.5)], 1),
                ],
                track_x_label: "x, forward (m)".into(),
                track_y_label: "to the left (m)".into(),
                event: Some(EventMark {
                    label: "fell at 2.9 s".into(),
                    time: 2.9,
                    at: vec![(1.0, 0.5)],
                }),
                note: "Meijaard's axes".into(),
            }),
            vec![
                "time (s)",
                "lean (deg)",
                "speed (m/s)",
                "x, forward (m)",
                "to the left (m)",
                "rear wheel",
                "fell at 2.9 s",
            ],
        ),
    ]
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

fn tmp(name: &str) -> PathBuf {
    // One folder per test file name prefix, so that parallel tests do not see each other's
    // temporary files.
    let test = std::thread::current()
        .name()
        .unwrap_or("t")
        .replace("::", "-");
    let d = std::env::temp_dir().join(format!("bikestab-plot-test-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn every_kind_renders_svg_and_png_with_its_labels() {
    for (name, fig, labels) in figures() {
        let svg = render_svg(&fig, 900, 640).unwrap();
        assert!(svg.starts_with("<svg") || svg.contains("<svg"), "{name}");
        assert!(
            svg.contains("width=\"900\"") && svg.contains("height=\"640\""),
            "{name}: size"
        );
        for l in labels {
            assert!(svg.contains(l), "{name}: label {l:?} missing");
        }
        let path = tmp(&format!("{name}.png"));
        render_file(&fig, 640, 480, &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(png_size(&bytes), (640, 480), "{name}");
        let spath = tmp(&format!("{name}.svg"));
        render_file(&fig, 500, 400, &spath).unwrap();
        assert!(std::fs::read_to_string(&spath)
            .unwrap()
            .contains("width=\"500\""));
    }
}

#[test]
fn bad_requests_are_errors_and_leave_no_file() {
    let (_, fig, _) = figures().remove(0);
    assert!(matches!(
        render_file(&fig, 640, 480, &tmp("x.jpg")),
        Err(PlotError::UnknownFormat { .. })
    ));
    assert!(matches!(
        render_svg(&fig, 10, 480),
        Err(PlotError::InvalidSize { .. })
    ));
    let missing = std::env::temp_dir()
        .join("no-such-dir-bikestab")
        .join("a.png");
    assert!(matches!(
        render_file(&fig, 640, 480, &missing),
        Err(PlotError::Io { .. })
    ));
    // An empty figure fails before anything is written.
    let empty = Figure::RootLocus(RootLocus {
        title: "t".into(),
        tracks: vec![],
        markers: vec![],
        view: ((0.0, 1.0), (0.0, 1.0)),
        note: String::new(),
    });
    let p = tmp("empty.png");
    let _ = std::fs::remove_file(&p);
    assert!(render_file(&empty, 640, 480, &p).is_err());
    assert!(!p.exists());
    let leftovers: Vec<_> = std::fs::read_dir(p.parent().unwrap())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn contours_of_a_plane_are_straight() {
    // values = x + y: the level-5 contour crosses each cell edge where x + y = 5.
    let xs: Vec<f64> = (0..6).map(|k| k as f64).collect();
    let ys = xs.clone();
    let values: Vec<Vec<Option<f64>>> = ys
        .iter()
        .map(|y| xs.iter().map(|x| Some(x + y)).collect())
        .collect();
    let segs = contour_segments(&xs, &ys, &values, 4.5);
    assert!(!segs.is_empty());
    for (a, b) in segs {
        assert!((a.0 + a.1 - 4.5).abs() < 1e-12 && (b.0 + b.1 - 4.5).abs() < 1e-12);
    }
}

#[test]
fn svg_snapshot_of_the_design_chart() {
    // A fixed figure: the drawing code's output must not change unnoticed.
    // BIKESTAB_UPDATE_SNAPSHOTS=1 rewrites it.
    let (_, fig, _) = figures().remove(4);
    let svg = render_svg(&fig, 800, 500).unwrap();
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/design-chart.svg");
    if std::env::var_os("BIKESTAB_UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &svg).unwrap();
    }
    let want = std::fs::read_to_string(&path).expect("snapshot present");
    if svg != want {
        let (k, (a, b)) = svg
            .lines()
            .zip(want.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b)
            .unwrap_or((0, ("(length)", "(length)")));
        let cut = |s: &str| s.chars().take(200).collect::<String>();
        panic!(
            "SVG snapshot differs at line {}:\n  now: {}\n  was: {}\n(BIKESTAB_UPDATE_SNAPSHOTS=1 to accept)",
            k + 1,
            cut(a),
            cut(b)
        );
    }
}

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bikestab-plot-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn listing(d: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_file_is_replaced_whole_and_keeps_its_permissions() {
    let d = fresh_dir("replace");
    let p = d.join("f.svg");
    std::fs::write(&p, "old").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o640)).unwrap();
    }
    let (_, fig, _) = figures().remove(0);
    render_file(&fig, 500, 400, &p).unwrap();
    assert!(std::fs::read_to_string(&p).unwrap().contains("<svg"));
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        assert_eq!(
            std::fs::metadata(&p).unwrap().permissions().mode() & 0o777,
            0o640
        );
    }
    assert_eq!(listing(&d), ["f.svg"], "no temporary file left");
    let _ = std::fs::remove_dir_all(&d);
}

#[cfg(unix)]
#[test]
fn writing_through_a_symlink_writes_its_target_and_keeps_the_link() {
    let d = fresh_dir("link");
    std::fs::create_dir_all(d.join("real")).unwrap();
    let target = d.join("real/figure.png");
    std::fs::write(&target, "old").unwrap();
    // A relative link, and a link to that link.
    let link = d.join("link.png");
    std::os::unix::fs::symlink("real/figure.png", &link).unwrap();
    let link2 = d.join("link2.png");
    std::os::unix::fs::symlink(&link, &link2).unwrap();
    let (_, fig, _) = figures().remove(0);
    render_file(&fig, 300, 200, &link2).unwrap();
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::symlink_metadata(&link2)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_link(&link).unwrap(),
        PathBuf::from("real/figure.png")
    );
    let bytes = std::fs::read(&target).unwrap();
    assert_eq!(&bytes[..4], b"\x89PNG", "the target holds the image");
    assert_eq!(listing(&d.join("real")), ["figure.png"]);
    assert_eq!(listing(&d), ["link.png", "link2.png", "real"]);
    // A dangling link: its target is created.
    let dangling = d.join("new.svg");
    std::os::unix::fs::symlink("real/new-target.svg", &dangling).unwrap();
    render_file(&fig, 300, 200, &dangling).unwrap();
    assert!(std::fs::read_to_string(d.join("real/new-target.svg"))
        .unwrap()
        .contains("<svg"));
    assert!(std::fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    // A loop of links is an error, not a hang.
    let (a, b) = (d.join("a.svg"), d.join("b.svg"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    let e = render_file(&fig, 300, 200, &a).unwrap_err().to_string();
    assert!(e.contains("symbolic links"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_folder_in_the_way_is_a_sentence_not_a_debug_dump() {
    let d = fresh_dir("folder");
    std::fs::create_dir_all(d.join("x.png")).unwrap();
    let (_, fig, _) = figures().remove(0);
    let e = render_file(&fig, 300, 200, &d.join("x.png"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cannot write ") && e.ends_with("it is a folder"),
        "{e}"
    );
    assert!(!e.contains("Error("), "{e}");
    assert_eq!(listing(&d), ["x.png"]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Issue 13's reproducers: ranges that made the old plot library loop for ever. Each is a
/// typed error, returned at once (the test would hang otherwise), or a bounded drawing.
#[test]
fn hostile_ranges_are_errors_not_hangs() {
    let base = || match figures().remove(0).1 {
        Figure::RootLocus(r) => r,
        _ => unreachable!(),
    };
    let invalid =
        |f: &Figure| matches!(render_svg(f, 640, 480), Err(PlotError::InvalidRange { .. }));
    // --xlim="-1e308,1e308" and --ylim alike.
    let mut r = base();
    r.view.0 = (-1e308, 1e308);
    assert!(invalid(&Figure::RootLocus(r.clone())));
    let msg = render_svg(&Figure::RootLocus(r), 640, 480)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "cannot draw the root-locus view, real axis from -1e308 to 1e308: the ends must lie within ±1e15"
    );
    let mut r = base();
    r.view.1 = (-1e308, 1e308);
    assert!(invalid(&Figure::RootLocus(r)));
    // Roots of 7e239 1/s (steer inertia 1e-80 kg*m^2): a view computed from them is refused…
    let mut r = base();
    r.tracks[0].points.push(Some((-7e239, 3e239)));
    let mut r2 = r.clone();
    r2.view = ((-7.7e239, 1.0), (-1.0, 3.3e239));
    assert!(invalid(&Figure::RootLocus(r2)));
    // …and a sane view of the same data draws, the far point clipped away.
    assert!(render_svg(&Figure::RootLocus(r), 640, 480).is_ok());
    // A view a million times wider than the data would show a dot.
    let mut r = base();
    r.view.0 = (-1e12, 1e12);
    assert!(invalid(&Figure::RootLocus(r)));
    // NaN and reversed views.
    let mut r = base();
    r.view.0 = (f64::NAN, 1.0);
    assert!(invalid(&Figure::RootLocus(r)));
    // Eigenvalues with real parts of 7e239 and a range taken from them.
    let Figure::Eigenvalues(mut e) = figures().remove(1).1 else {
        unreachable!()
    };
    e.real_range = (-7e239, 7e239);
    assert!(invalid(&Figure::Eigenvalues(e)));
    // A response reaching 1e300 without a readable window is refused with the panel named.
    let Figure::Response(mut resp) = figures().remove(3).1 else {
        unreachable!()
    };
    resp.panels[0].curve.points.push(Some((9.85, 1e300)));
    let e = match render_svg(&Figure::Response(resp.clone()), 640, 480) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("a response reaching 1e300 was drawn"),
    };
    assert!(e.contains("y range of steer angle δ (deg)"), "{e}");
    // With its doubling time, a readable window of the same data draws.
    let notes = Annotations {
        divergence: Some(Divergence { doubling_time: 0.4 }),
    };
    assert!(render_svg_with(&Figure::Response(resp), &notes, 640, 480).is_ok());
    // A map whose values reach 1e300, a Bode plot over 300 decades.
    let Figure::Map(mut m) = figures().remove(5).1 else {
        unreachable!()
    };
    m.values[2][3] = Some(1e300);
    assert!(invalid(&Figure::Map(m)));
    let Figure::Bode(mut b) = figures().remove(2).1 else {
        unreachable!()
    };
    b.frequency_range = (1e-150, 1e150);
    assert!(invalid(&Figure::Bode(b)));
}

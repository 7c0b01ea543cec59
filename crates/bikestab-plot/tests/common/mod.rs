//! Fixed figures for the rendering tests: synthetic data shaped like the real figures (and
//! their flaws of issue 14: crowded marks, legends over data, diverging responses,
//! undefined map cells). No physics: the numbers are made up to exercise the layout.
#![allow(dead_code)]

pub use bikestab_plot::*;

pub fn curve(label: &str, pts: &[(f64, f64)], colour: usize) -> Curve {
    Curve {
        label: label.into(),
        points: pts.iter().map(|p| Some(*p)).collect(),
        colour,
        dashed: false,
    }
}

fn speeds(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Eigenvalues against speed with the stable band's three marks close together
/// ("to 17.02 mph", "inversion 16.90 mph") and data in every corner of the upper panel.
pub fn eigenvalues() -> Figure {
    let v = speeds(0.5, 40.0, 160);
    let weave_real: Vec<(f64, f64)> = v
        .iter()
        .filter(|s| **s >= 2.3)
        .map(|&s| (s, -0.55 * (s - 10.9) + 0.0085 * (s - 10.9).powi(2)))
        .collect();
    let two_real: Vec<(f64, f64)> = v
        .iter()
        .filter(|s| **s <= 2.3)
        .flat_map(|&s| [(s, 5.0 - 0.6 * s)])
        .collect();
    let capsize: Vec<(f64, f64)> = v
        .iter()
        .map(|&s| {
            (
                s,
                -3.0 * (-(s - 0.5) / 9.0).exp()
                    + 0.03 * (s - 16.9).min(0.0).abs() * 0.0
                    + 0.012 * (s - 16.9),
            )
        })
        .collect();
    let fast: Vec<(f64, f64)> = v
        .iter()
        .filter(|s| **s <= 23.5)
        .map(|&s| (s, -6.0 - 0.3 * s - 0.0011 * s.powi(3)))
        .collect();
    let second: Vec<(f64, f64)> = v
        .iter()
        .filter(|s| **s >= 23.5)
        .map(|&s| (s, -26.3 + 0.62 * (s - 23.5)))
        .collect();
    let weave_f: Vec<(f64, f64)> = v
        .iter()
        .filter(|s| **s >= 2.3)
        .map(|&s| {
            (
                s,
                0.55 + 0.0021 * (s - 8.0).powi(2) * (s - 8.0).signum() * (s > 8.0) as i32 as f64
                    + 0.002 * s,
            )
        })
        .collect();
    let second_f: Vec<(f64, f64)> = v
        .iter()
        .filter(|s| **s >= 23.5)
        .map(|&s| (s, 4.3 - 0.006 * (s - 23.5)))
        .collect();
    let real = vec![
        curve("oscillatory (as two real roots)", &two_real, 1),
        curve("oscillatory", &weave_real, 3),
        curve("capsize", &capsize, 4),
        curve("fast real", &fast, 2),
        curve("second oscillatory", &second, 5),
    ];
    let frequency = vec![
        curve("oscillatory", &weave_f, 3),
        curve("second oscillatory", &second_f, 5),
    ];
    Figure::Eigenvalues(Eigenvalues {
        title: "Eigenvalues against speed — Schwinn Suburban, 22 in (Calspan Table 6) — model calspan-full".into(),
        speed_label: "speed (mph)".into(),
        real,
        frequency,
        shaded: vec![(10.9, 17.02)],
        marks: vec![
            SpeedMark { at: 10.9, label: "stable from 10.90 mph".into() },
            SpeedMark { at: 17.02, label: "to 17.02 mph".into() },
            SpeedMark { at: 16.9, label: "inversion 16.90 mph".into() },
            SpeedMark { at: 35.01, label: "onset 35.01 mph (3.80 Hz)".into() },
        ],
        speed_range: (0.5, 40.0),
        real_range: (-28.0, 6.0),
        frequency_range: (0.0, 4.6),
        note: "Shaded: every root stable. Colours follow the modes (identified by continuity); frequencies are |λ|/2π of the complex roots.".into(),
    })
}

/// Root locus of two bicycles with long names; the capsize marks at 10, 20 and 30 mph fall
/// on one spot near the origin.
pub fn root_locus() -> Figure {
    let mut tracks = Vec::new();
    let mut markers = Vec::new();
    for (b, name) in [
        "Schwinn Suburban, 22 in (Calspan Table 6) [calspan-full]",
        "Suburban, trail 1 in (Calspan configuration 2) [calspan-full]",
    ]
    .iter()
    .enumerate()
    {
        let k = 1.0 + 0.25 * b as f64;
        let weave = |s: f64| (3.0 - 0.45 * k * s + 0.004 * s * s, 1.2 + 0.55 * s / k);
        let capsize = |s: f64| (-2.5 * (-(s) / (3.0 * k)).exp() + 0.002 * s, 0.0);
        let v = speeds(2.0, 40.0, 120);
        tracks.push(curve(
            name,
            &v.iter().map(|s| weave(*s)).collect::<Vec<_>>(),
            b,
        ));
        tracks.push(curve(
            name,
            &v.iter().map(|s| capsize(*s)).collect::<Vec<_>>(),
            b,
        ));
        for s in [10.0, 20.0, 30.0] {
            for p in [weave(s), capsize(s)] {
                markers.push(Marker {
                    at: p,
                    label: format!("{s:.0}"),
                    colour: b,
                });
            }
        }
    }
    Figure::RootLocus(RootLocus {
        title: "Root locus — Schwinn Suburban, 22 in (Calspan Table 6) vs Suburban, trail 1 in (Calspan configuration 2) — model calspan-full".into(),
        tracks,
        markers,
        view: ((-16.0, 3.6), (-1.2, 24.0)),
        note: "Speeds 2.00 mph to 40.00 mph; arrows point toward increasing speed; circles mark 10.00 mph, 20.00 mph, 30.00 mph.\nOff this view (use --xlim/--ylim): fast real (Re λ down to -363 1/s)".into(),
    })
}

/// A step response that diverges: ±4e7 deg after 10 s unless a readable window is drawn.
pub fn diverging_response() -> Figure {
    let t = speeds(0.0, 10.0, 500);
    let panels = [
        ("steer angle δ", "deg", 3),
        ("roll angle φ", "deg", 4),
        ("yaw rate r", "deg/s", 2),
        ("sideslip β", "deg", 5),
    ]
    .iter()
    .enumerate()
    .map(|(k, (name, unit, c))| {
        let a = 0.4 * (k as f64 + 1.0);
        let pts: Vec<(f64, f64)> = t
            .iter()
            .map(|&s| (s, a * (1.0 - (1.75 * s).exp() * (3.2 * s + k as f64).cos())))
            .collect();
        ResponsePanel {
            label: format!("{name} ({unit})"),
            curve: curve(name, &pts, *c),
            steady_state: None,
        }
    })
    .collect();
    Figure::Response(Response {
        title: "Response to a step of 1 N*m steer torque — Schwinn Suburban, 22 in (Calspan Table 6) at 8.00 mph — model calspan-full".into(),
        panels,
        time_range: (0.0, 10.0),
        note: "Computed exactly by partial fractions of the transfer functions (no time stepping).".into(),
    })
}

/// The doubling time of [`diverging_response`]: ln 2 / 1.75 s.
pub fn diverging_annotations() -> Annotations {
    Annotations {
        divergence: Some(Divergence {
            doubling_time: std::f64::consts::LN_2 / 1.75,
        }),
    }
}

/// A stable step response with a steady state.
pub fn stable_response() -> Figure {
    let t = speeds(0.0, 6.0, 300);
    let pts: Vec<(f64, f64)> = t
        .iter()
        .map(|&s| (s, -12.1 * (1.0 - (-0.7 * s).exp() * (4.0 * s).cos())))
        .collect();
    Figure::Response(Response {
        title: "Response to a step of 1 N*m steer torque — Schwinn Suburban, 22 in (Calspan Table 6) at 14.00 mph — model calspan-reduced".into(),
        panels: vec![ResponsePanel { label: "steer angle δ (deg)".into(), curve: curve("steer angle δ", &pts, 3), steady_state: Some(-12.1) }],
        time_range: (0.0, 6.0),
        note: "Computed exactly by partial fractions of the transfer functions (no time stepping).".into(),
    })
}

pub fn bode() -> Figure {
    let f: Vec<f64> = (0..200)
        .map(|k| 0.05 * (400.0f64).powf(k as f64 / 199.0))
        .collect();
    let mut magnitude = Vec::new();
    let mut phase = Vec::new();
    for (k, v) in [8.0, 12.0, 16.0].iter().enumerate() {
        let f0 = 0.4 + 0.04 * v;
        let z = 0.1 + 0.02 * v;
        let m: Vec<(f64, f64)> = f
            .iter()
            .map(|&x| {
                let r = x / f0;
                (
                    x,
                    20.0 - 10.0 * ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2)).log10(),
                )
            })
            .collect();
        let p: Vec<(f64, f64)> = f
            .iter()
            .map(|&x| {
                let r = x / f0;
                (x, -(2.0 * z * r).atan2(1.0 - r * r).to_degrees())
            })
            .collect();
        let label = format!("{v:.2} mph");
        magnitude.push(curve(&label, &m, k));
        phase.push(curve(&label, &p, k));
    }
    Figure::Bode(Bode {
        title: "steer angle δ / steer torque T — Schwinn Suburban, 22 in (Calspan Table 6) — model calspan-full".into(),
        magnitude_label: "|H| (dB re 1 rad/(N*m))".into(),
        magnitude,
        phase,
        frequency_range: (0.05, 20.0),
    })
}

/// The design chart with five bicycles close together.
pub fn design_chart() -> Figure {
    let b = |l: &str, h: f64, t: f64, pass: bool| PlacedBicycle {
        label: l.into(),
        at: (h, t),
        pass,
    };
    Figure::DesignChart(DesignChart {
        title: "Design-rule check: head angle × trail".into(),
        trail_label: "mechanical trail (in)".into(),
        region: vec![(66.0, 1.2), (74.0, 1.6), (74.0, 3.13), (66.0, 2.4)],
        region_label: "ISO 4210-2 Annex A region".into(),
        bicycles: vec![
            b("baseline", 69.0, 2.29, true),
            b("short-trail", 69.0, 1.0, false),
            b("long-trail", 69.0, 3.6, false),
            b("steep-head", 71.0, 2.45, true),
            b("shallow-head", 67.0, 2.1, true),
        ],
        view: ((64.0, 76.0), (0.0, 4.1)),
        note: "Region: ISO 4210-2 Annex A; drawn for R = 13.60 in (Schwinn Suburban, 22 in (Calspan Table 6)). The ISO region scales with the wheel radius.".into(),
    })
}

/// A map with a band of undefined cells, zero-valued cells beside it, round contour levels
/// and bicycles at the edges.
pub fn map() -> Figure {
    let xs: Vec<f64> = speeds(0.5, 5.0, 40);
    let ys: Vec<f64> = speeds(60.0, 80.0, 30);
    let values: Vec<Vec<Option<f64>>> = ys
        .iter()
        .map(|y| {
            xs.iter()
                .map(|x| {
                    let w = 2.6 * (x - 0.95) * (1.0 + (y - 70.0) / 40.0);
                    if *x < 0.8 {
                        None
                    } else {
                        Some(w.max(0.0))
                    }
                })
                .collect()
        })
        .collect();
    let (lo, hi) = values
        .iter()
        .flatten()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(*v), a.1.max(*v))
        });
    Figure::Map(Map {
        title: "Width of the stable speed range over trail × head angle — Schwinn Suburban, 22 in (Calspan Table 6) — model calspan-reduced".into(),
        x_label: "trail (in)".into(),
        y_label: "head angle (deg)".into(),
        value_label: "width of the stable speed range (mph)".into(),
        xs,
        ys,
        values,
        undefined_label: "no stable range, or not allowed".into(),
        contours: nice_levels(lo, hi, 6),
        bicycles: vec![
            Marker { at: (3.0, 69.0), label: "baseline".into(), colour: 4 },
            Marker { at: (1.0, 69.0), label: "short-trail".into(), colour: 4 },
            Marker { at: (5.0, 69.0), label: "long-trail".into(), colour: 4 },
        ],
    })
}

/// Every fixture: (name, figure, annotations).
pub fn all() -> Vec<(&'static str, Figure, Annotations)> {
    vec![
        ("eigenvalues", eigenvalues(), Annotations::default()),
        ("root-locus", root_locus(), Annotations::default()),
        (
            "response-diverging",
            diverging_response(),
            diverging_annotations(),
        ),
        ("response-stable", stable_response(), Annotations::default()),
        ("bode", bode(), Annotations::default()),
        ("design-chart", design_chart(), Annotations::default()),
        ("map", map(), Annotations::default()),
    ]
}

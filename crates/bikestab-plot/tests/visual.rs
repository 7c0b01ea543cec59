//! Visual regression: every plot kind, rendered to PNG for fixed inputs, is compared with a
//! committed reference image (`tests/reference/*.png`) by a perceptual difference; and every
//! layout is checked: no text box overlaps another or leaves the canvas.
//!
//! `BIKESTAB_UPDATE_SNAPSHOTS=1` rewrites the references (look at them before committing).

mod common;
use common::*;
use std::path::PathBuf;

const W: u32 = 800;
const H: u32 = 520;

/// A pixel differs when its colour difference ΔE (CIE 1976, L*a*b*), after a 3 × 3 box blur
/// of both images, exceeds this. Blurring first averages away sub-pixel anti-aliasing noise
/// (a glyph edge shifted by a fraction of a pixel gives ΔE of a few units); 10 is a
/// difference a reader sees at a glance.
const DELTA_E: f64 = 10.0;
/// The share of differing pixels allowed: 0.01 % (42 px of 800 × 520). The renderer is
/// deterministic (two runs give identical bytes: 0 px differ), so the allowance only absorbs
/// rounding differences of another CPU or compiler at a few edges. Measured: one tick label
/// added or lost changes 0.027 % of the pixels, a speed mark moved by 1.5 mph 0.48 %; every
/// layout regression of that size or larger fails.
const MAX_DIFFERING: f64 = 0.0001;

fn lab(p: [u8; 3]) -> [f64; 3] {
    let lin = |c: u8| {
        let c = c as f64 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let (r, g, b) = (lin(p[0]), lin(p[1]), lin(p[2]));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f64| {
        if t > 0.008856 {
            t.cbrt()
        } else {
            7.787 * t + 16.0 / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

fn pixels(png: &[u8]) -> (u32, u32, Vec<[u8; 3]>) {
    let pm = tiny_skia::Pixmap::decode_png(png).expect("a PNG");
    let px = pm
        .pixels()
        .iter()
        .map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    (pm.width(), pm.height(), px)
}

/// L*a*b* of pixel (x, y) box-blurred 3 × 3 (edges: the pixels that exist).
fn blurred(px: &[[u8; 3]], w: usize, h: usize, x: usize, y: usize) -> [f64; 3] {
    let mut s = [0.0; 3];
    let mut n = 0.0;
    for v in y.saturating_sub(1)..(y + 2).min(h) {
        for u in x.saturating_sub(1)..(x + 2).min(w) {
            let q = lab(px[v * w + u]);
            for k in 0..3 {
                s[k] += q[k];
            }
            n += 1.0;
        }
    }
    [s[0] / n, s[1] / n, s[2] / n]
}

/// The share of pixels whose blurred colours differ by more than [`DELTA_E`]. Only pixels
/// next to a raw difference can differ after blurring, so only those are computed.
fn differing(a: &[u8], b: &[u8]) -> f64 {
    let (wa, ha, pa) = pixels(a);
    let (wb, hb, pb) = pixels(b);
    assert_eq!((wa, ha), (wb, hb), "image sizes differ");
    let (w, h) = (wa as usize, ha as usize);
    let mut near = vec![false; w * h];
    for (i, (p, q)) in pa.iter().zip(&pb).enumerate() {
        if p != q {
            let (x, y) = (i % w, i / w);
            for v in y.saturating_sub(1)..(y + 2).min(h) {
                for u in x.saturating_sub(1)..(x + 2).min(w) {
                    near[v * w + u] = true;
                }
            }
        }
    }
    let n = (0..w * h)
        .filter(|&i| near[i])
        .filter(|&i| {
            let (x, y) = (i % w, i / w);
            let (p, q) = (blurred(&pa, w, h, x, y), blurred(&pb, w, h, x, y));
            let d2: f64 = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum();
            d2.sqrt() > DELTA_E
        })
        .count();
    n as f64 / (w * h) as f64
}

fn reference(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/reference/{name}.png"))
}

#[test]
fn every_plot_kind_matches_its_reference_image() {
    let update = std::env::var_os("BIKESTAB_UPDATE_SNAPSHOTS").is_some();
    let mut failures = Vec::new();
    for (name, fig, notes) in all() {
        let png = render_png(&fig, &notes, W, H).unwrap();
        let path = reference(name);
        if update {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &png).unwrap();
        }
        let want =
            std::fs::read(&path).unwrap_or_else(|_| panic!("reference {} present", path.display()));
        let d = differing(&png, &want);
        println!("{name}: {:.4} % of pixels differ", 100.0 * d);
        if d > MAX_DIFFERING {
            let got = std::env::temp_dir().join(format!("bikestab-plot-{name}-got.png"));
            std::fs::write(&got, &png).unwrap();
            failures.push(format!(
                "{name}: {:.3} % of pixels differ (allowed {:.2} %); the new image is {}",
                100.0 * d,
                100.0 * MAX_DIFFERING,
                got.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{}\n(BIKESTAB_UPDATE_SNAPSHOTS=1 to accept, after looking)",
        failures.join("\n")
    );
}

#[test]
fn the_difference_catches_a_moved_label_and_ignores_nothing_else() {
    // Same figure: no difference at all.
    let fig = eigenvalues();
    let a = render_png(&fig, &Annotations::default(), W, H).unwrap();
    assert_eq!(differing(&a, &a), 0.0);
    // One speed mark (its dashed lines and its label) moved by 1.5 mph: a layout change a
    // reader would see, and the test must see it.
    let Figure::Eigenvalues(mut e) = fig else {
        unreachable!()
    };
    e.marks[3].at -= 1.5;
    let b = render_png(&Figure::Eigenvalues(e), &Annotations::default(), W, H).unwrap();
    let d = differing(&a, &b);
    println!("moved mark: {:.4} % of pixels differ", 100.0 * d);
    assert!(
        d > 2.0 * MAX_DIFFERING,
        "a moved mark changes {:.4} % of pixels",
        100.0 * d
    );
}

#[test]
fn no_text_overlaps_another_or_leaves_the_canvas() {
    for size in [(W, H), (640, 480), (1000, 650), (1600, 1000)] {
        for (name, fig, notes) in all() {
            let l = layout(&fig, &notes, size.0, size.1).unwrap();
            let canvas = Rect::new(0.0, 0.0, size.0 as f64, size.1 as f64);
            for (i, a) in l.texts.iter().enumerate() {
                assert!(
                    canvas.contains(&a.rect),
                    "{name} {size:?}: {:?} leaves the canvas {:?}",
                    a.text,
                    a.rect
                );
                for b in &l.texts[i + 1..] {
                    assert!(
                        !a.rect.overlaps(&b.rect),
                        "{name} {size:?}: {:?} {:?} overlaps {:?} {:?}",
                        a.text,
                        a.rect,
                        b.text,
                        b.rect
                    );
                }
            }
            assert!(
                l.dropped.is_empty(),
                "{name} {size:?}: labels left out: {:?}",
                l.dropped
            );
        }
    }
}

fn texts(fig: &Figure, notes: &Annotations, role: TextRole) -> Vec<String> {
    layout(fig, notes, W, H)
        .unwrap()
        .texts
        .into_iter()
        .filter(|t| t.role == role)
        .map(|t| t.text)
        .collect()
}

#[test]
fn tick_labels_are_round_without_spurious_decimals() {
    let t = texts(&eigenvalues(), &Annotations::default(), TextRole::TickLabel);
    for want in ["5", "10", "40", "0", "-10", "-20"] {
        assert!(t.iter().any(|l| l == want), "{want} missing from {t:?}");
    }
    assert!(
        !t.iter()
            .any(|l| l.ends_with(".0") && l != "0.0" && !l.contains('.')),
        "{t:?}"
    );
    assert!(
        !t.iter().any(|l| l == "5.0" || l == "10.0" || l == "40.0"),
        "{t:?}"
    );
    // Colour-bar ticks of the map: round numbers (2, 4, … here), and the contours' labels too.
    let bar = texts(&map(), &Annotations::default(), TextRole::ColourBar);
    for want in ["0", "2", "4", "12"] {
        assert!(bar.iter().any(|l| l == want), "{want} missing from {bar:?}");
    }
    let contours = texts(&map(), &Annotations::default(), TextRole::Contour);
    assert_eq!(contours, ["2", "4", "6", "8", "10", "12"]);
}

#[test]
fn crowded_marks_get_separate_labels() {
    // The stable band's marks 0.12 mph apart: both labels drawn, apart (checked above for
    // overlap), and the root-locus marks that fall on one spot share one label.
    let marks = texts(&eigenvalues(), &Annotations::default(), TextRole::Mark);
    assert!(
        marks.contains(&"to 17.02 mph".to_string())
            && marks.contains(&"inversion 16.90 mph".to_string()),
        "{marks:?}"
    );
    let labels = texts(
        &root_locus(),
        &Annotations::default(),
        TextRole::MarkerLabel,
    );
    assert!(
        labels.iter().any(|l| l.contains(", ")),
        "coincident marks share a label: {labels:?}"
    );
}

#[test]
fn a_diverging_response_is_drawn_in_a_readable_window_and_says_so() {
    let notes = diverging_annotations();
    let fig = diverging_response();
    let ticks = texts(&fig, &notes, TextRole::TickLabel);
    // Without the window the axis runs to ±4e7; with it, plain numbers.
    assert!(!ticks.iter().any(|l| l.contains('e')), "{ticks:?}");
    let legend = texts(&fig, &notes, TextRole::Legend);
    assert!(
        legend
            .iter()
            .any(|l| l == "diverges (doubles every 0.396 s)"),
        "{legend:?}"
    );
    let note = texts(&fig, &notes, TextRole::Note).join(" ");
    assert!(
        note.contains("doubling every 0.396 s") && note.contains("of 10 s are shown"),
        "{note}"
    );
    // Without the annotation the same data still draw, with powers of ten on the axes.
    let plain = texts(&fig, &Annotations::default(), TextRole::TickLabel);
    assert!(plain.iter().any(|l| l.contains("e7")), "{plain:?}");
}

#[test]
fn the_svg_carries_its_glyphs_and_its_text() {
    let svg = render_svg(&map(), W, H).unwrap();
    // Glyph outlines defined once and placed: no font is needed to view it, and no font is
    // named for drawing (the invisible searchable copy names DejaVu Sans).
    assert!(svg.contains("<defs>") && svg.contains("<use xlink:href=\"#b"));
    assert!(
        svg.contains(">width of the stable speed range (mph)<") || svg.contains(">width of the<")
    );
    assert!(svg.contains(">head angle (deg)<"));
    assert!(!svg.contains("url("), "nothing fetched, no data URL");
    assert_eq!(svg.matches("<svg").count(), 1);
}

#[test]
fn every_allowed_size_draws_cleanly_or_says_it_is_too_small() {
    // 200 px to 8000 px a side are allowed; where the texts cannot fit, the answer is a
    // sentence, never an overlapping picture or a panic.
    for (w, h) in [(200, 200), (8000, 200), (200, 8000), (8000, 8000)] {
        for (name, fig, notes) in all() {
            match layout(&fig, &notes, w, h) {
                Ok(l) => assert!(l
                    .texts
                    .iter()
                    .all(|t| t.rect.x1 <= w as f64 && t.rect.y1 <= h as f64)),
                Err(e @ PlotError::TooSmall { .. }) => {
                    let m = e.to_string();
                    assert!(
                        m.starts_with(&format!("a {w} x {h} px image is too small")),
                        "{m}"
                    );
                }
                Err(e) => panic!("{name} {w}x{h}: {e}"),
            }
        }
    }
}

/// The largest colourfulness (max − min of R, G, B) of the pixels inside a box. Text is
/// black on white, and every grey of the frame, grid and mark lines is neutral: only data
/// drawn underneath (curves, fills, bands, through the legend's 92 % white) tints a pixel.
fn max_chroma(px: &[[u8; 3]], w: usize, r: &Rect) -> u8 {
    let mut m = 0;
    for y in r.y0.ceil() as usize..r.y1.floor() as usize {
        for x in r.x0.ceil() as usize..r.x1.floor() as usize {
            let p = px[y * w + x];
            m = m.max(p.iter().max().unwrap() - p.iter().min().unwrap());
        }
    }
    m
}

#[test]
fn legends_cover_no_data() {
    for (name, fig, notes) in all() {
        let png = render_png(&fig, &notes, W, H).unwrap();
        let (w, _, px) = pixels(&png);
        let l = layout(&fig, &notes, W, H).unwrap();
        for t in l.texts.iter().filter(|t| t.role == TextRole::Legend) {
            let c = max_chroma(&px, w as usize, &t.rect);
            assert!(
                c < 4,
                "{name}: data show under the legend entry {:?} (chroma {c})",
                t.text
            );
        }
    }
    // The check sees data under text: the label inside the shaded stable band is tinted.
    let fig = eigenvalues();
    let png = render_png(&fig, &Annotations::default(), W, H).unwrap();
    let (w, _, px) = pixels(&png);
    let l = layout(&fig, &Annotations::default(), W, H).unwrap();
    let in_band = l
        .texts
        .iter()
        .find(|t| t.text == "inversion 16.90 mph")
        .unwrap();
    assert!(max_chroma(&px, w as usize, &in_band.rect) >= 4);
}

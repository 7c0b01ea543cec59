//! A figure as a list of drawn primitives in pixels, written out as SVG or rasterised to PNG.
//! Both writers draw the same primitives with the same glyph outlines.

use crate::font;
use crate::layout::Rect;
use std::fmt::Write;

/// A colour with opacity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rgba(pub u8, pub u8, pub u8, pub f32);

impl Rgba {
    pub const BLACK: Rgba = Rgba(0, 0, 0, 1.0);
    pub const WHITE: Rgba = Rgba(255, 255, 255, 1.0);
    pub fn grey(v: u8) -> Rgba {
        Rgba(v, v, v, 1.0)
    }
    pub fn alpha(self, a: f32) -> Rgba {
        Rgba(self.0, self.1, self.2, a)
    }
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// A stroke.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Stroke {
    pub colour: Rgba,
    pub width: f64,
    /// Dash and gap lengths (px).
    pub dash: Option<(f64, f64)>,
}

impl Stroke {
    pub fn solid(colour: Rgba, width: f64) -> Stroke {
        Stroke {
            colour,
            width,
            dash: None,
        }
    }
    pub fn dashed(colour: Rgba, width: f64, dash: (f64, f64)) -> Stroke {
        Stroke {
            colour,
            width,
            dash: Some(dash),
        }
    }
}

/// How a text is anchored at its point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum HAlign {
    Left,
    Centre,
    Right,
}

/// Vertical anchoring: the top or bottom of the ink box, or its middle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum VAlign {
    Top,
    Middle,
    Bottom,
}

/// One line of text.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Text {
    pub text: String,
    pub at: (f64, f64),
    pub size: f64,
    pub h: HAlign,
    pub v: VAlign,
    pub colour: Rgba,
    /// Read bottom to top (a y-axis title).
    pub vertical: bool,
    /// A white outline behind the glyphs, for text over colour.
    pub halo: bool,
}

impl Text {
    pub fn new(text: impl Into<String>, at: (f64, f64), size: f64, h: HAlign, v: VAlign) -> Text {
        Text {
            text: text.into(),
            at,
            size,
            h,
            v,
            colour: Rgba::BLACK,
            vertical: false,
            halo: false,
        }
    }

    /// Where the line starts and its baseline, in the text's own (unrotated) frame relative to
    /// the anchor; and its width.
    fn origin(&self) -> (f64, f64, f64) {
        let w = font::width(&self.text, self.size);
        let x = match self.h {
            HAlign::Left => 0.0,
            HAlign::Centre => -w / 2.0,
            HAlign::Right => -w,
        };
        let s = self.size;
        let base = match self.v {
            VAlign::Top => font::ASCENT * s,
            VAlign::Middle => (font::ASCENT - font::DESCENT) * s / 2.0,
            VAlign::Bottom => -font::DESCENT * s,
        };
        (x, base, w)
    }

    /// The box the text's ink occupies on the canvas.
    pub fn bounds(&self) -> Rect {
        let (x, base, w) = self.origin();
        let (lx0, lx1) = (x, x + w);
        let (ly0, ly1) = (
            base - font::ASCENT * self.size,
            base + font::DESCENT * self.size,
        );
        let (ax, ay) = self.at;
        if self.vertical {
            // Rotation by -90°: (u, v) → (v, -u).
            Rect::new(ax + ly0, ay - lx1, ax + ly1, ay - lx0)
        } else {
            Rect::new(ax + lx0, ay + ly0, ax + lx1, ay + ly1)
        }
    }

    /// The affine map (a, b, c, d, e, f) from outline units to the canvas:
    /// x' = a·u + c·v + e, y' = b·u + d·v + f.
    fn transform(&self) -> [f64; 6] {
        let (x, base, _) = self.origin();
        let k = self.size / font::UNITS;
        let (ax, ay) = self.at;
        if self.vertical {
            // Local (x + k u, base + k v) rotated: (X, Y) → (Y, -X).
            [0.0, -k, k, 0.0, ax + base, ay - x]
        } else {
            [k, 0.0, 0.0, k, ax + x, ay + base]
        }
    }
}

/// A drawn primitive.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Item {
    Path {
        points: Vec<(f64, f64)>,
        closed: bool,
        fill: Option<Rgba>,
        stroke: Option<Stroke>,
    },
    Circle {
        centre: (f64, f64),
        radius: f64,
        fill: Option<Rgba>,
        stroke: Option<Stroke>,
    },
    Text(Text),
}

/// Everything drawn, in order, on a white canvas.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Scene {
    pub width: u32,
    pub height: u32,
    /// The figure's title, for the SVG's `<title>` (read by screen readers).
    pub title: String,
    pub items: Vec<Item>,
}

impl Scene {
    pub fn line(&mut self, points: Vec<(f64, f64)>, stroke: Stroke) {
        if points.len() >= 2 {
            self.items.push(Item::Path {
                points,
                closed: false,
                fill: None,
                stroke: Some(stroke),
            });
        }
    }
    pub fn polygon(&mut self, points: Vec<(f64, f64)>, fill: Rgba, stroke: Option<Stroke>) {
        if points.len() >= 3 {
            self.items.push(Item::Path {
                points,
                closed: true,
                fill: Some(fill),
                stroke,
            });
        }
    }
    pub fn rect(&mut self, r: Rect, fill: Option<Rgba>, stroke: Option<Stroke>) {
        self.items.push(Item::Path {
            points: vec![(r.x0, r.y0), (r.x1, r.y0), (r.x1, r.y1), (r.x0, r.y1)],
            closed: true,
            fill,
            stroke,
        });
    }
    pub fn circle(
        &mut self,
        centre: (f64, f64),
        radius: f64,
        fill: Option<Rgba>,
        stroke: Option<Stroke>,
    ) {
        self.items.push(Item::Circle {
            centre,
            radius,
            fill,
            stroke,
        });
    }
    pub fn text(&mut self, t: Text) {
        if !t.text.is_empty() {
            self.items.push(Item::Text(t));
        }
    }
}

fn n(v: f64) -> String {
    // One decimal is a tenth of a pixel; trailing zeros dropped.
    let s = format!("{:.1}", v);
    let s = s.strip_suffix(".0").unwrap_or(&s).to_string();
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn paint_attrs(fill: Option<Rgba>, stroke: Option<Stroke>) -> String {
    let mut a = String::new();
    match fill {
        Some(f) => {
            let _ = write!(a, " fill=\"{}\"", f.hex());
            if f.3 < 1.0 {
                let _ = write!(a, " fill-opacity=\"{:.3}\"", f.3);
            }
        }
        None => a.push_str(" fill=\"none\""),
    }
    if let Some(s) = stroke {
        let _ = write!(
            a,
            " stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"",
            s.colour.hex(),
            n(s.width)
        );
        if s.colour.3 < 1.0 {
            let _ = write!(a, " stroke-opacity=\"{:.3}\"", s.colour.3);
        }
        if let Some((d, g)) = s.dash {
            let _ = write!(a, " stroke-dasharray=\"{} {}\"", n(d), n(g));
        }
    }
    a
}

/// FNV-1a, for ids unique to one document (several SVGs are inlined in one HTML report).
fn fnv(s: &str) -> u32 {
    let mut h: u32 = 0x811c9dc5;
    for b in s.bytes() {
        h ^= b as u32;
        h = h.wrapping_mul(0x01000193);
    }
    h
}

/// The scene as an SVG document. Text is drawn with the embedded font's glyph outlines
/// (defined once each, then placed), so it looks the same in every viewer with no font
/// installed; an invisible `<text>` of the same extent on top keeps it selectable and
/// searchable.
pub(crate) fn to_svg(scene: &Scene) -> String {
    let mut glyphs = std::collections::BTreeSet::new();
    let mut all_text = String::new();
    for it in &scene.items {
        if let Item::Text(t) = it {
            for (g, _) in font::shape(&t.text) {
                glyphs.insert(g);
            }
            all_text.push_str(&t.text);
            all_text.push('\n');
        }
    }
    let prefix = format!(
        "b{:08x}",
        fnv(&format!("{}x{}\n{all_text}", scene.width, scene.height))
    );
    let (w, h) = (scene.width, scene.height);
    let mut s = String::with_capacity(64 * 1024);
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">"
    );
    if !scene.title.is_empty() {
        let _ = writeln!(s, "<title>{}</title>", esc(&scene.title));
    }
    s.push_str("<defs>\n");
    for g in &glyphs {
        let d = font::outline_svg(*g);
        if !d.is_empty() {
            let _ = writeln!(s, "<path id=\"{prefix}-g{g}\" d=\"{d}\"/>");
        }
    }
    s.push_str("</defs>\n");
    let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>");
    for it in &scene.items {
        match it {
            Item::Path {
                points,
                closed,
                fill,
                stroke,
            } => {
                let mut d = String::new();
                for (k, p) in points.iter().enumerate() {
                    let _ = write!(d, "{}{} {}", if k == 0 { "M" } else { "L" }, n(p.0), n(p.1));
                }
                if *closed {
                    d.push('Z');
                }
                let _ = writeln!(s, "<path d=\"{d}\"{}/>", paint_attrs(*fill, *stroke));
            }
            Item::Circle {
                centre,
                radius,
                fill,
                stroke,
            } => {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{}/>",
                    n(centre.0),
                    n(centre.1),
                    n(*radius),
                    paint_attrs(*fill, *stroke)
                );
            }
            Item::Text(t) => {
                let m = t.transform();
                let k = t.size / font::UNITS;
                let halo = if t.halo {
                    format!(
                        " stroke=\"#ffffff\" stroke-width=\"{:.0}\" stroke-linejoin=\"round\" paint-order=\"stroke\"",
                        3.0 / k
                    )
                } else {
                    String::new()
                };
                let _ = write!(
                    s,
                    "<g transform=\"matrix({:.4} {:.4} {:.4} {:.4} {} {})\" fill=\"{}\"{halo}>",
                    m[0],
                    m[1],
                    m[2],
                    m[3],
                    n(m[4]),
                    n(m[5]),
                    t.colour.hex()
                );
                for (g, at) in font::shape(&t.text) {
                    if !font::outline(g).is_empty() {
                        let _ = write!(
                            s,
                            "<use xlink:href=\"#{prefix}-g{g}\" x=\"{:.0}\"/>",
                            at * font::UNITS
                        );
                    }
                }
                // The same text, invisible, spanning the drawn glyphs: for selection, search
                // and screen readers.
                let w = font::width(&t.text, t.size) / k;
                let _ = writeln!(
                    s,
                    "<text x=\"0\" y=\"0\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"{:.0}\" textLength=\"{:.0}\" lengthAdjust=\"spacingAndGlyphs\" fill-opacity=\"0\" stroke=\"none\">{}</text></g>",
                    font::UNITS,
                    w,
                    esc(&t.text)
                );
            }
        }
    }
    s.push_str("</svg>\n");
    s
}

/// The scene rasterised (anti-aliased) to RGBA pixels.
pub(crate) fn to_pixmap(scene: &Scene) -> Option<tiny_skia::Pixmap> {
    use tiny_skia::{FillRule, LineJoin, Paint, PathBuilder, Pixmap, StrokeDash, Transform};
    let mut pm = Pixmap::new(scene.width, scene.height)?;
    pm.fill(tiny_skia::Color::WHITE);
    let paint_of = |c: Rgba| {
        let mut p = Paint::default();
        p.set_color_rgba8(c.0, c.1, c.2, (c.3.clamp(0.0, 1.0) * 255.0).round() as u8);
        p.anti_alias = true;
        p
    };
    let stroke_of = |s: &Stroke| {
        let mut st = tiny_skia::Stroke {
            width: s.width as f32,
            line_join: LineJoin::Round,
            ..Default::default()
        };
        if let Some((d, g)) = s.dash {
            st.dash = StrokeDash::new(vec![d as f32, g as f32], 0.0);
        }
        st
    };
    let mut glyph_cache: std::collections::HashMap<u16, Option<tiny_skia::Path>> =
        Default::default();
    for it in &scene.items {
        match it {
            Item::Path {
                points,
                closed,
                fill,
                stroke,
            } => {
                let mut pb = PathBuilder::new();
                for (k, p) in points.iter().enumerate() {
                    if k == 0 {
                        pb.move_to(p.0 as f32, p.1 as f32);
                    } else {
                        pb.line_to(p.0 as f32, p.1 as f32);
                    }
                }
                if *closed {
                    pb.close();
                }
                let Some(path) = pb.finish() else { continue };
                if let Some(f) = fill {
                    pm.fill_path(
                        &path,
                        &paint_of(*f),
                        FillRule::Winding,
                        Transform::identity(),
                        None,
                    );
                }
                if let Some(s) = stroke {
                    pm.stroke_path(
                        &path,
                        &paint_of(s.colour),
                        &stroke_of(s),
                        Transform::identity(),
                        None,
                    );
                }
            }
            Item::Circle {
                centre,
                radius,
                fill,
                stroke,
            } => {
                let Some(path) =
                    PathBuilder::from_circle(centre.0 as f32, centre.1 as f32, *radius as f32)
                else {
                    continue;
                };
                if let Some(f) = fill {
                    pm.fill_path(
                        &path,
                        &paint_of(*f),
                        FillRule::Winding,
                        Transform::identity(),
                        None,
                    );
                }
                if let Some(s) = stroke {
                    pm.stroke_path(
                        &path,
                        &paint_of(s.colour),
                        &stroke_of(s),
                        Transform::identity(),
                        None,
                    );
                }
            }
            Item::Text(t) => {
                let m = t.transform();
                let k = t.size / font::UNITS;
                for (g, at) in font::shape(&t.text) {
                    let path = glyph_cache.entry(g).or_insert_with(|| {
                        let mut pb = PathBuilder::new();
                        for s in font::outline(g) {
                            match s {
                                font::Seg::Move(x, y) => pb.move_to(x, y),
                                font::Seg::Line(x, y) => pb.line_to(x, y),
                                font::Seg::Quad(a, b, x, y) => pb.quad_to(a, b, x, y),
                                font::Seg::Cubic(a, b, c, d, x, y) => pb.cubic_to(a, b, c, d, x, y),
                                font::Seg::Close => pb.close(),
                            }
                        }
                        pb.finish()
                    });
                    let Some(path) = path else { continue };
                    let u = at * font::UNITS;
                    // Translate by the pen position along the line, in outline units.
                    let tr = Transform::from_row(
                        m[0] as f32,
                        m[1] as f32,
                        m[2] as f32,
                        m[3] as f32,
                        (m[0] * u + m[4]) as f32,
                        (m[1] * u + m[5]) as f32,
                    );
                    if t.halo {
                        let st = tiny_skia::Stroke {
                            width: (3.0 / k) as f32,
                            line_join: LineJoin::Round,
                            ..Default::default()
                        };
                        pm.stroke_path(path, &paint_of(Rgba::WHITE), &st, tr, None);
                    }
                    pm.fill_path(path, &paint_of(t.colour), FillRule::Winding, tr, None);
                }
            }
        }
    }
    Some(pm)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns of the pixmap with ink (any pixel darker than mid-grey... or lighter grey).
    fn ink_columns(pm: &tiny_skia::Pixmap) -> Vec<bool> {
        let w = pm.width() as usize;
        (0..w)
            .map(|x| {
                (0..pm.height() as usize).any(|y| pm.pixels()[y * w + x].demultiply().red() < 160)
            })
            .collect()
    }

    #[test]
    fn letters_are_spaced_by_their_advances_not_letter_spaced() {
        // Issue 14's "b aseline": the PNG text had a gap after some glyphs. Drawn from the
        // font's advances, no gap inside a word is wider than the widest pair of side
        // bearings in it (l|i: 0.188 em, 7.5 px at 40 px) plus a pixel of anti-aliasing,
        // while a space (0.318 em, 12.7 px, plus bearings) is wider still.
        let mut s = Scene {
            width: 400,
            height: 80,
            ..Scene::default()
        };
        s.text(Text::new(
            "baseline",
            (10.0, 30.0),
            40.0,
            HAlign::Left,
            VAlign::Middle,
        ));
        let cols = ink_columns(&to_pixmap(&s).unwrap());
        let first = cols.iter().position(|c| *c).unwrap();
        let last = cols.iter().rposition(|c| *c).unwrap();
        let mut gap = 0;
        let mut widest = 0;
        for c in &cols[first..=last] {
            if *c {
                gap = 0;
            } else {
                gap += 1;
                widest = widest.max(gap);
            }
        }
        assert!(widest <= 9, "a gap of {widest} px inside \"baseline\"");
        // And the drawn ink is as wide as measured, less the outer side bearings of b and e
        // (0.15 em, 6 px) and a pixel of anti-aliasing.
        let measured = font::width("baseline", 40.0);
        assert!(
            ((last - first + 1) as f64 - measured).abs() < 8.0,
            "{} vs {measured}",
            last - first + 1
        );
        // A space does show as a gap.
        let mut s2 = Scene {
            width: 400,
            height: 80,
            ..Scene::default()
        };
        s2.text(Text::new(
            "b aseline",
            (10.0, 30.0),
            40.0,
            HAlign::Left,
            VAlign::Middle,
        ));
        let cols = ink_columns(&to_pixmap(&s2).unwrap());
        let mut run = 0;
        let mut widest2 = 0;
        let first = cols.iter().position(|c| *c).unwrap();
        for c in &cols[first..] {
            if *c {
                widest2 = widest2.max(run);
                run = 0;
            } else {
                run += 1;
            }
        }
        assert!(widest2 >= 13, "the space is {widest2} px");
    }

    #[test]
    fn svg_escapes_text_and_has_a_title() {
        let mut s = Scene {
            width: 400,
            height: 80,
            ..Scene::default()
        };
        s.title = "a < b & c".into();
        s.text(Text::new(
            "x<y&\"z\"",
            (10.0, 30.0),
            12.0,
            HAlign::Left,
            VAlign::Middle,
        ));
        let svg = to_svg(&s);
        assert!(svg.contains("<title>a &lt; b &amp; c</title>"));
        assert!(svg.contains(">x&lt;y&amp;&quot;z&quot;</text>"));
    }
}

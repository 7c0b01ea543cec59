//! The embedded font (DejaVu Sans): measuring text and the outlines of its glyphs.
//!
//! Text is measured as the sum of the glyphs' advance widths, without kerning or ligatures,
//! and drawn glyph by glyph from the same outlines in both SVG and PNG, so a measured box is
//! the box that is drawn.

use std::sync::OnceLock;
use ttf_parser::{Face, GlyphId, OutlineBuilder};

static BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The top of a line's ink above the baseline, in em (capitals and ascenders of DejaVu Sans).
pub(crate) const ASCENT: f64 = 0.80;
/// The bottom of a line's ink below the baseline, in em (descenders).
pub(crate) const DESCENT: f64 = 0.24;
/// Units of the outline paths: font units are scaled to this many per em.
pub(crate) const UNITS: f64 = 1000.0;

fn face() -> &'static Face<'static> {
    static FACE: OnceLock<Face<'static>> = OnceLock::new();
    // The embedded file is a valid TrueType font (the crate's tests parse it); were it not,
    // every figure would fail here, in every test.
    FACE.get_or_init(|| Face::parse(BYTES, 0).expect("the embedded DejaVu Sans parses"))
}

/// The glyph of a character (the font's `.notdef` box where it has none).
pub(crate) fn glyph(c: char) -> u16 {
    face().glyph_index(c).map(|g| g.0).unwrap_or(0)
}

/// Advance width of a glyph in em.
fn advance_em(gid: u16) -> f64 {
    let f = face();
    f.glyph_hor_advance(GlyphId(gid)).unwrap_or(0) as f64 / f.units_per_em() as f64
}

/// Width of `text` at font size `size` px.
pub(crate) fn width(text: &str, size: f64) -> f64 {
    text.chars().map(|c| advance_em(glyph(c))).sum::<f64>() * size
}

/// Glyphs of `text` with their pen positions in em from the start of the line.
pub(crate) fn shape(text: &str) -> Vec<(u16, f64)> {
    let mut pen = 0.0;
    text.chars()
        .map(|c| {
            let g = glyph(c);
            let at = pen;
            pen += advance_em(g);
            (g, at)
        })
        .collect()
}

/// One command of a glyph outline, in [`UNITS`] per em, y pointing down (screen axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Seg {
    Move(f32, f32),
    Line(f32, f32),
    Quad(f32, f32, f32, f32),
    Cubic(f32, f32, f32, f32, f32, f32),
    Close,
}

struct Collect {
    k: f32,
    segs: Vec<Seg>,
}

impl OutlineBuilder for Collect {
    fn move_to(&mut self, x: f32, y: f32) {
        self.segs.push(Seg::Move(x * self.k, -y * self.k));
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.segs.push(Seg::Line(x * self.k, -y * self.k));
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let k = self.k;
        self.segs.push(Seg::Quad(x1 * k, -y1 * k, x * k, -y * k));
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let k = self.k;
        self.segs
            .push(Seg::Cubic(x1 * k, -y1 * k, x2 * k, -y2 * k, x * k, -y * k));
    }
    fn close(&mut self) {
        self.segs.push(Seg::Close);
    }
}

/// The outline of a glyph (empty for a space).
pub(crate) fn outline(gid: u16) -> Vec<Seg> {
    let f = face();
    let mut c = Collect {
        k: (UNITS / f.units_per_em() as f64) as f32,
        segs: Vec::new(),
    };
    let _ = f.outline_glyph(GlyphId(gid), &mut c);
    c.segs
}

/// The outline as SVG path data (integer units).
pub(crate) fn outline_svg(gid: u16) -> String {
    use std::fmt::Write;
    let mut d = String::new();
    let r = |v: f32| v.round() as i32;
    for s in outline(gid) {
        let _ = match s {
            Seg::Move(x, y) => write!(d, "M{} {}", r(x), r(y)),
            Seg::Line(x, y) => write!(d, "L{} {}", r(x), r(y)),
            Seg::Quad(a, b, x, y) => write!(d, "Q{} {} {} {}", r(a), r(b), r(x), r(y)),
            Seg::Cubic(a, b, c, e, x, y) => {
                write!(d, "C{} {} {} {} {} {}", r(a), r(b), r(c), r(e), r(x), r(y))
            }
            Seg::Close => write!(d, "Z"),
        };
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_font_has_every_character_the_figures_use() {
        // Greek symbols, the multiplication sign, the en and em dashes, super- and subscript
        // digits used in labels: each has its own glyph (not the .notdef box).
        for c in "λφδβπ×–—−²³⁰¹⁴⁵⁶⁷⁸⁹·°|ΔΦ_".chars() {
            assert_ne!(glyph(c), 0, "{c:?}");
        }
        // Widths add: "ab" is as wide as "a" plus "b" (no kerning is applied anywhere).
        let (a, b) = (width("a", 10.0), width("b", 10.0));
        assert!((width("ab", 10.0) - a - b).abs() < 1e-12);
        assert!(a > 4.0 && a < 8.0, "a is about 0.6 em: {a}");
    }
}

//! The layout step: validated ranges, nice-number ticks and their labels, margins from the
//! measured labels, legends placed where the data are not, and text placed without
//! collisions. Every loop here has a fixed bound.

use crate::font;
use crate::PlotError;

/// An axis-aligned box in pixels (x to the right, y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl Rect {
    /// The box spanned by two corners, in either order.
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Rect {
        Rect {
            x0: x0.min(x1),
            y0: y0.min(y1),
            x1: x0.max(x1),
            y1: y0.max(y1),
        }
    }
    /// Width.
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    /// Height.
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
    /// Whether the two boxes share interior area.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    /// Whether `o` lies inside this box (edges included).
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 - 1e-9
            && o.x1 <= self.x1 + 1e-9
            && o.y0 >= self.y0 - 1e-9
            && o.y1 <= self.y1 + 1e-9
    }
    /// The box grown by `d` on every side.
    pub fn grow(&self, d: f64) -> Rect {
        Rect::new(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)
    }
}

/// Largest magnitude of an axis bound: beyond it, tick labels lose their meaning on a figure
/// of this kind (and f64 spans could overflow).
pub(crate) const MAX_ABS: f64 = 1e15;
/// Smallest relative span: below it the ends of the axis cannot be told apart in 15 digits.
pub(crate) const MIN_REL_SPAN: f64 = 1e-9;
/// A view may be at most this many times wider than the data drawn in it: wider and every
/// curve collapses to a point.
pub(crate) const MAX_VIEW_OVER_DATA: f64 = 1e6;

/// Checks an axis range: finite, increasing, not degenerate, bounded.
pub(crate) fn check_range(what: &str, (lo, hi): (f64, f64)) -> Result<(), PlotError> {
    let bad = |reason: String| {
        Err(PlotError::InvalidRange {
            what: what.to_string(),
            lo,
            hi,
            reason,
        })
    };
    if !(lo.is_finite() && hi.is_finite()) {
        return bad("both ends must be finite numbers".into());
    }
    if hi <= lo {
        return bad("the upper end must be greater than the lower".into());
    }
    if lo.abs().max(hi.abs()) > MAX_ABS {
        return bad(format!("the ends must lie within ±{MAX_ABS:e}"));
    }
    if hi - lo < MIN_REL_SPAN * lo.abs().max(hi.abs()) {
        return bad("the range is too narrow to draw (its ends agree to 9 digits)".into());
    }
    Ok(())
}

/// Checks a view against the extent of the data drawn in it: the view may not be more than
/// [`MAX_VIEW_OVER_DATA`] times wider than the data.
pub(crate) fn check_view_against_data(
    what: &str,
    view: (f64, f64),
    data: Option<(f64, f64)>,
) -> Result<(), PlotError> {
    check_range(what, view)?;
    if let Some((a, b)) = data {
        let span = b - a;
        if span > 0.0 && (view.1 - view.0) > MAX_VIEW_OVER_DATA * span {
            return Err(PlotError::InvalidRange {
                what: what.to_string(),
                lo: view.0,
                hi: view.1,
                reason: format!(
                    "it is more than {MAX_VIEW_OVER_DATA:e} times wider than the data ({a:.4e} to {b:.4e}), which would shrink to a point"
                ),
            });
        }
    }
    Ok(())
}

/// The nice step (1, 2 or 5 × 10ⁿ) nearest to `raw` (by ratio).
pub(crate) fn nice_step(raw: f64) -> f64 {
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * base)
        .min_by(|a, b| (a / raw).ln().abs().total_cmp(&(b / raw).ln().abs()))
        .unwrap_or(base)
}

/// Ticks of a checked range: multiples of a nice step, at most about `target` of them, and
/// at least two where the range allows. Returns (step, ticks).
pub(crate) fn nice_ticks(lo: f64, hi: f64, target: usize) -> (f64, Vec<f64>) {
    let target = target.clamp(2, 20) as f64;
    let mut step = nice_step((hi - lo) / target);
    let mut out = Vec::new();
    // Two attempts: if the first step leaves fewer than two ticks, take the next smaller step.
    for _ in 0..3 {
        out.clear();
        let k0 = (lo / step - 1e-9).ceil();
        let k1 = (hi / step + 1e-9).floor();
        // Bounded: (hi - lo) / step ≤ target·(a factor below 10), and k0, k1 are finite for a
        // checked range.
        let count = (k1 - k0 + 1.0).clamp(0.0, 200.0) as usize;
        for i in 0..count {
            let v = (k0 + i as f64) * step;
            // Exact zero rather than -0 or 1e-17.
            out.push(if v.abs() < step * 1e-9 { 0.0 } else { v });
        }
        if out.len() >= 2 {
            break;
        }
        step = nice_step(step / 2.5);
    }
    (step, out)
}

/// Round contour or colour levels (1, 2, 5 × 10ⁿ steps) strictly inside `lo..hi`, at most
/// `max_count` of them (none if the range is not finite and increasing, or `max_count` is 0).
pub fn nice_levels(lo: f64, hi: f64, max_count: usize) -> Vec<f64> {
    if max_count == 0 || check_range("levels", (lo, hi)).is_err() {
        return Vec::new();
    }
    let max_count = max_count.min(50);
    // Start with about max_count levels and coarsen until they fit (bounded: each pass at
    // least doubles the step).
    let mut target = max_count + 1;
    for _ in 0..12 {
        let (_, t) = nice_ticks(lo, hi, target);
        let inside: Vec<f64> = t.into_iter().filter(|v| *v > lo && *v < hi).collect();
        if inside.len() <= max_count {
            return inside;
        }
        target = (target / 2).max(2);
    }
    Vec::new()
}

/// Tick labels for ticks of `step`: as few decimals as the step needs (`5, 10, 15`, not
/// `5.0, 10.0`), and powers of ten (`2e7`) for very large or small values.
pub(crate) fn tick_labels(step: f64, ticks: &[f64]) -> Vec<String> {
    let big = ticks.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if big >= 1e6 || (big > 0.0 && big < 1e-3) {
        // A shared power of ten: mantissas with the decimals the step needs.
        let e = big.log10().floor() as i32;
        let scale = 10f64.powi(e);
        let d = decimals(step / scale);
        return ticks
            .iter()
            .map(|v| {
                if *v == 0.0 {
                    "0".to_string()
                } else {
                    format!("{:.d$}e{e}", v / scale)
                }
            })
            .collect();
    }
    let d = decimals(step);
    ticks.iter().map(|v| format!("{v:.d$}")).collect()
}

/// Decimals needed to write multiples of a nice step exactly.
fn decimals(step: f64) -> usize {
    if step <= 0.0 || !step.is_finite() {
        return 0;
    }
    let e = step.log10().floor() as i32;
    // A 2.5-like step never occurs (steps are 1, 2, 5 × 10ⁿ).
    (-e).clamp(0, 12) as usize
}

/// A short label for a value (contour levels, steady states): 4 significant figures,
/// without trailing zeros.
pub(crate) fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let mag = v.abs().log10().floor() as i32;
    let s = if !(-3..=5).contains(&mag) {
        format!("{v:.3e}")
    } else {
        let d = (3 - mag).max(0) as usize;
        format!("{v:.d$}")
    };
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A linear or logarithmic mapping of one axis onto pixels.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scale {
    pub lo: f64,
    pub hi: f64,
    pub p0: f64,
    pub p1: f64,
    pub log: bool,
}

impl Scale {
    pub fn map(&self, v: f64) -> f64 {
        let t = if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        self.p0 + t * (self.p1 - self.p0)
    }
}

/// Ticks and labels of an axis.
#[derive(Clone, Debug)]
pub(crate) struct Ticks {
    pub values: Vec<f64>,
    pub labels: Vec<String>,
    /// Minor ticks (log axes: 2…9 × 10ⁿ), without labels.
    pub minor: Vec<f64>,
}

pub(crate) fn linear_ticks(lo: f64, hi: f64, pixels: f64, per_tick: f64) -> Ticks {
    let target = ((pixels / per_tick).floor() as usize).clamp(2, 12);
    let (step, values) = nice_ticks(lo, hi, target);
    let labels = tick_labels(step, &values);
    Ticks {
        values,
        labels,
        minor: Vec::new(),
    }
}

/// Decades (and 2, 5 × 10ⁿ when the range is under two decades) of a checked positive range.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mut values = Vec::new();
    let mut minor = Vec::new();
    let few = e1 - e0 <= 2;
    // Bounded: the range is at most 24 decades (checked by the caller).
    for e in e0..=e1.min(e0 + 30) {
        let b = 10f64.powi(e);
        for m in 1..=9 {
            let v = m as f64 * b;
            if v < lo * (1.0 - 1e-9) || v > hi * (1.0 + 1e-9) {
                continue;
            }
            if m == 1 || (few && (m == 2 || m == 5)) {
                values.push(v);
            } else {
                minor.push(v);
            }
        }
    }
    let labels = values.iter().map(|v| short(*v)).collect();
    Ticks {
        values,
        labels,
        minor,
    }
}

/// What a placed text is, for tests and callers that check a layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextRole {
    /// The figure's title.
    Title,
    /// The note under the figure.
    Note,
    /// An axis title.
    AxisTitle,
    /// A tick label.
    TickLabel,
    /// A legend entry.
    Legend,
    /// A label of a speed mark or annotation line.
    Mark,
    /// A label of a marker or a placed bicycle.
    MarkerLabel,
    /// A contour level.
    Contour,
    /// Colour-bar ticks and title.
    ColourBar,
    /// An annotation (e.g. "diverges").
    Annotation,
}

/// A text that the layout placed: its box on the canvas.
#[derive(Clone, Debug, PartialEq)]
pub struct TextBox {
    /// The text.
    pub text: String,
    /// Its ink box (px).
    pub rect: Rect,
    /// What it is.
    pub role: TextRole,
}

/// Cells of the plot area that drawn data cover, to find empty places for legends and
/// labels.
#[derive(Clone)]
pub(crate) struct Occupancy {
    area: Rect,
    cell: f64,
    nx: usize,
    ny: usize,
    hit: Vec<bool>,
}

impl Occupancy {
    pub fn new(area: Rect) -> Occupancy {
        let cell = 4.0;
        let nx = ((area.width() / cell).ceil() as usize).clamp(1, 4000);
        let ny = ((area.height() / cell).ceil() as usize).clamp(1, 4000);
        Occupancy {
            area,
            cell,
            nx,
            ny,
            hit: vec![false; nx * ny],
        }
    }
    fn idx(&self, x: f64, y: f64) -> Option<usize> {
        let i = ((x - self.area.x0) / self.cell).floor();
        let j = ((y - self.area.y0) / self.cell).floor();
        if i < 0.0 || j < 0.0 || i >= self.nx as f64 || j >= self.ny as f64 {
            return None;
        }
        Some(j as usize * self.nx + i as usize)
    }
    /// Marks a polyline (already clipped to the area).
    pub fn line(&mut self, pts: &[(f64, f64)]) {
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            let steps = ((len / (self.cell * 0.5)).ceil() as usize).clamp(1, 10_000);
            for s in 0..=steps {
                let t = s as f64 / steps as f64;
                if let Some(k) = self.idx(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)) {
                    self.hit[k] = true;
                }
            }
        }
    }
    /// Marks a box.
    pub fn rect(&mut self, r: &Rect) {
        let r = Rect::new(
            r.x0.max(self.area.x0),
            r.y0.max(self.area.y0),
            r.x1.min(self.area.x1),
            r.y1.min(self.area.y1),
        );
        if r.x1 <= r.x0 || r.y1 <= r.y0 {
            return;
        }
        let mut y = r.y0;
        while y < r.y1 {
            let mut x = r.x0;
            while x < r.x1 {
                if let Some(k) = self.idx(x, y) {
                    self.hit[k] = true;
                }
                x += self.cell;
            }
            y += self.cell;
        }
    }
    /// Marks the inside of a polygon (even–odd rule, cell centres).
    pub fn polygon(&mut self, pts: &[(f64, f64)]) {
        if pts.len() < 3 {
            return;
        }
        for j in 0..self.ny {
            let y = self.area.y0 + (j as f64 + 0.5) * self.cell;
            // Crossings of the row with the edges, then fill between pairs.
            let mut xs: Vec<f64> = Vec::new();
            for k in 0..pts.len() {
                let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
                if (a.1 <= y) != (b.1 <= y) {
                    xs.push(a.0 + (y - a.1) / (b.1 - a.1) * (b.0 - a.0));
                }
            }
            xs.sort_by(|p, q| p.total_cmp(q));
            for pair in xs.chunks(2) {
                if let [x0, x1] = pair {
                    let i0 = ((x0 - self.area.x0) / self.cell).ceil().max(0.0) as usize;
                    let i1 =
                        (((x1 - self.area.x0) / self.cell).floor().max(0.0) as usize).min(self.nx);
                    for i in i0..i1 {
                        self.hit[j * self.nx + i] = true;
                    }
                }
            }
        }
    }
    /// Covered cells under a box (cells outside the area count as covered).
    pub fn cost(&self, r: &Rect) -> usize {
        let mut n = 0;
        let mut y = r.y0 + 0.5 * self.cell;
        while y < r.y1 {
            let mut x = r.x0 + 0.5 * self.cell;
            while x < r.x1 {
                match self.idx(x, y) {
                    Some(k) if !self.hit[k] => {}
                    _ => n += 1,
                }
                x += self.cell;
            }
            y += self.cell;
        }
        n
    }
}

/// Text boxes placed so far on a canvas; new texts are placed where they collide with none.
#[derive(Default)]
pub(crate) struct Placed {
    pub boxes: Vec<TextBox>,
    /// Boxes that are not text but that text must avoid (legend frames, markers).
    pub keep_out: Vec<Rect>,
}

impl Placed {
    /// Free of other texts and kept-out boxes by a 3 px gap.
    pub fn free(&self, r: &Rect) -> bool {
        self.free_by(r, 3.0)
    }
    /// Free by a gap of `gap` px.
    pub fn free_by(&self, r: &Rect, gap: f64) -> bool {
        let g = r.grow(gap);
        self.boxes.iter().all(|b| !b.rect.overlaps(&g))
            && self.keep_out.iter().all(|b| !b.overlaps(&g))
    }
    pub fn add(&mut self, text: &str, rect: Rect, role: TextRole) {
        self.boxes.push(TextBox {
            text: text.to_string(),
            rect,
            role,
        });
    }
}

/// Wraps `text` into lines no wider than `width` px at `size`, at spaces; a word wider than
/// the width is broken between characters.
pub(crate) fn wrap(text: &str, size: f64, width: f64) -> Vec<String> {
    let mut out = Vec::new();
    for para in text.lines() {
        let mut line = String::new();
        for word in para.split(' ') {
            let cand = if line.is_empty() {
                word.to_string()
            } else {
                format!("{line} {word}")
            };
            if font::width(&cand, size) <= width || (line.is_empty() && word.is_empty()) {
                line = cand;
                continue;
            }
            if !line.is_empty() {
                out.push(std::mem::take(&mut line));
            }
            // The word alone, broken where it must be.
            for ch in word.chars() {
                line.push(ch);
                if font::width(&line, size) > width && line.chars().count() > 1 {
                    line.pop();
                    out.push(std::mem::take(&mut line));
                    line.push(ch);
                }
            }
        }
        out.push(line);
    }
    out
}

/// The widest word of `text` at `size` (px).
pub(crate) fn widest_word(text: &str, size: f64) -> f64 {
    text.split_whitespace()
        .map(|w| font::width(w, size))
        .fold(0.0, f64::max)
}

/// A label for a level given by the caller: exact when the level is round (`2`, `0.5`),
/// else four significant figures (`1.51`): never rounded to a different number.
pub(crate) fn level_label(v: f64) -> String {
    for d in 0..=6usize {
        let s = format!("{v:.d$}");
        if let Ok(r) = s.parse::<f64>() {
            if (r - v).abs() <= 1e-9 * v.abs().max(1e-300) {
                return s;
            }
        }
    }
    short(v)
}

/// Clips the segment a–b to `r` (Liang–Barsky); `None` when it lies outside.
pub(crate) fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    r: &Rect,
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Clips a polyline (`None` breaks it) to `r`: the visible runs, each cut at the border.
pub(crate) fn clip_polyline(points: &[Option<(f64, f64)>], r: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let flush = |cur: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    let mut prev: Option<(f64, f64)> = None;
    for p in points {
        let p = p.filter(|q| q.0.is_finite() && q.1.is_finite());
        match (prev, p) {
            (Some(a), Some(b)) => match clip_segment(a, b, r) {
                Some((c, d)) => {
                    if cur.last() != Some(&c) {
                        flush(&mut cur, &mut out);
                        cur.push(c);
                    }
                    cur.push(d);
                    if d != b {
                        flush(&mut cur, &mut out);
                    }
                }
                None => flush(&mut cur, &mut out),
            },
            _ => flush(&mut cur, &mut out),
        }
        prev = p;
    }
    flush(&mut cur, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_labels_have_no_spurious_decimals() {
        let (step, t) = nice_ticks(0.0, 40.0, 8);
        assert_eq!(step, 5.0);
        assert_eq!(tick_labels(step, &t)[..4], ["0", "5", "10", "15"]);
        let (step, t) = nice_ticks(-0.27, 1.13, 6);
        assert_eq!(step, 0.2);
        assert_eq!(
            tick_labels(step, &t),
            ["-0.2", "0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]
        );
        let (step, t) = nice_ticks(-4.1e7, 4.1e7, 4);
        assert_eq!(step, 2e7);
        assert_eq!(tick_labels(step, &t), ["-4e7", "-2e7", "0", "2e7", "4e7"]);
    }

    #[test]
    fn levels_are_round_and_inside() {
        assert_eq!(nice_levels(0.0, 10.57, 7), [2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(
            nice_levels(0.0, 10.57, 10),
            [1., 2., 3., 4., 5., 6., 7., 8., 9., 10.]
        );
        assert!(nice_levels(1.0, 1.0, 5).is_empty());
        assert!(nice_levels(f64::NEG_INFINITY, 1.0, 5).is_empty());
        assert!(nice_levels(0.0, 1e300, 5).is_empty(), "beyond the bound");
    }

    #[test]
    fn hostile_ranges_are_refused_and_ticks_are_bounded() {
        // The reproducers of issue 13: ±1e308 views and data of 7e239 hung the old library.
        for r in [
            (-1e308, 1e308),
            (0.0, 7e239),
            (f64::NAN, 1.0),
            (1.0, 1.0),
            (2.0, 1.0),
        ] {
            assert!(check_range("x", r).is_err(), "{r:?}");
        }
        assert!(check_range("x", (1.0, 1.0 + 1e-12)).is_err());
        assert!(check_view_against_data("x", (-1e12, 1e12), Some((-3.0, 2.0))).is_err());
        assert!(check_view_against_data("x", (-10.0, 5.0), Some((-3.0, 2.0))).is_ok());
        // Whatever checked range, the tick count stays small.
        for (lo, hi) in [
            (-1e15, 1e15),
            (1e15 - 1e7, 1e15),
            (-1e-300, 1e-300),
            (0.1, 0.1 + 1e-9),
        ] {
            if check_range("x", (lo, hi)).is_ok() {
                let (_, t) = nice_ticks(lo, hi, 10);
                assert!((2..=30).contains(&t.len()), "{lo} {hi}: {}", t.len());
            }
        }
    }

    #[test]
    fn level_labels_are_never_rounded_to_another_number() {
        assert_eq!(level_label(2.0), "2");
        assert_eq!(level_label(0.5), "0.5");
        assert_eq!(level_label(1.509_943_21), "1.51");
        assert_eq!(level_label(10.57), "10.57");
    }

    #[test]
    fn long_words_are_broken_to_fit() {
        for l in wrap("stable-range-width (mph)", 11.0, 60.0) {
            assert!(font::width(&l, 11.0) <= 60.0, "{l}");
        }
        assert_eq!(wrap("a b", 11.0, 1000.0), ["a b"]);
    }

    #[test]
    fn clipping_cuts_at_the_border() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        let runs = clip_polyline(
            &[Some((-5.0, 5.0)), Some((5.0, 5.0)), Some((15.0, 5.0))],
            &r,
        );
        assert_eq!(runs, vec![vec![(0.0, 5.0), (5.0, 5.0), (10.0, 5.0)]]);
        let runs = clip_polyline(
            &[Some((5.0, 5.0)), None, Some((6.0, 6.0)), Some((7.0, 7.0))],
            &r,
        );
        assert_eq!(runs, vec![vec![(6.0, 6.0), (7.0, 7.0)]]);
    }
}

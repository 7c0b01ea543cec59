//! Bars (a tornado chart or a histogram) and phasor diagrams, laid out with the same axes,
//! text placement and collision checks as the other figures.

use crate::draw::*;
use crate::font;
use crate::layout::*;
use crate::scene::*;
use crate::*;

const FRAME: Rgba = Rgba(110, 110, 110, 1.0);
const GRID: Rgba = Rgba(232, 232, 232, 1.0);

/// A tornado chart (horizontal bars from zero, one labelled row each) or a histogram.
pub(crate) fn bars(c: &mut Canvas, d: &Bars) -> Pass {
    if d.bars.is_empty() {
        return Err(PlotError::Draw("a bar chart needs at least one bar".into()));
    }
    if d.bars.len() > 200 {
        return Err(PlotError::Draw(format!(
            "{} bars: at most 200",
            d.bars.len()
        )));
    }
    let values = d
        .bars
        .iter()
        .flat_map(|b| [b.from, b.to])
        .chain(d.marks.iter().map(|m| m.at));
    let (lo, hi) = extent(values).ok_or_else(|| PlotError::Draw("no finite bar".into()))?;
    let mut cell = frame(c, &d.title, &d.note);
    if d.horizontal {
        // Room on the left for the row labels.
        let lfs = c.fs * 0.92;
        let lw = d
            .bars
            .iter()
            .map(|b| font::width(&b.label, lfs))
            .fold(0.0, f64::max);
        cell.x0 += lw + 0.8 * c.fs;
        let span = (hi.max(0.0) - lo.min(0.0)).max(1e-300);
        let xr = (lo.min(0.0) - 0.05 * span, hi.max(0.0) + 0.05 * span);
        check_view_against_data("bar chart, value axis", xr, Some((lo, hi)))?;
        let n = d.bars.len() as f64;
        let x = AxisSpec::linear(xr, &d.value_label);
        let y = AxisSpec {
            range: (0.0, n),
            log: false,
            title: "",
            labelled: false,
        };
        let a = layout_axes(cell, &x, &y, c.fs, Reserve::default(), 0.0);
        draw_axes(c, &a, &x, &y);
        let row_h = a.area.height() / n;
        if row_h < lfs * 1.1 {
            return Err(PlotError::TooSmall {
                width: c.scene.width,
                height: c.scene.height,
                reason: format!("{} rows need {:.0} px each", d.bars.len(), lfs * 1.1),
                fits: None,
            });
        }
        let zero = a.x.map(0.0);
        c.scene.line(
            vec![(zero, a.area.y0), (zero, a.area.y1)],
            Stroke::solid(FRAME, 1.2),
        );
        for (k, b) in d.bars.iter().enumerate() {
            let yc = a.area.y0 + (k as f64 + 0.5) * row_h;
            let (x0, x1) = (a.x.map(b.from.min(b.to)), a.x.map(b.from.max(b.to)));
            let r = Rect::new(x0, yc - 0.32 * row_h, x1.max(x0 + 1.0), yc + 0.32 * row_h);
            c.scene.rect(r, Some(colour(b.colour)), None);
            c.put(
                Text::new(
                    b.label.clone(),
                    (a.area.x0 - 6.0, yc),
                    lfs,
                    HAlign::Right,
                    VAlign::Middle,
                ),
                TextRole::TickLabel,
            );
            // The value at the bar's end, outside it.
            let (at, h) = if b.to >= b.from {
                (x1 + 4.0, HAlign::Left)
            } else {
                (x0 - 4.0, HAlign::Right)
            };
            let t = Text::new(sig3(b.to), (at, yc), lfs * 0.9, h, VAlign::Middle);
            if a.area.contains(&t.bounds()) && c.placed.free(&t.bounds()) {
                c.put(t, TextRole::MarkerLabel);
            } else {
                // No room beyond the bar's end: inside it, in white.
                let (at, h) = if b.to >= b.from {
                    (x1 - 4.0, HAlign::Right)
                } else {
                    (x0 + 4.0, HAlign::Left)
                };
                let mut t = Text::new(sig3(b.to), (at, yc), lfs * 0.9, h, VAlign::Middle);
                t.colour = Rgba::WHITE;
                if r.contains(&t.bounds()) && c.placed.free(&t.bounds()) {
                    c.put(t, TextRole::MarkerLabel);
                }
            }
        }
    } else {
        let top = d.bars.iter().map(|b| b.height).fold(0.0, f64::max).max(1.0);
        let x = AxisSpec::linear(padded((lo, hi)), &d.value_label);
        let y = AxisSpec::linear((0.0, 1.08 * top), &d.count_label);
        let a = layout_axes(cell, &x, &y, c.fs, Reserve::default(), 0.0);
        draw_axes(c, &a, &x, &y);
        for b in &d.bars {
            let (p0, p1) = (a.px((b.from, 0.0)), a.px((b.to, b.height)));
            let r = Rect::new(
                p0.0.min(p1.0),
                p1.1.min(p0.1),
                p0.0.max(p1.0),
                p0.1.max(p1.1),
            );
            c.scene.rect(
                r,
                Some(colour(b.colour)),
                Some(Stroke::solid(Rgba::WHITE, 0.8)),
            );
        }
        let lfs = c.fs * 0.85;
        let mut row = 0.0;
        for m in &d.marks {
            let px = a.x.map(m.at);
            if !(a.area.x0..=a.area.x1).contains(&px) {
                continue;
            }
            c.scene.line(
                vec![(px, a.area.y0), (px, a.area.y1)],
                Stroke::dashed(FRAME, 1.2, (6.0, 4.0)),
            );
            let t = Text::new(
                m.label.clone(),
                (px + 4.0, a.area.y0 + 4.0 + row),
                lfs,
                HAlign::Left,
                VAlign::Top,
            );
            let b = t.bounds();
            if a.area.contains(&b) && c.placed.free(&b) {
                c.put(t, TextRole::Mark);
                row += lfs * 1.3;
            } else {
                let mut t = Text::new(
                    m.label.clone(),
                    (px - 4.0, a.area.y0 + 4.0 + row),
                    lfs,
                    HAlign::Right,
                    VAlign::Top,
                );
                t.halo = true;
                if a.area.contains(&t.bounds()) && c.placed.free(&t.bounds()) {
                    c.put(t, TextRole::Mark);
                    row += lfs * 1.3;
                }
            }
        }
    }
    Ok(None)
}

/// Three significant digits without a trailing point.
fn sig3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..=5).contains(&mag) {
        return format!("{v:.2e}");
    }
    let d = (2 - mag).max(0) as usize;
    format!("{v:.d$}")
}

/// One polar panel per mode: each component an arrow of its amplitude at its phase, drawn to
/// the panel's largest amplitude, with a circle at that amplitude and the real axis.
pub(crate) fn phasors(c: &mut Canvas, d: &Phasors) -> Pass {
    let n = d.panels.len();
    if n == 0 {
        return Err(PlotError::Draw(
            "a phasor diagram needs at least one mode".into(),
        ));
    }
    if n > 12 {
        return Err(PlotError::Draw(format!("{n} panels: at most 12")));
    }
    for p in &d.panels {
        for q in &p.phasors {
            if !(q.amplitude.is_finite() && q.phase_deg.is_finite() && q.amplitude >= 0.0) {
                return Err(PlotError::InvalidRange {
                    what: format!("phasor {} of {}", q.label, p.label),
                    lo: q.amplitude,
                    hi: q.phase_deg,
                    reason: "an amplitude must be finite and not negative, a phase finite".into(),
                });
            }
        }
    }
    let cell = frame(c, &d.title, &d.note);
    let cols = if n > 4 { n.div_ceil(2) } else { n };
    let rows = n.div_ceil(cols);
    let (pw, ph) = (cell.width() / cols as f64, cell.height() / rows as f64);
    let fs = c.fs * 0.9;
    for (k, p) in d.panels.iter().enumerate() {
        let (col, row) = (k % cols, k / cols);
        let r = Rect::new(
            cell.x0 + col as f64 * pw,
            cell.y0 + row as f64 * ph,
            cell.x0 + (col + 1) as f64 * pw,
            cell.y0 + (row + 1) as f64 * ph,
        );
        c.put(
            Text::new(
                p.label.clone(),
                ((r.x0 + r.x1) / 2.0, r.y0 + 2.0),
                c.fs * 0.95,
                HAlign::Centre,
                VAlign::Top,
            ),
            TextRole::AxisTitle,
        );
        let lw = p
            .phasors
            .iter()
            .map(|q| font::width(&q.label, fs))
            .fold(0.0, f64::max);
        let top = r.y0 + c.fs * 1.6;
        let radius = ((r.width() - 2.0 * lw - 24.0).min(r.height() - c.fs * 1.6 - 2.0 * fs - 16.0)
            / 2.0)
            .max(0.0);
        if radius < 3.0 * c.fs {
            return Err(PlotError::TooSmall {
                width: c.scene.width,
                height: c.scene.height,
                reason: format!("{n} phasor panels need more room each"),
                fits: None,
            });
        }
        // Centred in the room below the panel's title.
        let centre = ((r.x0 + r.x1) / 2.0, (top + r.y1) / 2.0);
        let biggest = p
            .phasors
            .iter()
            .map(|q| q.amplitude)
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let circle: Vec<(f64, f64)> = (0..=72)
            .map(|i| {
                let t = i as f64 / 72.0 * std::f64::consts::TAU;
                (centre.0 + radius * t.cos(), centre.1 - radius * t.sin())
            })
            .collect();
        c.scene.line(circle, Stroke::solid(GRID, 1.2));
        c.scene.line(
            vec![(centre.0 - radius, centre.1), (centre.0 + radius, centre.1)],
            Stroke::solid(GRID, 1.0),
        );
        c.scene.line(
            vec![(centre.0, centre.1 - radius), (centre.0, centre.1 + radius)],
            Stroke::solid(GRID, 1.0),
        );
        let area = Rect::new(r.x0, top, r.x1, r.y1);
        let mut ink = Occupancy::new(area);
        let mut tips = Vec::new();
        for q in &p.phasors {
            let len = radius * q.amplitude / biggest;
            let th = q.phase_deg.to_radians();
            let tip = (centre.0 + len * th.cos(), centre.1 - len * th.sin());
            let col = colour(q.colour);
            c.scene.line(vec![centre, tip], Stroke::solid(col, 2.4));
            // Arrow head.
            if len > 6.0 {
                let (ux, uy) = ((tip.0 - centre.0) / len, (tip.1 - centre.1) / len);
                let h = 8.0f64.min(0.4 * len);
                let base = (tip.0 - ux * h, tip.1 - uy * h);
                c.scene.polygon(
                    vec![
                        tip,
                        (base.0 - uy * h * 0.45, base.1 + ux * h * 0.45),
                        (base.0 + uy * h * 0.45, base.1 - ux * h * 0.45),
                    ],
                    col,
                    None,
                );
            }
            ink.line(&[centre, tip]);
            tips.push((q, tip));
        }
        c.scene.circle(centre, 2.5, Some(FRAME), None);
        // Labels: a phasor's label beside its tip, in its colour, with its amplitude and phase.
        for (q, tip) in tips {
            // −180° and 180° are one direction: shown as 180°.
            let deg = if q.phase_deg <= -179.5 {
                180.0
            } else {
                q.phase_deg
            };
            let text = format!("{} {}∠{:.0}°", q.label, sig3(q.amplitude), deg);
            let mut cands = around(&text, tip, 3.0, fs);
            for (t, _) in &mut cands {
                t.colour = colour(q.colour);
                t.halo = true;
            }
            c.place(cands, TextRole::MarkerLabel, &area, Some(&ink));
        }
    }
    Ok(None)
}

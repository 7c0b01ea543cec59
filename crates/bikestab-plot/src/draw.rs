//! Drawing with plotters, generic over the backend.

use crate::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Okabe–Ito colours: orange, sky blue, bluish green, blue, vermillion, reddish purple,
/// yellow, black.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

const FONT: &str = "sans-serif";

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Registers the embedded font once.
pub(crate) fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../fonts/DejaVuSans.ttf");
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            // Registration fails only for invalid font data, which the embedded file is not.
            let _ = plotters::style::register_font(FONT, style, bytes);
        }
    });
}

fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

pub(crate) fn draw<DB: DrawingBackend>(fig: &Figure, backend: DB) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    match fig {
        Figure::RootLocus(d) => root_locus(&root, d)?,
        Figure::Eigenvalues(d) => eigenvalues(&root, d)?,
        Figure::Bode(d) => bode(&root, d)?,
        Figure::Response(d) => response(&root, d)?,
        Figure::DesignChart(d) => design_chart(&root, d)?,
        Figure::Map(d) => map(&root, d)?,
    }
    root.present().map_err(err)
}

fn font_size(area_h: u32, base: f64) -> f64 {
    (base * (area_h as f64 / 600.0).clamp(0.8, 2.0)).round()
}

/// Wraps `text` to lines of at most `width` characters, at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut out = Vec::new();
    for para in text.lines() {
        let mut line = String::new();
        for word in para.split(' ') {
            if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
                out.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        out.push(line);
    }
    out
}

/// Splits a title area and a note area off `area`; returns the plot area. The title's
/// font shrinks to fit the width and the note wraps.
fn frame<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    note: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let (w, h) = area.dim_in_pixel();
    // DejaVu Sans averages about 0.58 em a character.
    let fit = 0.95 * w as f64 / (0.58 * title.chars().count().max(1) as f64);
    let fs = font_size(h, 18.0).min(fit).max(9.0);
    let (top, rest) = area.split_vertically((fs * 2.0) as u32);
    top.draw(&Text::new(
        title.to_string(),
        ((top.dim_in_pixel().0 / 2) as i32, (fs * 0.5) as i32),
        (FONT, fs)
            .into_font()
            .style(FontStyle::Bold)
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(err)?;
    if note.is_empty() {
        return Ok(rest);
    }
    let nfs = font_size(h, 12.0);
    let lines = wrap(note, ((w as f64 - 20.0) / (0.56 * nfs)).max(20.0) as usize);
    let note_h = ((lines.len() as f64 + 0.6) * nfs * 1.3) as u32;
    let (plot, bottom) = rest.split_vertically(rest.dim_in_pixel().1.saturating_sub(note_h));
    for (i, l) in lines.iter().enumerate() {
        bottom
            .draw(&Text::new(
                l.clone(),
                (10, (i as f64 * nfs * 1.3 + 0.3 * nfs) as i32),
                (FONT, nfs).into_font().color(&RGBColor(60, 60, 60)),
            ))
            .map_err(err)?;
    }
    Ok(plot)
}

fn in_view(p: (f64, f64), x: (f64, f64), y: (f64, f64)) -> bool {
    p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1
}

/// Runs of consecutive in-view points (plotters would squash the rest onto the border).
fn runs(points: &[Option<(f64, f64)>], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        match p {
            Some(q) if q.0.is_finite() && q.1.is_finite() && in_view(*q, x, y) => cur.push(*q),
            _ => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur.clear();
                }
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn padded(r: (f64, f64)) -> (f64, f64) {
    if r.1 > r.0 {
        r
    } else {
        (r.0 - 1.0, r.0 + 1.0)
    }
}

fn draw_curves<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    curves: &[Curve],
    x: (f64, f64),
    y: (f64, f64),
    width: u32,
    legend: bool,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let mut labelled = std::collections::HashSet::new();
    for c in curves {
        let col = colour(c.colour);
        let style = ShapeStyle {
            color: col.to_rgba(),
            filled: false,
            stroke_width: width,
        };
        for run in runs(&c.points, x, y) {
            let s = if c.dashed {
                chart
                    .draw_series(DashedLineSeries::new(run, 6, 4, style))
                    .map_err(err)?
            } else {
                chart
                    .draw_series(LineSeries::new(run, style))
                    .map_err(err)?
            };
            if legend && !c.label.is_empty() && labelled.insert(c.label.clone()) {
                s.label(c.label.clone()).legend(move |(px, py)| {
                    PathElement::new(
                        vec![(px, py), (px + 20, py)],
                        ShapeStyle {
                            color: col.to_rgba(),
                            filled: false,
                            stroke_width: 3,
                        },
                    )
                });
            }
        }
    }
    Ok(())
}

fn legend_box<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    fs: f64,
    pos: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(120, 120, 120))
        .label_font((FONT, fs))
        .draw()
        .map_err(err)
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A linear chart on `area` with labelled axes in the house style (`mesh`: light grid lines).
#[allow(clippy::too_many_arguments)]
fn linear_chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
    fs: f64,
    (margin, y_label_em): (u32, f64),
    mesh: bool,
) -> Result<Chart<'a, DB>, PlotError>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(margin)
        .x_label_area_size((fs * 3.0) as u32)
        .y_label_area_size((fs * y_label_em) as u32)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    let mut m = chart.configure_mesh();
    m.x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, fs))
        .axis_desc_style((FONT, fs))
        .light_line_style(RGBColor(235, 235, 235));
    if !mesh {
        m.disable_mesh();
    }
    m.draw().map_err(err)?;
    Ok(chart)
}

fn root_locus<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &RootLocus,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    if d.tracks
        .iter()
        .all(|c| c.points.iter().all(|p| p.is_none()))
    {
        return Err(PlotError::Empty("no roots to draw".into()));
    }
    let area = frame(root, &d.title, &d.note)?;
    let (_, h) = area.dim_in_pixel();
    let fs = font_size(h, 14.0);
    let (x, y) = (padded(d.view.0), padded(d.view.1));
    let mut chart = linear_chart(&area, x, y, "Re λ (1/s)", "Im λ (1/s)", fs, (12, 4.5), true)?;
    // Axes through the origin.
    let axis = ShapeStyle {
        color: RGBColor(90, 90, 90).to_rgba(),
        filled: false,
        stroke_width: 1,
    };
    if x.0 < 0.0 && x.1 > 0.0 {
        chart
            .draw_series(LineSeries::new(vec![(0.0, y.0), (0.0, y.1)], axis))
            .map_err(err)?;
    }
    if y.0 < 0.0 && y.1 > 0.0 {
        chart
            .draw_series(LineSeries::new(vec![(x.0, 0.0), (x.1, 0.0)], axis))
            .map_err(err)?;
    }
    draw_curves(&mut chart, &d.tracks, x, y, 2, true)?;
    // Arrows toward increasing speed, about every eighth of each run.
    for c in &d.tracks {
        let col = colour(c.colour);
        for run in runs(&c.points, x, y) {
            let n = run.len();
            let step = (n / 4).max(2);
            let mut k = step / 2;
            while k + 1 < n {
                let (a, b) = (run[k], run[k + 1]);
                let pa = chart.plotting_area().map_coordinate(&a);
                let pb = chart.plotting_area().map_coordinate(&b);
                let (dx, dy) = ((pb.0 - pa.0) as f64, (pb.1 - pa.1) as f64);
                let len = (dx * dx + dy * dy).sqrt();
                if len > 0.5 {
                    let (ux, uy) = (dx / len, dy / len);
                    let s = 7.0;
                    let tip = (pb.0 as f64, pb.1 as f64);
                    let left = (tip.0 - s * ux - 0.6 * s * uy, tip.1 - s * uy + 0.6 * s * ux);
                    let right = (tip.0 - s * ux + 0.6 * s * uy, tip.1 - s * uy - 0.6 * s * ux);
                    root.draw(&Polygon::new(
                        vec![
                            (tip.0 as i32, tip.1 as i32),
                            (left.0 as i32, left.1 as i32),
                            (right.0 as i32, right.1 as i32),
                        ],
                        col.filled(),
                    ))
                    .map_err(err)?;
                }
                k += step;
            }
        }
    }
    for m in d.markers.iter().filter(|m| in_view(m.at, x, y)) {
        let col = colour(m.colour);
        chart
            .draw_series(std::iter::once(Circle::new(
                m.at,
                5,
                ShapeStyle {
                    color: col.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                },
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                m.label.clone(),
                m.at,
                (FONT, fs * 0.9)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            )))
            .map_err(err)?;
    }
    legend_box(&mut chart, fs, SeriesLabelPosition::UpperLeft)
}

fn eigenvalues<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &Eigenvalues,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let area = frame(root, &d.title, &d.note)?;
    let (_, h) = area.dim_in_pixel();
    let fs = font_size(h, 13.0);
    let (upper, lower) = area.split_vertically(h / 2);
    let sx = padded(d.speed_range);
    for (panel, curves, yr, ydesc) in [
        (&upper, &d.real, padded(d.real_range), "Re λ (1/s)"),
        (
            &lower,
            &d.frequency,
            padded(d.frequency_range),
            "frequency |λ|/2π (Hz)",
        ),
    ] {
        let mut chart = linear_chart(
            panel,
            sx,
            yr,
            d.speed_label.as_str(),
            ydesc,
            fs,
            (10, 4.5),
            true,
        )?;
        for &(a, b) in &d.shaded {
            let (a, b) = (a.max(sx.0), b.min(sx.1));
            if b > a {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(a, yr.0), (b, yr.1)],
                        RGBColor(0, 158, 115).mix(0.12).filled(),
                    )))
                    .map_err(err)?;
            }
        }
        if yr.0 < 0.0 && yr.1 > 0.0 {
            chart
                .draw_series(LineSeries::new(
                    vec![(sx.0, 0.0), (sx.1, 0.0)],
                    ShapeStyle {
                        color: RGBColor(90, 90, 90).to_rgba(),
                        filled: false,
                        stroke_width: 1,
                    },
                ))
                .map_err(err)?;
        }
        draw_curves(&mut chart, curves, sx, yr, 2, std::ptr::eq(curves, &d.real))?;
        for (i, m) in d.marks.iter().enumerate() {
            if m.at < sx.0 || m.at > sx.1 {
                continue;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(m.at, yr.0), (m.at, yr.1)],
                    5,
                    4,
                    ShapeStyle {
                        color: RGBColor(60, 60, 60).to_rgba(),
                        filled: false,
                        stroke_width: 1,
                    },
                ))
                .map_err(err)?;
            if std::ptr::eq(curves, &d.real) {
                let yl = yr.1 - (yr.1 - yr.0) * (0.06 + 0.07 * (i % 4) as f64);
                chart
                    .draw_series(std::iter::once(Text::new(
                        m.label.clone(),
                        (m.at, yl),
                        (FONT, fs * 0.9)
                            .into_font()
                            .color(&BLACK)
                            .pos(Pos::new(HPos::Left, VPos::Center)),
                    )))
                    .map_err(err)?;
            }
        }
        if std::ptr::eq(curves, &d.real) {
            legend_box(&mut chart, fs, SeriesLabelPosition::LowerRight)?;
        }
    }
    Ok(())
}

fn bode<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &Bode) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let area = frame(root, &d.title, "")?;
    let (_, h) = area.dim_in_pixel();
    let fs = font_size(h, 13.0);
    let (upper, lower) = area.split_vertically(h / 2);
    let (f0, f1) = d.frequency_range;
    if !(f0 > 0.0 && f1 > f0) {
        return Err(PlotError::Empty(
            "the frequency range must be positive and increasing".into(),
        ));
    }
    for (panel, curves, ydesc) in [
        (&upper, &d.magnitude, d.magnitude_label.as_str()),
        (&lower, &d.phase, "phase (deg)"),
    ] {
        let ys: Vec<f64> = curves
            .iter()
            .flat_map(|c| c.points.iter().flatten().map(|p| p.1))
            .filter(|v| v.is_finite())
            .collect();
        if ys.is_empty() {
            return Err(PlotError::Empty("no frequency response".into()));
        }
        let (lo, hi) = ys
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let pad = ((hi - lo) * 0.05).max(1.0);
        let yr = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size((fs * 3.0) as u32)
            .y_label_area_size((fs * 4.5) as u32)
            .build_cartesian_2d((f0..f1).log_scale(), yr.0..yr.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("frequency (Hz)")
            .y_desc(ydesc)
            .label_style((FONT, fs))
            .axis_desc_style((FONT, fs))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        let mut first = std::collections::HashSet::new();
        for c in curves {
            let col = colour(c.colour);
            let pts: Vec<(f64, f64)> = c
                .points
                .iter()
                .flatten()
                .copied()
                .filter(|p| p.0 >= f0 && p.0 <= f1 && p.1.is_finite())
                .collect();
            let s = chart
                .draw_series(LineSeries::new(
                    pts,
                    ShapeStyle {
                        color: col.to_rgba(),
                        filled: false,
                        stroke_width: 2,
                    },
                ))
                .map_err(err)?;
            if first.insert(c.label.clone()) {
                s.label(c.label.clone()).legend(move |(px, py)| {
                    PathElement::new(
                        vec![(px, py), (px + 20, py)],
                        ShapeStyle {
                            color: col.to_rgba(),
                            filled: false,
                            stroke_width: 3,
                        },
                    )
                });
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(120, 120, 120))
            .label_font((FONT, fs))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

fn response<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &Response,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    if d.panels.is_empty() {
        return Err(PlotError::Empty("no outputs".into()));
    }
    let area = frame(root, &d.title, &d.note)?;
    let (_, h) = area.dim_in_pixel();
    let fs = font_size(h, 12.0);
    let cols = if d.panels.len() > 1 { 2 } else { 1 };
    let rows = d.panels.len().div_ceil(cols);
    let cells = area.split_evenly((rows, cols));
    let tr = padded(d.time_range);
    for (cell, p) in cells.iter().zip(&d.panels) {
        let mut ys: Vec<f64> = p
            .curve
            .points
            .iter()
            .flatten()
            .map(|q| q.1)
            .filter(|v| v.is_finite())
            .collect();
        if let Some(s) = p.steady_state {
            ys.push(s);
        }
        ys.push(0.0);
        let (lo, hi) = ys
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let pad = ((hi - lo) * 0.08).max(1e-12);
        let yr = (lo - pad, hi + pad);
        let mut chart = linear_chart(
            cell,
            tr,
            yr,
            "time (s)",
            p.label.as_str(),
            fs,
            (8, 5.0),
            true,
        )?;
        draw_curves(&mut chart, std::slice::from_ref(&p.curve), tr, yr, 2, true)?;
        if let Some(s) = p.steady_state {
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(tr.0, s), (tr.1, s)],
                    6,
                    4,
                    ShapeStyle {
                        color: RGBColor(60, 60, 60).to_rgba(),
                        filled: false,
                        stroke_width: 1,
                    },
                ))
                .map_err(err)?
                .label(format!("steady state {}", short(s)))
                .legend(|(px, py)| {
                    PathElement::new(
                        vec![(px, py), (px + 20, py)],
                        ShapeStyle {
                            color: RGBColor(60, 60, 60).to_rgba(),
                            filled: false,
                            stroke_width: 1,
                        },
                    )
                });
        }
        legend_box(&mut chart, fs, SeriesLabelPosition::LowerRight)?;
    }
    Ok(())
}

fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..=5).contains(&mag) {
        format!("{v:.3e}")
    } else {
        let d = (3 - mag).max(0) as usize;
        format!("{v:.d$}")
    }
}

fn design_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &DesignChart,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let area = frame(root, &d.title, &d.note)?;
    let (_, h) = area.dim_in_pixel();
    let fs = font_size(h, 14.0);
    let (x, y) = (padded(d.view.0), padded(d.view.1));
    let mut chart = linear_chart(
        &area,
        x,
        y,
        "head angle (deg)",
        d.trail_label.as_str(),
        fs,
        (12, 4.5),
        true,
    )?;
    if d.region.len() >= 3 {
        let green = RGBColor(0, 158, 115);
        chart
            .draw_series(std::iter::once(Polygon::new(
                d.region.clone(),
                green.mix(0.18).filled(),
            )))
            .map_err(err)?
            .label(d.region_label.clone())
            .legend(move |(px, py)| {
                Rectangle::new([(px, py - 5), (px + 20, py + 5)], green.mix(0.4).filled())
            });
        let mut outline = d.region.clone();
        outline.push(d.region[0]);
        chart
            .draw_series(LineSeries::new(
                outline,
                ShapeStyle {
                    color: green.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                },
            ))
            .map_err(err)?;
    }
    let (pass_c, fail_c) = (colour(3), colour(4));
    let mut shown = (false, false);
    for b in &d.bicycles {
        if !in_view(b.at, x, y) {
            continue;
        }
        let c = if b.pass { pass_c } else { fail_c };
        let s = if b.pass {
            chart
                .draw_series(std::iter::once(Circle::new(b.at, 6, c.filled())))
                .map_err(err)?
        } else {
            chart
                .draw_series(std::iter::once(Cross::new(
                    b.at,
                    7,
                    ShapeStyle {
                        color: c.to_rgba(),
                        filled: false,
                        stroke_width: 3,
                    },
                )))
                .map_err(err)?
        };
        if b.pass && !shown.0 {
            shown.0 = true;
            s.label("passes the rule")
                .legend(move |(px, py)| Circle::new((px + 10, py), 5, pass_c.filled()));
        } else if !b.pass && !shown.1 {
            shown.1 = true;
            s.label("fails the rule").legend(move |(px, py)| {
                Cross::new(
                    (px + 10, py),
                    5,
                    ShapeStyle {
                        color: fail_c.to_rgba(),
                        filled: false,
                        stroke_width: 2,
                    },
                )
            });
        }
        chart
            .draw_series(std::iter::once(Text::new(
                format!(" {}", b.label),
                b.at,
                (FONT, fs * 0.9)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            )))
            .map_err(err)?;
    }
    legend_box(&mut chart, fs, SeriesLabelPosition::UpperRight)
}

/// Line segments of the `level` contour of a grid, by marching squares (`values[j][i]` at
/// `(xs[i], ys[j])`; cells with an undefined corner are skipped).
pub fn contour_segments(
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<Option<f64>>],
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..xs.len().saturating_sub(1) {
            let corner = |di: usize, dj: usize| {
                values
                    .get(j + dj)
                    .and_then(|r| r.get(i + di))
                    .copied()
                    .flatten()
            };
            let (Some(a), Some(b), Some(c), Some(d)) =
                (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1))
            else {
                continue;
            };
            // Corners in order around the cell: (i,j) (i+1,j) (i+1,j+1) (i,j+1).
            let pts = [
                (xs[i], ys[j], a),
                (xs[i + 1], ys[j], b),
                (xs[i + 1], ys[j + 1], c),
                (xs[i], ys[j + 1], d),
            ];
            let mut cuts = Vec::new();
            for k in 0..4 {
                let (p, q) = (pts[k], pts[(k + 1) % 4]);
                if (p.2 < level) != (q.2 < level) {
                    let t = (level - p.2) / (q.2 - p.2);
                    cuts.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
                }
            }
            if cuts.len() == 2 {
                out.push((cuts[0], cuts[1]));
            } else if cuts.len() == 4 {
                out.push((cuts[0], cuts[1]));
                out.push((cuts[2], cuts[3]));
            }
        }
    }
    out
}

fn map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &Map) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    if d.xs.len() < 2 || d.ys.len() < 2 {
        return Err(PlotError::Empty(
            "a map needs at least 2 x 2 grid points".into(),
        ));
    }
    let area = frame(root, &d.title, "")?;
    let (w, h) = area.dim_in_pixel();
    let fs = font_size(h, 13.0);
    let (plot, bar) = area.split_horizontally(w - (fs * 8.0) as u32);
    let x = (d.xs[0], d.xs[d.xs.len() - 1]);
    let y = (d.ys[0], d.ys[d.ys.len() - 1]);
    let defined: Vec<f64> = d
        .values
        .iter()
        .flatten()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let (vmin, vmax) = defined
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (vmin, vmax) = if defined.is_empty() {
        (0.0, 1.0)
    } else if vmax > vmin {
        (vmin, vmax)
    } else {
        (vmin - 0.5, vmax + 0.5)
    };
    let norm = |v: f64| ((v - vmin) / (vmax - vmin)).clamp(0.0, 1.0);
    let mut chart = linear_chart(
        &plot,
        x,
        y,
        d.x_label.as_str(),
        d.y_label.as_str(),
        fs,
        (12, 4.5),
        false,
    )?;
    // Cells centred on the grid points (half cells at the edges).
    let edge = |v: &[f64], k: usize| -> (f64, f64) {
        let lo = if k == 0 {
            v[0]
        } else {
            0.5 * (v[k - 1] + v[k])
        };
        let hi = if k + 1 == v.len() {
            v[k]
        } else {
            0.5 * (v[k] + v[k + 1])
        };
        (lo, hi)
    };
    let grey = RGBColor(200, 200, 200);
    let mut cells = Vec::with_capacity(d.xs.len() * d.ys.len());
    for (j, row) in d.values.iter().enumerate().take(d.ys.len()) {
        let (y0, y1) = edge(&d.ys, j);
        for (i, v) in row.iter().enumerate().take(d.xs.len()) {
            let (x0, x1) = edge(&d.xs, i);
            let c = match v {
                Some(v) if v.is_finite() => ViridisRGB::get_color(norm(*v)).filled(),
                _ => grey.filled(),
            };
            cells.push(Rectangle::new([(x0, y0), (x1, y1)], c));
        }
    }
    chart.draw_series(cells).map_err(err)?;
    for (k, &level) in d.contours.iter().enumerate() {
        let segs = contour_segments(&d.xs, &d.ys, &d.values, level);
        let style = ShapeStyle {
            color: RGBColor(255, 255, 255).to_rgba(),
            filled: false,
            stroke_width: 1,
        };
        chart
            .draw_series(
                segs.iter()
                    .map(|(a, b)| PathElement::new(vec![*a, *b], style)),
            )
            .map_err(err)?;
        // Label each level once, at its first segment.
        if let Some((a, _)) = segs.get(segs.len() / 2).or(segs.first()) {
            let _ = k;
            chart
                .draw_series(std::iter::once(Text::new(
                    short(level),
                    *a,
                    (FONT, fs * 0.8).into_font().color(&WHITE),
                )))
                .map_err(err)?;
        }
    }
    for m in d.bicycles.iter().filter(|m| in_view(m.at, x, y)) {
        chart
            .draw_series(std::iter::once(Circle::new(
                m.at,
                6,
                ShapeStyle {
                    color: RGBColor(213, 94, 0).to_rgba(),
                    filled: true,
                    stroke_width: 1,
                },
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!(" {}", m.label),
                m.at,
                (FONT, fs * 0.9)
                    .into_font()
                    .color(&WHITE)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            )))
            .map_err(err)?;
    }
    // Colour bar.
    let (bw, bh) = bar.dim_in_pixel();
    let top = (fs * 3.0) as i32;
    let bottom = bh as i32 - (fs * 4.0) as i32;
    let x0 = (fs * 0.8) as i32;
    let x1 = x0 + (fs * 1.5) as i32;
    let n = 100;
    for k in 0..n {
        let t = k as f64 / (n - 1) as f64;
        let ya = bottom - ((bottom - top) as f64 * (k as f64 / n as f64)) as i32;
        let yb = bottom - ((bottom - top) as f64 * ((k + 1) as f64 / n as f64)) as i32;
        bar.draw(&Rectangle::new(
            [(x0, yb), (x1, ya)],
            ViridisRGB::get_color(t).filled(),
        ))
        .map_err(err)?;
    }
    for k in 0..=4 {
        let t = k as f64 / 4.0;
        let yv = bottom - ((bottom - top) as f64 * t) as i32;
        bar.draw(&Text::new(
            short(vmin + t * (vmax - vmin)),
            (x1 + 4, yv),
            (FONT, fs * 0.85)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
    }
    // The label on two lines, name above unit, to fit the bar's width.
    let (name, unit) = match d.value_label.split_once(" (") {
        Some((n, u)) => (n.to_string(), format!("({u}")),
        None => (d.value_label.clone(), String::new()),
    };
    for (i, line) in [unit, name].iter().enumerate() {
        bar.draw(&Text::new(
            line.clone(),
            (x0, top - (fs * (0.4 + 1.0 * i as f64)) as i32),
            (FONT, fs * 0.8)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Bottom)),
        ))
        .map_err(err)?;
    }
    if defined.len() < d.xs.len() * d.ys.len() {
        let yb = bottom + (fs * 1.2) as i32;
        bar.draw(&Rectangle::new(
            [(x0, yb), (x1, yb + (fs * 1.2) as i32)],
            grey.filled(),
        ))
        .map_err(err)?;
        for (i, line) in d
            .undefined_label
            .split(' ')
            .collect::<Vec<_>>()
            .chunks(2)
            .enumerate()
        {
            bar.draw(&Text::new(
                line.join(" "),
                (x1 + 4, yb + (i as f64 * fs) as i32),
                (FONT, fs * 0.75)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Top)),
            ))
            .map_err(err)?;
        }
    }
    let _ = bw;
    Ok(())
}

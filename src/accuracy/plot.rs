//! The pictures of `umbra accuracy`, drawn with `plotters` into memory
//! (the caller writes them out): error against time with the Pareto front,
//! and the false-colour scale of the error images.

use std::sync::Once;

use plotters::prelude::*;
use plotters::style::FontStyle;
use umbra::reference::{FALSE_COLOUR_STOPS, false_colour_of};

use super::report::{Row, pareto_front};

/// The family every label is drawn in.
const FONT: &str = "sans-serif";

/// Registers the embedded font (Hack, from egui's default fonts) under
/// [`FONT`] once: `plotters` has no font of its own without the system's
/// font libraries, which a fresh machine need not have.
fn register_font() -> Result<(), String> {
    static REGISTER: Once = Once::new();
    let mut result = Ok(());
    REGISTER.call_once(|| {
        result = plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            epaint_default_fonts::HACK_REGULAR,
        )
        .map_err(|_| "the embedded plot font did not load".to_owned());
    });
    result
}

/// An RGB buffer as RGBA.
fn rgba(rgb: &[u8]) -> Vec<u8> {
    rgb.chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect()
}

/// The smallest mean error the log axis shows: a point with less (an
/// image the reference's own), is drawn there.
const ERROR_FLOOR: f64 = 1e-3;

/// Mean error (log) against milliseconds per frame (log), every point
/// labelled, the Pareto front drawn as a line through its points: RGBA8
/// of `width × height`.
pub fn pareto(rows: &[Row], title: &str, width: u32, height: u32) -> Result<Vec<u8>, String> {
    register_font()?;
    let mut rgb = vec![255u8; width as usize * height as usize * 3];
    draw_pareto(&mut rgb, rows, title, (width, height)).map_err(|e| format!("plot: {e}"))?;
    Ok(rgba(&rgb))
}

fn draw_pareto(
    rgb: &mut [u8],
    rows: &[Row],
    title: &str,
    size: (u32, u32),
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
    root.fill(&WHITE)?;
    let error = |r: &Row| r.error.mean.max(ERROR_FLOOR);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for r in rows {
        x0 = x0.min(r.ms_median);
        x1 = x1.max(r.ms_median);
        y0 = y0.min(error(r));
        y1 = y1.max(error(r));
    }
    if rows.is_empty() || !(x0 > 0.0 && x1.is_finite()) {
        return Err("no point to plot".into());
    }
    // A margin of a fifth of a decade on each side, for the labels.
    let pad = 10f64.powf(0.2);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(
            (x0 / pad..x1 * pad).log_scale(),
            (y0 / pad..y1 * pad).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("milliseconds per frame (median, shadow maps rendered)")
        .y_desc("mean error against the reference (8-bit levels)")
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|ms| format!("{ms:.0}"))
        .y_label_formatter(&|levels| format!("{levels}"))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()?;
    let front = pareto_front(rows);
    let blue = RGBColor(30, 90, 200);
    chart.draw_series(LineSeries::new(
        front.iter().map(|&i| (rows[i].ms_median, error(&rows[i]))),
        blue.stroke_width(2),
    ))?;
    let grey = RGBColor(120, 120, 120);
    let colour = |i: usize| if front.contains(&i) { blue } else { grey };
    for (i, r) in rows.iter().enumerate() {
        let dot = Circle::new((r.ms_median, error(r)), 4, colour(i).filled());
        chart.draw_series(std::iter::once(dot))?;
    }
    // Labels where they overlap neither another label nor a dot: the
    // front's first, each at the first free place around its dot.
    let at: Vec<(i32, i32)> = rows
        .iter()
        .map(|r| chart.backend_coord(&(r.ms_median, error(r))))
        .collect();
    let mut order: Vec<usize> = front.clone();
    order.extend((0..rows.len()).filter(|i| !front.contains(i)));
    let dots: Vec<Rect> = at.iter().map(|&(x, y)| Rect::around(x, y, 5)).collect();
    let mut placed: Vec<Rect> = Vec::new();
    for i in order {
        let name = &rows[i].point.name;
        let rect = place_label(at[i], label_width(name), &placed, &dots);
        placed.push(rect);
        // A label pushed away from its dot gets a leader line to it.
        let (x, y) = at[i];
        let near = (x.clamp(rect.x0, rect.x1), y.clamp(rect.y0, rect.y1));
        if (near.0 - x).abs().max((near.1 - y).abs()) > 16 {
            root.draw(&PathElement::new(
                vec![(x, y), near],
                RGBColor(190, 190, 190).stroke_width(1),
            ))?;
        }
        root.draw(&Text::new(
            name.clone(),
            (rect.x0, rect.y0),
            (FONT, LABEL_SIZE).into_font().color(&colour(i)),
        ))?;
    }
    root.present()?;
    Ok(())
}

/// Label height in pixels.
const LABEL_SIZE: i32 = 12;

/// The width of `text` in the monospaced label font (0.6 em a glyph).
fn label_width(text: &str) -> i32 {
    (text.chars().count() as f64 * 0.6 * f64::from(LABEL_SIZE)).ceil() as i32
}

/// A box in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Rect {
    fn around(x: i32, y: i32, r: i32) -> Self {
        Self {
            x0: x - r,
            y0: y - r,
            x1: x + r,
            y1: y + r,
        }
    }

    fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }
}

/// Where a label of `width` goes beside the dot at `(x, y)`: the first of
/// the places right, left, above and below it, stepping further out,
/// that overlaps no label `placed` and no dot; the least crowded one if
/// none is free.
fn place_label((x, y): (i32, i32), width: i32, placed: &[Rect], dots: &[Rect]) -> Rect {
    let h = LABEL_SIZE;
    let mut best: Option<(usize, Rect)> = None;
    for step in 0..6 {
        let lift = step * (h + 2);
        for (dx, dy) in [
            (7, -h - 2 - lift),
            (7, 2 + lift),
            (-7 - width, -h - 2 - lift),
            (-7 - width, 2 + lift),
        ] {
            let rect = Rect {
                x0: x + dx,
                y0: y + dy,
                x1: x + dx + width,
                y1: y + dy + h,
            };
            let crowd = placed
                .iter()
                .chain(dots)
                .filter(|other| rect.overlaps(other))
                .count();
            if crowd == 0 {
                return rect;
            }
            if best.is_none_or(|(c, _)| crowd < c) {
                best = Some((crowd, rect));
            }
        }
    }
    best.map_or(Rect::around(x, y, 0), |(_, rect)| rect)
}

/// The false-colour scale of the error images: a bar of the colours from
/// 1 to past the last stop with each stop labelled in levels. RGBA8 of
/// `width × height`.
pub fn error_scale(width: u32, height: u32) -> Result<Vec<u8>, String> {
    register_font()?;
    let mut rgb = vec![255u8; width as usize * height as usize * 3];
    draw_scale(&mut rgb, (width, height)).map_err(|e| format!("error scale: {e}"))?;
    Ok(rgba(&rgb))
}

fn draw_scale(rgb: &mut [u8], size: (u32, u32)) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
    root.fill(&WHITE)?;
    let (w, h) = (size.0 as i32, size.1 as i32);
    let (left, right) = (20, w - 20);
    let (top, bottom) = (h / 3, h * 2 / 3);
    let last = f64::from(FALSE_COLOUR_STOPS[FALSE_COLOUR_STOPS.len() - 1].0);
    // Position of `levels` along the bar, on log₂ from 1 to the last stop.
    let x_of =
        |levels: f64| left + ((levels.log2() / last.log2()) * f64::from(right - left)) as i32;
    for x in left..right {
        let levels = 2f64.powf(f64::from(x - left) / f64::from(right - left) * last.log2());
        let [r, g, b] = false_colour_of(levels.round().clamp(1.0, 255.0) as u8);
        root.draw(&Rectangle::new(
            [(x, top), (x + 1, bottom)],
            RGBColor(r, g, b).filled(),
        ))?;
    }
    root.draw(&Text::new(
        "levels off the reference (within 1: the reference, dimmed)",
        (left, 4),
        (FONT, 14).into_font(),
    ))?;
    for (levels, _) in FALSE_COLOUR_STOPS {
        let x = x_of(f64::from(levels));
        let label = if f64::from(levels) == last {
            format!("≥{levels}")
        } else {
            levels.to_string()
        };
        root.draw(&Text::new(
            label,
            (x - 4, bottom + 4),
            (FONT, 14).into_font(),
        ))?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A label goes to the first free place, past labels already there.
    #[test]
    fn labels_avoid_each_other_and_the_dots() {
        let dots = [Rect::around(100, 100, 5)];
        let first = place_label((100, 100), 40, &[], &dots);
        assert_eq!((first.x0, first.y1), (107, 98));
        let second = place_label((102, 101), 40, &[first], &dots);
        assert!(
            !second.overlaps(&first) && !second.overlaps(&dots[0]),
            "{second:?}"
        );
    }
}

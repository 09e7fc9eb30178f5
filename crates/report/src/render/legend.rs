//! The legend strip right of the panels.

use super::{colour, font, msg};
use crate::layout::LegendEntry;
use crate::options::FigureOptions;
use crate::plot::SeriesStyle;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Legend entries top to bottom: a swatch (bar, dashes, or marker) and the label; entries
/// that do not fit are summarised in a last line.
pub(super) fn draw_legend<DB: DrawingBackend>(
    side: &DrawingArea<DB, Shift>,
    legend: &[LegendEntry],
    notes: &[String],
    opts: &FigureOptions,
) -> std::result::Result<(), String> {
    let fs = opts.font_size as i32;
    let (_, h) = side.dim_in_pixel();
    let row = fs * 3 / 2;
    let top = fs + 8;
    let rows = ((h as i32 - top) / row).max(1) as usize;
    let total = legend.len() + notes.len();
    let shown = if total > rows { rows - 1 } else { total };
    let x0 = fs / 2;
    let sw = 2 * fs;
    let text = font(opts.font_size).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, e) in legend.iter().take(shown).enumerate() {
        let yc = top + k as i32 * row;
        let c = colour(e.colour);
        let t = (e.width as i32).max(3);
        let bar =
            |a: i32, b: i32| Rectangle::new([(a, yc - t / 2), (b, yc - t / 2 + t)], c.filled());
        match e.style {
            SeriesStyle::Line => side.draw(&bar(x0, x0 + sw)).map_err(msg)?,
            SeriesStyle::Dashed => {
                let d = sw / 5;
                for j in [0, 2 * d, 4 * d] {
                    side.draw(&bar(x0 + j, x0 + j + d)).map_err(msg)?;
                }
            }
            SeriesStyle::Markers | SeriesStyle::LineMarkers => {
                if e.style == SeriesStyle::LineMarkers {
                    side.draw(&bar(x0, x0 + sw)).map_err(msg)?;
                }
                side.draw(&Circle::new(
                    (x0 + sw / 2, yc),
                    (fs / 4).max(3) as u32,
                    c.filled(),
                ))
                .map_err(msg)?;
            }
        }
        side.draw(&Text::new(
            e.label.clone(),
            (x0 + sw + fs / 2, yc),
            text.clone(),
        ))
        .map_err(msg)?;
    }
    let mut lines: Vec<String> = notes
        .iter()
        .take(shown.saturating_sub(legend.len()))
        .cloned()
        .collect();
    if shown < total {
        lines.push(format!("… {} more", total - shown));
    }
    let first = shown.min(legend.len());
    for (k, line) in lines.iter().enumerate() {
        let yc = top + (first + k) as i32 * row;
        side.draw(&Text::new(line.clone(), (x0, yc), text.clone()))
            .map_err(msg)?;
    }
    Ok(())
}

//! Combining marks (the hat of θ̂) in bitmap text: plotters 0.3.7's ab_glyph rasteriser
//! places them badly, so the bitmap copy of a figure's text is rearranged.

use crate::plot::LinePlot;

/// Whether `c` is a combining diacritical mark (the hat of θ̂).
fn is_combining(c: char) -> bool {
    ('\u{0300}'..='\u{036F}').contains(&c)
}

/// Whether a combining mark above `base` would be drawn through it: letters taller than the
/// x-height (capitals, digits, ascenders, θ, δ, ...).
fn is_tall(base: char) -> bool {
    base.is_uppercase() || base.is_ascii_digit() || "bdfhijkltθδβλζξ".contains(base)
}

/// Text for the bitmap backend: each combining mark moved before its base letter, or dropped
/// where the base is tall.
///
/// plotters 0.3.7's ab_glyph rasteriser starts every glyph at the pen position and ignores its
/// left bearing, and the subset font has no mark positioning, so a zero-advance combining mark
/// lands right of the letter it belongs to ("φ^"). Drawn first, it lands over the letter;
/// over a tall letter it would cross the letter, so there it is left out ("θ̂" becomes "θ").
/// SVG text is left as written.
pub(crate) fn marks_first_text(text: &str) -> String {
    let mut out: Vec<char> = Vec::with_capacity(text.len());
    for c in text.chars() {
        match out.pop() {
            Some(base) if is_combining(c) && !is_combining(base) => {
                if !is_tall(base) {
                    out.push(c);
                }
                out.push(base);
            }
            prev => {
                out.extend(prev);
                out.push(c);
            }
        }
    }
    out.into_iter().collect()
}

/// A copy of `plot` with [`marks_first_text`] applied to every text, if any text needs it.
pub(super) fn marks_first(plot: &LinePlot) -> Option<LinePlot> {
    let needs = |s: &str| s.chars().any(is_combining);
    let any = plot.title.as_deref().is_some_and(needs)
        || plot.notes.iter().any(|n| needs(n))
        || plot.panels.iter().any(|p| {
            needs(&p.x_label)
                || needs(&p.y_label)
                || p.caption.as_deref().is_some_and(needs)
                || p.series
                    .iter()
                    .any(|s| s.label.as_deref().is_some_and(needs))
        });
    if !any {
        return None;
    }
    let mut copy = plot.clone();
    let fix = |s: &mut String| *s = marks_first_text(s);
    copy.title.iter_mut().for_each(fix);
    copy.notes.iter_mut().for_each(fix);
    for p in &mut copy.panels {
        fix(&mut p.x_label);
        fix(&mut p.y_label);
        p.caption.iter_mut().for_each(fix);
        for s in &mut p.series {
            s.label.iter_mut().for_each(fix);
        }
    }
    Some(copy)
}

#[cfg(test)]
mod tests {
    use super::marks_first_text;

    #[test]
    fn bitmap_text_puts_hats_before_short_letters_and_drops_them_over_tall_ones() {
        assert_eq!(
            marks_first_text("adaptive gain φ\u{302}_i"),
            "adaptive gain \u{302}φ_i"
        );
        assert_eq!(marks_first_text("‖θ\u{302}_i‖"), "‖θ_i‖");
        assert_eq!(marks_first_text("time t (s)"), "time t (s)");
        // a mark at the very start has no base and stays
        assert_eq!(marks_first_text("\u{302}x"), "\u{302}x");
    }
}

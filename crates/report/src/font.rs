//! The embedded font, registered once with plotters' `ab_glyph` text backend.
//!
//! PNG text is rasterised from these bytes, so no system font library is involved; SVG text
//! names the same generic family and leaves the glyphs to the viewer.

use crate::error::{ReportError, Result};
use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// DejaVu Sans, subset to Latin, Greek and mathematical symbols (see `assets/README.md`).
pub const FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");

/// The family name every text element of this crate uses.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers [`FONT_BYTES`] under [`FAMILY`] the first time it is called.
pub(crate) fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok { Ok(()) } else { Err(ReportError::Font) }
}

//! Helpers shared by the xtask end-to-end tests.
#![allow(dead_code)]

use std::path::Path;

/// Width and height of a PNG file, after checking its signature (IHDR is the first chunk:
/// width and height are big-endian u32 at bytes 16..24).
pub fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

//! Radiance `.hdr` and OpenEXR files, decoded by the `image` crate.

use std::io::Cursor;
use std::path::Path;

use image::{ImageFormat, ImageReader};

use crate::error::{Error, Result, one_line};

use super::map::EnvironmentMap;

/// The most bytes of a map file: a 16k × 8k RGB float map, uncompressed.
pub const MAX_MAP_BYTES: u64 = 2 << 30;

/// Reads the HDR environment map at `path`; any other file, or a map that
/// [`EnvironmentMap::new`] refuses, is a usage error naming the file.
pub fn load(path: &Path) -> Result<EnvironmentMap> {
    let name = path.display();
    let fail = |what: String| Error::usage(one_line(&format!("environment map {name}: {what}")));
    let bytes = crate::input::read_bytes(path, MAX_MAP_BYTES)
        .map_err(|e| fail(format!("cannot read it: {e}")))?;
    let reader = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| fail(format!("cannot read it: {e}")))?;
    match reader.format() {
        Some(ImageFormat::Hdr | ImageFormat::OpenExr) => {}
        _ => return Err(fail("not a Radiance .hdr or OpenEXR file".to_string())),
    }
    let image = reader
        .decode()
        .map_err(|e| fail(format!("cannot decode it: {e}")))?
        .into_rgb32f();
    let (width, height) = (image.width() as usize, image.height() as usize);
    let texels = image.pixels().map(|p| p.0).collect();
    EnvironmentMap::new(width, height, texels).map_err(fail)
}

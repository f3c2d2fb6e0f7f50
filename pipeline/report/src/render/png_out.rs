//! PNG output: RGB8, fixed encoder settings (so the same image gives the same bytes), written
//! atomically (a temporary file in the target folder, then a rename).

use super::{Image, RenderError};
use std::path::Path;

/// The image as PNG bytes (RGB, 8 bits per channel, adaptive filtering, balanced compression).
pub fn encode_png(image: &Image) -> Result<Vec<u8>, RenderError> {
    if image.width == 0 || image.height == 0 {
        return Err(super::bad(
            "image size",
            format!("{}x{}", image.width, image.height),
            "must not be empty",
        ));
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, image.width, image.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Balanced);
        let mut w = enc
            .write_header()
            .map_err(|e| RenderError::Png(e.to_string()))?;
        w.write_image_data(&image.bytes())
            .map_err(|e| RenderError::Png(e.to_string()))?;
        w.finish().map_err(|e| RenderError::Png(e.to_string()))?;
    }
    Ok(out)
}

/// Writes the image as PNG to `path` atomically, creating the parent folder.
pub fn write_png(path: &Path, image: &Image) -> Result<(), RenderError> {
    let bytes = encode_png(image)?;
    write_atomic(path, &bytes)
}

/// Writes bytes to `path` through a temporary file in the same folder and a rename, so a reader
/// never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    crate::artifacts::write_bytes_atomic(path, bytes).map_err(|source| RenderError::Io {
        path: path.to_path_buf(),
        source,
    })
}

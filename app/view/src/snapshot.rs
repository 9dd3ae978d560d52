//! The 3D view to a PNG file, headless: what `teleassist run --snapshot` writes.

use std::path::Path;

use teleassist_render::{Image, View, render_image};
use thiserror::Error;

use super::scene::ViewInputs;

/// Why a snapshot could not be written.
#[derive(Debug, Error)]
pub enum SnapshotError {
    /// The view could not be drawn.
    #[error(transparent)]
    Render(#[from] teleassist_render::RenderError),
    /// The PNG could not be written.
    #[error("{path}: {reason}")]
    Write {
        /// The file.
        path: String,
        /// What failed.
        reason: String,
    },
}

/// Writes an image as an 8-bit RGBA PNG.
///
/// # Errors
/// [`SnapshotError::Write`].
pub fn write_png(path: &Path, image: &Image) -> Result<(), SnapshotError> {
    let fail = |reason: String| SnapshotError::Write { path: path.display().to_string(), reason };
    let file = std::fs::File::create(path).map_err(|e| fail(e.to_string()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| fail(e.to_string()))?;
    writer.write_image_data(&image.rgba).map_err(|e| fail(e.to_string()))?;
    writer.finish().map_err(|e| fail(e.to_string()))
}

/// Draws the view headless; returns the image and the adapter that drew it.
///
/// # Errors
/// [`SnapshotError::Render`].
pub fn render_view(
    inputs: &ViewInputs<'_>,
    view: View,
    width: u32,
    height: u32,
) -> Result<(Image, String), SnapshotError> {
    let scene = inputs.scene(view, width as f32 / height.max(1) as f32);
    Ok(render_image(&scene, width, height)?)
}

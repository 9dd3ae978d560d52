//! Comparing rendered images with the reference PNGs in `tests/snapshots/`, with a tolerance;
//! `UPDATE_SNAPSHOTS=1` rewrites them; a failure writes `<name>.new.png` (what was drawn) and
//! `<name>.diff.png` (where it differs) beside the reference and says where they are. A missing
//! reference is written and fails the test, so that it is looked at before it is checked in.

use std::path::{Path, PathBuf};

use teleassist_render::Image;

/// How different an image may be from its reference.
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    /// Largest mean absolute difference per channel, in 0…255 units.
    pub mean: f64,
    /// Largest share of pixels that differ by more than `threshold` in some channel.
    pub pixels: f64,
    /// The per-channel difference that makes a pixel count as differing.
    pub threshold: u8,
}

/// The tolerance of the 3D view's snapshots. lavapipe draws the same bytes run to run; these
/// bounds leave room for another Mesa or LLVM on another machine rasterising thin lines, MSAA
/// edges and glyph coverage a little differently (a few hundred pixels of 921 600), while a
/// moved arm, a missing marker or a changed label (thousands of pixels) fails.
pub const VIEW: Tolerance = Tolerance { mean: 0.6, pixels: 0.004, threshold: 40 };

fn snapshot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("snapshots")
}

fn read_png(path: &Path) -> Option<Image> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).ok()?));
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()?];
    let info = reader.next_frame(&mut buf).ok()?;
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return None;
    }
    buf.truncate(info.buffer_size());
    Some(Image { width: info.width, height: info.height, rgba: buf })
}

/// Writes an RGBA image as PNG.
///
/// # Panics
/// When the file cannot be written.
pub fn write_png(path: &Path, image: &Image) {
    let file = std::fs::File::create(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().expect("PNG header");
    writer.write_image_data(&image.rgba).expect("PNG data");
}

/// Compares `image` with `snapshots/<name>.png`.
///
/// # Panics
/// When it differs beyond the tolerance, or has no reference yet.
pub fn check(name: &str, image: &Image, tolerance: Tolerance) {
    let dir = snapshot_dir();
    std::fs::create_dir_all(&dir).expect("snapshot folder");
    let reference_path = dir.join(format!("{name}.png"));
    let new_path = dir.join(format!("{name}.new.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        write_png(&reference_path, image);
        let _ = std::fs::remove_file(&new_path);
        let _ = std::fs::remove_file(&diff_path);
        return;
    }
    let Some(reference) = read_png(&reference_path) else {
        write_png(&reference_path, image);
        panic!(
            "no reference for {name}: written to {}; look at it, then commit it",
            reference_path.display()
        );
    };
    assert_eq!(
        (reference.width, reference.height),
        (image.width, image.height),
        "{name}: size differs from the reference"
    );
    let mut total = 0u64;
    let mut differing = 0usize;
    let mut diff =
        Image { width: image.width, height: image.height, rgba: vec![0; image.rgba.len()] };
    for (i, (a, b)) in image.rgba.chunks_exact(4).zip(reference.rgba.chunks_exact(4)).enumerate() {
        let d: [u8; 3] = std::array::from_fn(|c| a[c].abs_diff(b[c]));
        total += d.iter().map(|v| u64::from(*v)).sum::<u64>();
        let worst = d.iter().copied().max().unwrap_or(0);
        if worst > tolerance.threshold {
            differing += 1;
        }
        diff.rgba[i * 4..i * 4 + 4].copy_from_slice(&[
            worst.saturating_mul(4),
            0,
            if worst > tolerance.threshold { 255 } else { 0 },
            255,
        ]);
    }
    let pixels = (image.width * image.height) as usize;
    let mean = total as f64 / (pixels * 3) as f64;
    let share = differing as f64 / pixels as f64;
    if mean > tolerance.mean || share > tolerance.pixels {
        write_png(&new_path, image);
        write_png(&diff_path, &diff);
        panic!(
            "{name} differs from its reference: mean {mean:.3} (at most {}), {differing} pixels ({:.3} %, at most {:.3} %) beyond {}\n  drawn: {}\n  diff:  {}\n  (UPDATE_SNAPSHOTS=1 accepts it)",
            tolerance.mean,
            share * 100.0,
            tolerance.pixels * 100.0,
            tolerance.threshold,
            new_path.display(),
            diff_path.display()
        );
    }
    let _ = std::fs::remove_file(&new_path);
    let _ = std::fs::remove_file(&diff_path);
}

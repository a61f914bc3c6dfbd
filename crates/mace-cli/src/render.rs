//! Pixel rendering of grids into RGB images: free cells white, walls black, at an integer
//! number of pixels per cell (or an integer number of cells per pixel for maps too big to
//! show whole). Overlays (robots, frontiers, paths) are drawn on the returned image by their
//! own code; writing files is the caller's business.

use image::{Rgb, RgbImage};
use mace_core::{Truth, TruthGrid};

/// Colour of a free cell.
pub const FREE_RGB: Rgb<u8> = Rgb([255, 255, 255]);
/// Colour of an occupied cell.
pub const OCCUPIED_RGB: Rgb<u8> = Rgb([0, 0, 0]);

/// The longest image side `mace` writes, in pixels. Larger renders are refused or shrunk so
/// an accidental `--scale` cannot fill the disk.
pub const MAX_SIDE_PX: u32 = 8192;

/// Renders `truth` with `scale_px` × `scale_px` pixels per cell (a `scale_px` of 0 counts as
/// 1). The image is `width · scale_px` by `height · scale_px`, row 0 on top as in the grid.
///
/// # Complexity
/// `O(pixels)`.
pub fn truth_to_rgb(truth: &TruthGrid, scale_px: u32) -> RgbImage {
    let scale = scale_px.max(1);
    let w = truth.width();
    RgbImage::from_fn(truth.width() * scale, truth.height() * scale, |px, py| {
        let idx = (py / scale) as usize * w as usize + (px / scale) as usize;
        colour(truth.at(idx))
    })
}

/// Renders `truth` shrunk by `cells_per_px` in each direction (0 counts as 1): each pixel
/// covers a block of cells and is black when **any** of them is a wall, so one-cell walls
/// stay visible and a shrunk map never shows a gap that is not there. The image is
/// `ceil(width / cells_per_px)` by `ceil(height / cells_per_px)`.
///
/// # Complexity
/// `O(cells)`.
pub fn truth_to_rgb_shrunk(truth: &TruthGrid, cells_per_px: u32) -> RgbImage {
    let k = cells_per_px.max(1);
    let (w, h) = (truth.width(), truth.height());
    let mut img = RgbImage::from_pixel(w.div_ceil(k), h.div_ceil(k), FREE_RGB);
    for (idx, &t) in truth.cells().iter().enumerate() {
        if t == Truth::Occupied {
            let (x, y) = (idx as u32 % w, idx as u32 / w);
            img.put_pixel(x / k, y / k, OCCUPIED_RGB);
        }
    }
    img
}

/// Encodes an image as PNG bytes (the `image` crate's default encoder settings, so the same
/// image always gives the same bytes with the locked dependency versions).
///
/// # Errors
/// Only if the encoder fails, which it does not for in-memory RGB images.
pub fn png_bytes(img: &RgbImage) -> image::ImageResult<Vec<u8>> {
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)?;
    Ok(bytes)
}

fn colour(t: Truth) -> Rgb<u8> {
    match t {
        Truth::Free => FREE_RGB,
        Truth::Occupied => OCCUPIED_RGB,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mace_core::formats::ascii;

    #[test]
    fn scaled_pixels_follow_cells() {
        let truth = ascii::parse("#..\n.#.\n").unwrap().truth;
        let img = truth_to_rgb(&truth, 3);
        assert_eq!(img.dimensions(), (9, 6));
        assert_eq!(*img.get_pixel(0, 0), OCCUPIED_RGB);
        assert_eq!(*img.get_pixel(2, 2), OCCUPIED_RGB, "same cell as (0, 0)");
        assert_eq!(*img.get_pixel(3, 0), FREE_RGB);
        assert_eq!(*img.get_pixel(4, 4), OCCUPIED_RGB, "cell (1, 1)");
        assert_eq!(*img.get_pixel(8, 5), FREE_RGB);
        assert_eq!(truth_to_rgb(&truth, 0).dimensions(), (3, 2));
    }

    #[test]
    fn shrinking_keeps_thin_walls() {
        let truth = ascii::parse(".....\n...#.\n.....\n").unwrap().truth;
        let img = truth_to_rgb_shrunk(&truth, 2);
        assert_eq!(img.dimensions(), (3, 2));
        assert_eq!(*img.get_pixel(1, 0), OCCUPIED_RGB, "block of cells x 2..4, y 0..2");
        let free = img.pixels().filter(|&&p| p == FREE_RGB).count();
        assert_eq!(free, 5);
    }
}

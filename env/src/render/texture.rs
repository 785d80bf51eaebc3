//! Procedural textures as small periodic luminance tiles, built once.
//!
//! A tile is `TILE x TILE` bytes; the value [`UNIT`] means "the base colour".
//! Shading multiplies a face's colour by `tile / UNIT`, so textures cost one
//! table lookup per pixel. Tiles wrap seamlessly (all noise is periodic).

use crate::catalog::Texture;
use std::sync::OnceLock;

/// Tile side in texels (a power of two).
pub(super) const TILE: usize = 64;
/// Texel value meaning "unchanged colour".
pub(super) const UNIT: f32 = 200.0;
/// Tile index of the blotchy dirt overlay.
pub(super) const DIRT: u8 = 8;
/// Tile index of the bright screen speckle.
pub(super) const SCREEN: u8 = 9;
const COUNT: usize = 10;

/// The tile index of a catalog texture.
pub(super) fn index(t: Texture) -> u8 {
    match t {
        Texture::Plain => 0,
        Texture::Wood => 1,
        Texture::Checker => 2,
        Texture::Stripes => 3,
        Texture::Noise => 4,
        Texture::Tile => 5,
        Texture::Fabric => 6,
        Texture::Metal => 7,
    }
}

/// Texels per metre of each tile.
pub(super) fn scale(tex: u8) -> f32 {
    match tex {
        1 => 80.0,
        2 => 200.0,
        3 => 160.0,
        4 => 150.0,
        5 => 160.0,
        6 => 420.0,
        7 => 120.0,
        DIRT => 140.0,
        SCREEN => 180.0,
        _ => 0.0,
    }
}

/// All tiles, `COUNT * TILE * TILE` bytes.
pub(super) fn tiles() -> &'static [u8] {
    static TILES: OnceLock<Vec<u8>> = OnceLock::new();
    TILES.get_or_init(build)
}

fn hash(x: u32, y: u32, seed: u32) -> u32 {
    let mut h =
        x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841) ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^ (h >> 15)
}

/// Uniform value in [0, 1) per lattice point.
fn lattice(x: u32, y: u32, seed: u32) -> f32 {
    (hash(x, y, seed) >> 8) as f32 / (1u32 << 24) as f32
}

/// Smooth periodic value noise in [0, 1) with `cells` lattice cells per tile.
fn vnoise(x: usize, y: usize, cells: usize, seed: u32) -> f32 {
    let c = TILE / cells;
    let (gx, gy) = (x / c, y / c);
    let (fx, fy) = ((x % c) as f32 / c as f32, (y % c) as f32 / c as f32);
    let (sx, sy) = (fx * fx * (3.0 - 2.0 * fx), fy * fy * (3.0 - 2.0 * fy));
    let at = |i: usize, j: usize| lattice((i % cells) as u32, (j % cells) as u32, seed);
    let top = at(gx, gy) * (1.0 - sx) + at(gx + 1, gy) * sx;
    let bot = at(gx, gy + 1) * (1.0 - sx) + at(gx + 1, gy + 1) * sx;
    top * (1.0 - sy) + bot * sy
}

fn texel(kind: usize, x: usize, y: usize) -> f32 {
    let fine = lattice(x as u32, y as u32, 7 + kind as u32);
    match kind {
        // Wood: four boards per tile along u with seams, each its own shade, and
        // gently warped grain lines.
        1 => {
            let board = y / 16;
            let seam = if y & 15 == 0 { -45.0 } else { 0.0 };
            let tone = 24.0 * (lattice(board as u32, 0, 13) - 0.5);
            let warp = vnoise(x, y, 4, 11) * 2.5;
            let t = (y as f32 / 16.0 * 3.0 + warp) * std::f32::consts::TAU;
            200.0 + tone + seam + 9.0 * t.sin() + 4.0 * (fine - 0.5)
        }
        2 => {
            if (x / 32 + y / 32) & 1 == 0 {
                228.0
            } else {
                165.0
            }
        }
        3 => {
            if (y / 8) & 1 == 0 {
                222.0
            } else {
                172.0
            }
        }
        4 => 200.0 + 36.0 * (vnoise(x, y, 8, 3) - 0.5) + 16.0 * (vnoise(x, y, 32, 4) - 0.5),
        // Tiles: one 64-texel tile with a grout border.
        5 => {
            if x % 64 < 2 || y % 64 < 2 {
                140.0
            } else {
                208.0 + 12.0 * (vnoise(x, y, 4, 5) - 0.5)
            }
        }
        6 => {
            let weave = if ((x / 2) + (y / 2)) & 1 == 0 {
                12.0
            } else {
                -12.0
            };
            200.0 + weave + 16.0 * (fine - 0.5)
        }
        // Brushed metal: streaks along u.
        7 => 205.0 + 22.0 * (vnoise(0, y, 16, 21) - 0.5) + 6.0 * (fine - 0.5),
        // Dirt: dark blotches.
        8 => {
            let n = vnoise(x, y, 8, 31);
            if n > 0.55 {
                125.0
            } else {
                200.0
            }
        }
        9 => 190.0 + 25.0 * vnoise(x, y, 4, 41),
        _ => UNIT,
    }
}

fn build() -> Vec<u8> {
    let mut v = vec![0u8; COUNT * TILE * TILE];
    for k in 0..COUNT {
        for y in 0..TILE {
            for x in 0..TILE {
                v[(k * TILE + y) * TILE + x] = texel(k, x, y).clamp(0.0, 255.0) as u8;
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_are_built_and_plain_is_unit() {
        let t = tiles();
        assert_eq!(t.len(), COUNT * TILE * TILE);
        assert!(t[..TILE * TILE].iter().all(|&v| v as f32 == UNIT));
        // Textured tiles vary.
        for k in 1..COUNT {
            let s = &t[k * TILE * TILE..(k + 1) * TILE * TILE];
            assert!(s.iter().max() > s.iter().min(), "tile {k} is flat");
        }
    }
}

//! The one PNG codec of hearth: 8-bit grey or RGB images to PNG bytes and back
//! (the Python package writes its images through these).
//!
//! Invariant: `decode(encode(img)) == img` for every image this encodes; bad
//! shapes and foreign formats are errors that say what is accepted.

use std::io;
use std::path::Path;

/// Channels of an 8-bit image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channels {
    /// One byte per pixel.
    Grey,
    /// Three bytes per pixel.
    Rgb,
}

impl Channels {
    /// Bytes per pixel.
    pub fn count(self) -> usize {
        match self {
            Channels::Grey => 1,
            Channels::Rgb => 3,
        }
    }
}

/// An 8-bit image: row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Grey or RGB.
    pub channels: Channels,
    /// `width * height * channels` bytes.
    pub data: Vec<u8>,
}

/// Why an image could not be encoded or decoded.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The buffer does not match the shape.
    #[error(
        "an image of {width}x{height} with {channels} channel(s) needs {need} bytes, got {got}"
    )]
    Size {
        /// Width.
        width: usize,
        /// Height.
        height: usize,
        /// Channels.
        channels: usize,
        /// Bytes needed.
        need: usize,
        /// Bytes given.
        got: usize,
    },
    /// An empty image.
    #[error("PNG images must not be empty, got {0}x{1}")]
    Empty(usize, usize),
    /// Not a PNG this codec reads.
    #[error("not an 8-bit grey or RGB PNG: {0}")]
    Format(String),
    /// The file could not be read or written.
    #[error(transparent)]
    Io(#[from] io::Error),
}

/// Encodes an image as PNG bytes.
pub fn encode_png(
    width: usize,
    height: usize,
    channels: Channels,
    data: &[u8],
) -> Result<Vec<u8>, PngError> {
    if width == 0 || height == 0 {
        return Err(PngError::Empty(width, height));
    }
    let need = width * height * channels.count();
    if data.len() != need {
        return Err(PngError::Size {
            width,
            height,
            channels: channels.count(),
            need,
            got: data.len(),
        });
    }
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, width as u32, height as u32);
    enc.set_color(match channels {
        Channels::Grey => png::ColorType::Grayscale,
        Channels::Rgb => png::ColorType::Rgb,
    });
    enc.set_depth(png::BitDepth::Eight);
    let fmt = |e: png::EncodingError| PngError::Format(e.to_string());
    let mut writer = enc.write_header().map_err(fmt)?;
    writer.write_image_data(data).map_err(fmt)?;
    writer.finish().map_err(fmt)?;
    Ok(out)
}

/// Decodes 8-bit grey or RGB PNG bytes.
pub fn decode_png(bytes: &[u8]) -> Result<Image, PngError> {
    let fmt = |e: png::DecodingError| PngError::Format(e.to_string());
    let mut reader = png::Decoder::new(bytes).read_info().map_err(fmt)?;
    let info = reader.info();
    let channels = match (info.color_type, info.bit_depth) {
        (png::ColorType::Grayscale, png::BitDepth::Eight) => Channels::Grey,
        (png::ColorType::Rgb, png::BitDepth::Eight) => Channels::Rgb,
        (c, d) => return Err(PngError::Format(format!("{c:?} at {d:?}"))),
    };
    let (width, height) = (info.width as usize, info.height as usize);
    let mut data = vec![0; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut data).map_err(fmt)?;
    data.truncate(frame.buffer_size());
    Ok(Image {
        width,
        height,
        channels,
        data,
    })
}

/// Writes an 8-bit RGB PNG file.
pub fn write_png(path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<(), PngError> {
    let bytes = encode_png(width, height, Channels::Rgb, rgb)?;
    std::fs::write(path, bytes)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_round_trip_and_bad_shapes_are_refused() {
        let rgb: Vec<u8> = (0..5 * 3 * 3).map(|i| (i * 7) as u8).collect();
        let grey: Vec<u8> = (0..4 * 2).map(|i| (i * 31) as u8).collect();
        for (w, h, c, d) in [(5, 3, Channels::Rgb, &rgb), (4, 2, Channels::Grey, &grey)] {
            let bytes = encode_png(w, h, c, d).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
            let img = decode_png(&bytes).unwrap();
            assert_eq!((img.width, img.height, img.channels), (w, h, c));
            assert_eq!(&img.data, d);
        }
        let e = encode_png(5, 3, Channels::Rgb, &rgb[1..]).unwrap_err();
        assert!(e.to_string().contains("needs 45 bytes, got 44"), "{e}");
        assert!(matches!(
            encode_png(0, 3, Channels::Grey, &[]),
            Err(PngError::Empty(0, 3))
        ));
        assert!(matches!(decode_png(b"GIF89a"), Err(PngError::Format(_))));
    }
}

//! The rendered image: 8-bit sRGB RGBA, rows top to bottom; PNG encoding and
//! a tolerant comparison for snapshot tests.

use crate::error::{RenderError, RenderResult};

/// An 8-bit RGBA image, sRGB-encoded (straight alpha, always opaque here).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbaImage {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

impl RgbaImage {
    /// Wraps `data` (`width * height * 4` bytes, row-major, top row first).
    ///
    /// # Panics
    /// If the length does not match (a programming error inside this crate).
    pub(crate) fn from_raw(width: u32, height: u32, data: Vec<u8>) -> Self {
        assert_eq!(
            data.len(),
            width as usize * height as usize * 4,
            "image buffer size"
        );
        RgbaImage {
            width,
            height,
            data,
        }
    }

    pub fn width(&self) -> u32 {
        self.width
    }
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Pixels, `[r, g, b, a]` per pixel, row-major, top row first.
    pub fn as_bytes(&self) -> &[u8] {
        &self.data
    }
    /// The pixel at column `x`, row `y` (top row 0).
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        Some([
            self.data[i],
            self.data[i + 1],
            self.data[i + 2],
            self.data[i + 3],
        ])
    }

    /// PNG bytes (8-bit RGBA, tagged sRGB).
    pub fn to_png(&self) -> RenderResult<Vec<u8>> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width, self.height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            // Fast (fdeflate): several times quicker than the default at about 20 % larger files.
            enc.set_compression(png::Compression::Fast);
            let mut w = enc
                .write_header()
                .map_err(|e| RenderError::Png(e.to_string()))?;
            w.write_image_data(&self.data)
                .map_err(|e| RenderError::Png(e.to_string()))?;
            w.finish().map_err(|e| RenderError::Png(e.to_string()))?;
        }
        Ok(out)
    }

    /// Decodes an 8-bit RGBA or RGB PNG (as written by [`RgbaImage::to_png`]).
    pub fn from_png(bytes: &[u8]) -> RenderResult<Self> {
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec
            .read_info()
            .map_err(|e| RenderError::Png(e.to_string()))?;
        let mut buf = vec![
            0;
            reader
                .output_buffer_size()
                .ok_or_else(|| RenderError::Png("image too large".into()))?
        ];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| RenderError::Png(e.to_string()))?;
        if info.bit_depth != png::BitDepth::Eight {
            return Err(RenderError::Png(format!(
                "unsupported bit depth {:?}",
                info.bit_depth
            )));
        }
        let px = (info.width * info.height) as usize;
        let data = match info.color_type {
            png::ColorType::Rgba => buf[..px * 4].to_vec(),
            png::ColorType::Rgb => buf[..px * 3]
                .chunks_exact(3)
                .flat_map(|c| [c[0], c[1], c[2], 255])
                .collect(),
            other => {
                return Err(RenderError::Png(format!(
                    "unsupported colour type {other:?}"
                )));
            }
        };
        Ok(RgbaImage::from_raw(info.width, info.height, data))
    }

    /// Compares with `other` pixel by pixel (RGB channels).
    ///
    /// Returns `None` when the sizes differ.
    pub fn diff(&self, other: &RgbaImage, channel_threshold: u8) -> Option<ImageDiff> {
        if self.width != other.width || self.height != other.height {
            return None;
        }
        let mut differing = 0u64;
        let mut sum = 0u64;
        let mut max = 0u8;
        for (a, b) in self.data.chunks_exact(4).zip(other.data.chunks_exact(4)) {
            let d = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
            sum += (0..3).map(|k| u64::from(a[k].abs_diff(b[k]))).sum::<u64>();
            max = max.max(d);
            if d > channel_threshold {
                differing += 1;
            }
        }
        let px = (self.width as u64 * self.height as u64).max(1);
        Some(ImageDiff {
            differing_share: differing as f64 / px as f64,
            mean_abs_diff: sum as f64 / (px * 3) as f64,
            max_channel_diff: max,
        })
    }
}

/// How far two images are apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageDiff {
    /// Share of pixels (0..=1) with a channel differing by more than the threshold.
    pub differing_share: f64,
    /// Mean absolute difference over all RGB channels, in 8-bit levels.
    pub mean_abs_diff: f64,
    /// Largest channel difference, 8-bit levels.
    pub max_channel_diff: u8,
}

impl ImageDiff {
    pub fn is_exact(&self) -> bool {
        self.max_channel_diff == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_and_diff() {
        let mut data = vec![0u8; 4 * 3 * 2];
        for (i, b) in data.iter_mut().enumerate() {
            *b = if i % 4 == 3 { 255 } else { (i * 10) as u8 };
        }
        let img = RgbaImage::from_raw(3, 2, data);
        let back = RgbaImage::from_png(&img.to_png().unwrap()).unwrap();
        assert_eq!(back, img);
        let d = img.diff(&back, 0).unwrap();
        assert!(d.is_exact() && d.differing_share == 0.0);
        let mut other = img.as_bytes().to_vec();
        other[0] = other[0].wrapping_add(20);
        let d = img.diff(&RgbaImage::from_raw(3, 2, other), 8).unwrap();
        assert!((d.differing_share - 1.0 / 6.0).abs() < 1e-12);
        assert_eq!(d.max_channel_diff, 20);
        assert!(
            img.diff(&RgbaImage::from_raw(2, 3, vec![0; 24]), 0)
                .is_none()
        );
    }
}

//! The Jakob–Hanika coefficient table (`srgb_jh16.spec`, see [`super::upsample`]) and its
//! trilinear fetch: RGB → the sigmoid polynomial's three coefficients.
//!
//! The `rgb2spec` crate's own fetch is the definition; this one does the same arithmetic in
//! the same order (tested bit for bit against it), with the table's resolution known when
//! compiling, so that the eight corners are read without a bounds check each and the scale's
//! interval is found without a branch per step. The gradient sky's colour changes with every
//! direction and misses the memo of [`super::upsample`], so the fetch runs about once a
//! spectral sample; the crate's took 6–8 % of a sample's instructions.

use std::sync::OnceLock;

/// Cells per axis of the embedded table.
const RES: usize = 16;
/// Coefficients per entry.
const COEFFS: usize = 3;
/// Strides between neighbouring entries along x, y and z.
const DX: usize = COEFFS;
const DY: usize = COEFFS * RES;
const DZ: usize = COEFFS * RES * RES;
/// Floats of the table: three blocks (the largest component r, g or b), RES³ entries each.
const DATA: usize = 3 * RES * RES * RES * COEFFS;

/// The embedded file: "SPEC", the resolution (u32), RES scale values, then the data (f32 LE).
pub(super) const TABLE_BYTES: &[u8] = include_bytes!("srgb_jh16.spec");

/// The table: `scale` maps the largest component to the z axis (increasing), `data` holds
/// the coefficients, block by block, z, y, x.
pub(super) struct Coefficients {
    scale: [f32; RES],
    data: Box<[f32]>,
}

/// The embedded table, read once.
pub(super) fn coefficients() -> &'static Coefficients {
    static TABLE: OnceLock<Coefficients> = OnceLock::new();
    TABLE.get_or_init(|| {
        Coefficients::read(TABLE_BYTES).expect("the embedded Jakob–Hanika table is valid")
    })
}

impl Coefficients {
    /// Reads the file format of Jakob and Hanika's `rgb2spec` (and of the crate), at
    /// resolution [`RES`].
    fn read(bytes: &[u8]) -> Result<Self, String> {
        let floats = |b: &[u8]| -> Vec<f32> {
            b.chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect()
        };
        let (head, rest) = bytes.split_at_checked(8).ok_or("shorter than its header")?;
        if &head[..4] != b"SPEC"
            || u32::from_le_bytes([head[4], head[5], head[6], head[7]]) != RES as u32
        {
            return Err(format!("not a SPEC table of resolution {RES}"));
        }
        if rest.len() != 4 * (RES + DATA) {
            return Err(format!(
                "{} bytes after the header, not {}",
                rest.len(),
                4 * (RES + DATA)
            ));
        }
        let (scale, data) = rest.split_at(4 * RES);
        let scale: [f32; RES] = floats(scale).try_into().map_err(|_| "scale")?;
        if !scale.windows(2).all(|w| w[0] < w[1]) {
            return Err("its scale does not increase".into());
        }
        // One float of padding, so that every entry can be read as four (see `fetch`).
        let mut data = floats(data);
        data.push(0.0);
        Ok(Coefficients {
            scale,
            data: data.into_boxed_slice(),
        })
    }

    /// The coefficients of linear sRGB `rgb` (each component clamped to [0, 1]): `rgb2spec`'s
    /// `RGB2Spec::fetch`, operation for operation.
    #[inline]
    pub fn fetch(&self, rgb: [f32; 3]) -> [f32; 3] {
        let rgb = rgb.map(|x| x.clamp(0.0, 1.0));
        // The largest component picks the block (the last one on ties, as the crate's loop).
        let mut i = 0;
        for j in 1..3 {
            if rgb[j] >= rgb[i] {
                i = j;
            }
        }
        let z = rgb[i];
        let scale = if z > 0.0 { (RES - 1) as f32 / z } else { 0.0 };
        let x = rgb[(i + 1) % 3] * scale;
        let y = rgb[(i + 2) % 3] * scale;
        let xi = (x as u32).min(RES as u32 - 2) as usize;
        let yi = (y as u32).min(RES as u32 - 2) as usize;
        // The last interval whose start is at most z: the crate's binary search, as a count
        // of the inner starts not above z (the scale increases; NaN counts none).
        let zi = self.scale[1..RES - 1].iter().filter(|&&s| s <= z).count();
        let offset = (((i * RES + zi) * RES + yi) * RES + xi) * COEFFS;
        let x1 = x - xi as f32;
        let x0 = 1.0 - x1;
        let y1 = y - yi as f32;
        let y0 = 1.0 - y1;
        let z1 = (z - self.scale[zi]) / (self.scale[zi + 1] - self.scale[zi]);
        let z0 = 1.0 - z1;
        // The cell's eight corners, each read as four floats (its three coefficients and one
        // more, which is dropped), so that the three interpolate together in one register with
        // the crate's operations per coefficient (so its bits): indices below DZ + DY + DX + 4,
        // the slice's length, which the padding keeps inside the table.
        let d = &self.data[offset..offset + DZ + DY + DX + 4];
        let c = |k: usize| glam::Vec4::from_slice(&d[k..k + 4]);
        let v = ((c(0) * x0 + c(DX) * x1) * y0 + (c(DY) * x0 + c(DY + DX) * x1) * y1) * z0
            + ((c(DZ) * x0 + c(DZ + DX) * x1) * y0 + (c(DZ + DY) * x0 + c(DZ + DY + DX) * x1) * y1)
                * z1;
        [v.x, v.y, v.z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rgb2spec::RGB2Spec;

    /// The fetch is the crate's bit for bit: random colours, greys, primaries, ties between
    /// the largest components, colours on the table's cell and scale boundaries, values
    /// outside [0, 1], zeros of both signs and NaN.
    #[test]
    fn the_fetch_is_the_crates_bit_for_bit() {
        let theirs = RGB2Spec::from_reader(&mut &TABLE_BYTES[..]).unwrap();
        let ours = coefficients();
        let mut next = crate::spectrum::uniforms(0x5851_f42d_4c95_7f2d);
        let mut colours: Vec<[f32; 3]> = (0..20_000).map(|_| [next(), next(), next()]).collect();
        let special = [
            0.0,
            -0.0,
            1.0,
            0.5,
            1e-30,
            1e-7,
            1.0 - 1e-7,
            -0.3,
            1.7,
            f32::NAN,
            1.0 / 15.0,
        ];
        for a in special {
            for b in special {
                colours.push([a, b, 0.25]);
                colours.push([0.25, a, b]);
                colours.push([b, 0.25, a]);
                colours.push([a, a, b]);
            }
        }
        // Every scale value and its neighbours, as the largest component.
        for &s in &ours.scale {
            for v in [s, s.next_down(), s.next_up()] {
                colours.push([v, v * 0.5, v * 0.25]);
                colours.push([v * (3.0 / 15.0), v, v * (7.0 / 15.0)]);
            }
        }
        for c in colours {
            let (a, b) = (ours.fetch(c), theirs.fetch(c));
            assert_eq!(
                a.map(f32::to_bits),
                b.map(f32::to_bits),
                "{c:?}: {a:?} against {b:?}"
            );
        }
    }

    /// A file of another size or resolution is refused with a reason, not read.
    #[test]
    fn a_wrong_table_is_refused() {
        assert!(Coefficients::read(b"SPEC").is_err());
        assert!(Coefficients::read(&TABLE_BYTES[..TABLE_BYTES.len() - 4]).is_err());
        let mut other = TABLE_BYTES.to_vec();
        other[4] = 32;
        assert!(matches!(Coefficients::read(&other), Err(e) if e.contains("resolution 16")));
    }
}

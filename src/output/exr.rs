//! OpenEXR for science: one part, linear f32 channels, PIZ-compressed scanlines (lossless;
//! the crate's tiled RLE default crashes some readers). PIZ, not ZIP: at 1920 × 1080 the ZIP
//! compression of the layers took longer than a 2-spp render, and made a larger file
//! (docs/benchmarks-log.md, "Writing the outputs"). Channels:
//! - every layer of [`crate::film::LAYERS`] (colour `R G B`, depth `Z`, Doppler factor `D`,
//!   `dir.X/Y/Z`, `id`, `albedo.R/G/B`, `N.X/Y/Z`, `variance.R/G/B`, `spp`), as the table says;
//! - with spectral bands ([`write_spectral_exr`]): `S0.<λ>nm` per band, the observed spectral
//!   radiance (the band's mean per nm), named by the band's centre with a decimal comma as the
//!   spectral OpenEXR layout has it (Fichet, Pacanowski & Wilkie, JCGT 10(3), 2021: the
//!   `spectralLayoutVersion` and `emissiveUnits` attributes), and `luminance` in cd/m²,
//!   K_m ∫ L′ ȳ dλ′ of the colour.
//!
//! The scene's parameters go into the header as `terrell.*` text attributes.

use super::write_atomically;
use crate::error::{Error, Result};
use crate::film::{Film, LAYERS, SpectralFilm};
use exr::prelude::*;
use std::path::Path;

/// Writes the film and its layers to `path`, atomically, with `metadata` in the header.
pub fn write_exr(film: &Film, metadata: &[(String, String)], path: &Path) -> Result<()> {
    write_layers(film, None, metadata, path)
}

/// [`write_exr`] with the film's spectral bands and its luminance.
pub fn write_spectral_exr(
    film: &Film,
    spectral: &SpectralFilm,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<()> {
    write_layers(film, Some(spectral), metadata, path)
}

/// The channel name of a band centred at `lambda_nm`: `S0.552,500000nm`.
pub fn band_channel(lambda_nm: f64) -> String {
    format!("S0.{}nm", format!("{lambda_nm:.6}").replace('.', ","))
}

fn write_layers(
    film: &Film,
    spectral: Option<&SpectralFilm>,
    metadata: &[(String, String)],
    path: &Path,
) -> Result<()> {
    let size = (film.width as usize, film.height as usize);
    let channel = |name: &str, values: Vec<f32>| AnyChannel::new(name, FlatSamples::F32(values));
    let mut list: Vec<AnyChannel<FlatSamples>> = LAYERS
        .iter()
        .flat_map(|layer| {
            let film = &film;
            (layer.channels.iter().enumerate())
                .map(move |(k, name)| channel(name, film.channel(layer, k)))
        })
        .collect();
    let mut standard: Vec<(&str, String)> = Vec::new();
    if let Some(s) = spectral {
        let count = s.bands.count as usize;
        for b in 0..count {
            let values = s.values.iter().skip(b).step_by(count).copied().collect();
            list.push(channel(&band_channel(s.bands.center(b as u32)), values));
        }
        // Y of linear sRGB (docs/physics.md §3.5), normalised by ∫ȳ: K_m ∫ȳ · Y is cd/m².
        let k = crate::spectrum::LUMINOUS_EFFICACY * crate::spectrum::CIE_Y_INTEGRAL;
        let luminance = film
            .color
            .iter()
            .map(|c| ((0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z) as f64 * k) as f32)
            .collect();
        list.push(channel("luminance", luminance));
        standard.push(("spectralLayoutVersion", "1.0".into()));
        standard.push(("emissiveUnits", "W.m^-2.sr^-1".into()));
        standard.push((
            "terrell.bands",
            format!(
                "{} bands of {} nm over {}-{} nm; each the mean spectral radiance per nm over                  the band, W.m^-2.sr^-1.nm^-1 for emitters given as spectra (RGB emitters are                  relative); luminance in cd/m2",
                s.bands.count,
                s.bands.width(),
                s.bands.lo_nm,
                s.bands.hi_nm
            ),
        ));
    }
    let channels = AnyChannels::sort(SmallVec::from_vec(list));
    let mut attributes = LayerAttributes::named("terrell");
    for (key, value) in standard {
        if let (Some(k), Some(v)) = (Text::new_or_none(key), Text::new_or_none(value)) {
            attributes.other.insert(k, AttributeValue::Text(v));
        }
    }
    for (key, value) in metadata {
        let latin1: String = value
            .chars()
            .map(|c| if (c as u32) < 256 { c } else { '?' })
            .collect();
        if let (Some(k), Some(v)) = (
            Text::new_or_none(format!("terrell.{key}")),
            Text::new_or_none(latin1),
        ) {
            attributes.other.insert(k, AttributeValue::Text(v));
        }
    }
    let layer = Layer::new(size, attributes, ENCODING, channels);
    let mut image = Image::from_layer(layer);
    // The standard attribute that says what R, G, B mean: linear sRGB (Rec. 709) primaries
    // and the D65 white point.
    image.attributes.chromaticities = Some(exr::meta::attribute::Chromaticities {
        red: Vec2(0.64, 0.33),
        green: Vec2(0.30, 0.60),
        blue: Vec2(0.15, 0.06),
        white: Vec2(0.3127, 0.3290),
    });
    write_atomically(path, |tmp| {
        image.write().to_file(tmp).map_err(|e| e.to_string())?;
        sort_file_header(tmp)
    })
}

/// Lossless PIZ (wavelet and Huffman, in blocks of 32 scanlines), in increasing line order.
const ENCODING: Encoding = Encoding {
    compression: exr::compression::Compression::PIZ,
    blocks: exr::image::Blocks::ScanLines,
    line_order: exr::meta::attribute::LineOrder::Increasing,
};

/// Sorts the header attributes of the single-part OpenEXR file at `path`. The exr crate
/// writes them in hash-map order, different on every run: sorted, identical images give
/// identical files.
pub fn sort_file_header(path: &Path) -> std::result::Result<(), String> {
    let mut bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    sort_header_attributes(&mut bytes)?;
    std::fs::write(path, &bytes).map_err(|e| e.to_string())
}

/// Sorts the attributes of a single-part OpenEXR header by name, in place. The header keeps
/// its length, so the offset table and chunks that follow stay where they are.
pub fn sort_header_attributes(bytes: &mut [u8]) -> std::result::Result<(), String> {
    const MULTIPART: u8 = 0x10; // bit 12 of the version field, in its second byte
    if bytes.len() < 8 || bytes[..4] != [0x76, 0x2f, 0x31, 0x01] || bytes[5] & MULTIPART != 0 {
        return Err("not a single-part OpenEXR file".into());
    }
    let bad = || "malformed OpenEXR header".to_string();
    let start = 8;
    let mut at = start;
    let mut attributes: Vec<(usize, usize)> = Vec::new(); // (start, end) of each
    while *bytes.get(at).ok_or_else(bad)? != 0 {
        let begin = at;
        for _ in 0..2 {
            // The name, then the type: null-terminated strings.
            let len = bytes[at..].iter().position(|&b| b == 0).ok_or_else(bad)?;
            at += len + 1;
        }
        let size = bytes.get(at..at + 4).ok_or_else(bad)?;
        let size = u32::from_le_bytes(size.try_into().map_err(|_| bad())?) as usize;
        at = at
            .checked_add(4 + size)
            .filter(|&e| e < bytes.len())
            .ok_or_else(bad)?;
        attributes.push((begin, at));
    }
    let name = |&(b, _): &(usize, usize)| {
        let len = bytes[b..].iter().position(|&c| c == 0).unwrap_or(0);
        bytes[b..b + len].to_vec()
    };
    let mut sorted = attributes.clone();
    sorted.sort_by_key(name);
    let reordered: Vec<u8> = sorted
        .iter()
        .flat_map(|&(b, e)| bytes[b..e].to_vec())
        .collect();
    bytes[start..at].copy_from_slice(&reordered);
    Ok(())
}

/// The channels (name, values; sorted by name) and text header attributes of an EXR layer.
pub struct ExrLayers {
    pub channels: Vec<(String, Vec<f32>)>,
    pub attributes: Vec<(String, String)>,
}

impl ExrLayers {
    /// The values of channel `name`.
    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| &v[..])
    }
}

/// Reads every channel of the first layer of an EXR written by [`write_exr`], with its text
/// header attributes. Used by tests and tools.
pub fn read_layers(path: &Path) -> Result<ExrLayers> {
    let image =
        read_all_flat_layers_from_file(path).map_err(|e| Error::file(path, e.to_string()))?;
    let layer = image
        .layer_data
        .first()
        .ok_or_else(|| Error::file(path, "the file has no layer"))?;
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| {
            let values = match &c.sample_data {
                FlatSamples::F32(v) => v.clone(),
                FlatSamples::F16(v) => v.iter().map(|x| x.to_f32()).collect(),
                FlatSamples::U32(v) => v.iter().map(|&x| x as f32).collect(),
            };
            (c.name.to_string(), values)
        })
        .collect();
    let mut attributes: Vec<(String, String)> = layer
        .attributes
        .other
        .iter()
        .filter_map(|(k, v)| match v {
            AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
            _ => None,
        })
        .collect();
    attributes.sort();
    Ok(ExrLayers {
        channels,
        attributes,
    })
}

impl ExrLayers {
    /// The film these channels hold, `width × height` pixels: every layer of
    /// [`crate::film::LAYERS`], bit for bit as [`write_exr`] wrote it. `Err` names the first
    /// channel that is missing or of another size.
    pub fn film(&self, width: u32, height: u32) -> std::result::Result<Film, String> {
        let n = width as usize * height as usize;
        let mut film = Film::new(width, height);
        for layer in LAYERS {
            let columns = (layer.channels.iter())
                .map(|name| {
                    self.channel(name)
                        .filter(|v| v.len() == n)
                        .ok_or_else(|| format!("has no {name} channel of {width} × {height}"))
                })
                .collect::<std::result::Result<Vec<_>, _>>()?;
            for i in 0..n {
                let mut v = [0.0; 3];
                for (k, c) in columns.iter().enumerate() {
                    v[k] = c[i];
                }
                (layer.set)(&mut film, i, v);
            }
        }
        Ok(film)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// The file is PIZ-compressed and gives back every value bit for bit: the film's extremes
    /// (the f32 range's ends, a subnormal, both zeros) and noise, which PIZ's wavelet must
    /// not round.
    #[test]
    fn the_exr_is_piz_and_lossless() {
        let (w, h) = (67, 45);
        let mut film = Film::new(w, h);
        let special = [f32::MAX, -f32::MAX, 1e-40, -0.0, 0.0, 1.0, 3.5e-7];
        let mut next = crate::spectrum::uniforms(0x2545_f491_4f6c_dd1d);
        for (i, c) in film.color.iter_mut().enumerate() {
            *c = if i < special.len() {
                Vec3::splat(special[i])
            } else {
                Vec3::new(next() * 40.0, next(), next() * 1e-3)
            };
        }
        for (i, d) in film.doppler.iter_mut().enumerate() {
            *d = 0.5 + next() + i as f32 * 1e-3;
        }
        let path = std::env::temp_dir().join(format!("terrell-piz-{}.exr", std::process::id()));
        write_exr(&film, &[], &path).unwrap();
        let meta = exr::meta::MetaData::read_from_file(&path, false).unwrap();
        assert_eq!(
            meta.headers[0].compression,
            exr::compression::Compression::PIZ
        );
        let layers = read_layers(&path).unwrap();
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let red: Vec<f32> = film.color.iter().map(|c| c.x).collect();
        let blue: Vec<f32> = film.color.iter().map(|c| c.z).collect();
        assert_eq!(bits(layers.channel("R").unwrap()), bits(&red));
        assert_eq!(bits(layers.channel("B").unwrap()), bits(&blue));
        assert_eq!(bits(layers.channel("D").unwrap()), bits(&film.doppler));
        std::fs::remove_file(&path).unwrap();
    }
}

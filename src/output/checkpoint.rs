//! Checkpoints of a progressive render: the exact per-pixel sums and sample counts of an
//! [`Accumulation`] in an OpenEXR file (f32 sums as F32 channels, f64 sums split into two U32
//! channels of their bits, counts as U32), with the scene's fingerprint and the samples done in
//! its header. Written atomically, so that a render killed at any moment leaves the previous
//! checkpoint intact.

use super::write_atomically;
use crate::error::{Error, Result};
use crate::film::Accumulation;
use crate::film::PixelSum;
use exr::prelude::*;
use glam::Vec3;
use std::path::Path;

/// The header key holding the fingerprint of the scene that made the sums.
const FINGERPRINT: &str = "terrell.checkpoint.scene";

/// The header key and value of the checkpoint layout this terrell writes and reads.
const VERSION: &str = "terrell.checkpoint.version";
const THIS_VERSION: &str = "1";

/// The header key holding [`checksum`] of the sums, so that a corrupted file (a flipped
/// bit that still decompresses) is refused rather than resumed into a wrong image.
const CHECKSUM: &str = "terrell.checkpoint.checksum";

/// FNV-1a (64 bit) over every stored bit of `acc`, in pixel order; written as 16 hex digits.
/// A fixed, documented function (not the standard library's hasher, which may change between
/// Rust releases), so that a checkpoint stays readable by later builds.
fn checksum(acc: &Accumulation) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |word: u64| {
        for b in word.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for (s, &n) in acc.sums.iter().zip(&acc.samples) {
        for field in vec3_fields() {
            for c in (field.get)(s).to_array() {
                eat(c.to_bits() as u64);
            }
        }
        eat(s.depth.to_bits());
        eat(s.doppler.to_bits());
        eat(s.hits as u64);
        eat(s.object.unwrap_or(u32::MAX) as u64);
        eat(n as u64);
    }
    format!("{h:016x}")
}

/// Writes `acc` to `path` (atomically) with `fingerprint`, the parameters that must match to
/// resume (the scene's metadata without its sample count).
pub fn write(acc: &Accumulation, fingerprint: &str, path: &Path) -> Result<()> {
    let size = (acc.width as usize, acc.height as usize);
    let f32s = |name: &str, f: &dyn Fn(&PixelSum) -> f32| {
        AnyChannel::new(name, FlatSamples::F32(acc.sums.iter().map(f).collect()))
    };
    let u32s = |name: &str, v: Vec<u32>| AnyChannel::new(name, FlatSamples::U32(v));
    let bits = |name: &str, f: &dyn Fn(&PixelSum) -> f64, high: bool| {
        let v = acc
            .sums
            .iter()
            .map(|s| {
                let b = f(s).to_bits();
                if high { (b >> 32) as u32 } else { b as u32 }
            })
            .collect();
        u32s(name, v)
    };
    let mut channels = Vec::new();
    for field in vec3_fields() {
        for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
            let name = format!("{}.{axis}", field.name);
            channels.push(f32s(&name, &|s: &PixelSum| (field.get)(s)[k]));
        }
    }
    channels.push(bits("depth.hi", &|s| s.depth, true));
    channels.push(bits("depth.lo", &|s| s.depth, false));
    channels.push(bits("doppler.hi", &|s| s.doppler, true));
    channels.push(bits("doppler.lo", &|s| s.doppler, false));
    channels.push(u32s("hits", acc.sums.iter().map(|s| s.hits).collect()));
    channels.push(u32s(
        "object",
        acc.sums
            .iter()
            .map(|s| s.object.unwrap_or(u32::MAX))
            .collect(),
    ));
    channels.push(u32s("samples", acc.samples.clone()));
    let mut attributes = LayerAttributes::named("terrell.checkpoint");
    let text =
        |s: &str| Text::new_or_none(s).ok_or_else(|| Error::file(path, "non-Latin-1 header"));
    attributes
        .other
        .insert(text(FINGERPRINT)?, AttributeValue::Text(text(fingerprint)?));
    attributes
        .other
        .insert(text(VERSION)?, AttributeValue::Text(text(THIS_VERSION)?));
    attributes
        .other
        .insert(text(CHECKSUM)?, AttributeValue::Text(text(&checksum(acc))?));
    attributes.other.insert(
        text("terrell.checkpoint.samples")?,
        AttributeValue::Text(text(&acc.total_samples().to_string())?),
    );
    let layer = Layer::new(
        size,
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    let image = Image::from_layer(layer);
    write_atomically(path, |tmp| {
        image.write().to_file(tmp).map_err(|e| e.to_string())?;
        // Attributes in a fixed order: the same state gives the same file.
        super::exr::sort_file_header(tmp)
    })
}

/// Reads the checkpoint at `path` of a `width × height` image, refusing one made by another
/// scene (other size, seed, speed, effects, ...) with a message saying what to do. The header
/// is checked before any pixel is read: a data window of another size, or one beyond the
/// memory budget, is refused without allocating it.
pub fn read(path: &Path, fingerprint: &str, (width, height): (u32, u32)) -> Result<Accumulation> {
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .map_err(|e| Error::file(path, format!("not a checkpoint: {e}")))?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| Error::file(path, "not a checkpoint: no layer"))?;
    let attribute = |key: &str| {
        header
            .own_attributes
            .other
            .iter()
            .find_map(|(k, v)| match v {
                AttributeValue::Text(t) if k == key => Some(t.to_string()),
                _ => None,
            })
    };
    let saved = attribute(FINGERPRINT);
    if saved.is_some() && attribute(VERSION).as_deref() != Some(THIS_VERSION) {
        return Err(Error::file(
            path,
            format!(
                "the checkpoint's layout is version {}, this terrell reads version \
                 {THIS_VERSION}; delete it or choose another --checkpoint path to start afresh",
                attribute(VERSION).map_or("0 (before versions)".into(), |v| {
                    crate::error::printable(&v)
                })
            ),
        ));
    }
    match saved {
        None => return Err(Error::file(path, "not a terrell checkpoint")),
        Some(s) if s != fingerprint => {
            return Err(Error::file(
                path,
                "this checkpoint was made by a different scene or settings; delete it or choose \
                 another --checkpoint path to start afresh",
            ));
        }
        Some(_) => {}
    }
    let size = header.layer_size;
    if (size.width(), size.height()) != (width as usize, height as usize) {
        return Err(Error::file(
            path,
            format!(
                "the checkpoint holds {} × {} pixels, the image is {width} × {height}; delete it \
                 or choose another --checkpoint path to start afresh",
                size.width(),
                size.height()
            ),
        ));
    }
    let channels = header.channels.list.len() as u64;
    crate::memory::check(
        &format!("the {width} × {height} checkpoint"),
        (width as u64 * height as u64)
            .saturating_mul(channels * 4 + 2 * std::mem::size_of::<PixelSum>() as u64),
    )
    .map_err(|m| Error::file(path, m))?;
    let image = read_all_flat_layers_from_file(path).map_err(|e| {
        Error::file(
            path,
            format!(
                "cannot read the checkpoint's sums ({e}); delete it or choose another \
                 --checkpoint path to start afresh"
            ),
        )
    })?;
    let layer = image
        .layer_data
        .first()
        .ok_or_else(|| Error::file(path, "not a checkpoint: no layer"))?;
    let size = layer.size;
    let n = size.width() * size.height();
    let channel = |name: &str| {
        layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .map(|c| &c.sample_data)
            .ok_or_else(|| Error::file(path, format!("checkpoint lacks channel {name}")))
    };
    let f32s = |name: &str| match channel(name)? {
        FlatSamples::F32(v) if v.len() == n => Ok(v.clone()),
        _ => Err(Error::file(
            path,
            format!("checkpoint channel {name} is not f32"),
        )),
    };
    let u32s = |name: &str| match channel(name)? {
        FlatSamples::U32(v) if v.len() == n => Ok(v.clone()),
        _ => Err(Error::file(
            path,
            format!("checkpoint channel {name} is not u32"),
        )),
    };
    let f64s = |name: &str| -> Result<Vec<f64>> {
        let (hi, lo) = (u32s(&format!("{name}.hi"))?, u32s(&format!("{name}.lo"))?);
        Ok(hi
            .iter()
            .zip(&lo)
            .map(|(&h, &l)| f64::from_bits((h as u64) << 32 | l as u64))
            .collect())
    };
    let mut sums = vec![PixelSum::default(); n];
    for field in vec3_fields() {
        let [x, y, z] = ["X", "Y", "Z"].map(|a| f32s(&format!("{}.{a}", field.name)));
        let (x, y, z) = (x?, y?, z?);
        for (i, s) in sums.iter_mut().enumerate() {
            (field.set)(s, Vec3::new(x[i], y[i], z[i]));
        }
    }
    let (depth, doppler) = (f64s("depth")?, f64s("doppler")?);
    let (hits, object, samples) = (u32s("hits")?, u32s("object")?, u32s("samples")?);
    for (i, s) in sums.iter_mut().enumerate() {
        s.depth = depth[i];
        s.doppler = doppler[i];
        s.hits = hits[i];
        s.object = (samples[i] > 0).then_some(object[i]);
    }
    let acc = Accumulation {
        width: size.width() as u32,
        height: size.height() as u32,
        sums,
        samples,
    };
    if attribute(CHECKSUM).as_deref() != Some(checksum(&acc).as_str()) {
        return Err(Error::file(
            path,
            "the checkpoint is corrupted (its sums do not match the checksum in its header); \
             delete it or choose another --checkpoint path to start afresh",
        ));
    }
    Ok(acc)
}

/// A vector field of a pixel sum: its channel name, and how it is read and written.
struct Field {
    name: &'static str,
    get: fn(&PixelSum) -> Vec3,
    set: fn(&mut PixelSum, Vec3),
}

/// The vector fields of a pixel sum, by channel name. The scalar ones (depth, doppler, hits,
/// object) have channels of their own types; `tests/it/layers.rs` fails if a field of
/// [`PixelSum`] does not survive a checkpoint.
fn vec3_fields() -> [Field; 5] {
    [
        Field {
            name: "color",
            get: |s| s.color,
            set: |s, v| s.color = v,
        },
        Field {
            name: "color2",
            get: |s| s.color2,
            set: |s, v| s.color2 = v,
        },
        Field {
            name: "direction",
            get: |s| s.direction,
            set: |s, v| s.direction = v,
        },
        Field {
            name: "albedo",
            get: |s| s.albedo,
            set: |s, v| s.albedo = v,
        },
        Field {
            name: "normal",
            get: |s| s.normal,
            set: |s, v| s.normal = v,
        },
    ]
}

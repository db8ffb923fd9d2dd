//! A digest of everything a loaded world holds (geometry, attributes, materials, textures,
//! lights, sky, stars, moving objects), so that a checkpoint made of one world is never
//! resumed into another: the same scene name over edited geometry, a re-exported model or a
//! changed sky map all change it. FNV-1a (64 bit), a fixed function, so that a later build
//! computes the same digest.

use super::World;
use std::fmt::Write;

/// FNV-1a over bytes; also a `fmt::Write`, so that small values are fed their `Debug` text
/// without building a string.
pub struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }

    pub fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    pub fn f32s(&mut self, values: &[f32]) {
        for v in values {
            self.bytes(&v.to_bits().to_le_bytes());
        }
    }

    /// The digest of `value`'s `Debug` text alone, as 16 hex digits.
    pub fn of_debug(value: &impl std::fmt::Debug) -> String {
        let mut d = Digest::new();
        d.debug(value);
        format!("{:016x}", d.0)
    }

    /// `value`'s `Debug` text.
    pub fn debug(&mut self, value: &impl std::fmt::Debug) {
        // Writing into a digest cannot fail.
        let _ = write!(self, "{value:?}");
    }
}

impl Write for Digest {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.bytes(s.as_bytes());
        Ok(())
    }
}

impl World {
    /// The world's digest as 16 hex digits.
    pub fn digest(&self) -> String {
        let mut d = Digest::new();
        d.debug(&self.name);
        self.geometry.digest(&mut d);
        for m in &self.movers {
            d.debug(&(&m.name, &m.line, m.anchor, m.radius, m.traveller_model));
            m.geometry.digest(&mut d);
        }
        d.debug(&self.lights);
        self.sky.digest(&mut d);
        d.debug(&self.stars);
        d.debug(&self.speed_of_light);
        format!("{:016x}", d.0)
    }
}

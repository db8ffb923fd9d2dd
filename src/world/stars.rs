//! The star sky: a catalogue of point sources with blackbody spectra (docs/physics.md §2: a point
//! source's spectral flux transforms as F′_λ(λ′) = D³ F_λ(D λ′), its bolometric flux as D²).
//!
//! Stars sit on the celestial sphere, infinitely far away, with the north celestial pole at
//! world +Y and (right ascension 0, declination 0) along −Z; right ascension grows toward +X.
//! Each star's spectrum is a blackbody at the temperature of its B−V colour (Ballesteros 2012,
//! EPL 97, 34008), scaled so that its flux per nm at 550 nm is `brightness · 10^(−0.4 V)`
//! scene units: a V = 0 star gives `brightness` per nm there.
//!
//! The embedded catalogue holds the 8,874 stars to V = 6.5 of d3-celestial's Hipparcos-based
//! `stars.8.json` (BSD-3-Clause, © 2015 Olaf Frohn; the licence is in the table's header);
//! larger catalogues in the same GeoJSON form can be read from a file.

use super::light::Emitter;
use crate::spectrum::blackbody::planck;
use glam::DVec3;

const BUILTIN: &str = include_str!("stars_v6_5.csv");

/// B−V assumed where the catalogue gives none (the Sun's).
const SOLAR_BV: f64 = 0.65;

/// One star: where it is and what it sends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Star {
    /// Unit viewing direction toward the star, world frame.
    pub direction: DVec3,
    /// Spectral irradiance (flux per nm) at the observer, at rest; with its sRGB.
    pub flux: Emitter,
}

/// Effective temperature from B−V (Ballesteros 2012, eq. 14).
pub fn temperature_from_bv(bv: f64) -> f64 {
    4600.0 * (1.0 / (0.92 * bv + 1.7) + 1.0 / (0.92 * bv + 0.62))
}

/// World-frame direction of right ascension `ra` and declination `dec`, degrees.
pub fn direction(ra_deg: f64, dec_deg: f64) -> DVec3 {
    let (ra, dec) = (ra_deg.to_radians(), dec_deg.to_radians());
    DVec3::new(dec.cos() * ra.sin(), dec.sin(), -dec.cos() * ra.cos())
}

impl Star {
    /// A star of V magnitude `v` and colour `bv` at (`ra_deg`, `dec_deg`).
    pub fn new(ra_deg: f64, dec_deg: f64, v: f64, bv: f64, brightness: f64) -> Star {
        let t = temperature_from_bv(bv.clamp(-0.4, 2.0));
        let scale = brightness * 10f64.powf(-0.4 * v) / planck(550.0, t);
        Star {
            direction: direction(ra_deg, dec_deg),
            flux: Emitter::physical_blackbody(t, scale),
        }
    }
}

/// The embedded catalogue, stars up to `magnitude_limit`.
pub fn builtin(magnitude_limit: f64, brightness: f64) -> Vec<Star> {
    BUILTIN
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut f = l.split(',');
            let ra: f64 = f.next()?.parse().ok()?;
            let dec: f64 = f.next()?.parse().ok()?;
            let v: f64 = f.next()?.parse().ok()?;
            let bv = f.next().and_then(|b| b.parse().ok()).unwrap_or(SOLAR_BV);
            (v <= magnitude_limit).then(|| Star::new(ra, dec, v, bv, brightness))
        })
        .collect()
}

/// The brightest V magnitude a catalogue star may have: brighter would overflow the flux.
pub const BRIGHTEST_MAGNITUDE: f64 = -30.0;

/// A d3-celestial GeoJSON star catalogue (`features[].properties.{mag, bv}`,
/// `features[].geometry.coordinates = [ra, dec]` in degrees).
pub fn from_geojson(
    text: &str,
    magnitude_limit: f64,
    brightness: f64,
) -> Result<Vec<Star>, String> {
    let root: serde_json::Value =
        serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    let features = root
        .get("features")
        .and_then(|f| f.as_array())
        .ok_or("expected a GeoJSON FeatureCollection with a \"features\" array")?;
    let mut stars = Vec::new();
    for (i, f) in features.iter().enumerate() {
        let bad =
            || format!("feature {i}: expected properties.mag and geometry.coordinates [ra, dec]");
        let mag = f
            .pointer("/properties/mag")
            .and_then(|m| m.as_f64())
            .ok_or_else(bad)?;
        let coords = f
            .pointer("/geometry/coordinates")
            .and_then(|c| c.as_array())
            .ok_or_else(bad)?;
        let (ra, dec) = match coords.as_slice() {
            [ra, dec, ..] => (ra.as_f64().ok_or_else(bad)?, dec.as_f64().ok_or_else(bad)?),
            _ => return Err(bad()),
        };
        if !(mag.is_finite() && ra.is_finite() && dec.is_finite()) {
            return Err(bad());
        }
        if mag < BRIGHTEST_MAGNITUDE {
            return Err(format!(
                "feature {i}: magnitude {mag} is brighter than anything in the sky (the Sun is \
                 −26.7); expected mag ≥ {BRIGHTEST_MAGNITUDE}"
            ));
        }
        // A colour that is not a finite number ("nan", "inf", text) is taken as the Sun's.
        let bv = match f.pointer("/properties/bv") {
            Some(serde_json::Value::String(s)) => s.parse().ok(),
            Some(v) => v.as_f64(),
            None => None,
        }
        .filter(|b: &f64| b.is_finite())
        .unwrap_or(SOLAR_BV);
        if mag <= magnitude_limit {
            stars.push(Star::new(ra, dec, mag, bv, brightness));
        }
    }
    Ok(stars)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A star's flux per nm at 550 nm (`brightness · 10^(−0.4 V)` by construction).
    fn flux_at_550(star: &Star) -> f64 {
        match star.flux {
            Emitter::Blackbody { spectrum, .. } => spectrum.eval(550.0),
            _ => 0.0,
        }
    }

    #[test]
    fn catalogue_loads_and_is_sorted_by_brightness() {
        let stars = builtin(6.5, 1.0);
        assert_eq!(stars.len(), 8874);
        assert_eq!(
            builtin(2.0, 1.0).len(),
            stars
                .iter()
                .filter(|s| flux_at_550(s) >= 10f64.powf(-0.8) - 1e-12)
                .count()
        );
        assert!(
            stars
                .iter()
                .all(|s| (s.direction.length() - 1.0).abs() < 1e-12)
        );
        // Sirius (V = −1.44) is first.
        assert!((flux_at_550(&stars[0]) - 10f64.powf(0.4 * 1.44)).abs() < 1e-9);
    }

    #[test]
    fn colours_follow_temperature() {
        // The Sun's B−V gives about 5800 K; blue stars are hotter.
        assert!((temperature_from_bv(0.65) - 5800.0).abs() < 150.0);
        assert!(temperature_from_bv(-0.2) > 10_000.0 && temperature_from_bv(1.5) < 4000.0);
        assert!((direction(0.0, 90.0) - DVec3::Y).length() < 1e-12);
        assert!((direction(0.0, 0.0) + DVec3::Z).length() < 1e-12);
        assert!((direction(90.0, 0.0) - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn geojson_catalogues_parse_and_bad_ones_are_refused() {
        let text = r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","id":1,"properties":{"mag":1.0,"bv":"0.5"},"geometry":{"type":"Point","coordinates":[10.0,20.0]}},
            {"type":"Feature","id":2,"properties":{"mag":7.0,"bv":"0.5"},"geometry":{"type":"Point","coordinates":[11.0,21.0]}}]}"#;
        assert_eq!(from_geojson(text, 6.5, 1.0).unwrap().len(), 1);
        assert!(
            from_geojson("{}", 6.5, 1.0)
                .unwrap_err()
                .contains("features")
        );
        assert!(
            from_geojson(r#"{"features":[{"properties":{}}]}"#, 6.5, 1.0)
                .unwrap_err()
                .contains("feature 0")
        );
    }
}

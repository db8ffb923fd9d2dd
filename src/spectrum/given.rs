//! Spectra as the scene gives them: a table, emission lines, or both summed, times a scale,
//! in absolute units (spectral radiance in W·m⁻²·sr⁻¹·nm⁻¹ for surfaces and skies; per
//! steradian for point lights, per square metre for the sun) or, for reflectances, a
//! fraction in [0, 1].

use super::Line;
use super::blackbody::xyz_of;
use super::table::Table;
use glam::DVec3;

/// K_m, lumens per watt at 555 nm (the CIE's 683.002 for the 1931 observer's ȳ).
pub const LUMINOUS_EFFICACY: f64 = 683.002;

/// Which of the world's spectra: an index into `World::spectra`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SpectrumId(pub u32);

/// scale · (table(λ) + Σ lines(λ)).
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    table: Option<Table>,
    lines: Vec<Line>,
    scale: f64,
}

impl Spectrum {
    /// A table, lines, or both, times `scale` (≥ 0).
    pub fn new(table: Option<Table>, lines: Vec<Line>, scale: f64) -> Spectrum {
        Spectrum {
            table,
            lines,
            scale,
        }
    }

    /// The value at `lambda_nm`.
    #[inline]
    pub fn eval(&self, lambda_nm: f64) -> f64 {
        let table = self.table.as_ref().map_or(0.0, |t| t.eval(lambda_nm));
        let lines: f64 = self.lines.iter().map(|l| l.eval(lambda_nm)).sum();
        self.scale * (table + lines)
    }

    /// The lines, with the scale applied to their power.
    pub fn lines(&self) -> impl Iterator<Item = Line> + '_ {
        self.lines.iter().map(|l| Line {
            power: l.power * self.scale,
            ..*l
        })
    }

    /// The largest tabulated value, scaled (a reflectance must not exceed 1).
    pub fn max_table_value(&self) -> f64 {
        self.table.as_ref().map_or(0.0, |t| t.max_value()) * self.scale
    }

    /// CIE XYZ normalised by ∫ȳ (a constant 1 per nm has Y = 1): the table by the 1 nm
    /// colour-matching table, each line by its own fine quadrature.
    pub fn xyz(&self) -> DVec3 {
        let table = match &self.table {
            Some(t) => xyz_of(|l| t.eval(l)),
            None => DVec3::ZERO,
        };
        let lines: DVec3 = self.lines.iter().map(Line::xyz).sum();
        (table + lines) * self.scale
    }

    /// The luminance, K_m ∫ L ȳ dλ: cd/m² for spectral radiance in W·m⁻²·sr⁻¹·nm⁻¹.
    pub fn luminance(&self) -> f64 {
        LUMINOUS_EFFICACY * super::CIE_Y_INTEGRAL * self.xyz().y
    }

    /// The same spectrum scaled to luminance `target` (cd/m², or cd, or lx, as its units
    /// are); `None` if it has no luminance to scale.
    pub fn with_luminance(mut self, target: f64) -> Option<Spectrum> {
        let now = self.luminance();
        (now > 0.0 && now.is_finite()).then(|| {
            self.scale *= target / now;
            self
        })
    }

    /// Linear sRGB at rest (negative components, outside the gamut, clipped to zero).
    pub fn rgb(&self) -> glam::Vec3 {
        super::xyz_to_linear_srgb(self.xyz())
            .as_vec3()
            .max(glam::Vec3::ZERO)
    }
}

/// The lines of `spectra`, each once: lines of the same centre and width share one wavelength
/// of a packet (the first one's power is kept; only the profile matters for sampling).
pub fn distinct_lines(spectra: &[Spectrum]) -> Vec<Line> {
    let mut lines: Vec<Line> = Vec::new();
    for line in spectra.iter().flat_map(|s| s.lines()) {
        let same = |l: &Line| l.center_nm == line.center_nm && l.fwhm_nm == line.fwhm_nm;
        if !lines.iter().any(same) {
            lines.push(line);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::super::blackbody::planck;
    use super::super::table::Outside;
    use super::*;

    #[test]
    fn a_tabulated_blackbody_is_the_blackbody() {
        // Planck at 2856 K every 5 nm, as a measured CIE A would be given.
        let lambda: Vec<f64> = (0..=100).map(|i| 300.0 + 5.0 * i as f64).collect();
        let value = lambda.iter().map(|&l| planck(l, 2856.0)).collect();
        let t = Table::new(lambda, value, Outside::Zero).unwrap();
        let s = Spectrum::new(Some(t), vec![], 1.0);
        let exact = xyz_of(|l| planck(l, 2856.0));
        let rel = ((s.xyz() - exact) / exact).abs().max_element();
        assert!(rel < 2e-4, "{rel}");
        // Between entries the interpolation's error is second order: below 1e-3 here.
        assert!((s.eval(552.5) / planck(552.5, 2856.0) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn luminance_is_km_times_the_photopic_integral() {
        // One watt per m²·sr in a narrow line at 555 nm (ȳ = 1) is 683 cd/m².
        let l = Line {
            center_nm: 555.0,
            fwhm_nm: 0.01,
            power: 1.0,
        };
        let s = Spectrum::new(None, vec![l], 1.0);
        assert!((s.luminance() - 683.002).abs() < 1e-3, "{}", s.luminance());
        let s = s.with_luminance(100.0).unwrap();
        assert!((s.luminance() - 100.0).abs() < 1e-9);
        assert!((s.lines().next().unwrap().power - 100.0 / 683.002).abs() < 1e-6);
    }
}

//! Spectra in the scene file (`spectrum = { … }`, scenes/README.md "Spectra"): Gaussian lines
//! and CSV tables, checked and scaled to absolute units, then added to the world's list of
//! given spectra, which emitters and materials refer to by [`SpectrumId`].

use super::Validator;
use crate::error::{Error, Location, Result};
use crate::format::{LineFile, Outside as OutsideFile, SpectrumFile};
use crate::spectrum::table::{Outside, Table};
use crate::spectrum::{Line, MAX_WAVELENGTHS, Spectrum, SpectrumId};
use glam::Vec3;
use std::cell::RefCell;
use std::path::Path;
use toml::Spanned;

/// Most emission lines a scene may give: each takes a wavelength of every spectral packet.
pub const MAX_LINES: usize = 16;
/// Largest spectrum table file read (a 1 nm table of many columns is a few hundred KB).
const MAX_TABLE_BYTES: u64 = 16 << 20;
/// Most rows of a table.
const MAX_TABLE_ROWS: usize = 100_000;

/// What a spectrum stands for, which sets its units and whether it may be scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Role {
    /// Spectral radiance of a surface or the sky: W·m⁻²·sr⁻¹·nm⁻¹, luminance in cd/m².
    Radiance,
    /// A point light's spectral intensity: W·sr⁻¹·nm⁻¹, in cd.
    Intensity,
    /// The sun's spectral irradiance: W·m⁻²·nm⁻¹, in lx.
    Irradiance,
    /// A reflectance: a fraction in [0, 1] at every wavelength.
    Reflectance,
}

impl Role {
    fn photometric_unit(self) -> &'static str {
        match self {
            Role::Radiance => "cd/m²",
            Role::Intensity => "cd",
            Role::Irradiance => "lx",
            Role::Reflectance => "",
        }
    }
}

/// The spectra given so far while a scene is validated.
#[derive(Default)]
pub(in crate::loader) struct Given(RefCell<Vec<Spectrum>>);

impl Given {
    /// The spectra given, leaving none.
    pub fn take(&self) -> Vec<Spectrum> {
        std::mem::take(&mut *self.0.borrow_mut())
    }
}

impl Validator<'_> {
    /// A spectrum of the file, added to the world's: its id and its linear sRGB at rest.
    pub(super) fn spectrum(
        &self,
        s: &Spanned<SpectrumFile>,
        role: Role,
    ) -> Result<(SpectrumId, Vec3)> {
        let f = s.get_ref();
        if f.lines.is_empty() && f.table.is_none() && f.samples.is_none() {
            return Err(self.err(
                s.span(),
                "a spectrum needs `lines`, a `table` (or `samples`), or both",
            ));
        }
        if role == Role::Reflectance {
            if let Some(l) = f.lines.first() {
                return Err(self.err(l.span(), "a reflectance cannot have emission lines"));
            }
            if let Some(k) = f.scale.as_ref().or(f.luminance.as_ref()) {
                return Err(self.err(k.span(), "a reflectance takes no scale or luminance"));
            }
        }
        let lines = f
            .lines
            .iter()
            .map(|l| self.line(l))
            .collect::<Result<Vec<Line>>>()?;
        let outside = match f.outside {
            None | Some(OutsideFile::Zero) => Outside::Zero,
            Some(OutsideFile::Clamp) => Outside::Clamp,
        };
        let table = match (&f.table, &f.samples) {
            (Some(_), Some(s)) => {
                return Err(self.err(s.span(), "give either table or samples, not both"));
            }
            (Some(path), None) => Some(self.table(path, &f.column, outside)?),
            (None, Some(s)) => {
                let (lambda, value) = s.get_ref().iter().map(|[l, v]| (l.0, v.0)).unzip();
                Some(
                    Table::new(lambda, value, outside)
                        .map_err(|m| self.err(s.span(), format!("samples: {m}")))?,
                )
            }
            (None, None) => None,
        };
        let scale = match (&f.scale, &f.luminance) {
            (Some(_), Some(l)) => {
                return Err(self.err(l.span(), "give either scale or luminance, not both"));
            }
            (Some(k), None) => self.num_in(k, |x| x >= 0.0, "scale must not be negative")?,
            _ => 1.0,
        };
        let mut spectrum = Spectrum::new(table, lines, scale);
        if let Some(l) = &f.luminance {
            let target = self.num_in(l, |x| x >= 0.0, "luminance must not be negative")?;
            spectrum = spectrum.with_luminance(target).ok_or_else(|| {
                self.err(
                    l.span(),
                    format!(
                        "this spectrum has no luminance to scale to {target} {}: it emits \
                         nothing the eye sees",
                        role.photometric_unit()
                    ),
                )
            })?;
        }
        if role == Role::Reflectance && spectrum.max_table_value() > 1.0 {
            return Err(self.err(
                s.span(),
                format!(
                    "a reflectance must lie in [0, 1]; this table reaches {}",
                    spectrum.max_table_value()
                ),
            ));
        }
        let rgb = spectrum.rgb();
        let mut given = self.spectra.0.borrow_mut();
        given.push(spectrum);
        let lines = crate::spectrum::distinct_lines(&given).len();
        if lines > MAX_LINES {
            return Err(self.err(
                s.span(),
                format!(
                    "a scene may give at most {MAX_LINES} distinct emission lines (each takes a \
                     wavelength of every sample); this one makes {lines}"
                ),
            ));
        }
        Ok((SpectrumId(given.len() as u32 - 1), rgb))
    }

    /// The emission lines given, for the check that they fit in a packet with the grid.
    pub(super) fn check_packet_room(
        &self,
        wavelengths: u32,
        at: std::ops::Range<usize>,
    ) -> Result<()> {
        let lines = crate::spectrum::distinct_lines(&self.spectra.0.borrow()).len();
        if wavelengths as usize + lines > MAX_WAVELENGTHS {
            return Err(self.err(
                at,
                format!(
                    "render.wavelengths ({wavelengths}) and the scene's {lines} emission lines \
                     make more than the {MAX_WAVELENGTHS} wavelengths a sample carries; lower \
                     render.wavelengths to {}",
                    MAX_WAVELENGTHS - lines
                ),
            ));
        }
        Ok(())
    }

    fn line(&self, l: &Spanned<LineFile>) -> Result<Line> {
        let f = l.get_ref();
        let center_nm = self.num_in(
            &f.line_nm,
            |x| x > 0.0 && x < 1e7,
            "line_nm must be a positive wavelength in nm (below 1e7)",
        )?;
        let fwhm_nm = self.num_in(
            &f.width_nm,
            |x| x >= 1e-6 && x <= center_nm,
            "width_nm (the full width at half maximum) must lie between 1e-6 nm and line_nm",
        )?;
        let power = match &f.radiance {
            None => 1.0,
            Some(r) => self.num_in(r, |x| x >= 0.0, "a line's radiance must not be negative")?,
        };
        Ok(Line {
            center_nm,
            fwhm_nm,
            power,
        })
    }

    fn table(
        &self,
        path: &Spanned<std::path::PathBuf>,
        column: &Option<Spanned<String>>,
        outside: Outside,
    ) -> Result<Table> {
        let resolved = self.path(path)?;
        let size = std::fs::metadata(&resolved).map_err(|e| {
            self.err(
                path.span(),
                format!("cannot read spectrum table {}: {e}", resolved.display()),
            )
        })?;
        if size.len() > MAX_TABLE_BYTES {
            return Err(self.err(
                path.span(),
                format!(
                    "spectrum table {} is {} bytes; at most {MAX_TABLE_BYTES} are read",
                    resolved.display(),
                    size.len()
                ),
            ));
        }
        let text = std::fs::read_to_string(&resolved).map_err(|e| {
            self.err(
                path.span(),
                format!("cannot read spectrum table {}: {e}", resolved.display()),
            )
        })?;
        let want = column.as_ref().map(|c| c.get_ref().as_str());
        let (lambda, value) = read_csv(&resolved, &text, want).map_err(|e| match e {
            CsvError::Column(m) => self.err(column.as_ref().map_or(path.span(), |c| c.span()), m),
            CsvError::At(e) => e,
        })?;
        Table::new(lambda, value, outside).map_err(|m| {
            self.err(
                path.span(),
                format!("spectrum table {}: {m}", resolved.display()),
            )
        })
    }
}

enum CsvError {
    /// About the scene file's `column` key.
    Column(String),
    /// At a place in the table file.
    At(Error),
}

/// Reads `wavelength_nm,value` rows after `#` comments and an optional header line; with
/// several value columns, `column` names the one to read.
fn read_csv(
    path: &Path,
    text: &str,
    column: Option<&str>,
) -> std::result::Result<(Vec<f64>, Vec<f64>), CsvError> {
    let at = |line: usize, col: usize, message: String| {
        CsvError::At(Error::Scene {
            location: Location {
                file: path.display().to_string(),
                line,
                column: col,
            },
            message,
        })
    };
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .peekable();
    let mut pick = 1;
    let mut width = None;
    if let Some(&(_, first)) = rows.peek() {
        let fields: Vec<&str> = first.split(',').map(str::trim).collect();
        if fields.iter().any(|f| f.parse::<f64>().is_err()) {
            rows.next();
            let names = &fields[1..];
            let listed = names
                .iter()
                .map(|n| format!("{n:?}"))
                .collect::<Vec<_>>()
                .join(", ");
            pick = match column {
                Some(c) => {
                    1 + names.iter().position(|n| *n == c).ok_or_else(|| {
                        CsvError::Column(format!(
                            "{}: no column {c:?}; the columns are {listed}",
                            path.display(),
                        ))
                    })?
                }
                None if names.len() > 1 => {
                    return Err(CsvError::Column(format!(
                        "{} has {} value columns: name one with column = \"…\" ({listed})",
                        path.display(),
                        names.len(),
                    )));
                }
                None => 1,
            };
            width = Some(fields.len());
        } else if column.is_some() {
            return Err(CsvError::Column(format!(
                "{} has no header line to find a column in",
                path.display()
            )));
        }
    }
    let (mut lambda, mut value) = (Vec::new(), Vec::new());
    for (n, line) in rows {
        if lambda.len() == MAX_TABLE_ROWS {
            return Err(at(n, 1, format!("more than {MAX_TABLE_ROWS} rows")));
        }
        let fields: Vec<(usize, &str)> = line
            .split(',')
            .scan(1, |col, f| {
                let start = *col;
                *col += f.chars().count() + 1;
                Some((start, f))
            })
            .collect();
        let expected = width.unwrap_or(fields.len().max(2));
        if fields.len() != expected || fields.len() < 2 {
            return Err(at(
                n,
                1,
                format!(
                    "expected {expected} comma-separated fields, found {}",
                    fields.len()
                ),
            ));
        }
        width = Some(expected);
        let number = |(col, f): (usize, &str), what: &str| {
            let t = f.trim();
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| at(n, col, format!("expected {what}, found {t:?}")))
        };
        lambda.push(number(fields[0], "a wavelength in nm")?);
        value.push(number(fields[pick], "a number")?);
    }
    Ok((lambda, value))
}

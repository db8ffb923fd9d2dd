//! Tabulated spectra: measured values at increasing wavelengths, linearly interpolated, with
//! what lies beyond the table chosen by the user (zero, or the end values held).

/// What a table gives outside its wavelength range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outside {
    /// Nothing is emitted (or reflected) beyond the measurement.
    Zero,
    /// The first and last values continue.
    Clamp,
}

/// A spectrum tabulated at strictly increasing wavelengths (nm).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    lambda: Vec<f64>,
    value: Vec<f64>,
    outside: Outside,
    /// The spacing when the wavelengths are evenly spaced (a direct index, no search).
    step: Option<f64>,
}

impl Table {
    /// A table of at least two finite, non-negative values at finite, strictly increasing
    /// wavelengths; otherwise what is wrong, with the 0-based entry.
    pub fn new(lambda: Vec<f64>, value: Vec<f64>, outside: Outside) -> Result<Table, String> {
        if lambda.len() != value.len() {
            return Err(format!(
                "{} wavelengths for {} values",
                lambda.len(),
                value.len()
            ));
        }
        if lambda.len() < 2 {
            return Err("a table needs at least two wavelengths".into());
        }
        for (i, (&l, &v)) in lambda.iter().zip(&value).enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(format!(
                    "entry {i}: wavelength {l} is not a positive number"
                ));
            }
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("entry {i}: value {v} is not a non-negative number"));
            }
            if i > 0 && l <= lambda[i - 1] {
                return Err(format!(
                    "entry {i}: wavelength {l} nm does not increase (after {} nm)",
                    lambda[i - 1]
                ));
            }
        }
        let first = lambda[1] - lambda[0];
        let even = lambda
            .windows(2)
            .all(|w| ((w[1] - w[0]) - first).abs() <= 1e-9 * first.max(1.0));
        Ok(Table {
            step: even.then_some(first),
            lambda,
            value,
            outside,
        })
    }

    /// The wavelength range the table covers, nm.
    pub fn range(&self) -> (f64, f64) {
        (self.lambda[0], self.lambda[self.lambda.len() - 1])
    }

    /// The largest value.
    pub fn max_value(&self) -> f64 {
        self.value.iter().copied().fold(0.0, f64::max)
    }

    /// The value at `lambda_nm`, linearly interpolated.
    #[inline]
    pub fn eval(&self, lambda_nm: f64) -> f64 {
        let (lo, hi) = self.range();
        let last = self.value.len() - 1;
        if !(lambda_nm >= lo && lambda_nm <= hi) {
            return match (self.outside, lambda_nm < lo) {
                (Outside::Zero, _) => 0.0,
                (Outside::Clamp, true) => self.value[0],
                (Outside::Clamp, false) => self.value[last],
            };
        }
        let i = match self.step {
            Some(step) => (((lambda_nm - lo) / step) as usize).min(last - 1),
            None => (self.lambda.partition_point(|&l| l <= lambda_nm)).clamp(1, last) - 1,
        };
        let (l0, l1) = (self.lambda[i], self.lambda[i + 1]);
        let f = ((lambda_nm - l0) / (l1 - l0)).clamp(0.0, 1.0);
        self.value[i] * (1.0 - f) + self.value[i + 1] * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_extends_as_chosen() {
        for lambda in [vec![400.0, 500.0, 600.0], vec![400.0, 450.0, 600.0]] {
            let t = |o| Table::new(lambda.clone(), vec![1.0, 3.0, 2.0], o).unwrap();
            let z = t(Outside::Zero);
            assert_eq!(z.eval(400.0), 1.0);
            assert_eq!(z.eval(600.0), 2.0);
            assert_eq!(z.eval(399.0), 0.0);
            assert_eq!(z.eval(601.0), 0.0);
            let mid = lambda[1];
            assert!((z.eval((400.0 + mid) / 2.0) - 2.0).abs() < 1e-12);
            let c = t(Outside::Clamp);
            assert_eq!(c.eval(10.0), 1.0);
            assert_eq!(c.eval(1e9), 2.0);
            assert_eq!(c.eval(f64::NAN), 2.0);
        }
    }

    #[test]
    fn refuses_what_is_not_a_spectrum() {
        let t = |l: Vec<f64>, v: Vec<f64>| Table::new(l, v, Outside::Zero).unwrap_err();
        assert_eq!(
            t(vec![400.0], vec![1.0]),
            "a table needs at least two wavelengths"
        );
        assert!(t(vec![400.0, 400.0], vec![1.0, 1.0]).contains("does not increase"));
        assert!(t(vec![400.0, 500.0], vec![1.0, -1.0]).contains("entry 1: value -1"));
        assert!(t(vec![400.0, 500.0], vec![1.0]).contains("2 wavelengths for 1 values"));
    }
}

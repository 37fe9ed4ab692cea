//! A rational bound on z, small enough to live in an identity (`Copy`).

use std::fmt;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;

/// A rational number p/q in lowest terms, q > 0: the lower end C of a cap
/// z ≥ C, written by users like `1/2`, `-1/3` or `0.25`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct Cut {
    numer: i64,
    denom: u64,
}

/// The most characters of a written rational: far more than a value that
/// fits 63 bits over 64 needs (39 digits, or a decimal with trailing
/// zeros), and few enough that reading it is immediate.
pub const MAX_CUT_CHARS: usize = 128;

impl Cut {
    pub const ZERO: Cut = Cut { numer: 0, denom: 1 };

    /// p/q in lowest terms; `None` for q = 0.
    pub fn new(numer: i64, denom: u64) -> Option<Cut> {
        if denom == 0 {
            return None;
        }
        let g = numer.unsigned_abs().gcd(&denom);
        let (p, q) = (numer / g as i64, denom / g);
        Some(Cut { numer: p, denom: q })
    }

    /// Reads `p/q`, an integer or a decimal (`0.25`, `-.5`), exactly, of
    /// at most [`MAX_CUT_CHARS`] characters; the value in lowest terms must
    /// fit an i64 numerator and a u64 denominator.
    pub fn parse(text: &str) -> Result<Cut, String> {
        let chars = text.chars().count();
        if chars > MAX_CUT_CHARS {
            return Err(format!(
                "a rational number has at most {MAX_CUT_CHARS} characters, got {chars}"
            ));
        }
        let bad = || format!("'{text}' is not a rational number such as 1/2 or 0.25");
        let digits = |s: &str| -> Result<BigInt, String> {
            if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            s.parse::<BigInt>().map_err(|_| bad())
        };
        let (negative, magnitude) = match text.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, text),
        };
        let (numer, denom) = if let Some((p, q)) = magnitude.split_once('/') {
            (digits(p)?, digits(q)?)
        } else if let Some((whole, fraction)) = magnitude.split_once('.') {
            let whole = if whole.is_empty() {
                BigInt::from(0)
            } else {
                digits(whole)?
            };
            let scale = num_traits::pow(BigInt::from(10), fraction.len());
            (whole * &scale + digits(fraction)?, scale)
        } else {
            (digits(magnitude)?, BigInt::from(1))
        };
        if denom == BigInt::from(0) {
            return Err(bad());
        }
        let value = BigRational::new(if negative { -numer } else { numer }, denom);
        let fits = |n: &BigInt| -> Option<i64> { i64::try_from(n).ok() };
        match (fits(value.numer()), u64::try_from(value.denom()).ok()) {
            (Some(p), Some(q)) => Cut::new(p, q).ok_or_else(bad),
            _ => Err(format!(
                "'{text}' is out of range: in lowest terms its numerator must fit 63 bits and its denominator 64"
            )),
        }
    }

    pub fn value(self) -> BigRational {
        BigRational::new(BigInt::from(self.numer), BigInt::from(self.denom))
    }

    pub fn numer(self) -> i64 {
        self.numer
    }

    pub fn denom(self) -> u64 {
        self.denom
    }

    /// The f64 nearest p/q (for the f32 a shader compares against).
    pub fn to_f64(self) -> f64 {
        self.numer as f64 / self.denom as f64
    }
}

impl fmt::Display for Cut {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.denom {
            1 => write!(f, "{}", self.numer),
            q => write!(f, "{}/{q}", self.numer),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_cuts_are_read_exactly_in_lowest_terms() {
        for (text, p, q) in [
            ("1/2", 1, 2),
            ("2/4", 1, 2),
            ("-1/3", -1, 3),
            ("0.25", 1, 4),
            ("-.5", -1, 2),
            ("1", 1, 1),
            ("0", 0, 1),
            ("-0", 0, 1),
            ("0.1", 1, 10),
        ] {
            assert_eq!(Cut::parse(text), Ok(Cut::new(p, q).unwrap()), "{text}");
        }
        for bad in [
            "",
            "1/0",
            "a",
            "1/2/3",
            "--1",
            "1e3",
            "99999999999999999999",
            "1/99999999999999999999",
            "+1",
            " 1",
        ] {
            assert!(Cut::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(Cut::parse("-2/6").unwrap().to_string(), "-1/3");
        // Long decimals are exact, and reduce before the range is checked.
        assert_eq!(
            Cut::parse("18446745.000000000000"),
            Ok(Cut::new(18446745, 1).unwrap())
        );
        assert_eq!(
            Cut::parse("0.1234567890123"),
            Ok(Cut::new(1234567890123, 10_000_000_000_000).unwrap())
        );
        assert_eq!(
            Cut::parse("0.999999999999"),
            Ok(Cut::new(999999999999, 1_000_000_000_000).unwrap())
        );
    }
}

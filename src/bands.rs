//! The band limit N (l = 0..N−1), valid by construction.

use std::fmt;

use serde::Serialize;

use crate::error::{Error, Result};

/// The largest band count every bracket supports.
pub const MAX_BANDS: u32 = 16;

/// A band count in 1..=[`MAX_BANDS`]. Some methods support fewer; they
/// check their own limit (`Method::max_bands`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(transparent)]
pub struct Bands(u32);

impl Bands {
    /// `count` bands, or a usage error outside 1..=[`MAX_BANDS`].
    pub fn new(count: u32) -> Result<Bands> {
        if (1..=MAX_BANDS).contains(&count) {
            Ok(Bands(count))
        } else {
            Err(Error::usage(format!(
                "bands must be a whole number from 1 to {MAX_BANDS}, got {count}"
            )))
        }
    }

    /// `count` bands, which the caller knows to be in range.
    ///
    /// # Panics
    /// Outside 1..=[`MAX_BANDS`] (at compile time in a constant).
    pub const fn of(count: u32) -> Bands {
        assert!(count >= 1 && count <= MAX_BANDS, "a band count in range");
        Bands(count)
    }

    /// N.
    pub const fn get(self) -> u32 {
        self.0
    }

    /// N², the number of coefficients.
    pub const fn coefficients(self) -> usize {
        (self.0 * self.0) as usize
    }

    /// 1..=`last`, each band count.
    pub fn up_to(last: Bands) -> impl DoubleEndedIterator<Item = Bands> {
        (1..=last.0).map(Bands)
    }
}

impl fmt::Display for Bands {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

//! Tables computed once per band count (or band) and shared: every
//! function, method and test at that count asks for the same one (exact
//! brackets, validation's inputs, the interpreter that draws them).

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// A table (`[T]`) or a value per key, filled on first use.
pub(crate) type PerKey<T> = Mutex<BTreeMap<u32, Arc<T>>>;

/// The table or value of `key`, computed under the lock when missing.
pub(crate) fn shared<T: ?Sized, V: Into<Arc<T>>>(
    cache: &PerKey<T>,
    key: u32,
    compute: impl FnOnce(u32) -> V,
) -> Arc<T> {
    cache
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .entry(key)
        .or_insert_with(|| compute(key).into())
        .clone()
}

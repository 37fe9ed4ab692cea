//! Tables computed once per key (a band count, a band, a precision) and
//! shared: every function, method and test at that key asks for the same
//! one (exact brackets, π's bounds, validation's inputs, the interpreter
//! that draws them).

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// A table (`[T]`) or a value per key (by default a band count), filled on first use.
pub(crate) type PerKey<T, K = u32> = Mutex<BTreeMap<K, Arc<T>>>;

/// The table or value of `key`, computed under the lock when missing.
pub(crate) fn shared<T: ?Sized, K: Ord + Copy, V: Into<Arc<T>>>(
    cache: &PerKey<T, K>,
    key: K,
    compute: impl FnOnce(K) -> V,
) -> Arc<T> {
    cache
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .entry(key)
        .or_insert_with(|| compute(key).into())
        .clone()
}

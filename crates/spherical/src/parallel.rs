//! Per-segment work, sequential or (feature `parallel`) on rayon's thread pool.

/// Applies `f` to every item with its index and collects the results in order: what
/// [`map_indices`] does for `items.len()` indices.
///
/// # Errors
/// The error of the first (lowest-index) item for which `f` fails.
pub fn map_segments<T, R, E, F>(items: &[T], f: F) -> Result<Vec<R>, E>
where
    T: Sync,
    R: Send,
    E: Send,
    F: Fn(usize, &T) -> Result<R, E> + Sync + Send,
{
    map_indices(items.len(), |k| f(k, &items[k]))
}

/// Applies `f` to the indices `0..count` and collects the results in order. With the
/// `parallel` feature the indices are processed on rayon's pool; either way the error
/// returned is the one of the lowest index, so results do not depend on scheduling.
///
/// # Errors
/// The error of the first (lowest) index for which `f` fails.
pub fn map_indices<R, E, F>(count: usize, f: F) -> Result<Vec<R>, E>
where
    R: Send,
    E: Send,
    F: Fn(usize) -> Result<R, E> + Sync + Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let results: Vec<Result<R, E>> = (0..count).into_par_iter().map(f).collect();
        results.into_iter().collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..count).map(f).collect()
    }
}

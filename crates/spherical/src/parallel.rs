//! Per-segment work, sequential or (feature `parallel`) on rayon's thread pool.

/// Applies `f` to every item with its index and collects the results in order. With the
/// `parallel` feature the items are processed on rayon's pool; either way the error
/// returned is the one of the lowest index, so results do not depend on scheduling.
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
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let results: Vec<Result<R, E>> =
            items.par_iter().enumerate().map(|(k, x)| f(k, x)).collect();
        results.into_iter().collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        items.iter().enumerate().map(|(k, x)| f(k, x)).collect()
    }
}

//! Values formed from their owner's data the first time they are read.

use std::sync::OnceLock;

/// A value that follows from the other fields of the struct holding it, formed the first
/// time it is read ([`Derived::get_or_init`]) and kept: the velocity and tangent estimates of
/// validated keys, which one layout reads and the other never does.
///
/// Every `Derived` equals every other: the value is a function of its owner's data, so the
/// owner's derived equality compares the data alone, formed or not (two keys built from the
/// same positions are equal whether or not one of them has been asked for its estimates).
#[derive(Debug, Clone, Default)]
pub struct Derived<T>(OnceLock<T>);

impl<T> Derived<T> {
    /// Not formed yet.
    pub const fn new() -> Self {
        Self(OnceLock::new())
    }

    /// The value, formed by `form` on the first call (from the owner's data, the same on
    /// every call), then kept.
    pub fn get_or_init(&self, form: impl FnOnce() -> T) -> &T {
        self.0.get_or_init(form)
    }
}

impl<T> PartialEq for Derived<T> {
    /// Always: the value follows from the owner's data, which the owner compares.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::Derived;

    #[test]
    fn formed_once_and_never_part_of_equality() {
        let (a, b) = (Derived::new(), Derived::<u32>::new());
        let mut calls = 0;
        assert_eq!(
            *a.get_or_init(|| {
                calls += 1;
                7
            }),
            7
        );
        assert_eq!(*a.get_or_init(|| 8), 7, "kept, not formed again");
        assert_eq!(calls, 1);
        // one formed, one not: equal, as their owners' data decide
        assert_eq!(a, b);
        assert_eq!(a.clone().get_or_init(|| 9), &7);
    }
}

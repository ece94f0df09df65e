//! The one shape in which long computations report progress and are cancelled: an
//! [`Observe`] sees each event as it happens and returns whether to go on (argmin's
//! `Observe` is the model). Closures `|event: &E| -> bool` are observers.

/// Watches the events `E` of a computation; `false` cancels it (the computation then ends
/// with [`crate::SolverError::Cancelled`]).
pub trait Observe<E: ?Sized> {
    fn observe(&mut self, event: &E) -> bool;
}

impl<E: ?Sized, F: FnMut(&E) -> bool> Observe<E> for F {
    fn observe(&mut self, event: &E) -> bool {
        self(event)
    }
}

/// An observer that watches nothing and never cancels.
pub fn unobserved<E: ?Sized>(_: &E) -> bool {
    true
}

//! The free degrees of freedom that the stepping's loops visit ([`FreeDofs`]) and the
//! residual's row mask ([`free_mask`]).

/// The free degrees of freedom, ascending, as the maximal runs of consecutive indices that the
/// stepping's loops visit ([`Self::runs`], vectorised). Three per node in 3-D, one per node
/// in the vertical plane ([`crate::dynamics::structure::Structure::dof`]): either way they form
/// a few long runs between the fixed anchors.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FreeDofs(Vec<std::ops::Range<usize>>);

impl FreeDofs {
    pub(super) fn new(fixed: &[bool]) -> FreeDofs {
        let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
        for i in (0..fixed.len()).filter(|&i| !fixed[i]) {
            match runs.last_mut() {
                Some(r) if r.end == i => r.end = i + 1,
                _ => runs.push(i..i + 1),
            }
        }
        FreeDofs(runs)
    }

    /// Number of free degrees of freedom.
    pub(super) fn count(&self) -> usize {
        self.0.iter().map(ExactSizeIterator::len).sum()
    }

    /// The runs of consecutive free degrees of freedom, ascending (loops over slices of them
    /// vectorise and need no bounds check per element).
    pub(super) fn runs(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.0.iter().cloned()
    }
}

/// Per row, the bit mask that the residual's zeroing of the fixed rows ANDs each row's bits with:
/// all ones at a free row, zero at a `fixed` one.
pub(super) fn free_mask(fixed: &[bool]) -> Vec<u64> {
    fixed
        .iter()
        .map(|&f| if f { 0 } else { u64::MAX })
        .collect()
}

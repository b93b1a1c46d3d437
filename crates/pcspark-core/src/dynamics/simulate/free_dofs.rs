//! The free degrees of freedom that the stepping's loops visit ([`FreeDofs`]).

/// The free degrees of freedom, ascending, for the stepping's loops ([`Self::for_each`]). In
/// 3-D nearly all of them form a few long runs of consecutive indices, which the loops visit
/// as ranges (vectorised); in the vertical plane (one free degree of freedom per node) the runs
/// are one long, and their per-run overhead dominated: there a list of indices is cheaper.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum FreeDofs {
    /// Maximal runs of consecutive indices.
    Runs(Vec<std::ops::Range<usize>>),
    /// Every free index.
    Indices(Vec<usize>),
}

impl FreeDofs {
    /// Runs at least this long on average are visited as ranges.
    const MIN_MEAN_RUN: usize = 8;

    pub(super) fn new(fixed: &[bool]) -> FreeDofs {
        let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
        for i in (0..fixed.len()).filter(|&i| !fixed[i]) {
            match runs.last_mut() {
                Some(r) if r.end == i => r.end = i + 1,
                _ => runs.push(i..i + 1),
            }
        }
        let count: usize = runs.iter().map(ExactSizeIterator::len).sum();
        if count >= Self::MIN_MEAN_RUN * runs.len() {
            FreeDofs::Runs(runs)
        } else {
            FreeDofs::Indices(runs.into_iter().flatten().collect())
        }
    }

    /// Number of free degrees of freedom.
    pub(super) fn count(&self) -> usize {
        match self {
            FreeDofs::Runs(runs) => runs.iter().map(ExactSizeIterator::len).sum(),
            FreeDofs::Indices(indices) => indices.len(),
        }
    }

    /// Call `f` with every free degree of freedom, ascending.
    #[inline(always)]
    pub(super) fn for_each(&self, mut f: impl FnMut(usize)) {
        match self {
            FreeDofs::Runs(runs) => {
                for r in runs {
                    for i in r.clone() {
                        f(i);
                    }
                }
            }
            FreeDofs::Indices(indices) => {
                for &i in indices {
                    f(i);
                }
            }
        }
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

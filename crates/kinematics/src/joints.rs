//! [`Joints`]: one value per joint, stored inline (no allocation) for up to [`MAX_JOINTS`].

use std::fmt;
use std::ops::{Deref, DerefMut};

/// Most joints an arm may have: joint states stay inline and `Copy`.
pub const MAX_JOINTS: usize = 8;

/// One value per joint (angles, rates, …), inline and `Copy`; reads as a slice.
#[derive(Clone, Copy, PartialEq)]
pub struct Joints {
    len: usize,
    values: [f64; MAX_JOINTS],
}

impl Joints {
    /// `n` zeros. `n` is clamped to [`MAX_JOINTS`]; arms are checked against it when built.
    #[inline]
    pub fn zeros(n: usize) -> Self {
        Self {
            len: n.min(MAX_JOINTS),
            values: [0.0; MAX_JOINTS],
        }
    }

    /// The values of `slice`; `None` when it has more than [`MAX_JOINTS`].
    #[inline]
    pub fn from_slice(slice: &[f64]) -> Option<Self> {
        (slice.len() <= MAX_JOINTS).then(|| {
            let mut out = Self::zeros(slice.len());
            out.values[..slice.len()].copy_from_slice(slice);
            out
        })
    }

    /// `f(i)` for every joint i of `n`.
    #[inline]
    pub fn from_fn(n: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        let mut out = Self::zeros(n);
        for i in 0..out.len {
            out.values[i] = f(i);
        }
        out
    }

    /// The values as a slice.
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }

    /// The first `N` values as an array: for loops specialised to a joint count, which then
    /// need no bounds checks. Values past [`len`](slice::len) are zeros.
    #[inline(always)]
    pub fn head<const N: usize>(&self) -> [f64; N] {
        const { assert!(N <= MAX_JOINTS) };
        std::array::from_fn(|i| self.values[i])
    }

    /// The values as a vector.
    pub fn to_vec(&self) -> Vec<f64> {
        self.as_slice().to_vec()
    }
}

impl Deref for Joints {
    type Target = [f64];

    #[inline]
    fn deref(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

impl DerefMut for Joints {
    #[inline]
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.values[..self.len]
    }
}

impl<const N: usize> From<[f64; N]> for Joints {
    /// An array of more than [`MAX_JOINTS`] values does not compile.
    fn from(values: [f64; N]) -> Self {
        const { assert!(N <= MAX_JOINTS) };
        let mut out = Self::zeros(N);
        out.values[..N].copy_from_slice(&values);
        out
    }
}

impl fmt::Debug for Joints {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_writes_as_a_slice() {
        let mut j = Joints::from([1.0, 2.0, 3.0]);
        assert_eq!(j.len(), 3);
        j[1] = 5.0;
        assert_eq!(j.as_slice(), &[1.0, 5.0, 3.0]);
        assert_eq!(
            Joints::from_fn(4, |i| i as f64).to_vec(),
            vec![0.0, 1.0, 2.0, 3.0]
        );
        assert!(Joints::from_slice(&[0.0; MAX_JOINTS + 1]).is_none());
        assert_eq!(format!("{:?}", Joints::zeros(2)), "[0.0, 0.0]");
        assert_eq!(j.head::<2>(), [1.0, 5.0]);
        assert_eq!(j.head::<4>(), [1.0, 5.0, 3.0, 0.0]);
    }
}

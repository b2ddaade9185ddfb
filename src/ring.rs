//! A fixed-capacity ring of `Copy` samples held inline: no heap, so cloning it is a copy and
//! pushing never allocates. The one ring under the plant's command link
//! ([`crate::link::TransportDelay`]) and the controller's record of its design model
//! (`control::compensation::History`); each owner decides which samples are live and how they
//! are serialized.

/// The last `len` ≤ `N` samples pushed, newest in slot `newest`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring<T: Copy, const N: usize> {
    samples: [T; N],
    /// Slot of the newest sample.
    newest: usize,
    /// Samples held, at most `N`.
    len: usize,
}

impl<T: Copy + Default, const N: usize> Default for Ring<T, N> {
    fn default() -> Self {
        Self::restored([T::default(); N], 0)
    }
}

impl<T: Copy, const N: usize> Ring<T, N> {
    /// A ring holding `N` copies of `value` (`N` > 0).
    pub fn full(value: T) -> Self {
        Self {
            samples: [value; N],
            newest: 0,
            len: N,
        }
    }

    /// A ring holding the first `len` of `samples`, oldest first (a restored record: the newest
    /// in slot `len − 1`). Panics if `len` > `N`; the deserializers refuse such a record first.
    pub fn restored(samples: [T; N], len: usize) -> Self {
        assert!(len <= N, "a ring of {N} samples cannot hold {len}");
        Self {
            samples,
            newest: len.saturating_sub(1),
            len,
        }
    }

    /// Number of samples held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True if nothing is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Forgets every sample (the next push starts the ring afresh in slot 0).
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Stores `value` as the newest sample, overwriting the oldest once the ring is full.
    pub fn push(&mut self, value: T) {
        self.newest = if self.len == 0 {
            0
        } else {
            (self.newest + 1) % N
        };
        self.samples[self.newest] = value;
        self.len = (self.len + 1).min(N);
    }

    /// The sample pushed `k` pushes before the newest (`k` = 0: the newest), `k` < `N`; a slot
    /// never pushed holds what the ring was made with.
    pub fn back(&self, k: usize) -> &T {
        &self.samples[(self.newest + N - k) % N]
    }

    /// The i-th of the samples held, oldest first.
    pub fn get(&self, i: usize) -> &T {
        let oldest = (self.newest + N + 1 - self.len) % N;
        &self.samples[(oldest + i) % N]
    }

    /// The newest sample, if any.
    pub fn newest(&self) -> Option<&T> {
        (self.len > 0).then(|| &self.samples[self.newest])
    }

    /// The `k` newest samples (`k` ≤ `N`), oldest first.
    pub fn latest(&self, k: usize) -> impl Iterator<Item = &T> + '_ {
        (0..k).map(move |j| self.back(k - 1 - j))
    }

    /// Makes `other` read as this ring for its `k` newest samples (`k` ≥ 1) and for every push
    /// from now on, copying only those slots: `other`'s other slots keep stale samples.
    pub fn copy_latest_to(&self, k: usize, other: &mut Self) {
        other.newest = self.newest;
        other.len = self.len;
        let oldest = (self.newest + N + 1 - k) % N;
        if oldest <= self.newest {
            other.samples[oldest..=self.newest]
                .copy_from_slice(&self.samples[oldest..=self.newest]);
        } else {
            other.samples[oldest..].copy_from_slice(&self.samples[oldest..]);
            other.samples[..=self.newest].copy_from_slice(&self.samples[..=self.newest]);
        }
    }

    /// The sample `k` pushes before the newest, to corrupt a record in a test.
    #[cfg(test)]
    pub(crate) fn back_mut(&mut self, k: usize) -> &mut T {
        &mut self.samples[(self.newest + N - k) % N]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type R = Ring<f64, 4>;

    fn held(r: &R) -> Vec<f64> {
        (0..r.len()).map(|i| *r.get(i)).collect()
    }

    #[test]
    fn the_newest_samples_are_held_oldest_first_and_the_oldest_overwritten() {
        let mut r = R::default();
        assert!(r.is_empty() && r.newest().is_none());
        for k in 0..3 {
            r.push(k as f64);
        }
        assert_eq!(held(&r), [0.0, 1.0, 2.0]);
        for k in 3..10 {
            r.push(k as f64);
        }
        assert_eq!(held(&r), [6.0, 7.0, 8.0, 9.0]);
        assert_eq!((*r.back(0), *r.back(3)), (9.0, 6.0));
        assert_eq!(r.latest(2).copied().collect::<Vec<_>>(), [8.0, 9.0]);
        r.clear();
        r.push(20.0);
        assert_eq!((held(&r), *r.newest().unwrap()), (vec![20.0], 20.0));
    }

    #[test]
    fn a_full_ring_reads_what_it_was_made_with_until_pushed_over() {
        let mut r = R::full(-1.0);
        assert_eq!(r.len(), 4);
        r.push(1.0);
        assert_eq!((*r.back(0), *r.back(1), *r.back(3)), (1.0, -1.0, -1.0));
    }

    #[test]
    fn a_restored_ring_holds_its_samples_with_the_newest_last() {
        let r = R::restored([1.0, 2.0, 3.0, 0.0], 3);
        assert_eq!(held(&r), [1.0, 2.0, 3.0]);
        assert_eq!(*r.newest().unwrap(), 3.0);
        assert!(R::restored([0.0; 4], 0).is_empty());
        assert!(std::panic::catch_unwind(|| R::restored([0.0; 4], 5)).is_err());
    }

    #[test]
    fn a_copy_of_the_latest_samples_reads_the_same_from_then_on() {
        for k in 1..=4 {
            let mut a = R::full(0.0);
            for j in 0..7 {
                a.push(j as f64);
            }
            let mut b = R::full(99.0);
            a.copy_latest_to(k, &mut b);
            assert!(a.latest(k).eq(b.latest(k)), "k = {k}");
            for j in 0..5 {
                a.push(50.0 + j as f64);
                b.push(50.0 + j as f64);
                assert!(a.latest(k).eq(b.latest(k)), "k = {k}, push {j}");
            }
        }
    }

    /// The ring is generic in its capacity, and the slot arithmetic must not rely on N dividing
    /// 2⁶⁴: at N = 1, 3, 5, 7, after every number of pushes m up to 3N, `get` reads the last
    /// min(m, N) values oldest first, `back(k)` the value pushed k before the newest,
    /// `latest(k)` the k newest oldest first, and a ring those k were copied into reads them.
    #[test]
    fn every_read_is_right_at_capacities_that_are_not_powers_of_two() {
        fn check<const N: usize>() {
            let mut ring = Ring::<usize, N>::default();
            for m in 1..=3 * N {
                ring.push(m);
                let held = m.min(N);
                assert_eq!(ring.len(), held);
                let oldest = m + 1 - held;
                for i in 0..held {
                    assert_eq!(*ring.get(i), oldest + i, "N = {N}, m = {m}, i = {i}");
                }
                for k in 0..held {
                    assert_eq!(*ring.back(k), m - k, "N = {N}, m = {m}, k = {k}");
                    let latest: Vec<usize> = ring.latest(k + 1).copied().collect();
                    assert_eq!(latest, (m - k..=m).collect::<Vec<_>>());
                    // A copy of the k + 1 newest reads them, and the same after a push.
                    let mut copy = Ring::<usize, N>::default();
                    ring.copy_latest_to(k + 1, &mut copy);
                    for j in 0..=k {
                        assert_eq!(copy.back(j), ring.back(j), "N = {N}, m = {m}, k = {k}");
                    }
                    let mut pushed = ring;
                    pushed.push(0);
                    copy.push(0);
                    for j in 0..=(k + 1).min(N - 1) {
                        assert_eq!(copy.back(j), pushed.back(j), "N = {N}, m = {m}, k = {k}");
                    }
                }
            }
        }
        check::<1>();
        check::<3>();
        check::<5>();
        check::<7>();
    }
}

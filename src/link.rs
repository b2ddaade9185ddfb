//! A transport delay of fixed capacity: the radio link between a ground station and an
//! autopilot (the paper's Fig. 1), or any history a model must look back into.
//!
//! [`TransportDelay`] is a [`Ring`] of `N` samples held inline (no heap: cloning it is a copy,
//! and pushing a sample never allocates). It is sampled on a fixed clock chosen by its owner (the
//! plant samples it once per internal step): [`TransportDelay::push`] stores the newest sample
//! and returns the one pushed `d` samples earlier, so a value entering at sample k leaves at
//! sample k + d. A delay of `d = 0` returns the pushed value itself, bit for bit.
//!
//! Before `d` samples have been pushed, the delay returns the value it was created with (what a
//! link delivers before the first command has crossed it: the owner chooses, e.g. the trim).
//!
//! Serialization (serde) writes only the `d + 1` samples that can still be read, oldest first,
//! so a state with a 1.6 s delay at 100 Hz is 161 samples, and one with no delay is one sample;
//! restoring it gives a delay that returns exactly the same values from then on. Equality
//! compares the same live samples.

use crate::invalid::Invalid;
use crate::ring::Ring;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::{SerializeStruct, SerializeTuple, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::marker::PhantomData;

/// Largest latency of the link τ, s: the declared maximum of `link.latency` for the plant that
/// delays its commands (within its `LINK_CAPACITY` at the default 0.01 s internal step) and the
/// controller that compensates the delay.
pub const MAX_LATENCY: f64 = 5.0;

/// A delay of `d` samples, `d` ≤ `N − 1`, over values of type `T`.
#[derive(Debug, Clone, Copy)]
pub struct TransportDelay<T: Copy, const N: usize> {
    /// Always holds a sample in every slot (`initial` until pushed over).
    ring: Ring<T, N>,
    /// The delay, in samples.
    delay: usize,
}

impl<T: Copy, const N: usize> TransportDelay<T, N> {
    /// Samples held; the longest delay is `CAPACITY − 1` samples.
    pub const CAPACITY: usize = N;

    /// A delay of `delay` samples whose output is `initial` until `delay` samples have been
    /// pushed. Refused when `delay` ≥ `N` (the ring could not hold the history).
    pub fn new(delay: usize, initial: T) -> Result<Self, String> {
        if N == 0 || delay >= N {
            return Err(format!(
                "a delay of {delay} samples needs more than the {N} samples this delay holds \
                 (at most {} samples)",
                N.saturating_sub(1)
            ));
        }
        Ok(Self {
            ring: Ring::full(initial),
            delay,
        })
    }

    /// The number of samples of a `duration` (s) on a clock of `period` (s), rounded to the
    /// nearest whole sample; `Err` is about `field` (the owner's, that set the duration) when
    /// the duration is not finite, negative, or longer than the `N − 1` samples this delay holds.
    pub fn samples_for<F: Copy>(field: F, duration: f64, period: f64) -> Result<usize, Invalid<F>> {
        let longest = N.saturating_sub(1) as f64 * period;
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(Invalid::new(
                field,
                format!(" must be finite and >= 0 s, got {duration}"),
            ));
        }
        let d = (duration / period).round();
        if d > N.saturating_sub(1) as f64 {
            return Err(Invalid::new(
                field,
                format!(
                    " = {duration} s is {d} samples of {period} s, more than the {} samples \
                     ({longest} s) the link holds",
                    N.saturating_sub(1)
                ),
            ));
        }
        Ok(d as usize)
    }

    /// The delay, in samples.
    pub fn delay(&self) -> usize {
        self.delay
    }

    /// Stores `value` as the newest sample and returns the sample pushed `d` samples earlier
    /// (`value` itself when `d = 0`).
    pub fn push(&mut self, value: T) -> T {
        self.ring.push(value);
        *self.ring.back(self.delay)
    }

    /// The sample that the next [`Self::push`] will return (it has already entered the delay).
    pub fn next_out(&self) -> T {
        *self.ring.back((self.delay + N - 1) % N)
    }

    /// Makes `other` this delay from now on, copying only the `d + 1` live samples and the
    /// clock: afterwards `other` returns the same values for the same pushes, compares equal
    /// and serializes the same. `other`'s other slots keep stale samples, which no push and no
    /// reader ever sees (a push overwrites a slot before the delay can return it). The cheap
    /// rollback copy of a plant's step: one sample without latency, not the whole ring.
    pub fn copy_live_to(&self, other: &mut Self) {
        other.delay = self.delay;
        self.ring.copy_latest_to(self.delay + 1, &mut other.ring);
    }

    /// The `d + 1` samples that can still be read, oldest first (the oldest is the one the
    /// last push returned, the newest the one it stored).
    pub fn live(&self) -> impl Iterator<Item = &T> + '_ {
        self.ring.latest(self.delay + 1)
    }
}

impl<T: Copy + PartialEq, const N: usize> PartialEq for TransportDelay<T, N> {
    /// Equal delays return equal values from now on: the same `d` and the same live samples.
    fn eq(&self, other: &Self) -> bool {
        self.delay == other.delay && self.live().eq(other.live())
    }
}

/// The live samples as a fixed-length tuple (no length prefix, no allocation).
struct Live<'a, T: Copy, const N: usize>(&'a TransportDelay<T, N>);

impl<T: Copy + Serialize, const N: usize> Serialize for Live<'_, T, N> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut t = serializer.serialize_tuple(self.0.delay + 1)?;
        for sample in self.0.live() {
            t.serialize_element(sample)?;
        }
        t.end()
    }
}

impl<T: Copy + Serialize, const N: usize> Serialize for TransportDelay<T, N> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("TransportDelay", 2)?;
        s.serialize_field("delay", &self.delay)?;
        s.serialize_field("live", &Live(self))?;
        s.end()
    }
}

impl<'de, T: Copy + Deserialize<'de>, const N: usize> Deserialize<'de> for TransportDelay<T, N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        // The live tuple's length depends on the delay read first, so the struct is read as a
        // sequence of (delay, samples) by hand.
        struct DelayVisitor<T, const N: usize>(PhantomData<T>);

        impl<'de, T: Copy + Deserialize<'de>, const N: usize> Visitor<'de> for DelayVisitor<T, N> {
            type Value = TransportDelay<T, N>;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(
                    f,
                    "a transport delay of at most {} samples",
                    N.saturating_sub(1)
                )
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let delay: usize = seq
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(0, &self))?;
                if N == 0 || delay >= N {
                    return Err(de::Error::custom(format!(
                        "transport delay of {delay} samples exceeds its capacity of {} samples",
                        N.saturating_sub(1)
                    )));
                }
                let samples: LiveSamples<T, N> = seq
                    .next_element_seed(LiveSeed(delay, PhantomData))?
                    .ok_or_else(|| de::Error::invalid_length(1, &self))?;
                Ok(TransportDelay {
                    ring: Ring::restored(samples.0, delay + 1),
                    delay,
                })
            }
        }

        deserializer.deserialize_struct(
            "TransportDelay",
            &["delay", "live"],
            DelayVisitor::<T, N>(PhantomData),
        )
    }
}

/// Live samples read into slots 0..=d (newest in slot d); the dead slots get the oldest sample.
struct LiveSamples<T, const N: usize>([T; N]);

struct LiveSeed<T, const N: usize>(usize, PhantomData<T>);

impl<'de, T: Copy + Deserialize<'de>, const N: usize> de::DeserializeSeed<'de> for LiveSeed<T, N> {
    type Value = LiveSamples<T, N>;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        let len = self.0 + 1;
        deserializer.deserialize_tuple(len, self)
    }
}

impl<'de, T: Copy + Deserialize<'de>, const N: usize> Visitor<'de> for LiveSeed<T, N> {
    type Value = LiveSamples<T, N>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} live samples", self.0 + 1)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let first: T = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let mut samples = [first; N];
        for (k, slot) in samples.iter_mut().enumerate().take(self.0 + 1).skip(1) {
            *slot = seq
                .next_element()?
                .ok_or_else(|| de::Error::invalid_length(k, &self))?;
        }
        Ok(LiveSamples(samples))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_names::Named;
    use bincode::Options;

    type Delay = TransportDelay<f64, 8>;

    #[test]
    fn a_sample_leaves_d_pushes_after_it_entered() {
        for d in 0..8 {
            let mut line = Delay::new(d, -1.0).unwrap();
            let out: Vec<f64> = (0..20).map(|k| line.push(k as f64)).collect();
            for (k, &y) in out.iter().enumerate() {
                let expected = if k >= d { (k - d) as f64 } else { -1.0 };
                assert_eq!(y, expected, "d = {d}, push {k}");
            }
        }
    }

    #[test]
    fn zero_delay_is_the_identity_bit_for_bit() {
        let mut line = Delay::new(0, 0.0).unwrap();
        for x in [
            0.1 + 0.2,
            -0.0,
            f64::MIN_POSITIVE,
            1e300,
            std::f64::consts::PI,
        ] {
            assert_eq!(line.push(x).to_bits(), x.to_bits());
        }
    }

    #[test]
    fn capacity_is_refused_with_a_message() {
        assert!(Delay::new(7, 0.0).is_ok());
        let e = Delay::new(8, 0.0).unwrap_err().n();
        assert!(e.contains("8 samples") && e.contains("at most 7"), "{e}");
        assert_eq!(Delay::samples_for("link.latency", 0.07, 0.01), Ok(7));
        // Not a multiple: the nearest whole sample.
        assert_eq!(Delay::samples_for("link.latency", 0.034, 0.01), Ok(3));
        assert_eq!(Delay::samples_for("link.latency", 0.036, 0.01), Ok(4));
        for bad in [0.08, -0.01, f64::NAN] {
            let e = Delay::samples_for("link.latency", bad, 0.01)
                .unwrap_err()
                .n();
            assert!(e.starts_with("link.latency"), "{e}");
        }
    }

    /// A duration too long for the ring is refused with the longest one it holds, in samples
    /// and in seconds: (N − 1) samples of the clock's period (here 7 × 0.5 s = 3.5 s).
    #[test]
    fn a_too_long_duration_is_refused_naming_the_longest_the_ring_holds() {
        for period in [0.5, 0.25, 2.0] {
            let longest = (Delay::CAPACITY - 1) as f64 * period;
            assert_eq!(Delay::samples_for("link.latency", longest, period), Ok(7));
            let e = Delay::samples_for("link.latency", longest + period, period)
                .unwrap_err()
                .n();
            assert!(
                e.contains("more than the 7 samples") && e.contains(&format!("({longest} s)")),
                "{e}"
            );
        }
    }

    #[test]
    fn a_live_copy_behaves_as_the_original_from_then_on() {
        for delay in [0, 1, 5, 7] {
            let mut a = TransportDelay::<f64, 8>::new(delay, -1.0).unwrap();
            // `other` starts as a delay of another length with other samples everywhere.
            let mut other = TransportDelay::<f64, 8>::new(7 - delay, 99.0).unwrap();
            for k in 0..13 {
                other.push(1000.0 + k as f64);
            }
            for k in 0..11 {
                a.push(k as f64);
                let mut b = other;
                a.copy_live_to(&mut b);
                assert_eq!(b, a);
                assert_eq!(b.delay(), delay);
                if delay > 0 {
                    // (With no delay the next push returns what it is given: nothing to read.)
                    assert_eq!(b.next_out().to_bits(), a.next_out().to_bits());
                }
                let (mut a2, mut b2) = (a, b);
                for j in 0..20 {
                    let v = 50.0 + j as f64;
                    assert_eq!(
                        a2.push(v).to_bits(),
                        b2.push(v).to_bits(),
                        "delay {delay} after {k}, {j}"
                    );
                }
                other = b2;
            }
        }
    }

    /// `next_out` is what the next push returns, for every delay d ≥ 1 of rings whose capacity is
    /// not a power of two (where index arithmetic that wraps around `usize` would show).
    #[test]
    fn next_out_is_what_the_next_push_returns_at_any_capacity() {
        fn check<const N: usize>() {
            for d in 0..N {
                let mut line = TransportDelay::<f64, N>::new(d, -1.0).unwrap();
                for k in 0..3 * N + 2 {
                    let expected = line.next_out();
                    let x = k as f64;
                    let got = line.push(x);
                    // (With no delay the next push returns what it is given: nothing to read.)
                    if d > 0 {
                        assert_eq!(got.to_bits(), expected.to_bits(), "N = {N}, d = {d}, {k}");
                    }
                    let want = if k >= d { (k - d) as f64 } else { -1.0 };
                    assert_eq!(got, want, "N = {N}, d = {d}, push {k}");
                }
            }
        }
        check::<1>();
        check::<3>();
        check::<5>();
        check::<7>();
        check::<12>();
    }

    /// Equality compares the delay and the d + 1 live samples: delays of different length, or of
    /// the same length with one live sample different, compare unequal (and return different
    /// values from then on, but for the oldest live sample, which the last push returned); a
    /// difference only in the stale slots does not count.
    #[test]
    fn delays_that_would_return_different_values_compare_unequal() {
        let filled = |d: usize, f: &dyn Fn(usize) -> f64| {
            let mut line = Delay::new(d, 0.0).unwrap();
            for k in 0..11 {
                line.push(f(k));
            }
            line
        };
        let a = filled(3, &|k| k as f64);
        assert_eq!(a, filled(3, &|k| k as f64));
        assert_ne!(a, filled(2, &|k| k as f64));
        assert_ne!(a, filled(4, &|k| k as f64));
        // The live samples are those of pushes 7..=10: change one of them.
        for changed in 7..=10 {
            let b = filled(3, &|k| k as f64 + if k == changed { 0.5 } else { 0.0 });
            assert_ne!(a, b, "push {changed} differs");
            let (mut a2, mut b2) = (a, b);
            let outs: Vec<_> = (0..4)
                .map(|j| (a2.push(j as f64), b2.push(j as f64)))
                .collect();
            // (Push 7 is the one the last push returned: live, but not returned again.)
            assert_eq!(outs.iter().any(|(x, y)| x != y), changed > 7, "{outs:?}");
        }
        // A push older than the live window differs: still equal, and the same from now on.
        let b = filled(3, &|k| k as f64 + if k == 6 { 0.5 } else { 0.0 });
        assert_eq!(a, b);
    }

    #[test]
    fn next_out_is_what_the_next_push_returns() {
        let mut line = Delay::new(3, 9.0).unwrap();
        for k in 0..12 {
            let expected = line.next_out();
            assert_eq!(line.push(k as f64), expected);
        }
    }

    fn bincode() -> impl Options {
        bincode::DefaultOptions::new().reject_trailing_bytes()
    }

    #[test]
    fn serialization_keeps_the_live_samples_and_restores_exactly() {
        let mut a = Delay::new(5, 0.5).unwrap();
        // Wrap around the ring several times so the live window straddles the end.
        for k in 0..23 {
            a.push(k as f64 * 0.1);
        }
        let bytes = bincode().serialize(&a).unwrap();
        // delay (u64 varint = 1 byte) + 6 samples of 8 bytes.
        assert_eq!(bytes.len(), 1 + 6 * 8);
        let mut b: Delay = bincode().deserialize(&bytes).unwrap();
        assert_eq!(a, b);
        for k in 0..30 {
            let x = (k as f64).sin();
            assert_eq!(a.push(x).to_bits(), b.push(x).to_bits());
        }
        // A clone is a copy of the whole ring.
        let mut c = a;
        assert_eq!(a.push(1.0), c.push(1.0));
    }

    #[test]
    fn corrupt_serialized_delays_are_refused() {
        let a = Delay::new(2, 0.0).unwrap();
        let mut bytes = bincode().serialize(&a).unwrap();
        bytes[0] = 9; // delay 9 > capacity
        let e = bincode()
            .deserialize::<Delay>(&bytes)
            .unwrap_err()
            .to_string();
        assert!(e.contains("exceeds its capacity"), "{e}");
        let bytes = bincode().serialize(&a).unwrap();
        assert!(bincode()
            .deserialize::<Delay>(&bytes[..bytes.len() - 1])
            .is_err());
    }

    /// A record of the wrong shape is refused with a message that says what was expected: a
    /// delay of at most N − 1 samples, then its d + 1 live samples.
    #[test]
    fn a_malformed_record_is_refused_saying_what_was_expected() {
        use serde::de::value::{Error, SeqDeserializer, U64Deserializer};
        use serde::de::IntoDeserializer;
        let wrong: U64Deserializer<Error> = 5u64.into_deserializer();
        let e = Delay::deserialize(wrong).unwrap_err().to_string();
        assert!(e.contains("a transport delay of at most 7 samples"), "{e}");
        let only_delay = SeqDeserializer::<_, Error>::new([2u64].into_iter());
        let e = Delay::deserialize(only_delay).unwrap_err().to_string();
        assert!(e.contains("a transport delay of at most 7 samples"), "{e}");
        // The live samples given as a number: three of them were expected (d = 2).
        let number_for_samples = SeqDeserializer::<_, Error>::new([2u64, 7].into_iter());
        let e = Delay::deserialize(number_for_samples)
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 live samples"), "{e}");
    }

    #[test]
    fn generic_over_copy_values() {
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        struct Cmd {
            a: f64,
            b: [f64; 2],
        }
        let mut line = TransportDelay::<Cmd, 4>::new(
            2,
            Cmd {
                a: 0.0,
                b: [0.0; 2],
            },
        )
        .unwrap();
        let c = |k: f64| Cmd { a: k, b: [k, -k] };
        line.push(c(1.0));
        line.push(c(2.0));
        assert_eq!(line.push(c(3.0)), c(1.0));
        let bytes = bincode().serialize(&line).unwrap();
        let back: TransportDelay<Cmd, 4> = bincode().deserialize(&bytes).unwrap();
        assert_eq!(back, line);
    }
}

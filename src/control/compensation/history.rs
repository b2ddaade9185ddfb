//! The design model as it was: a fixed-capacity record of η̂, η̂′ and the commands sent, read
//! τ back for the observer ((C2), (C3)) and for the lag estimator (C7).

use super::HISTORY_CAPACITY;
use crate::ring::Ring;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// One stored communication point: the design model's position and velocity, and the commands
/// sent.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Sample {
    /// Wall time, s.
    pub time: f64,
    /// η̂, m (read by [`History::hermite`]).
    pub value: Vector3<f64>,
    /// η̂′, m/s.
    pub rate: Vector3<f64>,
    /// (V_c, χ_c unwrapped, h_c) sent, h_c before the airspeed coupling is taken out of it
    /// ((C14); read by [`History::linear`]).
    pub command: Vector3<f64>,
    /// The design model's channel rates the commands were led with, [`super::lead_rates`] (read by
    /// [`History::linear`]; the lag estimator's instrument).
    pub model_rate: Vector3<f64>,
}

/// A fixed-capacity record of the design model and its commands over the last `span` seconds.
///
/// A sample is kept when at least `span / (HISTORY_CAPACITY − 2)` has passed since the last kept
/// one, so the record always reaches back more than `span` whatever the communication step:
/// the capacity can never be exceeded. Reads interpolate between the two samples around the
/// wanted time; before the first sample they extrapolate it linearly.
///
/// Serialized (FMU state) as its spacing and the live samples only, oldest first, so an unused
/// history costs a few bytes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct History {
    ring: Ring<Sample, HISTORY_CAPACITY>,
    spacing: f64,
}

impl History {
    /// An empty history that must reach back `span` seconds.
    pub fn new(span: f64) -> Self {
        Self {
            spacing: span.max(0.0) / (HISTORY_CAPACITY - 2) as f64,
            ..Self::default()
        }
    }

    /// Number of samples kept.
    pub fn len(&self) -> usize {
        self.ring.len()
    }

    /// True if nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.ring.is_empty()
    }

    /// True if the record could have come from [`Self::push`]: finite, in time order (a check
    /// for deserialized FMU states; the ring is in bounds by construction).
    pub fn is_consistent(&self) -> bool {
        self.spacing.is_finite()
            && self.spacing >= 0.0
            && (0..self.len()).all(|i| {
                let s = self.get(i);
                s.time.is_finite()
                    && s.value
                        .iter()
                        .chain(&s.rate)
                        .chain(&s.command)
                        .chain(&s.model_rate)
                        .all(|x| x.is_finite())
                    && (i == 0 || self.get(i - 1).time < s.time)
            })
    }

    /// The i-th sample, oldest first.
    fn get(&self, i: usize) -> &Sample {
        self.ring.get(i)
    }

    /// The newest sample, if any.
    pub fn newest(&self) -> Option<&Sample> {
        self.ring.newest()
    }

    /// Records `sample` if it is far enough from the newest one (see the type). A sample older
    /// than the newest (time went back) starts the record afresh.
    pub fn push(&mut self, sample: Sample) {
        if let Some(last) = self.newest() {
            if sample.time < last.time {
                self.ring.clear();
            } else if sample.time - last.time < self.spacing * (1.0 - 1e-9)
                || sample.time == last.time
            {
                return;
            }
        }
        self.ring.push(sample);
    }

    /// The two samples around `t` (equal at the ends).
    fn bracket(&self, t: f64) -> Option<(&Sample, &Sample)> {
        if self.is_empty() {
            return None;
        }
        let first = self.get(0);
        if t <= first.time {
            return Some((first, first));
        }
        // Newest first: the reads the controller makes are near the old end only when τ is
        // close to the span, so either direction is a few comparisons at 16 samples.
        for i in (0..self.len() - 1).rev() {
            let a = self.get(i);
            if a.time <= t {
                return Some((a, self.get(i + 1)));
            }
        }
        Some((first, first))
    }

    /// Value and rate at `t` by cubic Hermite interpolation (C¹, exact for cubics); linear
    /// extrapolation outside the record.
    pub fn hermite(&self, t: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let (a, b) = self.bracket(t)?;
        let d = b.time - a.time;
        if d <= 0.0 || t >= b.time {
            let s = if t >= b.time { b } else { a };
            return Some((s.value + s.rate * (t - s.time), s.rate));
        }
        let u = (t - a.time) / d;
        let (u2, u3) = (u * u, u * u * u);
        let value = a.value * (2.0 * u3 - 3.0 * u2 + 1.0)
            + a.rate * (d * (u3 - 2.0 * u2 + u))
            + b.value * (3.0 * u2 - 2.0 * u3)
            + b.rate * (d * (u3 - u2));
        let rate = (a.value - b.value) * ((6.0 * u2 - 6.0 * u) / d)
            + a.rate * (3.0 * u2 - 4.0 * u + 1.0)
            + b.rate * (3.0 * u2 - 2.0 * u);
        Some((value, rate))
    }

    /// The command and the model rates at `t` by linear interpolation; the end samples outside
    /// the record.
    pub fn linear(&self, t: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let (a, b) = self.bracket(t)?;
        let d = b.time - a.time;
        if d <= 0.0 || t <= a.time {
            return Some((a.command, a.model_rate));
        }
        if t >= b.time {
            return Some((b.command, b.model_rate));
        }
        let u = (t - a.time) / d;
        Some((
            a.command + (b.command - a.command) * u,
            a.model_rate + (b.model_rate - a.model_rate) * u,
        ))
    }
}

/// The serialized form of a [`History`].
#[derive(Serialize)]
struct HistoryOut<'a> {
    spacing: f64,
    samples: LiveSamples<'a>,
}

struct LiveSamples<'a>(&'a History);

impl Serialize for LiveSamples<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.0.ring.latest(self.0.len()))
    }
}

#[derive(Deserialize)]
struct HistoryIn {
    spacing: f64,
    samples: Vec<Sample>,
}

impl Serialize for History {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        HistoryOut {
            spacing: self.spacing,
            samples: LiveSamples(self),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for History {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let repr = HistoryIn::deserialize(deserializer)?;
        if repr.samples.len() > HISTORY_CAPACITY {
            return Err(serde::de::Error::custom(format!(
                "a history holds at most {HISTORY_CAPACITY} samples, got {}",
                repr.samples.len()
            )));
        }
        let mut samples = [Sample::default(); HISTORY_CAPACITY];
        samples[..repr.samples.len()].copy_from_slice(&repr.samples);
        Ok(History {
            ring: Ring::restored(samples, repr.samples.len()),
            spacing: repr.spacing,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample(t: f64) -> Sample {
        // A cubic and its derivative: Hermite interpolation must reproduce it exactly.
        let p = |t: f64| Vector3::new(t * t * t - 2.0 * t, 3.0 * t * t, -t);
        let dp = |t: f64| Vector3::new(3.0 * t * t - 2.0, 6.0 * t, -1.0);
        Sample {
            time: t,
            value: p(t),
            rate: dp(t),
            command: Vector3::zeros(),
            model_rate: Vector3::zeros(),
        }
    }

    /// A history of `span` s offered `n` samples `step` s apart from t = 0.
    fn flown(span: f64, step: f64, n: usize) -> History {
        let mut h = History::new(span);
        for k in 0..n {
            h.push(sample(step * k as f64));
        }
        h
    }

    #[test]
    fn the_record_keeps_a_sample_a_spacing_and_restarts_when_time_goes_back() {
        // span 14 s over 14 gaps: one sample a second.
        let mut h = History::new((HISTORY_CAPACITY - 2) as f64);
        assert!(h.is_empty() && h.newest().is_none());
        h.push(sample(0.0));
        assert!(!h.is_empty());
        h.push(sample(0.5)); // closer than the spacing: not kept
        h.push(sample(0.0)); // the same time again: not kept, and not a restart
        assert_eq!((h.len(), h.newest().unwrap().time), (1, 0.0));
        // Exactly the spacing, up to the 1e-9 tolerance the comparison allows: kept.
        let t = 1.0 * (1.0 - 1e-9);
        h.push(sample(t));
        assert_eq!((h.len(), h.newest().unwrap().time), (2, t));
        h.push(sample(t)); // equal time: ignored
        assert_eq!(h.len(), 2);
        for k in 2..40 {
            h.push(sample(k as f64));
        }
        // Full: the newest 16, oldest first, in order.
        assert_eq!(h.len(), HISTORY_CAPACITY);
        let times: Vec<f64> = (0..h.len()).map(|i| h.get(i).time).collect();
        let want: Vec<f64> = (24..40).map(f64::from).collect();
        assert_eq!(times, want);
        assert!(h.is_consistent());
        // Time went back: a new record with only that sample.
        h.push(sample(5.0));
        assert_eq!((h.len(), h.get(0).time), (1, 5.0));
    }

    #[test]
    fn a_record_that_push_could_not_have_made_is_inconsistent() {
        // 33 samples: the ring wrapped twice (its bounds are the ring's own, tested there).
        let full = flown(3.0, 0.25, 33);
        assert_eq!(full.len(), HISTORY_CAPACITY);
        assert!(full.is_consistent(), "a full record is consistent");
        type Break = fn(&mut History);
        let broken: [(&str, Break); 7] = [
            ("spacing NaN", |h| h.spacing = f64::NAN),
            ("spacing negative", |h| h.spacing = -1.0),
            ("a time NaN", |h| h.ring.back_mut(0).time = f64::NAN),
            ("a value infinite", |h| {
                h.ring.back_mut(0).value.x = f64::INFINITY
            }),
            ("a model rate NaN", |h| {
                h.ring.back_mut(13).model_rate.z = f64::NAN
            }),
            ("two samples at one time", |h| {
                h.ring.back_mut(0).time = h.ring.back(1).time;
            }),
            ("time out of order", |h| {
                h.ring.back_mut(0).time = h.ring.back(1).time - 1.0;
            }),
        ];
        for (what, break_it) in broken {
            let mut h = full;
            break_it(&mut h);
            assert!(!h.is_consistent(), "{what}: taken as consistent");
        }
    }

    #[test]
    fn hermite_is_exact_for_cubics_and_extrapolates_before_the_record() {
        let h = flown(3.0, 0.2, 40);
        assert_eq!(h.len(), HISTORY_CAPACITY);
        let newest = h.newest().unwrap().time;
        for t in [newest - 3.0, newest - 1.37, newest - 0.05, newest] {
            let (v, r) = h.hermite(t).unwrap();
            let want = sample(t);
            for i in 0..3 {
                assert_relative_eq!(v[i], want.value[i], epsilon = 1e-9, max_relative = 1e-12);
                assert_relative_eq!(r[i], want.rate[i], epsilon = 1e-9, max_relative = 1e-12);
            }
        }
        // Before the first sample: the first sample flown straight.
        let mut h = History::new(1.6);
        h.push(sample(10.0));
        let (v, r) = h.hermite(8.4).unwrap();
        let s = sample(10.0);
        assert_relative_eq!(v, s.value - s.rate * 1.6, epsilon = 1e-12);
        assert_relative_eq!(r, s.rate, epsilon = 1e-12);
    }

    #[test]
    fn the_record_always_reaches_back_its_span() {
        // Communication steps from much finer to much coarser than span / capacity.
        for step in [0.001, 0.01, 0.05, 0.2, 1.0] {
            let span = 5.0;
            let mut h = History::new(span);
            let mut t = 0.0;
            while t < 20.0 {
                h.push(sample(t));
                t += step;
                let newest = h.newest().unwrap().time;
                let oldest = h.get(0).time;
                if newest >= span + step {
                    assert!(
                        newest - oldest >= span,
                        "step {step}: record {oldest}..{newest} shorter than {span}"
                    );
                }
            }
        }
    }

    #[test]
    fn serialization_keeps_the_live_samples_only_and_restores_the_same_reads() {
        let h = flown(1.6, 0.2, 50);
        let bytes = bincode::serialize(&h).unwrap();
        // The spacing, the sample count and the live samples (13 numbers each), nothing else.
        assert_eq!(bytes.len(), 8 + 8 + h.len() * 13 * 8);
        let back: History = bincode::deserialize(&bytes).unwrap();
        assert!(back.is_consistent());
        for t in [8.0, 8.55, 9.3, 9.8] {
            assert_eq!(back.hermite(t), h.hermite(t));
            assert_eq!(back.linear(t), h.linear(t));
        }
        // The restored record keeps its spacing, so it goes on reaching back `span`: at 0.2 s
        // steps a 5 s record keeps every second sample, before and after a restore alike.
        let mut long = flown(5.0, 0.2, 10);
        let mut restored: History =
            bincode::deserialize(&bincode::serialize(&long).unwrap()).unwrap();
        for k in 10..60 {
            long.push(sample(0.2 * k as f64));
            restored.push(sample(0.2 * k as f64));
        }
        let times = |h: &History| (0..h.len()).map(|i| h.get(i).time).collect::<Vec<_>>();
        assert_eq!(times(&restored), times(&long));
        assert!(
            long.get(0).time <= 11.8 - 5.0,
            "the record reaches back the span"
        );
        let empty = bincode::serialize(&History::new(0.0)).unwrap();
        assert!(empty.len() <= 16, "{} bytes", empty.len());
        // More samples than the capacity: refused, not truncated.
        #[derive(Serialize)]
        struct Forged {
            spacing: f64,
            samples: Vec<Sample>,
        }
        let forged = Forged {
            spacing: 0.1,
            samples: vec![Sample::default(); HISTORY_CAPACITY + 1],
        };
        let bytes = bincode::serialize(&forged).unwrap();
        assert!(bincode::deserialize::<History>(&bytes).is_err());
    }

    #[test]
    fn linear_interpolates_and_holds_the_ends() {
        let mut h = History::new(1.0);
        for (t, v) in [(0.0, 0.0), (0.5, 1.0), (1.0, 3.0)] {
            h.push(Sample {
                time: t,
                command: Vector3::repeat(v),
                model_rate: Vector3::repeat(-2.0 * v),
                ..Sample::default()
            });
        }
        for (t, want) in [(0.25, 0.5), (0.75, 2.0), (-1.0, 0.0), (2.0, 3.0)] {
            let (command, model_rate) = h.linear(t).unwrap();
            assert_relative_eq!(command[0], want);
            assert_relative_eq!(model_rate[2], -2.0 * want);
        }
    }
}

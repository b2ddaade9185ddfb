//! The metrics of one flight, computed as uav_track.campaign.run's `measure` computes them
//! with numpy, operation for operation, so that the results are bit for bit the same: the
//! distance is `sqrt((dn*dn + de*de) + dd*dd)` (numpy's `linalg.norm(axis=1)`: a sequential
//! sum of three squares), the mean is numpy's pairwise sum divided by the count, `unwrap` and
//! `mod` follow numpy's definitions (numpy 2.x), and the reference orbit is eq. (16) evaluated
//! with the C library's `sin`/`cos` (numpy calls the same functions for float64 on x86-64
//! without AVX-512; the test compares with numpy on this machine).
//!
//! This is the only place the metrics' math lives in Rust.

use std::f64::consts::PI;

/// numpy's pairwise summation of a contiguous float64 array (`pairwise_sum_DOUBLE`, unrolled by
/// 8, blocks of 128), which `np.add.reduce` (and so `np.mean` and `np.sum`) uses.
pub fn pairwise_sum(a: &[f64]) -> f64 {
    let n = a.len();
    if n < 8 {
        let mut res = 0.0;
        for &x in a {
            res += x;
        }
        res
    } else if n <= 128 {
        let mut r = [a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]];
        let mut i = 8;
        while i < n - n % 8 {
            for j in 0..8 {
                r[j] += a[i + j];
            }
            i += 8;
        }
        let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        while i < n {
            res += a[i];
            i += 1;
        }
        res
    } else {
        let mut n2 = n / 2;
        n2 -= n2 % 8;
        pairwise_sum(&a[..n2]) + pairwise_sum(&a[n2..])
    }
}

/// `np.sum(a)` for a non-empty contiguous array: the identity 0.0 plus the pairwise sum.
pub fn np_sum(a: &[f64]) -> f64 {
    0.0 + pairwise_sum(a)
}

/// `np.mean(a)`.
pub fn np_mean(a: &[f64]) -> f64 {
    np_sum(a) / a.len() as f64
}

/// `np.mod(a, b)` (`npy_remainder`): the result has the sign of `b`.
pub fn np_mod(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        return a % b;
    }
    let m = a % b; // fmod
    if m != 0.0 {
        if (b < 0.0) != (m < 0.0) {
            m + b
        } else {
            m
        }
    } else {
        0.0f64.copysign(b)
    }
}

/// `np.unwrap(p)` with the default period 2*pi.
pub fn np_unwrap(p: &[f64]) -> Vec<f64> {
    let period = 2.0 * PI;
    let interval_high = period / 2.0;
    let interval_low = -interval_high;
    let discont = period / 2.0;
    let mut up = p.to_vec();
    let mut cumulative = 0.0;
    for i in 1..p.len() {
        let dd = p[i] - p[i - 1];
        let mut ddmod = np_mod(dd - interval_low, period) + interval_low;
        if ddmod == interval_low && dd > 0.0 {
            ddmod = interval_high;
        }
        let mut correct = ddmod - dd;
        if dd.abs() < discont {
            correct = 0.0;
        }
        // cumsum: the first element as is, then sequential additions.
        cumulative = if i == 1 {
            correct
        } else {
            cumulative + correct
        };
        up[i] = p[i] + cumulative;
    }
    up
}

/// The paper's reference eta_d(t), eq. (16), as cosim.py's `inclined_orbit` (NED).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub radius: f64,
    pub ground_speed: f64,
    pub altitude: f64,
    pub amplitude: f64,
    pub center_north: f64,
    pub center_east: f64,
}

/// The paper's scenario, `scenarios/paper.json`, whose orbit is the default one.
const PAPER_SCENARIO: &str = include_str!("../../scenarios/paper.json");

impl Default for Orbit {
    /// The orbit of the paper's scenario (its `trajectory.*` controller values, which are the
    /// controller's start values).
    fn default() -> Self {
        let scenario: serde_json::Value =
            serde_json::from_str(PAPER_SCENARIO).expect("scenarios/paper.json is JSON");
        let value = |name: &str| {
            scenario["controller"][format!("trajectory.{name}")]
                .as_f64()
                .unwrap_or_else(|| panic!("scenarios/paper.json: no number trajectory.{name}"))
        };
        Self {
            radius: value("radius"),
            ground_speed: value("groundSpeed"),
            altitude: value("altitude"),
            amplitude: value("altitudeAmplitude"),
            center_north: value("centerNorth"),
            center_east: value("centerEast"),
        }
    }
}

impl Orbit {
    pub fn at(&self, t: f64) -> [f64; 3] {
        let w = self.ground_speed / self.radius;
        let wt = w * t;
        let s = wt.sin();
        [
            self.radius * s + self.center_north,
            self.radius * wt.cos() + self.center_east,
            -self.altitude + self.amplitude * s,
        ]
    }
}

/// What `measure` needs of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub step: f64,
    pub settle: f64,
    pub bound: f64,
}

/// The metrics of campaign_run.py's METRICS, in that order; `None` where Python has `None`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Metrics {
    pub max_distance: f64,
    pub rms_distance: f64,
    pub final_distance: f64,
    pub time_to_bound: Option<f64>,
    pub saturation_time: Option<f64>,
    pub airspeed_command_min: Option<f64>,
    pub airspeed_command_max: Option<f64>,
    pub altitude_command_min: Option<f64>,
    pub altitude_command_max: Option<f64>,
    pub course_rate_max: Option<f64>,
}

impl Metrics {
    /// `(name, value)` in campaign_run.py's METRICS order.
    pub fn named(&self) -> [(&'static str, Option<f64>); 10] {
        [
            ("max_distance", Some(self.max_distance)),
            ("rms_distance", Some(self.rms_distance)),
            ("final_distance", Some(self.final_distance)),
            ("time_to_bound", self.time_to_bound),
            ("saturation_time", self.saturation_time),
            ("airspeed_command_min", self.airspeed_command_min),
            ("airspeed_command_max", self.airspeed_command_max),
            ("altitude_command_min", self.altitude_command_min),
            ("altitude_command_max", self.altitude_command_max),
            ("course_rate_max", self.course_rate_max),
        ]
    }
}

/// The recorded signals `measure` reads (absent ones are `None`, as missing dict keys).
pub struct Signals<'a> {
    pub time: &'a [f64],
    pub eta: [&'a [f64]; 3],
    pub eta_d: [&'a [f64]; 3],
    pub airspeed: Option<&'a [f64]>,
    pub course: Option<&'a [f64]>,
    pub altitude: Option<&'a [f64]>,
    pub saturated: Option<&'a [bool]>,
}

fn min(a: &[f64]) -> f64 {
    a.iter().copied().fold(
        f64::INFINITY,
        |m, x| if x < m || x.is_nan() { x } else { m },
    )
}

fn max(a: &[f64]) -> f64 {
    a.iter().copied().fold(
        f64::NEG_INFINITY,
        |m, x| if x > m || x.is_nan() { x } else { m },
    )
}

/// campaign_run.py's `measure(t, eta, eta_d, controller, scenario)`; the signals are finite
/// (the caller refuses a flight with a non-finite position or command first).
pub fn measure(s: &Signals, scenario: &Scenario) -> Metrics {
    let n = s.time.len();
    assert!(n > 0, "a flight has at least its initial row");
    let distance: Vec<f64> = (0..n)
        .map(|i| {
            let d = [
                s.eta[0][i] - s.eta_d[0][i],
                s.eta[1][i] - s.eta_d[1][i],
                s.eta[2][i] - s.eta_d[2][i],
            ];
            (((0.0 + d[0] * d[0]) + d[1] * d[1]) + d[2] * d[2]).sqrt()
        })
        .collect();
    let settle = scenario.settle - 1e-9;
    let after: Vec<f64> = (0..n)
        .filter(|&i| s.time[i] >= settle)
        .map(|i| distance[i])
        .collect();
    let last_outside = (0..n).rev().find(|&i| distance[i] > scenario.bound);
    let time_to_bound = match last_outside {
        None => Some(s.time[0]),
        Some(k) if k + 1 < n => Some(s.time[k + 1]),
        Some(_) => None,
    };
    let squares: Vec<f64> = after.iter().map(|d| d * d).collect();
    let course_rate_max = match s.course {
        Some(course) if course.len() > 1 => {
            let up = np_unwrap(course);
            let rate =
                up.windows(2)
                    .map(|w| (w[1] - w[0]).abs())
                    .fold(
                        f64::NEG_INFINITY,
                        |m, x| if x > m || x.is_nan() { x } else { m },
                    );
            Some(rate / scenario.step)
        }
        _ => None,
    };
    Metrics {
        max_distance: max(&after),
        rms_distance: np_mean(&squares).sqrt(),
        final_distance: distance[n - 1],
        time_to_bound,
        saturation_time: s
            .saturated
            .map(|sat| sat.iter().skip(1).filter(|&&b| b).count() as f64 * scenario.step),
        airspeed_command_min: s.airspeed.map(min),
        airspeed_command_max: s.airspeed.map(max),
        altitude_command_min: s.altitude.map(min),
        altitude_command_max: s.altitude.map(max),
        course_rate_max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairwise_sum_follows_numpys_blocks() {
        // np.sum / np.mean of this array (numpy 2.4), which a left-to-right sum misses by 1 ulp.
        let a: Vec<f64> = (0..1501)
            .map(|i| ((i * 7919) % 1000) as f64 * 0.1 + 1e-3 / (i + 1) as f64)
            .collect();
        assert_eq!(np_sum(&a).to_bits(), 0x40f2_5110_2052_c51b);
        assert_eq!(np_mean(&a).to_bits(), 0x4048_fdde_671d_3118);
        let sequential: f64 = a.iter().fold(0.0, |s, x| s + x);
        assert_eq!(sequential.to_bits(), 0x40f2_5110_2052_c51c);
        // Small arrays: plain left-to-right sums.
        assert_eq!(pairwise_sum(&[1.0, 2.0, 3.0]), 6.0);
        assert_eq!(pairwise_sum(&[]), 0.0);
        let b: Vec<f64> = (0..20).map(|i| i as f64).collect();
        assert_eq!(pairwise_sum(&b), 190.0);
    }

    #[test]
    fn mod_has_the_sign_of_the_divisor() {
        assert_eq!(np_mod(-1.0, 3.0), 2.0);
        assert_eq!(np_mod(1.0, -3.0), -2.0);
        assert_eq!(np_mod(6.0, 3.0), 0.0);
        assert!(np_mod(-6.0, 3.0).is_sign_positive());
        assert_eq!(np_mod(7.5, 2.0), 1.5);
    }

    #[test]
    fn unwrap_removes_jumps_of_two_pi() {
        let p = [3.0, -3.0, -2.9, 3.1, 0.0];
        let up = np_unwrap(&p);
        assert_eq!(up[0], 3.0);
        assert!((up[1] - (-3.0 + 2.0 * PI)).abs() < 1e-12);
        assert!((up[3] - 3.1).abs() < 1e-12);
        assert_eq!(np_unwrap(&[1.0]), vec![1.0]);
    }

    #[test]
    fn measure_a_flight_on_the_orbit() {
        let orbit = Orbit::default();
        let time: Vec<f64> = (0..11).map(|k| k as f64 * 0.5).collect();
        let ref_rows: Vec<[f64; 3]> = time.iter().map(|&t| orbit.at(t)).collect();
        let col = |rows: &[[f64; 3]], j: usize| rows.iter().map(|r| r[j]).collect::<Vec<f64>>();
        let eta_d = [col(&ref_rows, 0), col(&ref_rows, 1), col(&ref_rows, 2)];
        // 3 m off in north for the first 4 rows, then on the orbit.
        let mut north = eta_d[0].clone();
        for x in north.iter_mut().take(4) {
            *x += 3.0;
        }
        let airspeed = vec![
            13.0, 14.0, 15.0, 16.0, 15.0, 15.0, 15.0, 15.0, 15.0, 15.0, 15.0,
        ];
        let saturated = vec![
            true, true, false, true, false, false, false, false, false, false, false,
        ];
        let m = measure(
            &Signals {
                time: &time,
                eta: [&north, &eta_d[1], &eta_d[2]],
                eta_d: [&eta_d[0], &eta_d[1], &eta_d[2]],
                airspeed: Some(&airspeed),
                course: None,
                altitude: None,
                saturated: Some(&saturated),
            },
            &Scenario {
                step: 0.5,
                settle: 1.0,
                bound: 2.0,
            },
        );
        assert!((m.max_distance - 3.0).abs() < 1e-9);
        assert_eq!(m.final_distance, 0.0);
        assert_eq!(m.time_to_bound, Some(2.0));
        assert_eq!(m.saturation_time, Some(1.0));
        assert_eq!(
            (m.airspeed_command_min, m.airspeed_command_max),
            (Some(13.0), Some(16.0))
        );
        assert_eq!(m.course_rate_max, None);
        assert_eq!(m.altitude_command_min, None);
    }
}

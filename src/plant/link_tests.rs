//! The command link (`link.latency`): what it delays, by how much, and that it keeps the plant
//! a plain value (clone, serialize) and the zero-latency plant unchanged.

use super::*;
use crate::test_names::Named;
use bincode::Options;

const COMM: f64 = 0.2;

fn with_latency(latency: f64) -> PlantConfig {
    PlantConfig {
        link_latency: latency,
        steady_wind: Vector3::new(0.0, 3.0, 0.0),
        ..PlantConfig::default()
    }
}

/// Course, altitude, airspeed and roll after each communication step, trim commands before
/// `t_step` and a combined step (course +60°, altitude +20 m, airspeed +3 m/s) from then on.
fn step_response(latency: f64, t_step: f64, seconds: f64) -> Vec<[f64; 4]> {
    let mut p = UavPlant::new(&with_latency(latency)).unwrap();
    let trim = p.hold_commands();
    let stepped = Commands {
        airspeed: trim.airspeed + 3.0,
        course: trim.course + 60f64.to_radians(),
        altitude: trim.altitude + 20.0,
    };
    let mut out = Vec::new();
    for k in 0..(seconds / COMM).round() as usize {
        let c = if k as f64 * COMM >= t_step - 1e-9 {
            stepped
        } else {
            trim
        };
        p.advance(&c, COMM);
        let o = p.outputs();
        out.push([o.course, o.altitude, o.airspeed, o.roll]);
    }
    out
}

#[test]
fn a_command_step_arrives_latency_later() {
    // The plant starts trimmed and the link is filled with the trim commands, so a delayed
    // plant flies the undelayed plant's response shifted by τ (everything but the north/east
    // position, which only integrates the same velocities longer).
    let base = step_response(0.0, 2.0, 30.0);
    for latency in [0.8, 1.6] {
        let delayed = step_response(latency, 2.0, 30.0);
        let shift = (latency / COMM).round() as usize;
        for k in 0..base.len() - shift {
            for ch in 0..4 {
                let (a, b) = (base[k][ch], delayed[k + shift][ch]);
                assert!(
                    (a - b).abs() < 1e-9,
                    "tau {latency}, sample {k}, channel {ch}"
                );
            }
        }
        // ... and not earlier: until the step arrives, the delayed plant is still trimmed.
        let before = ((2.0 + latency) / COMM).round() as usize - 1;
        assert!((delayed[before][1] - 100.0).abs() < 1e-9);
        assert!((base[before][1] - 100.0).abs() > 0.1);
    }
}

#[test]
fn latency_is_counted_in_internal_steps_rounded_to_the_nearest() {
    let steps = |tau: f64| {
        UavPlant::new(&with_latency(tau))
            .unwrap()
            .link_delay_steps()
    };
    assert_eq!(steps(0.0), 0);
    assert_eq!(steps(0.004), 0);
    assert_eq!(steps(0.8), 80);
    assert_eq!(steps(0.804), 80);
    assert_eq!(steps(0.806), 81);
    assert_eq!(steps(MAX_LATENCY), 500);
}

#[test]
fn zero_latency_is_the_plant_without_a_link_bit_for_bit() {
    // τ = 0.004 s rounds to no delay: the link is bypassed, the run identical to the default.
    let a = step_response(0.0, 1.0, 10.0);
    let b = step_response(0.004, 1.0, 10.0);
    for (x, y) in a.iter().zip(&b) {
        for ch in 0..4 {
            assert_eq!(x[ch].to_bits(), y[ch].to_bits());
        }
    }
}

#[test]
fn out_of_range_latencies_are_refused_naming_the_parameter() {
    for bad in [-0.1, 5.01, 1e9, f64::NAN, f64::INFINITY] {
        let e = with_latency(bad).validate().unwrap_err().n();
        assert!(e.starts_with("link.latency"), "{bad}: {e}");
        assert!(UavPlant::new(&with_latency(bad)).is_err());
    }
    // A smaller internal step needs more samples for the same latency.
    let c = PlantConfig {
        step: 0.005,
        ..with_latency(4.0)
    };
    let e = c.validate().unwrap_err().n();
    assert!(e.contains("link.latency = 4 s is 800 samples"), "{e}");
}

#[test]
fn with_a_latency_the_step_must_be_a_multiple_of_the_internal_step() {
    let p = UavPlant::new(&with_latency(1.0)).unwrap();
    for ok in [0.01, 0.2, 0.25, 1.0, 0.1 + 0.2] {
        assert_eq!(p.check_step(ok), Ok(()), "{ok}");
    }
    for bad in [0.215, 0.005, 0.015] {
        let e = p.check_step(bad).unwrap_err().n();
        assert!(e.contains("link.latency") && e.contains("multiple"), "{e}");
    }
    let q = UavPlant::new(&with_latency(0.0)).unwrap();
    assert_eq!(q.check_step(0.215), Ok(()));
}

fn bincode() -> impl Options {
    bincode::DefaultOptions::new().reject_trailing_bytes()
}

#[test]
fn a_full_link_survives_clone_and_serialization_bit_for_bit() {
    let mut a = UavPlant::new(&with_latency(1.6)).unwrap();
    let cmd = |t: f64| Commands {
        airspeed: 15.0 + (0.3 * t).sin(),
        course: 0.2 * t,
        altitude: 100.0 + 5.0 * (0.1 * t).sin(),
    };
    // 3 s > τ: the link is full of distinct commands.
    for k in 0..15 {
        a.advance(&cmd(k as f64 * COMM), COMM);
    }
    let mut b = a.clone();
    let bytes = bincode().serialize(&a).unwrap();
    let mut c: UavPlant = bincode().deserialize(&bytes).unwrap();
    assert_eq!(c.check_consistency(), Ok(()));
    for k in 15..40 {
        let u = cmd(k as f64 * COMM);
        a.advance(&u, COMM);
        b.advance(&u, COMM);
        c.advance(&u, COMM);
        assert_eq!(a.outputs(), b.outputs());
        assert_eq!(a.outputs(), c.outputs());
    }
}

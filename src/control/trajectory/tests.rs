use crate::test_names::Named;
use std::io::Write as _;

use approx::assert_relative_eq;
use nalgebra::Vector3;

use super::feasibility::{check, Demand};
use super::waypoints::{parse, resolve, Waypoints};
use super::*;
use crate::airframe::Airframe;
use crate::control::envelope::Envelope;
use crate::control::reference::{Blend, Blended};

/// Each derivative against a central difference of the one below, relative to its size.
fn check_derivatives(r: &impl Reference, times: &[f64]) {
    let h = 1e-3;
    for &t in times {
        let (p, m, q) = (r.at(t), r.at(t - h), r.at(t + h));
        let d = |a: Vector3<f64>, b: Vector3<f64>| (a - b) / (2.0 * h);
        for (name, exact, fd) in [
            ("velocity", p.velocity, d(q.position, m.position)),
            ("acceleration", p.acceleration, d(q.velocity, m.velocity)),
            ("jerk", p.jerk, d(q.acceleration, m.acceleration)),
        ] {
            let scale = 1.0 + exact.norm();
            assert!(
                (exact - fd).norm() < 1e-5 * scale,
                "{name} at t = {t}: exact {exact:?}, central difference {fd:?}"
            );
        }
    }
}

fn orbit() -> InclinedOrbit {
    InclinedOrbit::default()
}

fn racetrack(clockwise: bool) -> Racetrack {
    Racetrack::new(400.0, 200.0, 15.0, 100.0, 10.0, -20.0, 0.3, clockwise).unwrap()
}

fn figure_eight() -> FigureEight {
    FigureEight {
        length: 400.0,
        width: 200.0,
        period: 75.0,
        altitude: 100.0,
        altitude_amplitude: 5.0,
        center_north: 0.0,
        center_east: 0.0,
        course: 0.5,
        clockwise: false,
    }
}

fn line() -> Line {
    Line {
        center_north: 5.0,
        center_east: -3.0,
        altitude: 100.0,
        course: 1.0,
        ground_speed: 15.0,
        climb_rate: 1.5,
    }
}

#[test]
fn every_kind_has_derivatives_consistent_with_its_position() {
    let times: Vec<f64> = (0..200).map(|i| i as f64 * 1.37 - 20.0).collect();
    check_derivatives(&orbit(), &times);
    check_derivatives(
        &InclinedOrbit {
            clockwise: true,
            ..orbit()
        },
        &times,
    );
    check_derivatives(&line(), &times);
    check_derivatives(&racetrack(false), &times);
    check_derivatives(&racetrack(true), &times);
    check_derivatives(&figure_eight(), &times);
    let hold = InputHold {
        time: 3.0,
        position: Vector3::new(1.0, 2.0, -100.0),
        velocity: Vector3::new(15.0, 1.0, 0.5),
        acceleration: Vector3::new(0.2, -1.0, 0.1),
        jerk: Vector3::new(0.01, 0.02, -0.03),
    };
    check_derivatives(&hold, &[3.0, 3.1, 3.5]);
    assert_eq!(hold.at(3.0).position, hold.position);
}

#[test]
fn clockwise_orbit_is_the_same_plane_flown_the_other_way() {
    let ccw = orbit();
    let cw = InclinedOrbit {
        clockwise: true,
        ..orbit()
    };
    assert_eq!(ccw.at(0.0).position, cw.at(0.0).position);
    assert_relative_eq!(ccw.at(0.0).velocity.x, -cw.at(0.0).velocity.x);
    for t in [3.0, 40.0, 71.0] {
        let p = cw.at(t).position;
        // down + h0 = (h_c/R) north on both.
        assert_relative_eq!(p.z + 100.0, 5.0 / 200.0 * p.x, epsilon = 1e-9);
        // Seen from above (north up, east right), clockwise: r × v has a negative vertical.
        let (r, v) = (p.xy(), cw.at(t).velocity.xy());
        assert!(r.y * v.x - r.x * v.y < 0.0, "east·v_n − north·v_e at {t}");
        let (r, v) = (ccw.at(t).position.xy(), ccw.at(t).velocity.xy());
        assert!(r.y * v.x - r.x * v.y > 0.0);
    }
}

#[test]
fn racetrack_closes_has_its_size_and_continuous_curvature() {
    for clockwise in [false, true] {
        let r = racetrack(clockwise);
        let period = r.period();
        // Closes, at constant ground speed.
        let (a, b) = (r.at(1.0), r.at(1.0 + period));
        assert!((a.position - b.position).norm() < 1e-9);
        for i in 0..500 {
            let t = i as f64 * period / 500.0;
            assert_relative_eq!(r.at(t).velocity.norm(), 15.0, epsilon = 1e-9);
            assert_relative_eq!(r.at(t).position.z, -100.0);
        }
        // The straights are W apart: in the local frame the first straight's midpoint (t = 0)
        // and the second's (half a lap on) differ by W across the course, 0 along it.
        let d = r.at(0.5 * period).position - r.at(0.0).position;
        let (s, c) = 0.3f64.sin_cos();
        let along = d.x * c + d.y * s;
        let across = -d.x * s + d.y * c;
        assert!(along.abs() < 1e-9, "along {along}");
        assert_relative_eq!(
            across,
            if clockwise { 200.0 } else { -200.0 },
            epsilon = 1e-9
        );
        // η'' and η''' never jump: sampled finely, neighbouring samples stay close.
        let dt = 1e-3;
        let mut worst = (0.0f64, 0.0f64);
        let mut t = 0.0;
        while t < period {
            let (p, q) = (r.at(t), r.at(t + dt));
            worst.0 = worst.0.max((q.acceleration - p.acceleration).norm());
            worst.1 = worst.1.max((q.jerk - p.jerk).norm());
            t += dt;
        }
        assert!(worst.0 < 1e-3 && worst.1 < 1e-3, "jumps {worst:?}");
        // Turn radius and the bank it needs at 15 m/s.
        assert!(
            r.turn_radius() > 50.0 && r.turn_radius() < 100.0,
            "{}",
            r.turn_radius()
        );
    }
}

#[test]
fn figure_eight_spans_its_length_and_width() {
    let f = FigureEight {
        course: 0.0,
        altitude_amplitude: 0.0,
        ..figure_eight()
    };
    let n = 2000;
    let pts: Vec<Vector3<f64>> = (0..n)
        .map(|i| f.at(i as f64 * 75.0 / n as f64).position)
        .collect();
    let max = |k: usize| pts.iter().map(|p| p[k]).fold(f64::MIN, f64::max);
    let min = |k: usize| pts.iter().map(|p| p[k]).fold(f64::MAX, f64::min);
    assert_relative_eq!(max(0) - min(0), 400.0, epsilon = 1e-3);
    assert_relative_eq!(max(1) - min(1), 200.0, epsilon = 1e-3);
    assert_eq!(f.at(0.0).position, Vector3::new(0.0, 0.0, -100.0));
    // Crossing: straight (no normal acceleration); the ends turn with radius b²/a = 200 m.
    let c = f.at(0.0);
    assert!(c.velocity.cross(&c.acceleration).norm() < 1e-9);
    // The time warp keeps the ground speed within 0.78 aω .. 1.22 aω.
    let aw = 200.0 * std::f64::consts::TAU / 75.0;
    for i in 0..n {
        let v = f.at(i as f64 * 75.0 / n as f64).velocity.norm() / aw;
        assert!((0.78..1.23).contains(&v), "{v}");
    }
    let e = f.at(75.0 / 4.0);
    let radius = e.velocity.norm().powi(3) / e.velocity.cross(&e.acceleration).norm();
    assert_relative_eq!(radius, 200.0, epsilon = 1e-6);
}

#[test]
fn the_blend_works_for_every_kind() {
    let kinds = [
        Trajectory::InclinedOrbit(orbit()),
        Trajectory::Line(line()),
        Trajectory::Racetrack(racetrack(false)),
        Trajectory::FigureEight(figure_eight()),
    ];
    for base in &kinds {
        let blend = Blend {
            start_time: 2.0,
            duration: 60.0,
            offset: Vector3::new(-60.0, -240.0, 3.0),
            velocity_offset: Vector3::new(1.0, 3.0, -0.375),
        };
        let r = Blended {
            base,
            blend: &blend,
        };
        let (a, b) = (r.at(2.0), base.at(2.0));
        assert_relative_eq!(a.position, b.position + blend.offset, epsilon = 1e-9);
        assert_relative_eq!(
            a.velocity,
            b.velocity + blend.velocity_offset,
            epsilon = 1e-9
        );
        assert_eq!(r.at(62.5), base.at(62.5));
        check_derivatives(&r, &[2.5, 20.0, 40.0, 61.9]);
    }
}

/// Rows sampled every `dt` from `r` over [0, t_end] (altitude = −down).
fn sampled(r: &impl Reference, t_end: f64, dt: f64) -> Vec<[f64; 4]> {
    let n = (t_end / dt).round() as usize;
    (0..=n)
        .map(|i| {
            let t = i as f64 * dt;
            let p = r.at(t).position;
            [t, p.x, p.y, -p.z]
        })
        .collect()
}

#[test]
fn spline_through_points_sampled_every_second_matches_the_curve_between_them() {
    // The figure-eight sampled every 1 s over two figures; compared at 0.1 s between the
    // points, away from the ends (where the spline's end conditions, not the curve, decide).
    let f = figure_eight();
    let rows = sampled(&f, 180.0, 1.0);
    let w = Waypoints::from_rows(&rows, false, "sampled").unwrap();
    for row in &rows {
        let p = w.at(row[0]).position;
        assert!(
            (p - Vector3::new(row[1], row[2], -row[3])).norm() < 1e-9,
            "passes through"
        );
    }
    let mut worst = [0.0f64; 4];
    let mut t = 20.0;
    while t <= 160.0 {
        let (s, c) = (w.at(t), f.at(t));
        for (k, (a, b)) in [
            (s.position, c.position),
            (s.velocity, c.velocity),
            (s.acceleration, c.acceleration),
            (s.jerk, c.jerk),
        ]
        .iter()
        .enumerate()
        {
            worst[k] = worst[k].max((a - b).norm());
        }
        t += 0.1;
    }
    eprintln!("spline vs figure-eight, 1 s points: max error p {:.2e} m, v {:.2e} m/s, a {:.2e} m/s2, j {:.2e} m/s3", worst[0], worst[1], worst[2], worst[3]);
    // Stated tolerances: 1 mm, 1 mm/s, 1 mm/s², 5 mm/s³.
    assert!(
        worst[0] < 1e-3 && worst[1] < 1e-3 && worst[2] < 1e-3 && worst[3] < 5e-3,
        "{worst:?}"
    );
    // η''' continuous across every waypoint (its jump is what a cubic spline would have).
    for row in &rows[1..rows.len() - 1] {
        let (l, r) = (w.at(row[0] - 1e-9), w.at(row[0] + 1e-9));
        assert!((l.jerk - r.jerk).norm() < 1e-5, "jerk jumps at {}", row[0]);
    }
}

#[test]
fn spline_continues_as_a_straight_line_and_loops_periodically() {
    let rows = [
        [0.0, 0.0, 0.0, 100.0],
        [10.0, 150.0, 20.0, 102.0],
        [20.0, 300.0, 0.0, 100.0],
        [35.0, 420.0, -100.0, 98.0],
    ];
    let w = Waypoints::from_rows(&rows, false, "open").unwrap();
    let end = w.at(35.0);
    assert!(
        end.acceleration.norm() < 1e-9 && end.jerk.norm() < 1e-9,
        "C³ join"
    );
    let after = w.at(50.0);
    assert_relative_eq!(
        after.position,
        end.position + end.velocity * 15.0,
        epsilon = 1e-9
    );
    assert_eq!(after.velocity, end.velocity);
    check_derivatives(&w, &[1.0, 9.9, 10.0, 10.1, 17.0, 34.99, 36.0, -1.0]);

    // A loop: the last row returns to the first point.
    let closed = [
        [0.0, 0.0, 0.0, 100.0],
        [20.0, 200.0, 100.0, 100.0],
        [40.0, 0.0, 200.0, 100.0],
        [60.0, -200.0, 100.0, 100.0],
        [80.0, 0.0, 0.0, 100.0],
    ];
    let w = Waypoints::from_rows(&closed, true, "loop").unwrap();
    for t in [0.0, 5.0, 33.0] {
        let (a, b) = (w.at(t), w.at(t + 80.0));
        assert!((a.position - b.position).norm() < 1e-9);
    }
    let (l, r) = (w.at(80.0 - 1e-7), w.at(80.0 + 1e-7));
    for (x, y) in [
        (l.position, r.position),
        (l.velocity, r.velocity),
        (l.acceleration, r.acceleration),
        (l.jerk, r.jerk),
    ] {
        assert!((x - y).norm() < 1e-5, "join: {x:?} vs {y:?}");
    }
    check_derivatives(&w, &[0.0, 1.0, 79.99, 80.0, 81.0, 150.0]);
    // Not closed: refused with the distance.
    let mut open = closed;
    open[4][1] = 5.0;
    let e = Waypoints::from_rows(&open, true, "x.csv").unwrap_err().n();
    assert!(e.contains("x.csv") && e.contains("5.000 m away"), "{e}");
}

fn temp_file(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("uav-track-waypoints-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .write_all(bytes)
        .unwrap();
    path
}

#[test]
fn every_bad_file_is_refused_naming_the_file_the_line_and_the_problem() {
    let good = "time,north,east,altitude\n0,0,0,100\n1,15,0,100\n";
    assert_eq!(parse(good, "f.csv").unwrap().len(), 2);
    for (text, expected) in [
        ("", "f.csv: is empty"),
        (
            "time,north,east\n0,0,0\n1,1,1\n",
            "f.csv: line 1: the header is \"time,north,east\"",
        ),
        (
            "t,n,e,h\n0,0,0,100\n1,15,0,100\n",
            "line 1: the header is \"t,n,e,h\", expected \"time,north,east,altitude\"",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n",
            "f.csv: 1 data row; at least 2 are needed",
        ),
        ("time,north,east,altitude\n", "f.csv: 0 data rows"),
        (
            "time,north,east,altitude\n0,0,0,100\n1,15,0,100\n1,30,0,100\n",
            "f.csv: line 4: time 1 s is not after 1 s (line 3)",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n2,15,0,100\n1,30,0,100\n",
            "line 4: time 1 s is not after 2 s",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1,NaN,0,100\n",
            "f.csv: line 3: north = NaN is not finite",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1,0,inf,100\n",
            "line 3: east = inf is not finite",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1,0,0,1e999\n",
            "line 3: altitude = 1e999 is not finite",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1,abc,0,100\n",
            "f.csv: line 3: north = \"abc\" is not a number",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1,,0,100\n",
            "line 3: north = \"\" is not a number",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1,0,100\n",
            "f.csv: line 3: 3 values, expected 4",
        ),
        (
            "time,north,east,altitude\n0,0,0,100\n1;0;0;100\n",
            "line 3: 1 value, expected 4",
        ),
    ] {
        let e = parse(text, "f.csv").unwrap_err().n();
        assert!(e.contains(expected), "{text:?}: {e}");
        assert!(e.starts_with("trajectory.file f.csv"), "{e}");
    }
    // Blank lines, CRLF, a byte-order mark and spaces are accepted.
    let rows = parse(
        "\u{feff}time, north, east, altitude\r\n\r\n0, 0, 0, 100\r\n1, 15, 0, 100\r\n",
        "f",
    )
    .unwrap();
    assert_eq!(rows[1], [1.0, 15.0, 0.0, 100.0]);

    // Through the file system: missing, a directory, not UTF-8.
    let missing = Waypoints::load("no-such-waypoints.csv", None, false)
        .unwrap_err()
        .n();
    assert!(
        missing.contains("trajectory.file \"no-such-waypoints.csv\" not found: looked for"),
        "{missing}"
    );
    let dir = temp_file("x", b"").parent().unwrap().to_path_buf();
    let e = Waypoints::load(dir.to_str().unwrap(), None, false)
        .unwrap_err()
        .n();
    assert!(e.contains("is a directory"), "{e}");
    let latin1 = temp_file(
        "latin1.csv",
        b"time,north,east,altitude\n0,0,0,100\n1,15,0,\xe9\n",
    );
    let e = Waypoints::load(latin1.to_str().unwrap(), None, false)
        .unwrap_err()
        .n();
    assert!(e.contains("latin1.csv") && e.contains("not UTF-8"), "{e}");
    let bad = temp_file(
        "bad row.csv",
        b"time,north,east,altitude\n0,0,0,100\n1,x,0,100\n",
    );
    let e = Waypoints::load(bad.to_str().unwrap(), None, false)
        .unwrap_err()
        .n();
    assert!(
        e.contains("bad row.csv: line 3: north = \"x\" is not a number"),
        "{e}"
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let locked = temp_file("locked.csv", good.as_bytes());
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).unwrap();
        // Root reads anything: only check the message when the read really fails.
        if std::fs::read(&locked).is_err() {
            let e = Waypoints::load(locked.to_str().unwrap(), None, false)
                .unwrap_err()
                .n();
            assert!(e.contains("locked.csv: cannot be read"), "{e}");
        }
    }
}

#[test]
fn relative_files_are_looked_up_in_resources_first_then_the_working_directory() {
    let good = b"time,north,east,altitude\n0,0,0,100\n1,15,0,100\n";
    let path = temp_file("in resources.csv", good);
    let resources = path.parent().unwrap();
    assert_eq!(resolve("in resources.csv", Some(resources)).unwrap(), path);
    // A file:// URI with a percent-escaped space.
    let uri = format!("file://{}", path.display()).replace(' ', "%20");
    assert_eq!(resolve(&uri, None).unwrap(), path);
    assert!(resolve("http://example/x.csv", None).is_err());
    // The working directory: Cargo.toml is there when tests run.
    assert!(resolve("Cargo.toml", Some(resources))
        .unwrap()
        .ends_with("Cargo.toml"));
    let e = resolve("nowhere.csv", Some(resources)).unwrap_err().n();
    assert!(
        e.contains(&resources.join("nowhere.csv").display().to_string()),
        "{e}"
    );
    assert!(resolve("", None)
        .unwrap_err()
        .n()
        .contains("trajectory.file is empty"));
}

#[test]
fn feasibility_names_the_first_time_the_limit_and_by_how_much() {
    let (env, airframe) = (Envelope::default(), Airframe::ZAGI);
    let wind = Vector3::new(0.0, 3.0, 0.0);
    // The paper's orbit is feasible in 3 m/s of wind, with a margin.
    let f = check(&orbit(), &env, &airframe, &wind, 0.0, 300.0);
    assert!(f.violation.is_none() && f.margin > 0.05, "{f:?}");
    for r in [
        Trajectory::Racetrack(racetrack(false)),
        Trajectory::FigureEight(figure_eight()),
        Trajectory::Line(line()),
    ] {
        let f = check(&r, &env, &airframe, &wind, 0.0, 300.0);
        assert!(f.violation.is_none(), "{}: {f:?}", r.kind());
    }
    // Too fast: 30 m/s into a 3 m/s wind.
    let fast = Line {
        course: std::f64::consts::FRAC_PI_2,
        ground_speed: 28.0,
        climb_rate: 0.0,
        ..line()
    };
    let f = check(&fast, &env, &airframe, &-wind, 0.0, 60.0);
    assert_eq!(
        f.violation.map(Named::n).as_deref(),
        Some("trajectory needs 31.00 m/s airspeed at t = 0.0 s; envelope.maxAirspeed = 25 (6.00 m/s over)")
    );
    assert_relative_eq!(f.margin, (25.0 - 31.0) / 25.0, epsilon = 1e-12);
    // Too steep a climb.
    let steep = Line {
        climb_rate: 6.0,
        ..line()
    };
    let e = check(&steep, &env, &airframe, &Vector3::zeros(), 0.0, 60.0)
        .violation
        .unwrap()
        .n();
    assert!(e.starts_with("trajectory needs a flight-path angle of 21.8 deg at t = 0.0 s; envelope.maxFlightPathAngle = 15.0 deg"), "{e}");
    // Too tight an orbit: the bank it needs, first reached at some time in the wind.
    let tight = InclinedOrbit {
        radius: 20.0,
        altitude_amplitude: 0.0,
        ..orbit()
    };
    let e = check(&tight, &env, &airframe, &wind, 0.0, 60.0)
        .violation
        .unwrap()
        .n();
    assert!(
        e.starts_with("trajectory needs a ")
            && e.contains("deg bank at t = ")
            && e.contains("envelope.maxRoll = 45.0 deg"),
        "{e}"
    );
    // Demand of level straight flight: n = 1, no bank, thrust = drag.
    let d = Demand::of(
        &Vector3::new(15.0, 0.0, 0.0),
        &Vector3::zeros(),
        &Vector3::zeros(),
        &airframe,
    );
    assert_relative_eq!(d.load_factor, 1.0, epsilon = 1e-12);
    assert_eq!(d.bank, 0.0);
    assert_relative_eq!(d.thrust, airframe.drag(15.0, 1.0), epsilon = 1e-12);
    // A level right turn at 15 m/s, radius 50 m: tan φ = V²/(g R).
    let d = Demand::of(
        &Vector3::new(15.0, 0.0, 0.0),
        &Vector3::new(0.0, 4.5, 0.0),
        &Vector3::zeros(),
        &airframe,
    );
    assert_relative_eq!(
        d.bank,
        (4.5f64 / crate::airframe::GRAVITY).atan(),
        epsilon = 1e-12
    );
}

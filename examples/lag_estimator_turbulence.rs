//! The online lag estimator (`autopilot.estimateLag`) on UavPlant's general-aviation autopilot
//! (`autopilot.kind = 1`: T_V = 2 s, T_χ = 5 s at 15 m/s, T_h = 5 s) in light Dryden turbulence,
//! seeds 1–10, paper scenario at 5 Hz, max and RMS of ‖η − η_d‖ over 300–420 s and the estimates
//! at 420 s: the instrumental fit against the design model's rate (docs (C7), the default), x on
//! the model rate, issue 8's least-squares fit and its first 1/â fit, beside the lags told and
//! nothing told. Then the same fits in calm air and on UavPlant's default (type-2) autopilot.
//! `cargo run --release --example lag_estimator_turbulence [-- --seeds N]`.

use uav_track_fmu::control::compensation::LagFit;
use uav_track_fmu::control::Compensation;
use uav_track_fmu::plant::autopilot::AutopilotKind;
use uav_track_fmu::plant::turbulence::{TurbulenceConfig, KNOT};
use uav_track_fmu::scenario::{fly, Scenario};

const FITS: [(LagFit, &str); 4] = [
    (LagFit::Instrumental, "instrumental (new)"),
    (LagFit::ModelRate, "x on model rate"),
    (LagFit::LeastSquares, "least squares (issue 8)"),
    (LagFit::InverseRate, "1/a (issue 8, first)"),
];

struct Flight {
    max: f64,
    rms: f64,
    /// (T_V, T_χ, T_h) at the end, s.
    estimates: [f64; 3],
    /// Their smallest and largest values over the window, s.
    low: [f64; 3],
    high: [f64; 3],
}

fn flown(s: &Scenario, from: f64) -> Flight {
    let (mut max, mut sum, mut n, mut last) = (0.0_f64, 0.0, 0usize, [0.0; 3]);
    let (mut low, mut high) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    fly(s, |p| {
        last = [
            p.time_constants[0],
            p.time_constants[1],
            p.time_constants[2],
        ];
        if p.time >= from {
            let e = p.tracking_error();
            max = max.max(e);
            sum += e * e;
            n += 1;
            for i in 0..3 {
                low[i] = low[i].min(last[i]);
                high[i] = high[i].max(last[i]);
            }
        }
    })
    .expect("valid scenario");
    Flight {
        max,
        rms: (sum / n.max(1) as f64).sqrt(),
        estimates: last,
        low,
        high,
    }
}

fn scenario(kind: AutopilotKind, compensation: Compensation, seed: Option<u64>) -> Scenario {
    let mut s = Scenario::paper();
    s.duration = 420.0;
    s.plant.autopilot.kind = kind;
    s.controller.compensation = compensation;
    s.plant.turbulence = seed.map(|seed| TurbulenceConfig {
        seed,
        ..TurbulenceConfig::default()
    });
    s
}

/// [`scenario`] in moderate turbulence (W20 = 30 kt).
fn moderate(kind: AutopilotKind, compensation: Compensation, seed: u64) -> Scenario {
    let mut s = scenario(kind, compensation, Some(seed));
    s.plant.turbulence = Some(TurbulenceConfig {
        seed,
        w20: 30.0 * KNOT,
    });
    s
}

fn estimating(fit: LagFit) -> Compensation {
    Compensation {
        heading_rate_form: true,
        estimate_lag: true,
        lag_fit: fit,
        ..Compensation::default()
    }
}

fn row(label: &str, f: &Flight) {
    let t = |i: usize| {
        format!(
            "{:5.2} ({:4.2}-{:5.2})",
            f.estimates[i], f.low[i], f.high[i]
        )
    };
    println!(
        "  {label:24} max {:6.2} m  rms {:6.2} m   T_V {}  T_chi {}  T_h {} s",
        f.max,
        f.rms,
        t(0),
        t(1),
        t(2)
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = match args.as_slice() {
        [] => 10,
        [flag, n] if flag == "--seeds" => match n.parse() {
            Ok(n) if n >= 1 => n,
            _ => {
                eprintln!("--seeds: expected a positive integer, got {n:?}");
                std::process::exit(2);
            }
        },
        _ => {
            eprintln!("usage: lag_estimator_turbulence [--seeds N]");
            std::process::exit(2);
        }
    };
    let ga = AutopilotKind::GeneralAviation;
    let told = Compensation {
        airspeed_time_constant: 2.0,
        course_time_constant: 5.0,
        altitude_time_constant: 5.0,
        heading_rate_form: true,
        ..Compensation::default()
    };
    println!(
        "general-aviation autopilot (true T_V 2, T_chi 5, T_h 5 s), light Dryden turbulence, \
         paper scenario 5 Hz, 300-420 s:"
    );
    for seed in 1..=seeds {
        println!("seed {seed}:");
        row("told", &flown(&scenario(ga, told, Some(seed)), 300.0));
        row(
            "nothing told",
            &flown(&scenario(ga, Compensation::default(), Some(seed)), 300.0),
        );
        for (fit, label) in FITS {
            row(
                label,
                &flown(&scenario(ga, estimating(fit), Some(seed)), 300.0),
            );
        }
    }
    println!("general-aviation autopilot, moderate Dryden turbulence (W20 = 30 kt), 300-420 s:");
    for seed in 1..=seeds.min(3) {
        println!("seed {seed}:");
        row("told", &flown(&moderate(ga, told, seed), 300.0));
        for (fit, label) in FITS {
            row(label, &flown(&moderate(ga, estimating(fit), seed), 300.0));
        }
    }
    println!("general-aviation autopilot, calm (3 m/s wind), 300-420 s:");
    for (fit, label) in FITS {
        row(label, &flown(&scenario(ga, estimating(fit), None), 300.0));
    }
    println!("UavPlant's default autopilot (type 2), calm, 170-420 s:");
    let default = AutopilotKind::SuccessiveLoopClosure;
    row(
        "estimateLag off",
        &flown(&scenario(default, Compensation::default(), None), 170.0),
    );
    for (fit, label) in FITS {
        let c = Compensation {
            heading_rate_form: false,
            ..estimating(fit)
        };
        row(label, &flown(&scenario(default, c, None), 170.0));
    }
    println!("UavPlant's default autopilot (type 2), light turbulence, 170-420 s:");
    for seed in 1..=seeds {
        println!("seed {seed}:");
        row(
            "estimateLag off",
            &flown(
                &scenario(default, Compensation::default(), Some(seed)),
                170.0,
            ),
        );
        for (fit, label) in FITS {
            let c = Compensation {
                heading_rate_form: false,
                ..estimating(fit)
            };
            row(label, &flown(&scenario(default, c, Some(seed)), 170.0));
        }
    }
}

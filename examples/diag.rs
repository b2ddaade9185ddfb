//! Investigation: design-model internals around a saturation episode.
//! `cargo run --release --example diag -- seed t0 t1`
use nalgebra::Vector3;
use uav_track_fmu::control::{Measurement, TrackingController};
use uav_track_fmu::plant::turbulence::TurbulenceConfig;
use uav_track_fmu::plant::{Commands, UavPlant};
use uav_track_fmu::scenario::Scenario;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let seed = a.first().copied().unwrap_or(2.0) as u64;
    let t0 = a.get(1).copied().unwrap_or(225.0);
    let t1 = a.get(2).copied().unwrap_or(265.0);
    let mut s = Scenario::paper();
    if seed > 0 {
        s.plant.turbulence = Some(TurbulenceConfig {
            seed,
            ..TurbulenceConfig::default()
        });
    }
    let mut plant = UavPlant::new(&s.plant).unwrap();
    let mut ctl = TrackingController::new(&s.controller).unwrap();
    let g = s.controller.gains;
    let h = s.step;
    let n = (s.duration / h).round() as usize;
    println!("   t   Va^  Vcmd  Va   gam^  gam  T^    n^   |e|  e_v  e_g  e_h  |d|  aV: ref    e'    e    d'  tot  | aG: ref  e'  e  d'   sat");
    for k in 0..n {
        let t = k as f64 * h;
        let o = plant.outputs();
        let m = Measurement {
            position: o.position,
            velocity: o.velocity,
            wind: o.wind_estimate,
        };
        if k == 0 {
            ctl.start(t, &m);
        }
        ctl.advance(t, h, &m);
        let c = ctl.outputs(&m);
        let tt = t + h;
        if tt >= t0 && tt < t1 {
            let l = ctl.law_output();
            let r = ctl.tracked_reference(tt);
            let x = ctl.state();
            let (v, gam, psi) = (x.xi[0], x.xi[1], x.xi[2]);
            let (sg, cg, sp, cp) = (gam.sin(), gam.cos(), psi.sin(), psi.cos());
            let ev = Vector3::new(cp * cg, sp * cg, -sg);
            let eg = Vector3::new(-(cp * sg), -(sp * sg), -cg);
            let ep = Vector3::new(-sp, cp, 0.0);
            let parts = [
                r.acceleration,
                -l.e_dot * (g.k1 + g.k2),
                -l.e * (1.0 + g.k1 * g.k2),
                -l.delta_dot,
            ];
            let tot: Vector3<f64> = parts.iter().sum();
            let mut continue_print = true;
            let pv: Vec<String> = parts
                .iter()
                .map(|p| format!("{:5.2}", p.dot(&ev)))
                .collect();
            let pg: Vec<String> = parts
                .iter()
                .map(|p| format!("{:5.2}", p.dot(&eg) / v))
                .collect();
            if std::env::var("VERT").is_ok() {
                println!("{tt:6.1} V {v:5.2} gam {:5.1} T {:4.2} e_d {:6.2} e'_d {:6.2} a_d {:6.2} (ref {:5.2} e' {:5.2} e {:5.2} d' {:5.2}) delta_d {:5.2} wind_d {:5.2} xi_dot {:6.3} {:6.3} | {}",
                    gam.to_degrees(), l.inputs[0], l.e[2], l.e_dot[2], tot[2], parts[0][2], parts[1][2], parts[2][2], parts[3][2], l.delta[2], ctl.held().wind[2], l.xi_dot[0], l.xi_dot[1],
                    (l.saturation | c.saturation).names().collect::<Vec<_>>().join(","));
                continue_print = false;
            }
            if continue_print {
                println!("{tt:6.1} {v:5.2} {:5.2} {:5.2} {:5.1} {:5.1} {:5.2} {:4.2} {:5.1} {:5.1} {:5.1} {:5.1} {:5.2} | {} {:5.2} | {} {:5.2} | {}",
                c.command_airspeed, o.airspeed, gam.to_degrees(), o.flight_path_angle.to_degrees(), l.inputs[0], l.inputs[1],
                l.e.norm(), l.e.dot(&ev), l.e.dot(&eg), l.e.dot(&ep), l.delta.norm(),
                pv.join(" "), tot.dot(&ev), pg.join(" "), tot.dot(&eg) / v,
                (l.saturation | c.saturation).names().collect::<Vec<_>>().join(","));
            }
        }
        plant.advance(
            &Commands {
                airspeed: c.command_airspeed,
                course: c.command_course,
                altitude: c.command_altitude,
            },
            h,
        );
    }
}

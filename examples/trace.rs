use uav_track_fmu::control::{Measurement, TrackingController};
use uav_track_fmu::plant::turbulence::TurbulenceConfig;
use uav_track_fmu::plant::{Commands, UavPlant};
use uav_track_fmu::scenario::Scenario;
fn main() {
    let seed: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(2);
    let t0: f64 = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(230.0);
    let mut s = Scenario::paper();
    s.plant.turbulence = Some(TurbulenceConfig { seed, ..TurbulenceConfig::default() });
    let mut plant = UavPlant::new(&s.plant).unwrap();
    let mut ctl = TrackingController::new(&s.controller).unwrap();
    let h = 0.2;
    for k in 0..1500 {
        let t = k as f64 * h;
        let o = plant.outputs();
        let m = Measurement { position: o.position, velocity: o.velocity, wind: o.wind_estimate };
        if k == 0 { ctl.start(t, &m); }
        ctl.advance(t, h, &m);
        let c = ctl.outputs(&m);
        if t >= t0 && t < t0 + 25.0 && k % 2 == 0 {
            let w = plant.wind_at_aircraft();
            println!("{t:6.1} Va {:5.2}/{:5.2} chi {:6.1}/{:6.1} h {:6.1}/{:6.1} phi {:5.1} gam {:5.1} mphi {:5.1} mgam {:5.1} T {:4.1} n {:4.2} wind {:5.2} {:5.2} {:5.2} west {:5.2} {:5.2} sat {:?}",
                c.command_airspeed, o.airspeed, c.command_course.to_degrees(), o.course.to_degrees(), c.command_altitude, o.altitude,
                o.roll.to_degrees(), o.flight_path_angle.to_degrees(), c.model_roll.to_degrees(), c.model_flight_path_angle.to_degrees(), o.thrust, o.load_factor, w.x, w.y, w.z, o.wind_estimate.x, o.wind_estimate.y, c.saturation.names().collect::<Vec<_>>());
        }
        plant.advance(&Commands { airspeed: c.command_airspeed, course: c.command_course, altitude: c.command_altitude }, h);
    }
}

//! `TrajectoryGenerator.fmu`: a small trajectory source for TrackingController's `input` kind.
//! It emits a figure-eight ([`FigureEight`]) as η_d and its first three derivatives on outputs
//! named like the controller's `trajectory.*` inputs, so a master connects them by name.

use serde::{Deserialize, Serialize};

use crate::control::trajectory::FigureEight;
use crate::control::{Field, Reference};
use crate::fmu::{Model, Values, Variable};
use crate::fmu_variables;

fmu_variables! {
    /// The variables of `TrajectoryGenerator.fmu`, in value-reference order.
    pub enum GenVar in GENERATOR_VARIABLES {
        Length = Variable::parameter("figureEight.length", "m", 1200.0, "Extent along figureEight.course (2a)")
            .range(0.0, 1e6),
        Width = Variable::parameter("figureEight.width", "m", 600.0, "Extent across (b)").range(0.0, 1e6),
        Period = Variable::parameter("figureEight.period", "s", 230.0, "Time for the whole figure").range(0.0, 1e7),
        Altitude = Variable::parameter("figureEight.altitude", "m", 100.0, "Mean altitude h0").range(-1e5, 1e5),
        AltitudeAmplitude = Variable::parameter("figureEight.altitudeAmplitude", "m", 0.0,
            "Altitude amplitude h_c (0 = level)").range(-1e4, 1e4),
        CenterNorth = Variable::parameter("figureEight.centerNorth", "m", 0.0, "Centre, north").range(-1e7, 1e7),
        CenterEast = Variable::parameter("figureEight.centerEast", "m", 0.0, "Centre, east").range(-1e7, 1e7),
        Course = Variable::parameter("figureEight.course", "rad", 0.0, "Direction of the long axis (0 = north)")
            .range(-std::f64::consts::TAU, std::f64::consts::TAU),
        Clockwise = Variable::parameter("figureEight.clockwise", "", 0.0, "Mirror the figure").boolean(),
        PositionNorth = Variable::output("trajectory.position.north", "m", "eta_d, north"),
        PositionEast = Variable::output("trajectory.position.east", "m", "eta_d, east"),
        PositionDown = Variable::output("trajectory.position.down", "m", "eta_d, down"),
        VelocityNorth = Variable::output("trajectory.velocity.north", "m/s", "eta_d', north"),
        VelocityEast = Variable::output("trajectory.velocity.east", "m/s", "eta_d', east"),
        VelocityDown = Variable::output("trajectory.velocity.down", "m/s", "eta_d', down"),
        AccelerationNorth = Variable::output("trajectory.acceleration.north", "m/s2", "eta_d'', north"),
        AccelerationEast = Variable::output("trajectory.acceleration.east", "m/s2", "eta_d'', east"),
        AccelerationDown = Variable::output("trajectory.acceleration.down", "m/s2", "eta_d'', down"),
        JerkNorth = Variable::output("trajectory.jerk.north", "m/s3", "eta_d''', north"),
        JerkEast = Variable::output("trajectory.jerk.east", "m/s3", "eta_d''', east"),
        JerkDown = Variable::output("trajectory.jerk.down", "m/s3", "eta_d''', down"),
    }
}

/// The generator as the FMI layer sees it: the curve and the time reached.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrajectoryGeneratorFmu {
    curve: FigureEight,
    time: f64,
}

impl Model for TrajectoryGeneratorFmu {
    const MODEL_IDENTIFIER: &'static str = "TrajectoryGenerator";
    const DESCRIPTION: &'static str = "Emits a figure-eight (lemniscate of Gerono) as eta_d and \
        its first three derivatives, for TrackingController's trajectory.kind = input";
    const VARIABLES: &'static [Variable] = GENERATOR_VARIABLES;
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 300.0, 0.2);

    fn new(values: &Values, start_time: f64) -> Result<Self, String> {
        use GenVar::*;
        let curve = FigureEight {
            length: values.get(Length),
            width: values.get(Width),
            period: values.get(Period),
            altitude: values.get(Altitude),
            altitude_amplitude: values.get(AltitudeAmplitude),
            center_north: values.get(CenterNorth),
            center_east: values.get(CenterEast),
            course: values.get(Course),
            clockwise: values.get_bool(Clockwise),
        };
        curve.validate().map_err(|e| {
            super::named(&e, GENERATOR_VARIABLES, |f| {
                Some(match f {
                    Field::Length => Length,
                    Field::Width => Width,
                    Field::Period => Period,
                    Field::Altitude => Altitude,
                    Field::AltitudeAmplitude => AltitudeAmplitude,
                    Field::CenterNorth => CenterNorth,
                    Field::CenterEast => CenterEast,
                    Field::Course => Course,
                    _ => return None,
                })
            })
        })?;
        Ok(TrajectoryGeneratorFmu {
            curve,
            time: start_time,
        })
    }

    fn do_step(&mut self, _values: &Values, time: f64, step: f64) -> Result<(), String> {
        self.time = time + step;
        Ok(())
    }

    fn calculate_outputs(&self, values: &mut Values) {
        use GenVar::*;
        let r = self.curve.at(self.time);
        values.set_vector3(PositionNorth, &r.position);
        values.set_vector3(VelocityNorth, &r.velocity);
        values.set_vector3(AccelerationNorth, &r.acceleration);
        values.set_vector3(JerkNorth, &r.jerk);
    }

    fn check_restored(&self) -> Result<(), String> {
        self.curve.validate()?;
        if self.time.is_finite() {
            Ok(())
        } else {
            Err(format!("time {} is not finite", self.time))
        }
    }
}

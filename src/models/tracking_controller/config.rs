//! TrackingController's parameters read into the controller's configuration, and the map from
//! the pure layers' fields to the variables that set them.

use super::*;

/// The controller configuration the parameters describe.
pub fn controller_config(values: &Values) -> ControllerConfig {
    use CtrlVar::*;
    ControllerConfig {
        gains: Gains {
            k1: values.get(K1),
            k2: values.get(K2),
            k3: values.get(K3),
            ell: values.get(Ell),
        },
        airframe: airframe_from(values, &CtrlVar::AIRFRAME),
        envelope: Envelope {
            min_airspeed: values.get(EnvelopeMinAirspeed),
            max_airspeed: values.get(EnvelopeMaxAirspeed),
            max_roll: values.get(EnvelopeMaxRoll),
            max_flight_path_angle: values.get(EnvelopeMaxFlightPathAngle),
            min_load_factor: values.get(EnvelopeMinLoadFactor),
            max_load_factor: values.get(EnvelopeMaxLoadFactor),
            max_roll_rate: values.get(EnvelopeMaxRollRate),
            ..Envelope::default()
        },
        // Built-in kinds are built here; `file` is read once, by new_in, where the resources
        // folder is known (reading it here too read it a second time, from the working
        // directory, before any check).
        trajectory: if values.string(CtrlVar::TrajectoryKind) == "file" {
            Trajectory::default()
        } else {
            trajectory_from(values, None).unwrap_or_default()
        },
        blend_time: values.get(TrajectoryBlendTime),
        step: values.get(IntegrationStep),
        velocity_source: if values.get_bool(UseVelocityInput) {
            VelocitySource::Input
        } else {
            VelocitySource::FiniteDifference
        },
        compensation: Compensation {
            latency: values.get(LinkLatency),
            airspeed_time_constant: values.get(AutopilotAirspeedTimeConstant),
            course_time_constant: values.get(AutopilotCourseTimeConstant),
            altitude_time_constant: values.get(AutopilotAltitudeTimeConstant),
            heading_rate_form: values.get_bool(AutopilotHeadingRateForm),
            course_reference_airspeed: values.get(AutopilotCourseReferenceAirspeed),
            estimate_lag: values.get_bool(AutopilotEstimateLag),
            estimate_coupling: values.get_bool(AutopilotEstimateAirspeedToAltitude),
            hold: hold_from(values).unwrap_or_default(),
            second_order: nalgebra::Vector3::new(
                values.get(AutopilotAirspeedSecondOrderLead),
                values.get(AutopilotCourseSecondOrderLead),
                values.get(AutopilotAltitudeSecondOrderLead),
            ),
            altitude_feedback: values.get(AutopilotAltitudeFeedback),
            altitude_integral_gain: values.get(AutopilotAltitudeIntegralGain),
            airspeed_to_altitude: CrossCoupling {
                gain: values.get(AutopilotAirspeedToAltitudeGain),
                frequency: values.get(AutopilotAirspeedToAltitudeFrequency),
                damping: values.get(AutopilotAirspeedToAltitudeDamping),
            },
            ..Compensation::default()
        },
    }
}

/// The variable that sets `field`, `None` for the fields no variable sets (the envelope's
/// recovery rates keep their built-in values).
pub(super) fn variable(field: Field) -> Option<CtrlVar> {
    use CtrlVar::*;
    Some(match field {
        Field::K1 => K1,
        Field::K2 => K2,
        Field::K3 => K3,
        Field::Ell => Ell,
        Field::TrajectoryKind => TrajectoryKind,
        Field::Radius => TrajectoryRadius,
        Field::GroundSpeed => TrajectoryGroundSpeed,
        Field::Altitude => TrajectoryAltitude,
        Field::AltitudeAmplitude => TrajectoryAltitudeAmplitude,
        Field::CenterNorth => TrajectoryCenterNorth,
        Field::CenterEast => TrajectoryCenterEast,
        Field::Course => TrajectoryCourse,
        Field::ClimbRate => TrajectoryClimbRate,
        Field::Length => TrajectoryLength,
        Field::Width => TrajectoryWidth,
        Field::Period => TrajectoryPeriod,
        Field::File => TrajectoryFile,
        Field::Loop => TrajectoryLoop,
        Field::BlendTime => TrajectoryBlendTime,
        Field::Step => IntegrationStep,
        Field::MinAirspeed => EnvelopeMinAirspeed,
        Field::MaxAirspeed => EnvelopeMaxAirspeed,
        Field::MaxRoll => EnvelopeMaxRoll,
        Field::MaxFlightPathAngle => EnvelopeMaxFlightPathAngle,
        Field::MinLoadFactor => EnvelopeMinLoadFactor,
        Field::MaxLoadFactor => EnvelopeMaxLoadFactor,
        Field::MaxRollRate => EnvelopeMaxRollRate,
        Field::AirspeedRecoveryRate | Field::FlightPathRecoveryRate | Field::RollRecoveryRate => {
            return None
        }
        Field::CourseReferenceAirspeed => AutopilotCourseReferenceAirspeed,
        Field::Latency => LinkLatency,
        Field::AirspeedTimeConstant => AutopilotAirspeedTimeConstant,
        Field::CourseTimeConstant => AutopilotCourseTimeConstant,
        Field::AltitudeTimeConstant => AutopilotAltitudeTimeConstant,
        Field::AirspeedSecondOrderLead => AutopilotAirspeedSecondOrderLead,
        Field::CourseSecondOrderLead => AutopilotCourseSecondOrderLead,
        Field::AltitudeSecondOrderLead => AutopilotAltitudeSecondOrderLead,
        Field::AirspeedToAltitudeGain => AutopilotAirspeedToAltitudeGain,
        Field::AirspeedToAltitudeFrequency => AutopilotAirspeedToAltitudeFrequency,
        Field::AirspeedToAltitudeDamping => AutopilotAirspeedToAltitudeDamping,
        Field::Airframe(f) => CtrlVar::AIRFRAME.of(f),
    })
}

/// The controller's message with each field named by its variable.
pub fn message(e: &Invalid) -> String {
    crate::models::named(e, CONTROLLER_VARIABLES, variable)
}

/// The `link.hold` the parameter names; an unknown name is refused naming the ones that exist.
pub(super) fn hold_from(values: &Values) -> Result<Hold, String> {
    let name = values.string(CtrlVar::LinkHold);
    Hold::parse(name).ok_or_else(|| {
        format!(
            "link.hold = {name:?} is not a hold; the holds are {}",
            Hold::NAMES.join(", ")
        )
    })
}

/// The trajectory the `trajectory.*` parameters describe; `file` is read here (relative paths
/// looked up in `resources` first). An unknown kind is refused naming the kinds that exist.
pub fn trajectory_from(
    values: &Values,
    resources: Option<&std::path::Path>,
) -> Result<Trajectory, String> {
    use CtrlVar::*;
    let (altitude, north, east) = (
        values.get(TrajectoryAltitude),
        values.get(TrajectoryCenterNorth),
        values.get(TrajectoryCenterEast),
    );
    let clockwise = values.get_bool(TrajectoryClockwise);
    let (speed, course) = (
        values.get(TrajectoryGroundSpeed),
        values.get(TrajectoryCourse),
    );
    Ok(match values.string(TrajectoryKind) {
        "inclinedOrbit" => Trajectory::InclinedOrbit(InclinedOrbit {
            radius: values.get(TrajectoryRadius),
            ground_speed: speed,
            altitude,
            altitude_amplitude: values.get(TrajectoryAltitudeAmplitude),
            center_north: north,
            center_east: east,
            clockwise,
        }),
        "line" => Trajectory::Line(Line {
            center_north: north,
            center_east: east,
            altitude,
            course,
            ground_speed: speed,
            climb_rate: values.get(TrajectoryClimbRate),
        }),
        "racetrack" => Trajectory::Racetrack(
            Racetrack::new(
                values.get(TrajectoryLength),
                values.get(TrajectoryWidth),
                speed,
                altitude,
                north,
                east,
                course,
                clockwise,
            )
            .map_err(|e| message(&e))?,
        ),
        "figureEight" => Trajectory::FigureEight(FigureEight {
            length: values.get(TrajectoryLength),
            width: values.get(TrajectoryWidth),
            period: values.get(TrajectoryPeriod),
            altitude,
            altitude_amplitude: values.get(TrajectoryAltitudeAmplitude),
            center_north: north,
            center_east: east,
            course,
            clockwise,
        }),
        "file" => Trajectory::File(
            Waypoints::load(
                values.string(TrajectoryFile),
                resources,
                values.get_bool(TrajectoryLoop),
            )
            .map_err(|e| message(&e))?,
        ),
        "input" => Trajectory::Input(InputHold::default()),
        other => {
            return Err(format!(
                "trajectory.kind = {other:?} is not a trajectory kind; the kinds are {}",
                KINDS.join(", ")
            ))
        }
    })
}

/// The `trajectory.position/velocity/acceleration/jerk.*` inputs as one sample.
pub(super) fn trajectory_input(values: &Values) -> RefPoint {
    RefPoint {
        position: values.get3(&CtrlVar::TRAJECTORY_POSITION),
        velocity: values.get3(&CtrlVar::TRAJECTORY_VELOCITY),
        acceleration: values.get3(&CtrlVar::TRAJECTORY_ACCELERATION),
        jerk: values.get3(&CtrlVar::TRAJECTORY_JERK),
    }
}

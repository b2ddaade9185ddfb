//! `UavPlant6Dof.fmu`: the Aerosonde as a rigid-body 6-DOF aircraft with its successive-loop-
//! closure autopilot ([`crate::plant6dof`]) behind the FMI layer. Interface:
//! `docs/interface.md`, sections UavPlant and UavPlant6Dof: the same inputs, outputs and
//! `environment.*` / `initial.*` / `link.latency` parameters as `UavPlant.fmu`, plus attitude,
//! rates, aerodynamic angles, surfaces, the trim and the autopilot gains.

use serde::{Deserialize, Serialize};

use super::check_substeps;
use crate::fmu::{Model, Values, Variable};
use crate::plant6dof::autopilot::{
    AirspeedFromThrottle, AltitudeFromPitch, CourseFromRoll, PitchFromElevator, RollFromAileron,
    YawDamper,
};
use crate::plant6dof::{
    AutopilotGains, Field, Invalid, Plant6Dof, Plant6DofConfig, RigidAirframe, DEFAULT_GAINS,
    INITIAL_AIRSPEED_RANGE,
};

const G: AutopilotGains = DEFAULT_GAINS;

/// Largest |gain| of the autopilot accepted, in the gain's unit: far beyond any design (the
/// defaults are below 6), so a typo or an absurd value is refused by `fmi2SetReal` by name.
const MAX_GAIN: f64 = 1e3;

/// An autopilot gain: a parameter in [-[`MAX_GAIN`], [`MAX_GAIN`]] (the sign is the design's:
/// the elevator gains are negative).
const fn gain(
    name: &'static str,
    unit: &'static str,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable::parameter(name, unit, start, description).range(-MAX_GAIN, MAX_GAIN)
}

plant_variables! {
    /// The variables of `UavPlant6Dof.fmu`, in value-reference order: the interface every plant
    /// has ([`plant_variables!`]) with attitude, rates, aerodynamic angles, surfaces and the trim
    /// among its outputs, then the autopilot gains.
    pub enum Plant6DofVar in PLANT_6DOF_VARIABLES {
        command.airspeed: start 25.0,
            "Airspeed command V_a^c (clamped to autopilot.minAirspeedCommand..maxAirspeedCommand)";
        wind: "Wind estimate (2 s low-pass of the wind at the aircraft), north",
            "Wind estimate, east", "Wind estimate, down";
        heading: "Heading = yaw psi in (-pi, pi]";
        thrust: "Propeller thrust T_p";
        loadFactor: "Lift / (m g)";
        outputs {
            Pitch = Variable::output("pitch", "rad", "Pitch angle theta"),
            Yaw = Variable::output("yaw", "rad", "Yaw angle psi in (-pi, pi]"),
            RollRate = Variable::output("rollRate", "rad/s", "Body roll rate p"),
            PitchRate = Variable::output("pitchRate", "rad/s", "Body pitch rate q"),
            YawRate = Variable::output("yawRate", "rad/s", "Body yaw rate r"),
            AngleOfAttack = Variable::output("angleOfAttack", "rad", "Angle of attack alpha"),
            Sideslip = Variable::output("sideslip", "rad", "Sideslip angle beta"),
            SurfaceElevator = Variable::output("surface.elevator", "rad",
                "Elevator delta_e after saturation (positive trailing edge down)"),
            SurfaceAileron = Variable::output("surface.aileron", "rad", "Aileron delta_a after saturation"),
            SurfaceRudder = Variable::output("surface.rudder", "rad", "Rudder delta_r after saturation"),
            Throttle = Variable::output("throttle", "1", "Throttle delta_t in [0, 1]"),
            TrimAlpha = Variable::output("trim.alpha", "rad", "Trim angle of attack (= pitch) at the initial airspeed"),
            TrimElevator = Variable::output("trim.elevator", "rad", "Trim elevator"),
            TrimThrottle = Variable::output("trim.throttle", "1", "Trim throttle"),
            TrimResidual = Variable::output("trim.residual", "1",
                "Norm of the six body accelerations at the trim solution (m/s2 and rad/s2)"),
            TrimAPhi1 = Variable::output("trim.aPhi1", "1/s", "a_phi1 of phi/delta_a = a_phi2/(s(s + a_phi1)) at the trim"),
            TrimAPhi2 = Variable::output("trim.aPhi2", "1/s2", "a_phi2 at the trim"),
            TrimATheta1 = Variable::output("trim.aTheta1", "1/s", "a_theta1 of theta/delta_e = a_theta3/(s2 + a_theta1 s + a_theta2)"),
            TrimATheta2 = Variable::output("trim.aTheta2", "1/s2", "a_theta2 at the trim"),
            TrimATheta3 = Variable::output("trim.aTheta3", "1/s2", "a_theta3 at the trim"),
            TrimAV1 = Variable::output("trim.aV1", "1/s", "a_V1 of V_a/delta_t = a_V2/(s + a_V1) at the trim"),
            TrimAV2 = Variable::output("trim.aV2", "m/s2", "a_V2 at the trim"),
        }
        initial.airspeed: start 25.0, range INITIAL_AIRSPEED_RANGE,
            "Initial airspeed; the aircraft is trimmed for level flight at it (fmi2Error names \
             the condition when no trim exists: stall, a saturated surface or throttle)";
        link.latency: "Transport delay of the three commands on their way to the autopilot \
            (0 = none), rounded to the internal step (0.01 s for the Aerosonde); with a delay \
            the communication step must be a multiple of it";
        parameters {
            RollKp = gain("autopilot.roll.kp", "1", G.roll_from_aileron.kp,
                "Aileron from roll: proportional gain (designed: omega_phi^2/a_phi2, omega_phi = 15 rad/s)"),
            RollKd = gain("autopilot.roll.kd", "s", G.roll_from_aileron.kd,
                "Aileron from roll: roll-rate gain ((2 zeta omega_phi - a_phi1)/a_phi2, zeta = 0.9)"),
            CourseKp = gain("autopilot.course.kp", "1", G.course_from_roll.kp,
                "Roll from course: proportional gain (2 zeta omega_chi V/g, omega_chi = omega_phi/15)"),
            CourseKi = gain("autopilot.course.ki", "1/s", G.course_from_roll.ki,
                "Roll from course: integral gain (omega_chi^2 V/g)"),
            MaxRoll = Variable::parameter("autopilot.maxRoll", "rad", G.course_from_roll.max_roll,
                "Largest roll command (45 deg)").range(0.0, 1.5),
            YawDamperKr = gain("autopilot.yawDamper.kr", "s", G.yaw_damper.kr,
                "Yaw damper: rudder per washed-out yaw rate (Dutch roll to zeta 0.5)"),
            YawDamperWashout = Variable::parameter("autopilot.yawDamper.washout", "rad/s", G.yaw_damper.washout,
                "Yaw damper: washout corner frequency p_wo").range(0.0, 1e3),
            PitchKp = gain("autopilot.pitch.kp", "1", G.pitch_from_elevator.kp,
                "Elevator from pitch: proportional gain ((omega_theta^2 - a_theta2)/a_theta3, omega_theta = 15 rad/s)"),
            PitchKd = gain("autopilot.pitch.kd", "s", G.pitch_from_elevator.kd,
                "Elevator from pitch: pitch-rate gain ((2 zeta omega_theta - a_theta1)/a_theta3, zeta = 0.8)"),
            AltitudeKp = gain("autopilot.altitude.kp", "rad/m", G.altitude_from_pitch.kp,
                "Pitch from altitude: proportional gain (2 zeta omega_h/(K_theta_DC V), omega_h = omega_theta/20)"),
            AltitudeKi = gain("autopilot.altitude.ki", "rad/(m.s)", G.altitude_from_pitch.ki,
                "Pitch from altitude: integral gain (omega_h^2/(K_theta_DC V))"),
            MaxPitch = Variable::parameter("autopilot.maxPitch", "rad", G.altitude_from_pitch.max_pitch,
                "Largest |pitch command| (15 deg)").range(0.0, 1.5),
            AirspeedKp = gain("autopilot.airspeed.kp", "s/m", G.airspeed_from_throttle.kp,
                "Throttle from airspeed: proportional gain ((2 zeta omega_V - a_V1)/a_V2, omega_V = 0.8 rad/s)"),
            AirspeedKi = gain("autopilot.airspeed.ki", "1/m", G.airspeed_from_throttle.ki,
                "Throttle from airspeed: integral gain (omega_V^2/a_V2)"),
            MinAirspeedCommand = Variable::parameter("autopilot.minAirspeedCommand", "m/s",
                G.airspeed_from_throttle.min_airspeed_command,
                "Airspeed commands below this are raised to it (stall 11.3 m/s)").range(0.0, 100.0),
            MaxAirspeedCommand = Variable::parameter("autopilot.maxAirspeedCommand", "m/s",
                G.airspeed_from_throttle.max_airspeed_command,
                "Airspeed commands above this are lowered to it (top speed about 33 m/s)").range(0.0, 100.0),
        }
    }
}

/// The 6-DOF plant as the FMI layer sees it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct UavPlant6DofFmu {
    plant: Plant6Dof,
}

/// The plant configuration the parameters describe.
pub fn plant_6dof_config(values: &Values) -> Plant6DofConfig {
    use Plant6DofVar::*;
    let v = |id| values.get(id);
    let interface = Plant6DofVar::INTERFACE;
    Plant6DofConfig {
        airframe: RigidAirframe::AEROSONDE,
        autopilot: AutopilotGains {
            roll_from_aileron: RollFromAileron {
                kp: v(RollKp),
                kd: v(RollKd),
            },
            course_from_roll: CourseFromRoll {
                kp: v(CourseKp),
                ki: v(CourseKi),
                max_roll: v(MaxRoll),
            },
            yaw_damper: YawDamper {
                kr: v(YawDamperKr),
                washout: v(YawDamperWashout),
            },
            pitch_from_elevator: PitchFromElevator {
                kp: v(PitchKp),
                kd: v(PitchKd),
            },
            altitude_from_pitch: AltitudeFromPitch {
                kp: v(AltitudeKp),
                ki: v(AltitudeKi),
                max_pitch: v(MaxPitch),
            },
            airspeed_from_throttle: AirspeedFromThrottle {
                kp: v(AirspeedKp),
                ki: v(AirspeedKi),
                min_airspeed_command: v(MinAirspeedCommand),
                max_airspeed_command: v(MaxAirspeedCommand),
            },
        },
        steady_wind: interface.steady_wind(values),
        turbulence: interface.turbulence(values),
        initial: interface.initial(values),
        link_latency: interface.link_latency(values),
        ..Plant6DofConfig::aerosonde()
    }
}

/// The variable that sets `field`, `None` for the fields no variable sets (the Aerosonde's
/// data, the wind estimate's time constant).
fn variable(field: Field) -> Option<Plant6DofVar> {
    use Plant6DofVar::*;
    Some(match field {
        Field::Shared(f) => return Plant6DofVar::INTERFACE.of(f),
        Field::RollKp => RollKp,
        Field::RollKd => RollKd,
        Field::CourseKp => CourseKp,
        Field::CourseKi => CourseKi,
        Field::YawDamperKr => YawDamperKr,
        Field::YawDamperWashout => YawDamperWashout,
        Field::PitchKp => PitchKp,
        Field::PitchKd => PitchKd,
        Field::AltitudeKp => AltitudeKp,
        Field::AltitudeKi => AltitudeKi,
        Field::AirspeedKp => AirspeedKp,
        Field::AirspeedKi => AirspeedKi,
        Field::MaxRoll => MaxRoll,
        Field::MaxPitch => MaxPitch,
        Field::MinAirspeedCommand => MinAirspeedCommand,
        Field::MaxAirspeedCommand => MaxAirspeedCommand,
        Field::WindEstimateTimeConstant | Field::RigidAirframe => return None,
    })
}

/// The plant's message with each field named by its variable.
pub fn message(e: &Invalid) -> String {
    super::named(e, PLANT_6DOF_VARIABLES, variable)
}

impl Model for UavPlant6DofFmu {
    const MODEL_IDENTIFIER: &'static str = "UavPlant6Dof";
    const DESCRIPTION: &'static str = "Aerosonde UAV as a rigid-body 6-DOF aircraft (quaternion \
        attitude, stall, propeller; Beard and McLain) with a successive-loop-closure airspeed, \
        course and altitude autopilot";
    const VARIABLES: &'static [Variable] = PLANT_6DOF_VARIABLES;
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 300.0, 0.2);

    fn new(values: &Values, _start_time: f64) -> Result<Self, String> {
        let config = plant_6dof_config(values);
        Ok(UavPlant6DofFmu {
            plant: Plant6Dof::new(&config).map_err(|e| message(&e))?,
        })
    }

    fn do_step(&mut self, values: &Values, _time: f64, step: f64) -> Result<(), String> {
        check_substeps(step, self.plant.step(), "the 6-DOF plant's RK4")?;
        self.plant.check_step(step).map_err(|e| message(&e))?;
        self.plant
            .advance(&Plant6DofVar::INTERFACE.commands(values), step);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        self.plant.check_consistency()
    }

    fn copy_to(&self, other: &mut Self) {
        self.plant.copy_to(&mut other.plant);
    }

    fn calculate_outputs(&self, values: &mut Values) {
        use Plant6DofVar::*;
        let o = self.plant.outputs();
        let t = self.plant.trim();
        let tf = self.plant.transfer_functions();
        Plant6DofVar::INTERFACE.set_outputs(values, &o.common);
        for (var, value) in [
            (Pitch, o.pitch),
            (Yaw, o.common.heading),
            (RollRate, o.rates.x),
            (PitchRate, o.rates.y),
            (YawRate, o.rates.z),
            (AngleOfAttack, o.alpha),
            (Sideslip, o.beta),
            (SurfaceElevator, o.surfaces.elevator),
            (SurfaceAileron, o.surfaces.aileron),
            (SurfaceRudder, o.surfaces.rudder),
            (Throttle, o.surfaces.throttle),
            (TrimAlpha, t.alpha),
            (TrimElevator, t.surfaces.elevator),
            (TrimThrottle, t.surfaces.throttle),
            (TrimResidual, t.residual),
            (TrimAPhi1, tf.a_phi1),
            (TrimAPhi2, tf.a_phi2),
            (TrimATheta1, tf.a_theta1),
            (TrimATheta2, tf.a_theta2),
            (TrimATheta3, tf.a_theta3),
            (TrimAV1, tf.a_v1),
            (TrimAV2, tf.a_v2),
        ] {
            values.set(var, value);
        }
    }
}

impl UavPlant6DofFmu {
    /// The wrapped plant, for tests.
    pub fn plant(&self) -> &Plant6Dof {
        &self.plant
    }
}

//! `UavPlant.fmu`: the fixed-wing UAV with its airspeed, course and altitude autopilot
//! ([`crate::plant`]) behind the FMI layer. Interface: `docs/interface.md`, UavPlant section.

use serde::{Deserialize, Serialize};

use super::{airframe_from, airframe_range, check_substeps};
use crate::fmu::{Model, Values, Variable, Vector3Vars};
use crate::plant::autopilot::{
    AutopilotKind, ClimbRateAltitudeHold, GeneralAviation, ProportionalAirspeedHold,
    ProportionalCourseHold,
};
use crate::plant::turbulence::{TurbulenceConfig, KNOT};
use crate::plant::AutopilotConfig;
use crate::plant::{
    Commands, InitialState, PlantConfig, UavPlant, INITIAL_AIRSPEED_RANGE, MAX_LINK_LATENCY,
    MAX_POSITION, MAX_WIND,
};

variables_with_airframe! {
    /// The variables of `UavPlant.fmu`, in value-reference order.
    pub enum PlantVar in PLANT_VARIABLES, airframe described as "Airframe " {
        CommandAirspeed = Variable::input("command.airspeed", "m/s", 15.0,
            "Airspeed command V_a^c to the autopilot (clamped to the autopilot's [10, 25] m/s)")
            .range(-1e3, 1e3),
        CommandCourse = Variable::input("command.course", "rad", 0.0,
            "Ground-track course command chi^c; any angle, the error is wrapped to +-pi")
            .range(-1e4, 1e4),
        CommandAltitude = Variable::input("command.altitude", "m", 100.0,
            "Altitude command h^c = -p_d^c").range(-1e5, 1e5),
        PositionNorth = Variable::output("position.north", "m", "North position p_n"),
        PositionEast = Variable::output("position.east", "m", "East position p_e"),
        PositionDown = Variable::output("position.down", "m", "Down position p_d"),
        VelocityNorth = Variable::output("velocity.north", "m/s", "Ground velocity, north"),
        VelocityEast = Variable::output("velocity.east", "m/s", "Ground velocity, east"),
        VelocityDown = Variable::output("velocity.down", "m/s", "Ground velocity, down"),
        WindNorth = Variable::output("wind.north", "m/s", "Autopilot's wind estimate, north"),
        WindEast = Variable::output("wind.east", "m/s", "Autopilot's wind estimate, east"),
        WindDown = Variable::output("wind.down", "m/s", "Autopilot's wind estimate, down"),
        Airspeed = Variable::output("airspeed", "m/s", "Airspeed V_a"),
        Course = Variable::output("course", "rad", "Ground-track course chi in (-pi, pi]"),
        Heading = Variable::output("heading", "rad", "Heading psi in (-pi, pi]"),
        FlightPathAngle = Variable::output("flightPathAngle", "rad", "Air-mass flight-path angle gamma_a"),
        Roll = Variable::output("roll", "rad", "Roll angle phi"),
        Altitude = Variable::output("altitude", "m", "Altitude h = -p_d"),
        Thrust = Variable::output("thrust", "N", "Thrust u_tau"),
        LoadFactor = Variable::output("loadFactor", "1", "Load factor u_n = L/(m g)"),
        EnvironmentWindNorth = Variable::parameter("environment.windNorth", "m/s", 0.0,
            "Steady wind w_n, north (the paper: 0)")
            .range(-MAX_WIND, MAX_WIND),
        EnvironmentWindEast = Variable::parameter("environment.windEast", "m/s", 0.0,
            "Steady wind w_e, east (the paper: 3, i.e. from the west)")
            .range(-MAX_WIND, MAX_WIND),
        EnvironmentWindDown = Variable::parameter("environment.windDown", "m/s", 0.0,
            "Steady wind w_d, down")
            .range(-MAX_WIND, MAX_WIND),
        Turbulence = Variable::parameter("environment.turbulence", "", 0.0,
            "Dryden turbulence (MIL-F-8785C, low altitude) on top of the steady wind").boolean(),
        TurbulenceSeed = Variable::parameter("environment.turbulenceSeed", "", 1.0,
            "Seed of the turbulence noise; equal seeds give identical gusts")
            .int32().range(0.0, 2147483647.0),
        TurbulenceW20 = Variable::parameter("environment.turbulenceW20", "m/s", 7.716,
            "Wind speed at 20 ft, W20 (turbulence intensity; 15 kt = light)")
            .range(0.0, 100.0 * KNOT),
        InitialNorth = Variable::parameter("initial.north", "m", -60.0, "Initial north position")
            .range(-MAX_POSITION, MAX_POSITION),
        InitialEast = Variable::parameter("initial.east", "m", -40.0, "Initial east position")
            .range(-MAX_POSITION, MAX_POSITION),
        InitialAltitude = Variable::parameter("initial.altitude", "m", 100.0, "Initial altitude")
            .range(-MAX_POSITION, MAX_POSITION),
        InitialAirspeed = Variable::parameter("initial.airspeed", "m/s", 15.0,
            "Initial airspeed (trimmed level flight)")
            .range(INITIAL_AIRSPEED_RANGE.0, INITIAL_AIRSPEED_RANGE.1),
        InitialHeading = Variable::parameter("initial.heading", "rad", 0.0, "Initial heading (0 = north)")
            .range(-1e3, 1e3),
        LinkLatency = Variable::parameter("link.latency", "s", 0.0,
            "Transport delay of the three commands on their way to the autopilot (0 = none), \
             rounded to the 0.01 s internal step; with a delay the communication step must be \
             a multiple of 0.01 s")
            .range(0.0, MAX_LINK_LATENCY),
        AutopilotKindVar = Variable::parameter("autopilot.kind", "", 0.0,
            "Which autopilot flies: 0 = successive loop closure (PI loops, type-2 course hold, \
             no steady lag on a course ramp; the default), 1 = general aviation (bank = \
             autopilot.generalAviation.bankPerCourseError x course error, no integral, no \
             feed-forward; rate-limited climb command; airspeed by throttle)")
            .int32().range(0.0, 1.0),
        GaBankPerCourseError = Variable::parameter("autopilot.generalAviation.bankPerCourseError",
            "1", GA.course.bank_per_course_error,
            "General-aviation autopilot: bank command K per rad of wrapped course error; course \
             time constant T = V/(g K), 5 s at 15 m/s")
            .range(1e-3, 100.0),
        GaMaxBank = Variable::parameter("autopilot.generalAviation.maxBank", "rad",
            GA.course.max_bank, "General-aviation autopilot: bank limit (30 deg)")
            .range(1e-3, 1.0471975511965976),
        GaClimbRatePerAltitudeError = Variable::parameter(
            "autopilot.generalAviation.climbRatePerAltitudeError", "1/s",
            GA.altitude.climb_rate_per_altitude_error,
            "General-aviation autopilot: climb-rate command K_h per m of altitude error (time \
             constant 1/K_h)")
            .range(1e-3, 100.0),
        GaMaxClimbRate = Variable::parameter("autopilot.generalAviation.maxClimbRate", "m/s",
            GA.altitude.max_climb_rate,
            "General-aviation autopilot: limit of the climb- and descent-rate command")
            .range(1e-3, 50.0),
        GaAirspeedGain = Variable::parameter("autopilot.generalAviation.airspeedGain", "1/s",
            GA.airspeed.airspeed_gain,
            "General-aviation autopilot: throttle gain k_V, V_a' = k_V (V_c - V_a) (time \
             constant 1/k_V)")
            .range(1e-3, 100.0),
    }
}

/// The default general-aviation autopilot, for the start values.
const GA: GeneralAviation = GeneralAviation::DEFAULT;

/// The plant model as the FMI layer sees it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct UavPlantFmu {
    plant: UavPlant,
}

/// The plant configuration the parameters describe.
pub fn plant_config(values: &Values) -> PlantConfig {
    use PlantVar::*;
    let defaults = PlantConfig::default();
    PlantConfig {
        airframe: airframe_from(values, &PlantVar::AIRFRAME),
        steady_wind: values.get3(&PlantVar::STEADY_WIND),
        turbulence: values.get_bool(Turbulence).then(|| TurbulenceConfig {
            seed: values.get(TurbulenceSeed) as u64,
            w20: values.get(TurbulenceW20),
        }),
        initial: InitialState {
            north: values.get(InitialNorth),
            east: values.get(InitialEast),
            altitude: values.get(InitialAltitude),
            airspeed: values.get(InitialAirspeed),
            heading: values.get(InitialHeading),
        },
        link_latency: values.get(LinkLatency),
        autopilot: AutopilotConfig {
            // An invalid value is refused at fmi2ExitInitializationMode by its declared range.
            kind: AutopilotKind::from_value(values.get(AutopilotKindVar))
                .unwrap_or(AutopilotKind::SuccessiveLoopClosure),
            general_aviation: GeneralAviation {
                course: ProportionalCourseHold {
                    bank_per_course_error: values.get(GaBankPerCourseError),
                    max_bank: values.get(GaMaxBank),
                },
                altitude: ClimbRateAltitudeHold {
                    climb_rate_per_altitude_error: values.get(GaClimbRatePerAltitudeError),
                    max_climb_rate: values.get(GaMaxClimbRate),
                },
                airspeed: ProportionalAirspeedHold {
                    airspeed_gain: values.get(GaAirspeedGain),
                },
            },
            ..defaults.autopilot
        },
        ..defaults
    }
}

impl Model for UavPlantFmu {
    const MODEL_IDENTIFIER: &'static str = "UavPlant";
    const DESCRIPTION: &'static str = "Fixed-wing UAV (Zagi-class point mass, coordinated flight, \
        eqs. 17-23 of Sun, Beard and Pack) with an airspeed, course and altitude hold autopilot";
    const VARIABLES: &'static [Variable] = PLANT_VARIABLES;
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 300.0, 0.2);

    fn new(values: &Values, _start_time: f64) -> Result<Self, String> {
        Ok(UavPlantFmu {
            plant: UavPlant::new(&plant_config(values))?,
        })
    }

    fn do_step(&mut self, values: &Values, _time: f64, step: f64) -> Result<(), String> {
        use PlantVar::*;
        check_substeps(step, PlantConfig::default().step, "the plant's RK4")?;
        self.plant.check_step(step)?;
        let commands = Commands {
            airspeed: values.get(CommandAirspeed),
            course: values.get(CommandCourse),
            altitude: values.get(CommandAltitude),
        };
        self.plant.advance(&commands, step);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        self.plant.check_consistency()
    }

    fn calculate_outputs(&self, values: &mut Values) {
        use PlantVar::*;
        let o = self.plant.outputs();
        values.set3(&PlantVar::POSITION, &o.position);
        values.set3(&PlantVar::VELOCITY, &o.velocity);
        values.set3(&PlantVar::WIND_ESTIMATE, &o.wind_estimate);
        for (var, value) in [
            (Airspeed, o.airspeed),
            (Course, o.course),
            (Heading, o.heading),
            (FlightPathAngle, o.flight_path_angle),
            (Roll, o.roll),
            (Altitude, o.altitude),
            (Thrust, o.thrust),
            (LoadFactor, o.load_factor),
        ] {
            values.set(var, value);
        }
    }
}

impl UavPlantFmu {
    /// The wrapped plant, for tests.
    pub fn plant(&self) -> &UavPlant {
        &self.plant
    }
}

/// The 3-vector groups of the plant's variables, each component by name.
impl PlantVar {
    const POSITION: Vector3Vars<PlantVar> = Vector3Vars([
        PlantVar::PositionNorth,
        PlantVar::PositionEast,
        PlantVar::PositionDown,
    ]);
    const VELOCITY: Vector3Vars<PlantVar> = Vector3Vars([
        PlantVar::VelocityNorth,
        PlantVar::VelocityEast,
        PlantVar::VelocityDown,
    ]);
    const WIND_ESTIMATE: Vector3Vars<PlantVar> =
        Vector3Vars([PlantVar::WindNorth, PlantVar::WindEast, PlantVar::WindDown]);
    const STEADY_WIND: Vector3Vars<PlantVar> = Vector3Vars([
        PlantVar::EnvironmentWindNorth,
        PlantVar::EnvironmentWindEast,
        PlantVar::EnvironmentWindDown,
    ]);
}

#[cfg(test)]
mod group_tests {
    use super::*;

    #[test]
    fn vector_groups_name_their_components() {
        use crate::models::assert_group;
        let t = PLANT_VARIABLES;
        for (g, prefix) in [
            (PlantVar::POSITION, "position"),
            (PlantVar::VELOCITY, "velocity"),
            (PlantVar::WIND_ESTIMATE, "wind"),
        ] {
            let n = ["north", "east", "down"].map(|a| format!("{prefix}.{a}"));
            assert_group(t, &g, [&n[0], &n[1], &n[2]]);
        }
        assert_group(
            t,
            &PlantVar::STEADY_WIND,
            [
                "environment.windNorth",
                "environment.windEast",
                "environment.windDown",
            ],
        );
    }
}

//! `UavPlant.fmu`: the fixed-wing UAV with its airspeed, course and altitude autopilot
//! ([`crate::plant`]) behind the FMI layer. Interface: `docs/interface.md`, UavPlant section.

use serde::{Deserialize, Serialize};

use super::{airframe_from, airframe_range, check_substeps};
use crate::fmu::{Model, Values, Variable};
use crate::plant::autopilot::{
    AutopilotKind, ClimbRateAltitudeHold, GeneralAviation, ProportionalAirspeedHold,
    ProportionalCourseHold, MAX_BANK_LIMIT, MAX_CLIMB_RATE_LIMIT, MAX_GAIN,
};
use crate::plant::AutopilotConfig;
use crate::plant::{Field, Invalid, PlantConfig, UavPlant, INITIAL_AIRSPEED_RANGE};

plant_variables! {
    /// The variables of `UavPlant.fmu`, in value-reference order: the interface every plant
    /// has ([`plant_variables!`]), the autopilot choice, then the airframe.
    pub enum PlantVar in PLANT_VARIABLES, airframe described as "Airframe " {
        command.airspeed: start 15.0,
            "Airspeed command V_a^c to the autopilot (clamped to the autopilot's [10, 25] m/s)";
        wind: "Autopilot's wind estimate, north", "Autopilot's wind estimate, east",
            "Autopilot's wind estimate, down";
        heading: "Heading psi in (-pi, pi]";
        thrust: "Thrust u_tau";
        loadFactor: "Load factor u_n = L/(m g)";
        outputs {}
        initial.airspeed: start 15.0, range INITIAL_AIRSPEED_RANGE,
            "Initial airspeed (trimmed level flight)";
        link.latency: "Transport delay of the three commands on their way to the autopilot \
            (0 = none), rounded to the 0.01 s internal step; with a delay the communication \
            step must be a multiple of 0.01 s";
        parameters {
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
                .range(1e-3, MAX_GAIN),
            GaMaxBank = Variable::parameter("autopilot.generalAviation.maxBank", "rad",
                GA.course.max_bank, "General-aviation autopilot: bank limit (30 deg)")
                .range(1e-3, MAX_BANK_LIMIT),
            GaClimbRatePerAltitudeError = Variable::parameter(
                "autopilot.generalAviation.climbRatePerAltitudeError", "1/s",
                GA.altitude.climb_rate_per_altitude_error,
                "General-aviation autopilot: climb-rate command K_h per m of altitude error (time \
                 constant 1/K_h)")
                .range(1e-3, MAX_GAIN),
            GaMaxClimbRate = Variable::parameter("autopilot.generalAviation.maxClimbRate", "m/s",
                GA.altitude.max_climb_rate,
                "General-aviation autopilot: limit of the climb- and descent-rate command")
                .range(1e-3, MAX_CLIMB_RATE_LIMIT),
            GaAirspeedGain = Variable::parameter("autopilot.generalAviation.airspeedGain", "1/s",
                GA.airspeed.airspeed_gain,
                "General-aviation autopilot: throttle gain k_V, V_a' = k_V (V_c - V_a) (time \
                 constant 1/k_V)")
                .range(1e-3, MAX_GAIN),
        }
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
    let interface = PlantVar::INTERFACE;
    PlantConfig {
        airframe: airframe_from(values, &PlantVar::AIRFRAME),
        steady_wind: interface.steady_wind(values),
        turbulence: interface.turbulence(values),
        initial: interface.initial(values),
        link_latency: interface.link_latency(values),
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

/// The variable that sets `field`, `None` for the fields no variable sets (the
/// successive-loop autopilot's gains and the lags keep their built-in values).
fn variable(field: Field) -> Option<PlantVar> {
    use PlantVar::*;
    Some(match field {
        Field::BankPerCourseError => GaBankPerCourseError,
        Field::MaxBank => GaMaxBank,
        Field::ClimbRatePerAltitudeError => GaClimbRatePerAltitudeError,
        Field::MaxClimbRate => GaMaxClimbRate,
        Field::AirspeedGain => GaAirspeedGain,
        Field::Airframe(f) => PlantVar::AIRFRAME.of(f),
        Field::AutopilotKind => AutopilotKindVar,
        shared => return PlantVar::INTERFACE.of(shared),
    })
}

/// The plant's message with each field named by its variable.
pub fn message(e: &Invalid) -> String {
    super::named(e, PLANT_VARIABLES, variable)
}

impl Model for UavPlantFmu {
    const MODEL_IDENTIFIER: &'static str = "UavPlant";
    const DESCRIPTION: &'static str = "Fixed-wing UAV (Zagi-class point mass, coordinated flight, \
        eqs. 17-23 of Sun, Beard and Pack) with an airspeed, course and altitude hold autopilot";
    const VARIABLES: &'static [Variable] = PLANT_VARIABLES;
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 300.0, 0.2);

    fn new(values: &Values, _start_time: f64) -> Result<Self, String> {
        let config = plant_config(values);
        config.validate().map_err(|e| message(&e))?;
        Ok(UavPlantFmu {
            plant: UavPlant::new(&config)?,
        })
    }

    fn do_step(&mut self, values: &Values, _time: f64, step: f64) -> Result<(), String> {
        check_substeps(step, PlantConfig::default().step, "the plant's RK4")?;
        self.plant.check_step(step).map_err(|e| message(&e))?;
        self.plant
            .advance(&PlantVar::INTERFACE.commands(values), step);
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        self.plant.check_consistency()
    }

    fn copy_to(&self, other: &mut Self) {
        self.plant.copy_to(&mut other.plant);
    }

    fn calculate_outputs(&self, values: &mut Values) {
        PlantVar::INTERFACE.set_outputs(values, &self.plant.outputs());
    }
}

impl UavPlantFmu {
    /// The wrapped plant, for tests.
    pub fn plant(&self) -> &UavPlant {
        &self.plant
    }
}

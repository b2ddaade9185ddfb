//! The interface every plant FMU has (`docs/interface.md`, sections UavPlant and UavPlant6Dof):
//! the three command inputs, the position, velocity and wind outputs the controller reads, the
//! eight flight states, and the `environment.*`, `initial.*` and `link.latency` parameters.
//!
//! [`plant_variables!`] declares them once, in one order, with one name, unit and range each; a
//! plant supplies what its physics makes different (the start of `command.airspeed` and
//! `initial.airspeed`, the range of `initial.airspeed`, the descriptions of the wind estimate,
//! heading, thrust, load factor and link) and adds its own outputs and parameters. The
//! generated `Var::INTERFACE` ([`PlantInterfaceVars`]) reads the commands and the shared
//! parameters and writes the shared outputs, so a third plant gets the interface, and the
//! adapter code around it, by construction.

use nalgebra::Vector3;

use crate::fmu::{Values, VariableId, Vector3Vars};
use crate::plant::turbulence::TurbulenceConfig;
use crate::plant::{Commands, InitialState, PlantOutputs};

/// Declares a plant FMU's variables: the shared interface (value references 0–19: commands,
/// position, velocity, wind estimate, airspeed, course, heading, flight-path angle, roll,
/// altitude, thrust, load factor), then the plant's own `outputs { … }`, then the shared
/// parameters (`environment.*`, `initial.*`, `link.latency`), then its own `parameters { … }`,
/// then, with `airframe described as "…"`, the eight `airframe.*` parameters
/// (`variables_with_airframe!`). Also generates `Var::INTERFACE` and the 3-vector groups
/// `POSITION`, `VELOCITY`, `WIND_ESTIMATE`, `STEADY_WIND`.
macro_rules! plant_variables {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident in $table:ident $(, airframe described as $what:literal)? {
            command.airspeed: start $airspeed_start:expr, $airspeed:literal;
            wind: $wind_north:literal, $wind_east:literal, $wind_down:literal;
            heading: $heading:literal;
            thrust: $thrust:literal;
            loadFactor: $load_factor:literal;
            outputs { $($outputs:tt)* }
            initial.airspeed: start $initial_start:expr, range $initial_range:expr, $initial_airspeed:literal;
            link.latency: $latency:literal;
            parameters { $($parameters:tt)* }
        }
    ) => {
        plant_variables! { @declare [$($what)?] $(#[$meta])* $vis enum $name in $table {
            CommandAirspeed = $crate::fmu::Variable::input("command.airspeed", "m/s",
                $airspeed_start, $airspeed).range(-1e3, 1e3),
            CommandCourse = $crate::fmu::Variable::input("command.course", "rad", 0.0,
                "Ground-track course command chi^c; any angle, the error is wrapped to +-pi")
                .range(-1e4, 1e4),
            CommandAltitude = $crate::fmu::Variable::input("command.altitude", "m", 100.0,
                "Altitude command h^c = -p_d^c").range(-1e5, 1e5),
            PositionNorth = $crate::fmu::Variable::output("position.north", "m", "North position p_n"),
            PositionEast = $crate::fmu::Variable::output("position.east", "m", "East position p_e"),
            PositionDown = $crate::fmu::Variable::output("position.down", "m", "Down position p_d"),
            VelocityNorth = $crate::fmu::Variable::output("velocity.north", "m/s", "Ground velocity, north"),
            VelocityEast = $crate::fmu::Variable::output("velocity.east", "m/s", "Ground velocity, east"),
            VelocityDown = $crate::fmu::Variable::output("velocity.down", "m/s", "Ground velocity, down"),
            WindNorth = $crate::fmu::Variable::output("wind.north", "m/s", $wind_north),
            WindEast = $crate::fmu::Variable::output("wind.east", "m/s", $wind_east),
            WindDown = $crate::fmu::Variable::output("wind.down", "m/s", $wind_down),
            Airspeed = $crate::fmu::Variable::output("airspeed", "m/s", "Airspeed V_a"),
            Course = $crate::fmu::Variable::output("course", "rad", "Ground-track course chi in (-pi, pi]"),
            Heading = $crate::fmu::Variable::output("heading", "rad", $heading),
            FlightPathAngle = $crate::fmu::Variable::output("flightPathAngle", "rad",
                "Air-mass flight-path angle gamma_a"),
            Roll = $crate::fmu::Variable::output("roll", "rad", "Roll angle phi"),
            Altitude = $crate::fmu::Variable::output("altitude", "m", "Altitude h = -p_d"),
            Thrust = $crate::fmu::Variable::output("thrust", "N", $thrust),
            LoadFactor = $crate::fmu::Variable::output("loadFactor", "1", $load_factor),
            $($outputs)*
            EnvironmentWindNorth = $crate::fmu::Variable::parameter("environment.windNorth", "m/s", 0.0,
                "Steady wind w_n, north (the paper: 0)")
                .range(-$crate::plant::MAX_WIND, $crate::plant::MAX_WIND),
            EnvironmentWindEast = $crate::fmu::Variable::parameter("environment.windEast", "m/s", 0.0,
                "Steady wind w_e, east (the paper: 3, i.e. from the west)")
                .range(-$crate::plant::MAX_WIND, $crate::plant::MAX_WIND),
            EnvironmentWindDown = $crate::fmu::Variable::parameter("environment.windDown", "m/s", 0.0,
                "Steady wind w_d, down")
                .range(-$crate::plant::MAX_WIND, $crate::plant::MAX_WIND),
            Turbulence = $crate::fmu::Variable::parameter("environment.turbulence", "", 0.0,
                "Dryden turbulence (MIL-F-8785C, low altitude) on top of the steady wind").boolean(),
            TurbulenceSeed = $crate::fmu::Variable::parameter("environment.turbulenceSeed", "", 1.0,
                "Seed of the turbulence noise; equal seeds give identical gusts")
                .int32().range(0.0, 2147483647.0),
            TurbulenceW20 = $crate::fmu::Variable::parameter("environment.turbulenceW20", "m/s", 7.716,
                "Wind speed at 20 ft, W20 (turbulence intensity; 15 kt = light)")
                .range(0.0, 100.0 * $crate::plant::turbulence::KNOT),
            InitialNorth = $crate::fmu::Variable::parameter("initial.north", "m", -60.0,
                "Initial north position")
                .range(-$crate::plant::MAX_POSITION, $crate::plant::MAX_POSITION),
            InitialEast = $crate::fmu::Variable::parameter("initial.east", "m", -40.0,
                "Initial east position")
                .range(-$crate::plant::MAX_POSITION, $crate::plant::MAX_POSITION),
            InitialAltitude = $crate::fmu::Variable::parameter("initial.altitude", "m", 100.0,
                "Initial altitude")
                .range(-$crate::plant::MAX_POSITION, $crate::plant::MAX_POSITION),
            InitialAirspeed = $crate::fmu::Variable::parameter("initial.airspeed", "m/s",
                $initial_start, $initial_airspeed)
                .range($initial_range.0, $initial_range.1),
            InitialHeading = $crate::fmu::Variable::parameter("initial.heading", "rad", 0.0,
                "Initial heading (0 = north)")
                .range(-1e3, 1e3),
            LinkLatency = $crate::fmu::Variable::parameter("link.latency", "s", 0.0, $latency)
                .range(0.0, $crate::link::MAX_LATENCY),
            $($parameters)*
        } }

        impl $name {
            /// The variables every plant has, each by name ([`PlantInterfaceVars`]).
            pub const INTERFACE: $crate::models::plant_interface::PlantInterfaceVars<$name> =
                $crate::models::plant_interface::PlantInterfaceVars {
                    command_airspeed: $name::CommandAirspeed,
                    command_course: $name::CommandCourse,
                    command_altitude: $name::CommandAltitude,
                    position: $name::POSITION,
                    velocity: $name::VELOCITY,
                    wind_estimate: $name::WIND_ESTIMATE,
                    airspeed: $name::Airspeed,
                    course: $name::Course,
                    heading: $name::Heading,
                    flight_path_angle: $name::FlightPathAngle,
                    roll: $name::Roll,
                    altitude: $name::Altitude,
                    thrust: $name::Thrust,
                    load_factor: $name::LoadFactor,
                    steady_wind: $name::STEADY_WIND,
                    turbulence: $name::Turbulence,
                    turbulence_seed: $name::TurbulenceSeed,
                    turbulence_w20: $name::TurbulenceW20,
                    initial_north: $name::InitialNorth,
                    initial_east: $name::InitialEast,
                    initial_altitude: $name::InitialAltitude,
                    initial_airspeed: $name::InitialAirspeed,
                    initial_heading: $name::InitialHeading,
                    link_latency: $name::LinkLatency,
                };
            /// η, `position.*`.
            pub const POSITION: $crate::fmu::Vector3Vars<$name> = $crate::fmu::Vector3Vars([
                $name::PositionNorth,
                $name::PositionEast,
                $name::PositionDown,
            ]);
            /// η', `velocity.*`.
            pub const VELOCITY: $crate::fmu::Vector3Vars<$name> = $crate::fmu::Vector3Vars([
                $name::VelocityNorth,
                $name::VelocityEast,
                $name::VelocityDown,
            ]);
            /// The wind estimate, `wind.*`.
            pub const WIND_ESTIMATE: $crate::fmu::Vector3Vars<$name> =
                $crate::fmu::Vector3Vars([$name::WindNorth, $name::WindEast, $name::WindDown]);
            /// The steady wind, `environment.wind*`.
            pub const STEADY_WIND: $crate::fmu::Vector3Vars<$name> = $crate::fmu::Vector3Vars([
                $name::EnvironmentWindNorth,
                $name::EnvironmentWindEast,
                $name::EnvironmentWindDown,
            ]);
        }
    };
    (@declare [] $($declaration:tt)*) => {
        $crate::fmu_variables! { $($declaration)* }
    };
    (
        @declare [$what:literal] $(#[$meta:meta])* $vis:vis enum $name:ident in $table:ident {
            $($body:tt)*
        }
    ) => {
        variables_with_airframe! {
            $(#[$meta])* $vis enum $name in $table, airframe described as $what { $($body)* }
        }
    };
}

/// The variables every plant has, one identifier each (generated by [`plant_variables!`] as
/// `Var::INTERFACE`), and the adapter code that goes with them.
#[derive(Debug, Clone, Copy)]
pub struct PlantInterfaceVars<I> {
    pub command_airspeed: I,
    pub command_course: I,
    pub command_altitude: I,
    pub position: Vector3Vars<I>,
    pub velocity: Vector3Vars<I>,
    pub wind_estimate: Vector3Vars<I>,
    pub airspeed: I,
    pub course: I,
    pub heading: I,
    pub flight_path_angle: I,
    pub roll: I,
    pub altitude: I,
    pub thrust: I,
    pub load_factor: I,
    pub steady_wind: Vector3Vars<I>,
    pub turbulence: I,
    pub turbulence_seed: I,
    pub turbulence_w20: I,
    pub initial_north: I,
    pub initial_east: I,
    pub initial_altitude: I,
    pub initial_airspeed: I,
    pub initial_heading: I,
    pub link_latency: I,
}

impl<I: VariableId> PlantInterfaceVars<I> {
    /// The three `command.*` inputs.
    pub fn commands(&self, values: &Values) -> Commands {
        Commands {
            airspeed: values.get(self.command_airspeed),
            course: values.get(self.command_course),
            altitude: values.get(self.command_altitude),
        }
    }

    /// `environment.windNorth/East/Down`, NED, m/s.
    pub fn steady_wind(&self, values: &Values) -> Vector3<f64> {
        values.get3(&self.steady_wind)
    }

    /// `environment.turbulence*`: the Dryden gusts, or `None` when switched off.
    pub fn turbulence(&self, values: &Values) -> Option<TurbulenceConfig> {
        values.get_bool(self.turbulence).then(|| TurbulenceConfig {
            seed: values.get(self.turbulence_seed) as u64,
            w20: values.get(self.turbulence_w20),
        })
    }

    /// `initial.*`.
    pub fn initial(&self, values: &Values) -> InitialState {
        InitialState {
            north: values.get(self.initial_north),
            east: values.get(self.initial_east),
            altitude: values.get(self.initial_altitude),
            airspeed: values.get(self.initial_airspeed),
            heading: values.get(self.initial_heading),
        }
    }

    /// `link.latency`, s.
    pub fn link_latency(&self, values: &Values) -> f64 {
        values.get(self.link_latency)
    }

    /// The variable that sets a field every plant has (`None` for the others).
    pub fn of(&self, field: crate::plant::Field) -> Option<I> {
        use crate::plant::Field::*;
        Some(match field {
            InitialNorth => self.initial_north,
            InitialEast => self.initial_east,
            InitialAltitude => self.initial_altitude,
            InitialAirspeed => self.initial_airspeed,
            InitialHeading => self.initial_heading,
            WindNorth => self.steady_wind.0[0],
            WindEast => self.steady_wind.0[1],
            WindDown => self.steady_wind.0[2],
            TurbulenceW20 => self.turbulence_w20,
            LinkLatency => self.link_latency,
            _ => return None,
        })
    }

    /// Writes the shared outputs.
    pub fn set_outputs(&self, values: &mut Values, o: &PlantOutputs) {
        values.set3(&self.position, &o.position);
        values.set3(&self.velocity, &o.velocity);
        values.set3(&self.wind_estimate, &o.wind_estimate);
        for (id, value) in [
            (self.airspeed, o.airspeed),
            (self.course, o.course),
            (self.heading, o.heading),
            (self.flight_path_angle, o.flight_path_angle),
            (self.roll, o.roll),
            (self.altitude, o.altitude),
            (self.thrust, o.thrust),
            (self.load_factor, o.load_factor),
        ] {
            values.set(id, value);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::fmu::{Causality, Model, Values, Variable, VariableId};
    use crate::models::uav_plant::PlantVar;
    use crate::models::uav_plant_6dof::Plant6DofVar;
    use crate::models::{UavPlant6DofFmu, UavPlantFmu};
    use crate::plant::{PlantOutputs, INITIAL_AIRSPEED_RANGE};
    use nalgebra::Vector3;

    // A third plant: the interface and one output and one parameter of its own.
    plant_variables! {
        enum ToyVar in TOY_VARIABLES {
            command.airspeed: start 20.0, "Airspeed command";
            wind: "Wind, north", "Wind, east", "Wind, down";
            heading: "Heading";
            thrust: "Thrust";
            loadFactor: "Load factor";
            outputs {
                Spin = Variable::output("spin", "rad/s", "Its own output"),
            }
            initial.airspeed: start 20.0, range INITIAL_AIRSPEED_RANGE, "Initial airspeed";
            link.latency: "Latency";
            parameters {
                Gain = Variable::parameter("gain", "1", 2.0, "Its own parameter"),
            }
        }
    }

    /// The interface's variables in the order of [`super::PlantInterfaceVars`]'s fields.
    const INTERFACE_NAMES: [&str; 32] = [
        "command.airspeed",
        "command.course",
        "command.altitude",
        "position.north",
        "position.east",
        "position.down",
        "velocity.north",
        "velocity.east",
        "velocity.down",
        "wind.north",
        "wind.east",
        "wind.down",
        "airspeed",
        "course",
        "heading",
        "flightPathAngle",
        "roll",
        "altitude",
        "thrust",
        "loadFactor",
        "environment.windNorth",
        "environment.windEast",
        "environment.windDown",
        "environment.turbulence",
        "environment.turbulenceSeed",
        "environment.turbulenceW20",
        "initial.north",
        "initial.east",
        "initial.altitude",
        "initial.airspeed",
        "initial.heading",
        "link.latency",
    ];

    /// The names every plant has, in declaration order, and whether the plant chooses the start.
    fn shared(table: &[Variable]) -> Vec<&Variable> {
        let names: Vec<&str> = UavPlantFmu::VARIABLES
            .iter()
            .filter(|v| !v.name.starts_with("autopilot.") && !v.name.starts_with("airframe."))
            .map(|v| v.name)
            .collect();
        assert_eq!(
            names.len(),
            32,
            "commands, 17 outputs, 12 parameters: {names:?}"
        );
        names
            .iter()
            .map(|n| table.iter().find(|v| v.name == *n).unwrap())
            .collect()
    }

    #[test]
    fn every_plant_declares_the_interface_alike() {
        let point_mass = shared(UavPlantFmu::VARIABLES);
        for table in [UavPlant6DofFmu::VARIABLES, TOY_VARIABLES] {
            for (a, b) in point_mass.iter().zip(shared(table)) {
                assert_eq!(
                    (a.kind, a.causality, a.variability, a.unit, a.depends_on),
                    (b.kind, b.causality, b.variability, b.unit, b.depends_on),
                    "{}",
                    a.name
                );
                if a.name != "initial.airspeed" {
                    assert_eq!((a.min, a.max), (b.min, b.max), "{}", a.name);
                }
                if !a.name.ends_with(".airspeed") {
                    assert_eq!(a.start, b.start, "{}", a.name);
                }
            }
        }
        // The first 20 value references are the same variables in every plant.
        for table in [UavPlant6DofFmu::VARIABLES, TOY_VARIABLES] {
            for (v, w) in table.iter().zip(UavPlantFmu::VARIABLES).take(20) {
                assert_eq!(v.name, w.name);
            }
        }
        assert_eq!(ToyVar::LinkLatency.vr(), 32);
        // The plant's own outputs come before the shared parameters, its parameters after.
        let names: Vec<&str> = TOY_VARIABLES.iter().map(|v| v.name).collect();
        assert_eq!(names[20], "spin");
        assert_eq!(names[21], "environment.windNorth");
        assert_eq!(names[32], "link.latency");
        assert_eq!(names[33], "gain");
        assert_eq!(
            TOY_VARIABLES[ToyVar::Gain as usize].causality,
            Causality::Parameter
        );
    }

    #[test]
    fn the_interface_group_names_each_variable() {
        fn names<I: VariableId>(
            table: &[Variable],
            i: &super::PlantInterfaceVars<I>,
        ) -> Vec<String> {
            let one = |id: I| table[id.vr() as usize].name.to_string();
            let three = |g: &crate::fmu::Vector3Vars<I>| g.0.map(one);
            [
                vec![
                    one(i.command_airspeed),
                    one(i.command_course),
                    one(i.command_altitude),
                ],
                three(&i.position).to_vec(),
                three(&i.velocity).to_vec(),
                three(&i.wind_estimate).to_vec(),
                [
                    i.airspeed,
                    i.course,
                    i.heading,
                    i.flight_path_angle,
                    i.roll,
                    i.altitude,
                ]
                .map(one)
                .to_vec(),
                vec![one(i.thrust), one(i.load_factor)],
                three(&i.steady_wind).to_vec(),
                [i.turbulence, i.turbulence_seed, i.turbulence_w20]
                    .map(one)
                    .to_vec(),
                [
                    i.initial_north,
                    i.initial_east,
                    i.initial_altitude,
                    i.initial_airspeed,
                    i.initial_heading,
                    i.link_latency,
                ]
                .map(one)
                .to_vec(),
            ]
            .concat()
        }
        for names in [
            names(UavPlantFmu::VARIABLES, &PlantVar::INTERFACE),
            names(UavPlant6DofFmu::VARIABLES, &Plant6DofVar::INTERFACE),
            names(TOY_VARIABLES, &ToyVar::INTERFACE),
        ] {
            assert_eq!(names, INTERFACE_NAMES);
        }
    }

    #[test]
    fn the_interface_reads_the_parameters_and_writes_the_outputs() {
        let i = ToyVar::INTERFACE;
        let mut values = Values::from_start(TOY_VARIABLES);
        values.set(ToyVar::EnvironmentWindEast, 3.0);
        values.set(ToyVar::CommandCourse, 0.5);
        values.set_bool(ToyVar::Turbulence, true);
        values.set(ToyVar::TurbulenceSeed, 7.0);
        values.set(ToyVar::InitialHeading, 1.5);
        values.set(ToyVar::LinkLatency, 0.4);
        let c = i.commands(&values);
        assert_eq!((c.airspeed, c.course, c.altitude), (20.0, 0.5, 100.0));
        assert_eq!(i.steady_wind(&values), Vector3::new(0.0, 3.0, 0.0));
        let t = i.turbulence(&values).unwrap();
        assert_eq!((t.seed, t.w20), (7, 7.716));
        let s = i.initial(&values);
        assert_eq!(
            (s.north, s.east, s.altitude, s.airspeed, s.heading),
            (-60.0, -40.0, 100.0, 20.0, 1.5)
        );
        assert_eq!(i.link_latency(&values), 0.4);
        values.set_bool(ToyVar::Turbulence, false);
        assert!(i.turbulence(&values).is_none());
        // Each output lands in its own variable: write distinct values, read them by name.
        let o = PlantOutputs {
            position: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::new(4.0, 5.0, 6.0),
            wind_estimate: Vector3::new(7.0, 8.0, 9.0),
            airspeed: 10.0,
            course: 11.0,
            heading: 12.0,
            flight_path_angle: 13.0,
            roll: 14.0,
            altitude: 15.0,
            thrust: 16.0,
            load_factor: 17.0,
        };
        i.set_outputs(&mut values, &o);
        let by_name = |n: &str| values.0[TOY_VARIABLES.iter().position(|v| v.name == n).unwrap()];
        // position.*, velocity.*, wind.* and the eight states: INTERFACE_NAMES[3..20].
        for (k, name) in INTERFACE_NAMES[3..20].iter().enumerate() {
            assert_eq!(by_name(name), k as f64 + 1.0, "{name}");
        }
        assert_eq!(values.get(ToyVar::Spin), 0.0, "its own output untouched");
    }
}

//! A plant and a controller FMU connected by name and stepped together: uav_track.master's
//! `connect_by_name`, call for call (the same FMI calls in the same order with the same
//! arguments), so that our FMUs give bit-identical signals under either master.
//!
//! Initialization: the plant is set up, gets its start values and goes through initialization
//! mode; the controller is set up, gets its start values, enters initialization mode, gets the
//! plant outputs on its inputs, exits; the controller's commands are set on the plant. Each
//! step t -> t+h (Gauss-Seidel, controller first): the controller steps, its `command.*`
//! outputs are set on the plant, the plant steps, the master's time becomes t + h, the plant
//! outputs are set on the controller inputs, and both FMUs' recorded signals are read.
//! The link latency is the controller's own (`link.latency`, a start value): not master-side.

use crate::description::Kind;
use crate::fmi::{FmiError, LogMessage, Plan, Scratch, SetError, Unit};
use crate::value::{py_repr, Value};

/// Controller input prefixes fed from the plant; the controller output prefix fed to the plant.
pub const CONNECTED_PREFIXES: [&str; 3] = ["position.", "velocity.", "wind."];
pub const COMMAND_PREFIX: &str = "command.";

/// One recorded signal, a value per communication point.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    Real(Vec<f64>),
    Integer(Vec<i64>),
    Boolean(Vec<bool>),
    String(Vec<String>),
}

impl Column {
    fn new(kind: Kind) -> Self {
        match kind {
            Kind::Real => Column::Real(Vec::new()),
            Kind::Integer => Column::Integer(Vec::new()),
            Kind::Boolean => Column::Boolean(Vec::new()),
            Kind::String => Column::String(Vec::new()),
        }
    }

    fn push(&mut self, v: &Value) {
        match (self, v) {
            (Column::Real(c), Value::Real(x)) => c.push(*x),
            (Column::Integer(c), Value::Integer(x)) => c.push(*x),
            (Column::Boolean(c), Value::Boolean(x)) => c.push(*x),
            (Column::String(c), Value::String(x)) => c.push(x.clone()),
            (c, v) => unreachable!("a {v:?} read into {c:?}"),
        }
    }

    /// The column as floats (numpy's `astype(float)`; `None` for strings).
    pub fn as_reals(&self) -> Option<Vec<f64>> {
        match self {
            Column::Real(c) => Some(c.clone()),
            Column::Integer(c) => Some(c.iter().map(|&x| x as f64).collect()),
            Column::Boolean(c) => Some(c.iter().map(|&x| x as u8 as f64).collect()),
            Column::String(_) => None,
        }
    }

    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Column::Real(c) => c.iter().map(|&x| Value::Real(x).to_json()).collect(),
            Column::Integer(c) => c.iter().map(|&x| serde_json::Value::from(x)).collect(),
            Column::Boolean(c) => c.iter().map(|&x| serde_json::Value::Bool(x)).collect(),
            Column::String(c) => c
                .iter()
                .map(|x| serde_json::Value::String(x.clone()))
                .collect(),
        }
    }
}

/// The signals of a flight, one row per communication point (`time[0]` = start).
#[derive(Clone, Debug, Default)]
pub struct Recorded {
    pub time: Vec<f64>,
    pub plant: Vec<(String, Column)>,
    pub controller: Vec<(String, Column)>,
    /// (plant output, controller input) and (controller output, plant input) pairs.
    pub to_controller: Vec<(String, String)>,
    pub to_plant: Vec<(String, String)>,
    /// Controller inputs no plant output drives.
    pub unconnected: Vec<String>,
    pub plant_log: Vec<LogMessage>,
    pub controller_log: Vec<LogMessage>,
}

impl Recorded {
    pub fn plant_column(&self, name: &str) -> Option<&Column> {
        self.plant.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }
    pub fn controller_column(&self, name: &str) -> Option<&Column> {
        self.controller
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| c)
    }
}

/// Why a flight did not complete.
#[derive(Debug)]
pub enum FlightError {
    /// Before any FMI call of the flight, as cosim.py's `KeyError` / `ValueError` / `TypeError`
    /// (the message starts with that name).
    Setup(String),
    /// An FMI call failed: cosim.py's `CoSimulationError` message (the call, the time, the
    /// messages of status Discard or worse of both FMUs).
    Fmi { message: String, time: f64 },
}

impl std::fmt::Display for FlightError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FlightError::Setup(m) => write!(f, "{m}"),
            FlightError::Fmi { message, .. } => write!(f, "{message}"),
        }
    }
}

/// The flight's parameters (connect_by_name's arguments).
#[derive(Clone, Debug)]
pub struct Options {
    pub step: f64,
    pub duration: f64,
    pub start_time: f64,
    pub plant_start: Vec<(String, Value)>,
    pub controller_start: Vec<(String, Value)>,
    /// Controller-side name -> plant-side name.
    pub name_map: Vec<(String, String)>,
    /// The variables to record (`None`: every input, output and local of a handled type).
    pub plant_signals: Option<Vec<String>>,
    pub controller_signals: Option<Vec<String>>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            step: 0.2,
            duration: 300.0,
            start_time: 0.0,
            plant_start: Vec::new(),
            controller_start: Vec::new(),
            name_map: Vec::new(),
            plant_signals: None,
            controller_signals: None,
        }
    }
}

/// Python's repr of a string, for messages.
fn quoted(s: &str) -> String {
    if s.contains('\'') && !s.contains('"') {
        format!("\"{s}\"")
    } else {
        format!("'{}'", s.replace('\\', "\\\\").replace('\'', "\\'"))
    }
}

fn signals(unit: &Unit) -> Vec<String> {
    unit.description
        .variables
        .iter()
        .filter(|v| {
            matches!(v.causality.as_str(), "input" | "output" | "local") && v.kind.is_some()
        })
        .map(|v| v.name.clone())
        .collect()
}

/// A plant and a controller instance, kept between flights (reset in between) as a campaign
/// worker keeps its pair.
pub struct Pair {
    pub plant: Unit,
    pub controller: Unit,
}

struct Recorder {
    names: Vec<String>,
    plan: Plan,
    columns: Vec<Column>,
    row: Vec<Value>,
}

impl Recorder {
    fn new(unit: &Unit, names: Vec<String>) -> Result<Self, String> {
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let plan = Plan::new(&unit.description, &refs)?;
        let columns = names
            .iter()
            .map(|n| {
                Column::new(
                    unit.description
                        .variable(n)
                        .and_then(|v| v.kind)
                        .unwrap_or(Kind::Real),
                )
            })
            .collect();
        Ok(Self {
            names,
            plan,
            columns,
            row: Vec::new(),
        })
    }

    fn sample(&mut self, unit: &mut Unit, scratch: &mut Scratch) -> Result<(), FmiError> {
        self.plan.get(unit, &mut self.row, scratch)?;
        for (c, v) in self.columns.iter_mut().zip(&self.row) {
            c.push(v);
        }
        Ok(())
    }

    fn finish(self) -> Vec<(String, Column)> {
        self.names.into_iter().zip(self.columns).collect()
    }
}

/// Python's `round(x)` for the step count: to nearest, ties to even.
fn round_half_even(x: f64) -> f64 {
    x.round_ties_even()
}

fn set_error(e: SetError) -> Result<(), Failure> {
    match e {
        SetError::Fmi(e) => Err(Failure::Fmi(e)),
        SetError::Value(m) => Err(Failure::Value(m)),
    }
}

enum Failure {
    Fmi(FmiError),
    Value(String),
}

impl From<FmiError> for Failure {
    fn from(e: FmiError) -> Self {
        Failure::Fmi(e)
    }
}

fn set(
    plan: &Plan,
    unit: &mut Unit,
    values: &[Value],
    scratch: &mut Scratch,
) -> Result<(), Failure> {
    plan.set(unit, values, scratch).or_else(set_error)
}

impl Pair {
    pub fn new(plant: Unit, controller: Unit) -> Self {
        Self { plant, controller }
    }

    /// Terminates (errors ignored) and frees both instances; the libraries stay loaded.
    pub fn close(&mut self) {
        self.plant.close();
        self.controller.close();
    }

    /// (plant output -> controller input), (controller output -> plant input), unconnected.
    #[allow(clippy::type_complexity)]
    fn connections(
        &self,
        name_map: &[(String, String)],
    ) -> Result<(Vec<(String, String)>, Vec<(String, String)>, Vec<String>), String> {
        let plant = &self.plant.description;
        let controller = &self.controller.description;
        for (ours, theirs) in name_map {
            if plant.variable(theirs).is_none() {
                return Err(format!(
                    "KeyError: \"name_map maps {} to {}, which {} does not have\"",
                    quoted(ours),
                    quoted(theirs),
                    plant.model_identifier
                ));
            }
        }
        let mapped = |name: &str| mapped_name(name_map, name);
        let (mut to_controller, mut to_plant, mut unconnected) =
            (Vec::new(), Vec::new(), Vec::new());
        for v in controller
            .variables
            .iter()
            .filter(|v| v.causality == "input")
        {
            if !CONNECTED_PREFIXES.iter().any(|p| v.name.starts_with(p)) {
                continue;
            }
            let source = mapped(&v.name);
            match plant.variable(&source) {
                Some(s) if s.causality == "output" => to_controller.push((source, v.name.clone())),
                _ => unconnected.push(v.name.clone()),
            }
        }
        for v in controller
            .variables
            .iter()
            .filter(|v| v.causality == "output")
        {
            if !v.name.starts_with(COMMAND_PREFIX) {
                continue;
            }
            let target = mapped(&v.name);
            if let Some(t) = plant.variable(&target) {
                if t.causality == "input" {
                    to_plant.push((v.name.clone(), target));
                }
            }
        }
        if to_plant.is_empty() {
            return Err(format!(
                "ValueError: no controller command.* output matches an input of {}",
                plant.model_identifier
            ));
        }
        if to_controller.is_empty() {
            return Err(format!(
                "ValueError: no output of {} matches a controller input",
                plant.model_identifier
            ));
        }
        Ok((to_controller, to_plant, unconnected))
    }

    /// Flies one co-simulation (connect_by_name with both units reused).
    pub fn connect(&mut self, options: &Options) -> Result<Recorded, FlightError> {
        let step = options.step;
        if !(step > 0.0 && step.is_finite()) {
            return Err(FlightError::Setup(format!(
                "ValueError: step must be finite and > 0, got {}",
                py_repr(step)
            )));
        }
        let n_steps = round_half_even(options.duration / step);
        if n_steps.is_nan() || n_steps < 0.0 {
            return Err(FlightError::Setup(format!(
                "ValueError: duration must be >= 0, got {}",
                py_repr(options.duration)
            )));
        }
        let n_steps = n_steps as u64;
        let start_time = options.start_time;
        let stop_time = start_time + n_steps as f64 * step;

        let (to_controller, to_plant, unconnected) = self
            .connections(&options.name_map)
            .map_err(FlightError::Setup)?;
        let sources: Vec<&str> = to_controller.iter().map(|(s, _)| s.as_str()).collect();
        let measured_targets: Vec<&str> = to_controller.iter().map(|(_, t)| t.as_str()).collect();
        let commands: Vec<&str> = to_plant.iter().map(|(c, _)| c.as_str()).collect();
        let command_targets: Vec<&str> = to_plant.iter().map(|(_, t)| t.as_str()).collect();
        let setup = FlightError::Setup;
        let get_sources = Plan::new(&self.plant.description, &sources)
            .map_err(|e| setup(format!("TypeError: {e}")))?;
        let set_measured = Plan::new(&self.controller.description, &measured_targets)
            .map_err(|e| setup(format!("TypeError: {e}")))?;
        let get_commands = Plan::new(&self.controller.description, &commands)
            .map_err(|e| setup(format!("TypeError: {e}")))?;
        let set_commands = Plan::new(&self.plant.description, &command_targets)
            .map_err(|e| setup(format!("TypeError: {e}")))?;
        let start_plan =
            |unit: &Unit, values: &[(String, Value)]| -> Result<(Plan, Vec<Value>), FlightError> {
                // A name given twice: the last value wins, at the first one's place (a Python dict).
                let mut names: Vec<&str> = Vec::new();
                let mut vals: Vec<Value> = Vec::new();
                for (n, v) in values {
                    match names.iter().position(|m| m == n) {
                        Some(i) => vals[i] = v.clone(),
                        None => {
                            names.push(n);
                            vals.push(v.clone());
                        }
                    }
                }
                let plan = Plan::new(&unit.description, &names)
                    .map_err(|e| FlightError::Setup(format!("KeyError: {}", quoted(&e))))?;
                Ok((plan, vals))
            };
        let (plant_start_plan, plant_start) = start_plan(&self.plant, &options.plant_start)?;
        let (controller_start_plan, controller_start) =
            start_plan(&self.controller, &options.controller_start)?;
        let plant_names = options
            .plant_signals
            .clone()
            .unwrap_or_else(|| signals(&self.plant));
        let controller_names = options
            .controller_signals
            .clone()
            .unwrap_or_else(|| signals(&self.controller));
        let mut plant_rec = Recorder::new(&self.plant, plant_names)
            .map_err(|e| setup(format!("KeyError: {}", quoted(&e))))?;
        let mut controller_rec = Recorder::new(&self.controller, controller_names)
            .map_err(|e| setup(format!("KeyError: {}", quoted(&e))))?;

        let mut scratch = Scratch::default();
        let mut values: Vec<Value> = Vec::with_capacity(sources.len().max(commands.len()));
        let mut t = start_time;
        let mut times = Vec::with_capacity(n_steps as usize + 1);
        let outcome = (|| -> Result<(), Failure> {
            for unit in [&mut self.plant, &mut self.controller] {
                if unit.instantiated() {
                    unit.reset()?;
                    unit.clear_log();
                }
            }
            // plant.initialize(plant_start, start_time, stop_time)
            let plant = &mut self.plant;
            if !plant.instantiated() {
                plant.instantiate()?;
            }
            plant.setup_experiment(start_time, stop_time)?;
            if !plant_start.is_empty() {
                set(&plant_start_plan, plant, &plant_start, &mut scratch)?;
            }
            plant.enter_initialization_mode(start_time, stop_time)?;
            plant.exit_initialization_mode()?;
            let controller = &mut self.controller;
            if !controller.instantiated() {
                controller.instantiate()?;
            }
            controller.setup_experiment(start_time, stop_time)?;
            if !controller_start.is_empty() {
                set(
                    &controller_start_plan,
                    controller,
                    &controller_start,
                    &mut scratch,
                )?;
            }
            controller.enter_initialization_mode(start_time, stop_time)?;
            get_sources.get(&mut self.plant, &mut values, &mut scratch)?;
            set(&set_measured, &mut self.controller, &values, &mut scratch)?;
            self.controller.exit_initialization_mode()?;
            get_commands.get(&mut self.controller, &mut values, &mut scratch)?;
            set(&set_commands, &mut self.plant, &values, &mut scratch)?;

            times.push(t);
            plant_rec.sample(&mut self.plant, &mut scratch)?;
            controller_rec.sample(&mut self.controller, &mut scratch)?;
            for k in 0..n_steps {
                self.controller.do_step(t, step)?;
                get_commands.get(&mut self.controller, &mut values, &mut scratch)?;
                set(&set_commands, &mut self.plant, &values, &mut scratch)?;
                self.plant.do_step(t, step)?;
                t += step;
                get_sources.get(&mut self.plant, &mut values, &mut scratch)?;
                set(&set_measured, &mut self.controller, &values, &mut scratch)?;
                times.push(start_time + (k + 1) as f64 * step);
                plant_rec.sample(&mut self.plant, &mut scratch)?;
                controller_rec.sample(&mut self.controller, &mut scratch)?;
            }
            self.plant.terminate()?;
            self.controller.terminate()?;
            Ok(())
        })();
        match outcome {
            Ok(()) => Ok(Recorded {
                time: times,
                plant: plant_rec.finish(),
                controller: controller_rec.finish(),
                to_controller,
                to_plant,
                unconnected,
                plant_log: self.plant.log(),
                controller_log: self.controller.log(),
            }),
            Err(Failure::Value(m)) => Err(FlightError::Setup(format!("ValueError: {m}"))),
            Err(Failure::Fmi(e)) => {
                let details: Vec<String> = self
                    .plant
                    .log()
                    .into_iter()
                    .chain(self.controller.log())
                    .filter(|m| m.status >= 2)
                    .map(|m| m.to_string())
                    .collect();
                let mut message = format!("{e} at t = {} s", py_repr(t));
                if !details.is_empty() {
                    message.push_str(": ");
                    message.push_str(&details.join("; "));
                }
                Err(FlightError::Fmi { message, time: t })
            }
        }
    }
}

/// The plant-side name of the controller-side `name` under `name_map` (controller name, plant
/// name; a later entry wins, as in a Python dict): `name` itself when unmapped.
pub(crate) fn mapped_name(name_map: &[(String, String)], name: &str) -> String {
    name_map
        .iter()
        .rev()
        .find(|(k, _)| k == name)
        .map_or_else(|| name.to_string(), |(_, v)| v.clone())
}

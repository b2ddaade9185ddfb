//! One campaign run, as uav_track.campaign.run's `fly` flies and measures it: the flight
//! (positions through the name map, the commands, `saturated`, the controller's `reference.*`
//! for a trajectory other than the inclined orbit), the refusal of a non-finite position or
//! command, and the metrics of [`crate::metrics`]. The row has the keys of campaign_run's.

use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use serde_json::{Map, Value as Json};

use crate::flight::{mapped_name, Column, FlightError, Options, Pair, Recorded};
use crate::metrics::{measure, Orbit, Scenario, Signals};
use crate::value::{py_g, Value};

pub const AXES: [&str; 3] = ["north", "east", "down"];
pub const COMMANDS: [&str; 3] = ["command.airspeed", "command.course", "command.altitude"];

/// A JSON object read with its keys in file order (start values are set in the order given).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ordered(pub Vec<(String, Json)>);

impl<'de> Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of name: value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Ordered, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, Json>()? {
                    out.push((k, v));
                }
                Ok(Ordered(out))
            }
            fn visit_unit<E>(self) -> Result<Ordered, E> {
                Ok(Ordered::default())
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Clone, Debug, Deserialize)]
pub struct ScenarioSpec {
    pub step: f64,
    pub duration: f64,
    #[serde(default = "default_settle")]
    pub settle: f64,
    #[serde(default = "default_bound")]
    pub bound: f64,
}

fn default_settle() -> f64 {
    170.0
}
fn default_bound() -> f64 {
    10.0
}

/// A run as campaign.py sends it to `campaign_run.fly`.
#[derive(Clone, Debug, Deserialize)]
pub struct Run {
    pub run: Json,
    pub scenario: ScenarioSpec,
    #[serde(default)]
    pub name_map: Option<Ordered>,
    #[serde(default)]
    pub plant: Option<Ordered>,
    #[serde(default)]
    pub controller: Option<Ordered>,
}

/// The result of one run: campaign_run's row, and the flight's signals if it flew.
pub struct Flown {
    pub row: Map<String, Json>,
    pub recorded: Option<Recorded>,
    /// The pair is to be freed (campaign_run drops it after a failed or non-finite run).
    pub drop_pair: bool,
    /// The co-simulation ran to its end (campaign_run counts these as `runs`).
    pub flew: bool,
}

fn values(o: &Option<Ordered>) -> Result<Vec<(String, Value)>, String> {
    o.as_ref()
        .map(|o| {
            o.0.iter()
                .map(|(k, v)| {
                    Value::from_json(v)
                        .map(|v| (k.clone(), v))
                        .map_err(|e| format!("{k}: {e}"))
                })
                .collect()
        })
        .unwrap_or_else(|| Ok(Vec::new()))
}

/// campaign_run's `_effective`: the value given for the run, else the model description's start
/// (Real as float, Integer as int, anything else as its text).
fn effective(pair: &Pair, given: &[(String, Value)], name: &str) -> Option<Value> {
    if let Some((_, v)) = given.iter().rev().find(|(k, _)| k == name) {
        return Some(v.clone());
    }
    let v = pair.controller.description.variable(name)?;
    let start = v.start.as_ref()?;
    Some(match v.type_name.as_str() {
        "Real" | "Float64" => Value::Real(start.trim().parse().ok()?),
        "Integer" | "Int32" => Value::Integer(start.trim().parse().ok()?),
        _ => Value::String(start.clone()),
    })
}

fn real_column(c: Option<&Column>) -> Option<Vec<f64>> {
    c.and_then(Column::as_reals)
}

/// Flies and measures one run on `pair`.
pub fn fly(pair: &mut Pair, run: &Run, keep_series: bool) -> Flown {
    let mut row = Map::new();
    row.insert("run".into(), run.run.clone());
    row.insert("status".into(), "failed".into());
    row.insert("message".into(), "".into());
    row.insert("reference".into(), "".into());
    let mut flown = Flown {
        row,
        recorded: None,
        drop_pair: false,
        flew: false,
    };
    let message = match fly_measured(pair, run, &mut flown, keep_series) {
        Ok(()) => return finish(flown),
        Err(m) => m,
    };
    flown.row.insert("message".into(), message.into());
    finish(flown)
}

fn finish(mut flown: Flown) -> Flown {
    if let Some(Json::String(m)) = flown.row.get("message") {
        let one_line = m.split_whitespace().collect::<Vec<_>>().join(" ");
        flown.row.insert("message".into(), one_line.into());
    }
    flown
}

fn fly_measured(
    pair: &mut Pair,
    run: &Run,
    flown: &mut Flown,
    keep_series: bool,
) -> Result<(), String> {
    let plant_start = values(&run.plant).map_err(|e| format!("ValueError: {e}"))?;
    let controller_start = values(&run.controller).map_err(|e| format!("ValueError: {e}"))?;
    let name_map: Vec<(String, String)> = run
        .name_map
        .as_ref()
        .map(|o| {
            o.0.iter()
                .map(|(k, v)| match v {
                    Json::String(s) => Ok((k.clone(), s.clone())),
                    other => Err(format!(
                        "TypeError: name_map[{k:?}] = {other} is not a name"
                    )),
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?
        .unwrap_or_default();
    let mapped = |name: &str| mapped_name(&name_map, name);
    let positions: Vec<String> = AXES
        .iter()
        .map(|a| mapped(&format!("position.{a}")))
        .collect();
    let kind = effective(pair, &controller_start, "trajectory.kind");
    let formula = match &kind {
        None => true,
        Some(Value::String(s)) => s == "inclinedOrbit",
        Some(_) => false,
    };
    let controller = &pair.controller.description;
    let mut wanted: Vec<String> = COMMANDS
        .iter()
        .filter(|n| controller.variable(n).is_some())
        .map(|n| n.to_string())
        .collect();
    if controller.variable("saturated").is_some() {
        wanted.push("saturated".into());
    }
    if !formula {
        wanted.extend(AXES.iter().map(|a| format!("reference.{a}")));
    }
    let options = Options {
        step: run.scenario.step,
        duration: run.scenario.duration,
        start_time: 0.0,
        plant_start,
        controller_start: controller_start.clone(),
        name_map,
        plant_signals: Some(positions.clone()),
        controller_signals: Some(wanted.clone()),
    };
    let result = match pair.connect(&options) {
        Ok(r) => r,
        Err(e) => {
            flown.drop_pair = true;
            return Err(match e {
                FlightError::Setup(m) => m,
                FlightError::Fmi { message, .. } => message,
            });
        }
    };
    flown.flew = true;
    let t = result.time.clone();
    let eta: Vec<Vec<f64>> = positions
        .iter()
        .map(|n| {
            real_column(result.plant_column(n))
                .ok_or_else(|| format!("TypeError: {n} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let eta_d: Vec<Vec<f64>> = if formula {
        let real = |name: &str| -> Result<Option<f64>, String> {
            effective(pair, &controller_start, name)
                .map(|v| v.as_real().map_err(|e| format!("ValueError: {e}")))
                .transpose()
        };
        let defaults = Orbit::default();
        let center = |name: &str| -> Result<f64, String> {
            // `_effective(...) or 0.0`
            Ok(match effective(pair, &controller_start, name) {
                Some(v) if v.truth() => v.as_real().map_err(|e| format!("ValueError: {e}"))?,
                _ => 0.0,
            })
        };
        let orbit = Orbit {
            radius: real("trajectory.radius")?.unwrap_or(defaults.radius),
            ground_speed: real("trajectory.groundSpeed")?.unwrap_or(defaults.ground_speed),
            altitude: real("trajectory.altitude")?.unwrap_or(defaults.altitude),
            amplitude: real("trajectory.altitudeAmplitude")?.unwrap_or(defaults.amplitude),
            center_north: center("trajectory.centerNorth")?,
            center_east: center("trajectory.centerEast")?,
        };
        let rows: Vec<[f64; 3]> = t.iter().map(|&x| orbit.at(x)).collect();
        flown.row.insert("reference".into(), "eq16".into());
        (0..3)
            .map(|j| rows.iter().map(|r| r[j]).collect())
            .collect()
    } else {
        flown.row.insert("reference".into(), "controller".into());
        AXES.iter()
            .map(|a| {
                let n = format!("reference.{a}");
                real_column(result.controller_column(&n)).ok_or_else(|| format!("KeyError: '{n}'"))
            })
            .collect::<Result<_, _>>()?
    };
    let mut bad: Vec<bool> = (0..t.len())
        .map(|i| !eta.iter().all(|c| c[i].is_finite()))
        .collect();
    for name in wanted.iter().filter(|n| n.as_str() != "saturated") {
        if let Some(c) = real_column(result.controller_column(name)) {
            for (b, x) in bad.iter_mut().zip(c) {
                *b |= !x.is_finite();
            }
        }
    }
    if let Some(k) = bad.iter().position(|&b| b) {
        flown.drop_pair = true;
        if keep_series {
            flown.recorded = Some(result);
        }
        return Err(format!(
            "non-finite position or command at t = {} s",
            py_g(t[k])
        ));
    }
    let column = |name: &str| real_column(result.controller_column(name));
    let (airspeed, course, altitude) = (
        column(COMMANDS[0]),
        column(COMMANDS[1]),
        column(COMMANDS[2]),
    );
    let saturated: Option<Vec<bool>> = result.controller_column("saturated").map(|c| match c {
        Column::Boolean(b) => b.clone(),
        other => other
            .as_reals()
            .unwrap_or_default()
            .iter()
            .map(|&x| x != 0.0)
            .collect(),
    });
    let metrics = measure(
        &Signals {
            time: &t,
            eta: [&eta[0], &eta[1], &eta[2]],
            eta_d: [&eta_d[0], &eta_d[1], &eta_d[2]],
            airspeed: airspeed.as_deref(),
            course: course.as_deref(),
            altitude: altitude.as_deref(),
            saturated: saturated.as_deref(),
        },
        &Scenario {
            step: run.scenario.step,
            settle: run.scenario.settle,
            bound: run.scenario.bound,
        },
    );
    for (name, value) in metrics.named() {
        flown.row.insert(
            name.into(),
            value.map_or(Json::Null, |x| Value::Real(x).to_json()),
        );
    }
    flown.row.insert("status".into(), "ok".into());
    if keep_series {
        flown.recorded = Some(result);
    }
    Ok(())
}

/// The recorded signals as JSON: `{"time": [...], "plant": {name: [...]}, "controller": {...}}`
/// (a non-finite float is `null`).
pub fn series_json(r: &Recorded) -> Json {
    let columns = |cols: &[(String, Column)]| -> Json {
        Json::Object(cols.iter().map(|(n, c)| (n.clone(), c.to_json())).collect())
    };
    serde_json::json!({
        "time": r.time.iter().map(|&x| Value::Real(x).to_json()).collect::<Vec<_>>(),
        "plant": columns(&r.plant),
        "controller": columns(&r.controller),
        "plant_log": r.plant_log.iter().map(|m| m.to_string()).collect::<Vec<_>>(),
        "controller_log": r.controller_log.iter().map(|m| m.to_string()).collect::<Vec<_>>(),
    })
}

//! The FMUs of a system, each with its variable table, and the connections that join equal
//! names.

use uav_track_fmu::fmu::{Causality, Model, Variable};

/// One FMU inside the system.
#[derive(Debug, Clone)]
pub struct Component {
    /// Element name in the system (`plant`, `controller`), the prefix masters show.
    pub name: &'static str,
    /// Path of the `.fmu` inside the archive (`resources/UavPlant.fmu`).
    pub source: String,
    /// The FMU's variable table.
    pub variables: &'static [Variable],
}

impl Component {
    pub fn of<M: Model>(name: &'static str) -> Self {
        Component {
            name,
            source: format!("resources/{}.fmu", M::MODEL_IDENTIFIER),
            variables: M::VARIABLES,
        }
    }

    pub(super) fn variable(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// A connection from an output of one component to an input of another.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub start_element: &'static str,
    pub start_connector: &'static str,
    pub end_element: &'static str,
    pub end_connector: &'static str,
}

/// Every output of `from` that `to` has as an input of the same name and type.
pub fn connections_by_name(from: &Component, to: &Component) -> Vec<Connection> {
    from.variables
        .iter()
        .filter(|o| o.causality == Causality::Output)
        .filter_map(|o| {
            to.variable(o.name)
                .filter(|i| i.causality == Causality::Input && i.kind == o.kind)
                .map(|i| Connection {
                    start_element: from.name,
                    start_connector: o.name,
                    end_element: to.name,
                    end_connector: i.name,
                })
        })
        .collect()
}

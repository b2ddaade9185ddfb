//! Tests only: an error of a pure-Rust layer as the FMU user reads it, each field named by the
//! variable that sets it (`src/models/`), so a test says which variable a message names.

/// The message with each field spelled as an FMU adapter spells it.
pub(crate) trait Named {
    fn n(self) -> String;
}

impl Named for String {
    fn n(self) -> String {
        self
    }
}

impl Named for crate::control::Invalid {
    fn n(self) -> String {
        crate::models::tracking_controller::message(&self)
    }
}

impl Named for crate::plant::Invalid {
    fn n(self) -> String {
        crate::models::uav_plant::message(&self)
    }
}

impl Named for crate::plant6dof::Invalid {
    fn n(self) -> String {
        crate::models::uav_plant_6dof::message(&self)
    }
}

impl Named for crate::invalid::Invalid<&str> {
    fn n(self) -> String {
        self.named(|f| f)
    }
}

//! The units a variable may use, each with its SI base-unit exponents: the `UnitDefinitions`
//! of both versions' model descriptions and the SSV documents are written from this table.

/// A unit used by some variable, with its SI base-unit exponents for `UnitDefinitions`.
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    pub name: &'static str,
    /// Exponents of (kg, m, s, rad).
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub rad: i8,
}

/// Every unit a variable may use. An unknown unit is a programming error caught by a test.
pub const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "m/s3",
        kg: 0,
        m: 1,
        s: -3,
        rad: 0,
    },
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
    },
    Unit {
        name: "1/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m2",
        kg: 0,
        m: 2,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "kg/m3",
        kg: 1,
        m: -3,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "1",
        kg: 0,
        m: 0,
        s: 0,
        rad: 0,
    },
    // Gains and transfer-function coefficients of the 6-DOF autopilot.
    Unit {
        name: "1/s2",
        kg: 0,
        m: 0,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "rad/m",
        kg: 0,
        m: -1,
        s: 0,
        rad: 1,
    },
    Unit {
        name: "rad/(m.s)",
        kg: 0,
        m: -1,
        s: -1,
        rad: 1,
    },
    Unit {
        name: "s/m",
        kg: 0,
        m: -1,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "s2",
        kg: 0,
        m: 0,
        s: 2,
        rad: 0,
    },
    Unit {
        name: "1/m",
        kg: 0,
        m: -1,
        s: 0,
        rad: 0,
    },
];

pub fn unit(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}

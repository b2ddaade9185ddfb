//! What the `.ssd` and `.ssv` documents share: the units block and attribute escaping.

use std::fmt::Write as _;

use uav_track_fmu::fmu::Variable;

/// The `<prefix:Units>` block for the units `variables` use (SSP requires every unit attribute
/// to name a unit defined in the same document), SI exponents from the layer's unit table.
pub(super) fn units_xml<'a>(prefix: &str, variables: impl Iterator<Item = &'a Variable>) -> String {
    let mut names: Vec<&str> = variables
        .map(|v| v.unit)
        .filter(|u| !u.is_empty())
        .collect();
    names.sort_unstable();
    names.dedup();
    if names.is_empty() {
        return String::new();
    }
    let mut xml = format!("  <{prefix}:Units>\n");
    for name in names {
        let Some(u) = uav_track_fmu::fmu::units::unit(name) else {
            continue;
        };
        let mut base = String::new();
        for (symbol, exponent) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if exponent != 0 {
                let _ = write!(base, " {symbol}=\"{exponent}\"");
            }
        }
        let _ = writeln!(
            xml,
            "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{base}/></ssc:Unit>",
            escape(name)
        );
    }
    let _ = writeln!(xml, "  </{prefix}:Units>");
    xml
}

pub(super) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

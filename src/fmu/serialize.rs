//! The byte format of `fmi2SerializeFMUstate` / `fmi3SerializeFMUState`: a header that lets a blob be refused before it is
//! read — wrong FMU, wrong version, truncated, corrupted — then the state in bincode.
//!
//! ```text
//! offset  size  content
//! 0       8     magic "UTFMUST\0"
//! 8       4     format version, u32 little-endian
//! 12      38    GUID of the FMU that wrote it ("{xxxxxxxx-...}")
//! 50      8     payload length n, u64 little-endian
//! 58      8     checksum of the payload (low 64 bits of FNV-1a 128), u64 little-endian
//! 66      n     payload: bincode of the instance core
//! ```

use bincode::Options;

use super::core::Core;
use super::hash::checksum;
use super::model::Model;
use super::state::State;
use super::variables::{Causality, Kind};

const MAGIC: &[u8; 8] = b"UTFMUST\0";
/// 2: the checksum became the low half of the layer's one hash (1 used FNV-1a 64).
const VERSION: u32 = 2;
const GUID_LEN: usize = 38;
const HEADER_LEN: usize = 8 + 4 + GUID_LEN + 8 + 8;
/// No state of these models comes near this; a larger length field is corruption.
const MAX_PAYLOAD: u64 = 1 << 20;

fn options() -> impl Options {
    bincode::DefaultOptions::new()
        .with_limit(MAX_PAYLOAD)
        .reject_trailing_bytes()
}

pub(crate) fn encode<M: Model>(guid: &str, core: &Core<M>) -> Result<Vec<u8>, String> {
    let payload = options()
        .serialize(core)
        .map_err(|e| format!("cannot serialize state: {e}"))?;
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    let mut guid_field = [b' '; GUID_LEN];
    let g = guid.as_bytes();
    guid_field[..g.len().min(GUID_LEN)].copy_from_slice(&g[..g.len().min(GUID_LEN)]);
    out.extend_from_slice(&guid_field);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&checksum(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

fn u64_at(bytes: &[u8], at: usize) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(b)
}

/// `type_name` spells the value types in messages as the caller's FMI version does.
pub(crate) fn decode<M: Model>(
    guid: &str,
    bytes: &[u8],
    type_name: fn(Kind) -> &'static str,
) -> Result<Core<M>, String> {
    if bytes.len() < HEADER_LEN {
        return Err(format!(
            "serialized state is {} bytes, shorter than its {HEADER_LEN}-byte header",
            bytes.len()
        ));
    }
    if &bytes[..8] != MAGIC {
        return Err("serialized state does not start with this FMU family's magic bytes".into());
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != VERSION {
        return Err(format!(
            "serialized state has format version {version}, expected {VERSION}"
        ));
    }
    let written_by = String::from_utf8_lossy(&bytes[12..12 + GUID_LEN]);
    if written_by.trim_end() != guid {
        return Err(format!(
            "serialized state was written by FMU {written_by}, not by this one ({guid})"
        ));
    }
    let length = u64_at(bytes, 12 + GUID_LEN);
    let payload = &bytes[HEADER_LEN..];
    if length > MAX_PAYLOAD || length != payload.len() as u64 {
        return Err(format!(
            "serialized state is truncated or padded: header says {length} payload bytes, {} given",
            payload.len()
        ));
    }
    if checksum(payload) != u64_at(bytes, 20 + GUID_LEN) {
        return Err("serialized state is corrupted: checksum mismatch".into());
    }
    let core: Core<M> = options()
        .deserialize(payload)
        .map_err(|e| format!("serialized state is malformed: {e}"))?;
    check(&core, type_name)?;
    Ok(core)
}

/// A well-formed blob must still describe a state this FMU can be in.
fn check<M: Model>(core: &Core<M>, type_name: fn(Kind) -> &'static str) -> Result<(), String> {
    if let Some(model) = &core.model {
        model
            .check_restored()
            .map_err(|e| format!("serialized state is inconsistent: {e}"))?;
    }
    if core.values.0.len() != M::VARIABLES.len() {
        return Err(format!(
            "serialized state has {} values, {} has {}",
            core.values.0.len(),
            M::MODEL_IDENTIFIER,
            M::VARIABLES.len()
        ));
    }
    if core.values.1.len() != M::VARIABLES.len() {
        return Err(format!(
            "serialized state has {} string slots, {} has {} variables",
            core.values.1.len(),
            M::MODEL_IDENTIFIER,
            M::VARIABLES.len()
        ));
    }
    for (v, s) in M::VARIABLES.iter().zip(&core.values.1) {
        let bad = match v.kind {
            Kind::String => v.check_string(s.to_bytes()).err(),
            _ => (!s.to_bytes().is_empty())
                .then(|| format!("{} is a {}, not a String", v.name, type_name(v.kind))),
        };
        if let Some(e) = bad {
            return Err(format!("serialized state holds an invalid string: {e}"));
        }
    }
    let bad_value = M::VARIABLES
        .iter()
        .zip(&core.values.0)
        .find(|(v, x)| v.causality != Causality::Output && v.check_value(**x).is_err());
    if let Some((v, x)) = bad_value {
        return Err(format!(
            "serialized state holds an invalid {} = {x}",
            v.name
        ));
    }
    let needs_model = !matches!(core.state, State::Instantiated | State::InitializationMode);
    if needs_model && core.model.is_none() && core.state != State::Error {
        return Err(format!("serialized state in {:?} has no model", core.state));
    }
    if let Some(model) = &core.model {
        model
            .check_restored()
            .map_err(|e| format!("serialized state is inconsistent: {e}"))?;
    }
    if matches!(core.state, State::StepInProgress | State::Fatal) || !core.time.is_finite() {
        return Err(format!(
            "serialized state in {:?} at t = {} cannot be restored",
            core.state, core.time
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::Instance;
    use crate::models::{TrackingControllerFmu, UavPlantFmu};

    /// A blob that passes every format check (its checksum recomputed) but whose model holds
    /// NaN where the initial airspeed was.
    fn forged<M: Model>() -> (Instance<M>, Vec<u8>) {
        let mut instance = Instance::<M>::standalone("forger");
        instance.setup_experiment(0.0, None).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.exit_initialization_mode().unwrap();
        let bytes = instance.serialize_state().unwrap();
        let (header, payload) = bytes.split_at(HEADER_LEN);
        let (fifteen, nan) = (15.0f64.to_le_bytes(), f64::NAN.to_le_bytes());
        let mut payload = payload.to_vec();
        let mut replaced = 0;
        for i in 0..payload.len().saturating_sub(7) {
            if payload[i..i + 8] == fifteen {
                payload[i..i + 8].copy_from_slice(&nan);
                replaced += 1;
            }
        }
        assert!(replaced > 0);
        let mut blob = header.to_vec();
        blob[58..66].copy_from_slice(&checksum(&payload).to_le_bytes());
        blob.extend_from_slice(&payload);
        (instance, blob)
    }

    #[test]
    fn a_well_formed_blob_with_an_impossible_model_state_is_refused() {
        let (mut plant, blob) = forged::<UavPlantFmu>();
        let e = plant.deserialize_state(&blob).unwrap_err();
        assert!(e.contains("inconsistent"), "{e}");
        let (mut controller, blob) = forged::<TrackingControllerFmu>();
        let e = controller.deserialize_state(&blob).unwrap_err();
        assert!(e.contains("inconsistent"), "{e}");
    }
}

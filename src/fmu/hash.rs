//! The layer's one hash: 128-bit FNV-1a, stable across builds and platforms (unlike
//! `DefaultHasher`). It names an interface (the GUID) and checks a serialized state (its low 64
//! bits). Neither use needs resistance to a deliberate collision: a forged blob still has to pass
//! the model's own consistency checks.

/// 128-bit FNV-1a of `bytes`.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

/// The checksum of a serialized payload: the low 64 bits of [`fnv1a_128`].
pub fn checksum(bytes: &[u8]) -> u64 {
    fnv1a_128(bytes) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_published_fnv1a_128_vectors() {
        // Offset basis for the empty input; "a" from the FNV reference test suite.
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
        assert_ne!(checksum(b"state 1"), checksum(b"state 2"));
    }
}

//! The byte format of an FMU state (what fmi2GetFMUstate keeps and fmi2SerializeFMUstate
//! writes), self-checking, so that a corrupted, truncated, foreign or newer byte string is
//! refused before its payload is decoded, and a refused one changes nothing.
//!
//! Layout, format version 1 (all srths FMUs so far):
//!
//! | bytes          | content                                                      |
//! |----------------|--------------------------------------------------------------|
//! | `0..7`         | magic `srthsFS`                                              |
//! | `7`            | format version, [`VERSION`]                                  |
//! | `8..24`        | the first 16 bytes of the SHA-256 of the model's GUID        |
//! | `24..32`       | payload length `n`, `u64` little-endian                      |
//! | `32..32+n`     | payload: the facade's snapshot, postcard-encoded             |
//! | `32+n..64+n`   | SHA-256 of all the bytes before                              |
//!
//! The FMI 2.0 facade's snapshot is its state-machine state followed by the core's state
//! (time, stop time, values, model and staleness flags). Version 1 is the layout srths has
//! always written (its 8-byte magic `srthsFS\x01` ended in what is now the version byte), so
//! states saved by earlier builds are read as before; a state of any other version is refused
//! with a message naming both versions. A change of the layout or of the snapshot's encoding
//! takes a new version.

use serde::Serialize;
use serde::de::DeserializeOwned;
use sha2::{Digest, Sha256};

use crate::core::FmiError;

/// The magic that starts every srths FMU state.
pub const MAGIC: &[u8; 7] = b"srthsFS";
/// The format version this build writes and reads.
pub const VERSION: u8 = 1;
/// Bytes before the payload: magic, version, GUID digest, payload length.
const HEAD: usize = MAGIC.len() + 1 + 16 + 8;
/// Bytes of the closing checksum.
const CHECK: usize = 32;

/// Encodes `snapshot` of a model whose GUID has the digest `model` (16 bytes); `function`
/// names the calling function in an error.
pub fn encode<S: Serialize>(
    function: &str,
    model: &[u8; 16],
    snapshot: &S,
) -> Result<Vec<u8>, FmiError> {
    let payload = postcard::to_stdvec(snapshot)
        .map_err(|e| FmiError::error(format!("{function}: cannot serialise: {e}")))?;
    let mut out = Vec::with_capacity(HEAD + payload.len() + CHECK);
    out.extend_from_slice(MAGIC);
    out.push(VERSION);
    out.extend_from_slice(model);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let check = Sha256::digest(&out);
    out.extend_from_slice(&check);
    Ok(out)
}

/// Decodes a state made by [`encode`] for the model whose GUID has the digest `model`, after
/// checking magic, version, model, length and checksum; the error, prefixed with `function`
/// (the calling function), says which check failed.
pub fn decode<S: DeserializeOwned>(
    function: &str,
    model: &[u8; 16],
    bytes: &[u8],
) -> Result<S, FmiError> {
    let bad = |why: &str| FmiError::error(format!("{function}: rejected FMU state: {why}"));
    if bytes.len() < HEAD + CHECK {
        return Err(bad("too short"));
    }
    if bytes[..MAGIC.len()] != MAGIC[..] {
        return Err(bad("not an srths FMU state (bad magic)"));
    }
    let version = bytes[MAGIC.len()];
    if version != VERSION {
        return Err(bad(&format!(
            "state format version {version}, this FMU reads version {VERSION}"
        )));
    }
    if bytes[8..24] != model[..] {
        return Err(bad("made by another FMU (GUID differs)"));
    }
    let len = u64::from_le_bytes(bytes[24..HEAD].try_into().expect("8 bytes"));
    // (Compared in u64, so that no length wraps around on a 32-bit host.)
    if bytes.len() as u64 - (HEAD + CHECK) as u64 != len {
        return Err(bad("length does not match"));
    }
    let end = bytes.len() - CHECK;
    if Sha256::digest(&bytes[..end])[..] != bytes[end..] {
        return Err(bad("checksum mismatch (corrupted)"));
    }
    postcard::from_bytes::<S>(&bytes[HEAD..end]).map_err(|e| bad(&format!("cannot decode: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: [u8; 16] = [7; 16];

    fn good() -> Vec<u8> {
        encode("f", &MODEL, &(1u8, 2.5f64, "x".to_string())).unwrap()
    }

    fn refusal(bytes: &[u8]) -> String {
        decode::<(u8, f64, String)>("fmiXCall", &MODEL, bytes)
            .unwrap_err()
            .message
    }

    #[test]
    fn a_state_round_trips_and_has_the_documented_layout() {
        let b = good();
        assert_eq!(&b[..7], b"srthsFS");
        assert_eq!(b[7], VERSION);
        assert_eq!(b[8..24], MODEL);
        let n = u64::from_le_bytes(b[24..32].try_into().unwrap()) as usize;
        assert_eq!(b.len(), 32 + n + 32);
        assert_eq!(Sha256::digest(&b[..32 + n])[..], b[32 + n..]);
        let s: (u8, f64, String) = decode("f", &MODEL, &b).unwrap();
        assert_eq!(s, (1, 2.5, "x".to_string()));
    }

    #[test]
    fn each_check_names_the_caller_and_its_reason() {
        let b = good();
        let msg = refusal(&b[..40]);
        assert_eq!(msg, "fmiXCall: rejected FMU state: too short");
        let mut m = b.clone();
        m[0] ^= 1;
        assert!(refusal(&m).ends_with("(bad magic)"));
        let mut m = b.clone();
        m[9] ^= 1;
        assert!(refusal(&m).ends_with("(GUID differs)"));
        let mut m = b.clone();
        m[24] ^= 1;
        assert!(refusal(&m).ends_with("length does not match"));
        let mut m = b.clone();
        m.push(0);
        assert!(refusal(&m).ends_with("length does not match"));
        let mut m = b.clone();
        m[33] ^= 1;
        assert!(refusal(&m).ends_with("(corrupted)"));
    }

    #[test]
    fn another_version_is_refused_before_the_rest_is_read() {
        // A version-2 state with a valid checksum (a later layout could move the checksum).
        let mut b = good();
        b[7] = 2;
        let end = b.len() - 32;
        let check = Sha256::digest(&b[..end]);
        b[end..].copy_from_slice(&check);
        assert_eq!(
            refusal(&b),
            "fmiXCall: rejected FMU state: state format version 2, this FMU reads version 1"
        );
    }

    #[test]
    fn a_checked_payload_that_does_not_decode_is_refused() {
        let b = encode("f", &MODEL, &(1u8,)).unwrap();
        assert!(refusal(&b).contains("cannot decode"), "{}", refusal(&b));
    }
}

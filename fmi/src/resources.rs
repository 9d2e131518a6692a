//! The FMU's `resources/` folder as a local path, from the `fmuResourceLocation` URI a host
//! passes to fmi2Instantiate (FMI 2.0, section 2.1.5: a URI, `file:` for a local folder).

use std::path::PathBuf;

/// The local folder named by a resource-location URI: `file:///abs/path`,
/// `file://localhost/abs/path` or `file:/abs/path`, percent-escapes decoded (`%20` a space).
/// `None` for another scheme, a remote host, a relative or empty path: the model is then told
/// that it has no resources folder.
pub fn resource_dir(uri: &str) -> Option<PathBuf> {
    let scheme = uri.get(..5)?;
    if !scheme.eq_ignore_ascii_case("file:") {
        return None;
    }
    let rest = &uri[5..];
    let path = match rest.strip_prefix("//") {
        Some(after) => {
            let slash = after.find('/')?;
            let host = &after[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return None;
            }
            &after[slash..]
        }
        None => rest,
    };
    if !path.starts_with('/') {
        return None;
    }
    let bytes: Vec<u8> = percent_encoding::percent_decode_str(path).collect();
    #[cfg(unix)]
    let path = {
        use std::os::unix::ffi::OsStringExt;
        PathBuf::from(std::ffi::OsString::from_vec(bytes))
    };
    #[cfg(not(unix))]
    let path = PathBuf::from(String::from_utf8(bytes).ok()?);
    Some(path)
}

#[cfg(test)]
mod tests {
    use super::resource_dir;
    use std::path::PathBuf;

    #[test]
    fn file_uris_in_their_three_spellings_and_escapes() {
        let want = Some(PathBuf::from("/tmp/a b/résumé/resources/"));
        for uri in [
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9/resources/",
            "file://localhost/tmp/a%20b/r%C3%A9sum%C3%A9/resources/",
            "FILE:/tmp/a%20b/r%C3%A9sum%C3%A9/resources/",
        ] {
            assert_eq!(resource_dir(uri), want, "{uri}");
        }
        for uri in [
            "",
            "(none)",
            "http://example.org/resources",
            "file://server/share/resources",
            "file:relative/resources",
            "/tmp/resources",
        ] {
            assert_eq!(resource_dir(uri), None, "{uri}");
        }
    }
}

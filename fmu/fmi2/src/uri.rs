//! fmuResourceLocation: a `file:` URI (FMI 2.0 §2.1.5) to a local folder.

use std::path::PathBuf;

/// Converts `file:///abs/path`, `file:/abs/path` or `file://localhost/abs/path` (percent-encoded)
/// to a path. Other schemes and malformed escapes are an error.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = if let Some(rest) = uri.strip_prefix("file://localhost/") {
        format!("/{rest}")
    } else if let Some(rest) = uri.strip_prefix("file:///") {
        format!("/{rest}")
    } else if let Some(rest) = uri.strip_prefix("file:/") {
        if rest.starts_with('/') {
            return Err(format!("fmuResourceLocation \"{uri}\": a host name is not supported"));
        }
        format!("/{rest}")
    } else {
        return Err(format!("fmuResourceLocation \"{uri}\": not a file: URI"));
    };
    percent_decode(&rest)
        .map(PathBuf::from)
        .map_err(|e| format!("fmuResourceLocation \"{uri}\": {e}"))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).ok_or("truncated percent escape")?;
            let hex = std::str::from_utf8(hex).map_err(|_| "invalid percent escape")?;
            out.push(
                u8::from_str_radix(hex, 16)
                    .map_err(|_| format!("invalid percent escape %{hex}"))?,
            );
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "escapes decode to invalid UTF-8".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_both_forms_and_decodes() {
        assert_eq!(
            resource_path("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(resource_path("file:/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_path("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
    }

    #[test]
    fn rejects_other_schemes_and_bad_escapes() {
        assert!(resource_path("http://example/x").is_err());
        assert!(resource_path("file:///tmp/%zz").is_err());
        assert!(resource_path("file:///tmp/%2").is_err());
        assert!(resource_path("file://server/share").is_err());
    }
}

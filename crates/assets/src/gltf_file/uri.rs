//! The URIs a glTF file names its buffers and images by: `data:` URIs
//! (base64 inside the file) and relative references, percent-encoded.

/// Decodes standard base64 (RFC 4648 §4), with or without `=` padding.
pub(crate) fn decode_base64(text: &str) -> Result<Vec<u8>, String> {
    let text = text.trim_end_matches('=');
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 3);
    let mut accumulator: u32 = 0;
    let mut bits = 0;
    for (position, byte) in text.bytes().enumerate() {
        let value = match byte {
            b'A'..=b'Z' => byte - b'A',
            b'a'..=b'z' => byte - b'a' + 26,
            b'0'..=b'9' => byte - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => {
                return Err(format!(
                    "invalid base64: unexpected character {:?} at position {position}",
                    byte as char
                ));
            }
        };
        accumulator = (accumulator << 6) | u32::from(value);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((accumulator >> bits) as u8);
            accumulator &= (1 << bits) - 1;
        }
    }
    if bits == 6 {
        return Err("invalid base64: truncated (a lone final character)".into());
    }
    Ok(out)
}

/// The bytes of a `data:` URI; `None` if `uri` is not one.
pub(crate) fn decode_data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    let Some((header, payload)) = rest.split_once(',') else {
        return Some(Err("malformed data: URI (no comma)".into()));
    };
    Some(if header.ends_with(";base64") {
        decode_base64(payload)
    } else {
        percent_decode(payload).map(String::into_bytes)
    })
}

/// Decodes `%XX` escapes (RFC 3986) into a UTF-8 string.
pub(crate) fn percent_decode(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("invalid percent escape at position {i}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "percent escapes do not decode to UTF-8".into())
}

/// The scheme of an absolute URI (`http`, `file`), if `uri` has one. A
/// single letter followed by `:` counts as a Windows drive, not a scheme.
pub(crate) fn scheme(uri: &str) -> Option<&str> {
    let (scheme, _) = uri.split_once(':')?;
    let valid = scheme.len() > 1
        && scheme.starts_with(|c: char| c.is_ascii_alphabetic())
        && scheme
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'));
    valid.then_some(scheme)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_the_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("Zg==", "f"),
            ("Zm8=", "fo"),
            ("Zm9v", "foo"),
            ("Zm9vYg==", "foob"),
            ("Zm9vYmE=", "fooba"),
            ("Zm9vYmFy", "foobar"),
            ("Zm9vYmE", "fooba"),
        ];
        for (encoded, decoded) in cases {
            assert_eq!(
                decode_base64(encoded).unwrap(),
                decoded.as_bytes(),
                "{encoded}"
            );
        }
        assert!(decode_base64("Zm9v!").unwrap_err().contains("position 4"));
        assert!(decode_base64("Zm9vY").unwrap_err().contains("truncated"));
    }

    #[test]
    fn uris_decode_and_schemes_are_recognized() {
        assert_eq!(
            decode_data_uri("data:application/octet-stream;base64,AAEC")
                .unwrap()
                .unwrap(),
            [0, 1, 2]
        );
        assert!(decode_data_uri("buffer.bin").is_none());
        assert!(decode_data_uri("data:abc").unwrap().is_err());
        assert_eq!(percent_decode("my%20buffer.bin").unwrap(), "my buffer.bin");
        assert!(percent_decode("bad%2").is_err());
        assert_eq!(scheme("http://x/y.bin"), Some("http"));
        assert_eq!(scheme("file:///x"), Some("file"));
        assert_eq!(scheme("C:/x.bin"), None);
        assert_eq!(scheme("buffers/x.bin"), None);
    }
}

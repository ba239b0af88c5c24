//! toml and serde error messages rewritten for people: keys named, tables
//! named, Rust type names replaced by what to write.

use super::schema::TABLES;

/// The words between backticks in `text`, in order.
fn backticked(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// The table whose key set is exactly `keys`.
fn table_with_keys(keys: &[&str]) -> Option<&'static str> {
    TABLES.iter().find_map(|(table, expected)| {
        let same = expected.len() == keys.len() && expected.iter().all(|k| keys.contains(k));
        same.then_some(*table)
    })
}

/// Replaces serde's Rust-flavoured expectations with the scene format's.
fn plain(message: &str) -> String {
    message
        .replace("expected f32", "expected a number")
        .replace("expected f64", "expected a number")
        .replace("expected u32", "expected a whole number ≥ 0")
        .replace("expected a sequence", "expected an array")
        .replace("expected a boolean", "expected true or false")
}

/// The key whose value starts at byte `start` of `text`, if it can be found
/// by looking back from the value (past an enclosing array) to `key =`.
pub(crate) fn key_before(text: &str, start: usize) -> Option<String> {
    let bytes = text.as_bytes();
    let mut i = start.min(bytes.len());
    // Inside an array? Step back to its opening bracket.
    let mut depth = 0i32;
    let mut j = i;
    let limit = i.saturating_sub(4096);
    while j > limit {
        j -= 1;
        match bytes[j] {
            b']' => depth += 1,
            b'[' if depth == 0 => {
                i = j;
                break;
            }
            b'[' => depth -= 1,
            b'=' if depth == 0 => break,
            _ => {}
        }
    }
    let before = text.get(..i)?.trim_end();
    let before = before.strip_suffix('=')?.trim_end();
    let key_start = before
        .char_indices()
        .rev()
        .find(|&(_, c)| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '"')))
        .map_or(0, |(k, c)| k + c.len_utf8());
    let key = before[key_start..].trim_matches('"');
    (!key.is_empty()).then(|| key.to_owned())
}

/// A readable message for a toml deserialization error; `spanned` is the
/// text the error's span covers, `key` the key of the value at fault.
pub(crate) fn rewrite(message: &str, spanned: &str, key: Option<&str>) -> String {
    let for_key = key.map(|k| format!(" for \"{k}\"")).unwrap_or_default();
    if let Some(rest) = message.strip_prefix("unknown field ") {
        let words = backticked(rest);
        let (unknown, expected) = words.split_first().map_or(("", &[][..]), |(u, e)| (*u, e));
        let table = table_with_keys(expected)
            .map(|t| format!(" in {t}"))
            .unwrap_or_default();
        return format!(
            "unknown key \"{unknown}\"{table} (expected one of: {})",
            expected.join(", ")
        );
    }
    if message.starts_with("missing field ") {
        let missing = backticked(message).first().copied().unwrap_or("");
        let table = spanned.trim();
        let place = if table.starts_with('[') {
            format!(" in {table}")
        } else {
            String::new()
        };
        return format!("missing required key \"{missing}\"{place}");
    }
    if message.starts_with("unknown variant ") {
        let words = backticked(message);
        let (unknown, expected) = words.split_first().map_or(("", &[][..]), |(u, e)| (*u, e));
        return format!(
            "unknown value \"{unknown}\"{for_key} (expected one of: {})",
            expected.join(", ")
        );
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        return format!("wrong type{for_key}: found {}", plain(rest));
    }
    if let Some(rest) = message.strip_prefix("invalid value: ") {
        return format!("invalid value{for_key}: {}", plain(rest));
    }
    if let Some(rest) = message.strip_prefix("invalid length ") {
        return format!("wrong number of values{for_key}: {rest}").replacen(
            ", expected",
            " given, expected",
            1,
        );
    }
    match key {
        Some(k) if !message.contains(k) => format!("\"{k}\": {}", plain(message)),
        _ => plain(message),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_found_before_values_and_inside_arrays() {
        let text =
            "radius = \"big\"\neye = [1, \"x\", 3]\nmesh = { shape = \"cube\", size = true }\n";
        let at = |needle: &str| text.find(needle).unwrap();
        assert_eq!(key_before(text, at("\"big\"")).as_deref(), Some("radius"));
        assert_eq!(key_before(text, at("\"x\"")).as_deref(), Some("eye"));
        assert_eq!(key_before(text, at("true")).as_deref(), Some("size"));
        assert_eq!(key_before(text, 0), None);
        let accented = "é = \"x\"\nçé=1";
        assert_eq!(key_before(accented, accented.find('1').unwrap()), None);
    }

    #[test]
    fn serde_messages_become_scene_format_messages() {
        let cases = [
            (
                "unknown field `colour`, expected one of `ka`, `kd`, `ks`, `diffuse`, `specular`, `shininess`",
                "",
                None,
                "unknown key \"colour\" in [object.material] (expected one of: ka, kd, ks, diffuse, specular, shininess)",
            ),
            (
                "missing field `kind`",
                "[[light]]",
                None,
                "missing required key \"kind\" in [[light]]",
            ),
            (
                "unknown variant `laser`, expected one of `directional`, `point`, `spot`",
                "",
                Some("kind"),
                "unknown value \"laser\" for \"kind\" (expected one of: directional, point, spot)",
            ),
            (
                "invalid type: string \"big\", expected f32",
                "",
                Some("radius"),
                "wrong type for \"radius\": found string \"big\", expected a number",
            ),
            (
                "invalid value: integer `-3`, expected u32",
                "",
                Some("width"),
                "invalid value for \"width\": integer `-3`, expected a whole number ≥ 0",
            ),
            (
                "invalid length 2, expected an array of three numbers [x, y, z]",
                "",
                Some("eye"),
                "wrong number of values for \"eye\": 2 given, expected an array of three numbers [x, y, z]",
            ),
        ];
        for (message, spanned, key, expected) in cases {
            assert_eq!(rewrite(message, spanned, key), expected);
        }
    }
}

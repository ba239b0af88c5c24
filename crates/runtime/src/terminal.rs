//! Text bound for a terminal, made safe to print as one line.
//!
//! Messages echo what a user's files hold — keys, values, paths, file
//! names — and a file can hold anything: a newline that splits an error
//! over lines, an ANSI escape that recolours or clears the terminal, a
//! NUL, a carriage return that overwrites what came before, or a Unicode
//! bidirectional override that makes a line read differently from what
//! it holds. [`one_line`] escapes all of them, so that every message
//! Umbra prints is exactly one line of visible text.

use std::borrow::Cow;
use std::fmt::Write as _;

/// `text` with every control character escaped: `\n`, `\r`, `\t` and
/// `\0` by name, any other C0 or C1 control, DEL and the Unicode
/// bidirectional and line/paragraph-separator characters as `\u{…}`.
/// Text without them is returned as it is, without a copy.
pub fn one_line(text: &str) -> Cow<'_, str> {
    if !text.chars().any(needs_escape) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\0' => out.push_str("\\0"),
            c if needs_escape(c) => {
                // Writing to a String cannot fail.
                let _ = write!(out, "\\u{{{:x}}}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// Whether `c` could move the cursor, change the terminal's state or
/// reorder the text around it.
fn needs_escape(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            // Line and paragraph separators.
            '\u{2028}' | '\u{2029}'
            // Bidirectional embeddings, overrides and isolates.
            | '\u{202a}'..='\u{202e}'
            | '\u{2066}'..='\u{2069}'
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_text_is_borrowed_unchanged() {
        let text = "scene.toml:3: unknown key \"colour\" — did you mean \"color\"?";
        assert!(matches!(one_line(text), Cow::Borrowed(t) if t == text));
    }

    #[test]
    fn every_control_character_becomes_visible_text() {
        let cases = [
            ("a\nb", "a\\nb"),
            ("a\r\nb", "a\\r\\nb"),
            ("tab\there", "tab\\there"),
            ("nul\0end", "nul\\0end"),
            ("\u{1b}[2Jcleared", "\\u{1b}[2Jcleared"),
            ("del\u{7f}", "del\\u{7f}"),
            ("c1\u{9b}31m", "c1\\u{9b}31m"),
            ("bidi\u{202e}txt.exe", "bidi\\u{202e}txt.exe"),
            ("iso\u{2066}late", "iso\\u{2066}late"),
            ("line\u{2028}sep", "line\\u{2028}sep"),
        ];
        for (raw, escaped) in cases {
            assert_eq!(one_line(raw), escaped, "{raw:?}");
        }
    }

    #[test]
    fn every_code_point_is_kept_or_escaped_to_itself() {
        // Every code point up to the end of the bidi block, between two
        // letters: kept as it is, or turned into an escape of visible
        // ASCII that names exactly that code point.
        for c in (0u32..0x2070).filter_map(char::from_u32) {
            let raw = format!("a{c}b");
            let out = one_line(&raw);
            let escape = out
                .strip_prefix('a')
                .and_then(|o| o.strip_suffix('b'))
                .unwrap();
            if !needs_escape(c) {
                assert_eq!(escape, c.to_string());
                continue;
            }
            assert!(
                escape.chars().all(|e| e.is_ascii_graphic()),
                "{c:?} -> {escape}"
            );
            let back = match escape {
                "\\n" => '\n',
                "\\r" => '\r',
                "\\t" => '\t',
                "\\0" => '\0',
                _ => {
                    let hex = escape
                        .strip_prefix("\\u{")
                        .and_then(|h| h.strip_suffix('}'));
                    char::from_u32(u32::from_str_radix(hex.unwrap(), 16).unwrap()).unwrap()
                }
            };
            assert_eq!(back, c);
        }
    }
}

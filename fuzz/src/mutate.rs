//! Mutations: what turns a seed into a hostile input.
//!
//! Byte-level edits (flip a bit, set a byte to one that matters to a
//! parser, delete, duplicate or insert a run, splice in part of another
//! seed) find what the tokenizers miss; number edits (replace a number in
//! the text by an extreme: 0, −1, 1e39, NaN, 2³², a denormal) find what
//! the range checks miss, where byte edits would mostly give syntax
//! errors. Each input gets one to eight edits.

use rand::Rng;

use crate::corpus::{Corpus, Seed};
use crate::targets::Target;

/// An input to run: the seed it came from (whose path it takes) and its
/// bytes, or for the `cli` target the command's arguments.
#[derive(Debug, Clone)]
pub struct Input {
    /// The seed it was made from.
    pub seed: Seed,
    /// The mutated bytes, written in the seed's place.
    pub bytes: Vec<u8>,
    /// The `umbra` arguments (the `cli` target only).
    pub args: Vec<String>,
}

/// Bytes that change how a scene, OBJ or JSON parser reads what follows.
const SPECIAL_BYTES: &[u8] = b"\0\n\r\t \"'[]{}=,.:#/\\-+0123456789eEfvn\xff\x80\x1b";

/// Numbers that sit on or past an edge of some range.
const EXTREME_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "3",
    "0.5",
    "1e-45",
    "1e-38",
    "1e30",
    "3.5e38",
    "1e39",
    "-1e39",
    "1e308",
    "nan",
    "inf",
    "-inf",
    "65535",
    "65536",
    "4096",
    "4097",
    "8192",
    "8193",
    "16777216",
    "2147483647",
    "2147483648",
    "4294967295",
    "4294967296",
    "18446744073709551616",
    "99999999999999999999",
    "1024",
    "1025",
];

/// A fresh input for `target` from one of its seeds.
pub fn input_for(target: Target, corpus: &Corpus, rng: &mut impl Rng) -> Input {
    let seeds = match target {
        Target::Scene | Target::Cli => &corpus.scenes,
        Target::Obj => &corpus.objs,
        Target::Gltf => &corpus.gltfs,
        Target::Glb => &corpus.glbs,
    };
    let seed = seeds[rng.random_range(0..seeds.len())].clone();
    let mut bytes = seed.bytes.clone();
    let args = if target == Target::Cli {
        cli_args(&seed, rng)
    } else {
        // Few edits most of the time, so that most inputs still parse and
        // reach the checks past the parser; now and then many.
        let edits = if rng.random_bool(0.7) {
            1
        } else {
            rng.random_range(2..=8)
        };
        match target {
            Target::Glb => mutate_glb(&mut bytes, edits, seeds, rng),
            _ => {
                for _ in 0..edits {
                    mutate(&mut bytes, seeds, rng);
                }
            }
        }
        Vec::new()
    };
    Input { seed, bytes, args }
}

/// Edits a GLB file as its structure allows, most of the time: the JSON
/// chunk as text and the binary chunk by bit flips, then the container
/// rebuilt with the right lengths (else every edit would only break the
/// header). Now and then, plain byte edits of the whole file.
fn mutate_glb(bytes: &mut Vec<u8>, edits: usize, others: &[Seed], rng: &mut impl Rng) {
    let Some((mut json, mut bin)) = split_glb(bytes).filter(|_| rng.random_bool(0.9)) else {
        for _ in 0..edits {
            mutate(bytes, others, rng);
        }
        return;
    };
    for _ in 0..edits {
        if bin.is_empty() || rng.random_bool(0.8) {
            mutate(&mut json, &[], rng);
        } else {
            let i = rng.random_range(0..bin.len());
            bin[i] ^= 1 << rng.random_range(0..8);
        }
    }
    *bytes = build_glb(&json, &bin);
}

/// The JSON and BIN chunks of a GLB file, if it is one.
fn split_glb(bytes: &[u8]) -> Option<(Vec<u8>, Vec<u8>)> {
    let u32_at = |at: usize| -> Option<usize> {
        let word: [u8; 4] = bytes.get(at..at + 4)?.try_into().ok()?;
        Some(u32::from_le_bytes(word) as usize)
    };
    if bytes.get(..4)? != b"glTF" {
        return None;
    }
    let json_len = u32_at(12)?;
    let json = bytes.get(20..20 + json_len)?.to_vec();
    let bin = match u32_at(20 + json_len) {
        Some(bin_len) => bytes.get(28 + json_len..28 + json_len + bin_len)?.to_vec(),
        None => Vec::new(),
    };
    Some((json, bin))
}

/// A GLB file of `json` (padded with spaces) and `bin` (with zeros).
fn build_glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let (json_len, bin_len) = (pad(json.len()), pad(bin.len()));
    let total = 12 + 8 + json_len + if bin.is_empty() { 0 } else { 8 + bin_len };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.resize(20 + json_len, b' ');
    if !bin.is_empty() {
        out.extend_from_slice(&(bin_len as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(bin);
        out.resize(total, 0);
    }
    out
}

/// One edit of `bytes`; `others` are the seeds to splice from (none: no
/// splicing). Half of the edits replace a number.
fn mutate(bytes: &mut Vec<u8>, others: &[Seed], rng: &mut impl Rng) {
    let len = bytes.len();
    let at = |rng: &mut dyn rand::RngCore| {
        if len == 0 {
            0
        } else {
            rng.random_range(0..len)
        }
    };
    match rng.random_range(0..14) {
        0 if len > 0 => {
            let i = at(rng);
            bytes[i] ^= 1 << rng.random_range(0..8);
        }
        1 if len > 0 => {
            let i = at(rng);
            bytes[i] = SPECIAL_BYTES[rng.random_range(0..SPECIAL_BYTES.len())];
        }
        2 if len > 0 => {
            let i = at(rng);
            let n = rng.random_range(1..=(len - i).min(64));
            bytes.drain(i..i + n);
        }
        3 if len > 0 => {
            let i = at(rng);
            let n = rng.random_range(1..=(len - i).min(256));
            let run: Vec<u8> = bytes[i..i + n].to_vec();
            let times = rng.random_range(1..=16);
            for _ in 0..times {
                bytes.splice(i..i, run.iter().copied());
            }
        }
        4 => {
            let i = at(rng);
            let n = rng.random_range(1..=16);
            let run: Vec<u8> = (0..n).map(|_| rng.random()).collect();
            bytes.splice(i..i, run);
        }
        5 if !others.is_empty() => {
            let other = &others[rng.random_range(0..others.len())].bytes;
            if !other.is_empty() {
                let from = rng.random_range(0..other.len());
                let n = rng.random_range(1..=(other.len() - from).min(512));
                let i = at(rng);
                bytes.splice(i..i, other[from..from + n].iter().copied());
            }
        }
        _ => replace_number(bytes, rng),
    }
}

/// Replaces one ASCII number of `bytes` (a run of digits, with its sign,
/// point and exponent) by an extreme one; nothing if it holds none.
fn replace_number(bytes: &mut Vec<u8>, rng: &mut impl Rng) {
    // A number starts at a digit that does not continue one: not after a
    // digit, a point, an exponent's `e` or its sign.
    let continues = |i: usize| {
        let before = |k: usize| i.checked_sub(k).map(|j| bytes[j]);
        matches!(before(1), Some(b'0'..=b'9' | b'.' | b'e' | b'E'))
            || (matches!(before(1), Some(b'-' | b'+')) && matches!(before(2), Some(b'e' | b'E')))
    };
    let starts: Vec<usize> = (0..bytes.len())
        .filter(|&i| bytes[i].is_ascii_digit() && !continues(i))
        .collect();
    if starts.is_empty() {
        return;
    }
    let mut start = starts[rng.random_range(0..starts.len())];
    if start > 0 && (bytes[start - 1] == b'-' || bytes[start - 1] == b'+') {
        start -= 1;
    }
    let mut end = start + 1;
    while end < bytes.len() && (bytes[end].is_ascii_digit() || b".eE-+".contains(&bytes[end])) {
        end += 1;
    }
    let number = EXTREME_NUMBERS[rng.random_range(0..EXTREME_NUMBERS.len())];
    bytes.splice(start..end, number.bytes());
}

/// Flags of `umbra render` and `umbra info` and the values worth trying.
const FLAGS: &[(&str, &[&str])] = &[
    ("--width", &["0", "1", "-1", "7", "8192", "8193", "x", ""]),
    ("--height", &["0", "1", "-5", "9", "99999999999"]),
    ("--threads", &["0", "1", "2", "256", "257", "100000", "-1"]),
    ("--shading", &["flat", "gouraud", "phong", "toon", "-x", ""]),
    (
        "--shadows",
        &["scene", "off", "hard", "pcf", "soft", "none"],
    ),
    ("--shadow-map-size", &["16", "15", "64", "4097", "-1"]),
    ("--pcss-taps", &["1", "2", "48", "49"]),
    (
        "--view",
        &[
            "color",
            "depth",
            "normals",
            "overdraw",
            "shadow-mask",
            "light-count",
            "x",
        ],
    ),
    ("--encoding", &["srgb", "linear", "hdr"]),
    ("--interpolation", &["perspective", "affine", "cubic"]),
    ("--kernel", &["simd", "scalar", "gpu"]),
    ("--prepass", &["auto", "on", "off", "maybe"]),
    (
        "--memory-limit",
        &["16M", "15M", "64M", "1G", "1.5G", "-1G", "lots", "1e400"],
    ),
    (
        "--stats",
        &["stats.json", "out.png", "./out.png", "missing/s.json", ""],
    ),
    ("--exhaustive", &[]),
    ("--allow-outside-paths", &[]),
    ("--bogus", &[]),
    ("-o", &["out.png", "-out.png", "missing/out.png", ""]),
];

/// Arguments for `umbra`: `render` or `info` of `seed`, with up to five
/// flags, some with bad values, and always a small image (unless a flag
/// given later says otherwise, which then must be refused or bounded).
fn cli_args(seed: &Seed, rng: &mut impl Rng) -> Vec<String> {
    let render = rng.random_bool(0.8);
    let mut args: Vec<String> = vec![if render { "render" } else { "info" }.into()];
    args.push(seed.path.display().to_string());
    if render {
        args.extend(["--width", "24", "--height", "16", "-o", "out.png"].map(String::from));
    }
    for _ in 0..rng.random_range(0..=5) {
        let (flag, values) = FLAGS[rng.random_range(0..FLAGS.len())];
        args.push(flag.into());
        if !values.is_empty() {
            // A flag's value, or now and then another flag in its place.
            if rng.random_bool(0.1) {
                args.push(FLAGS[rng.random_range(0..FLAGS.len())].0.into());
            } else {
                args.push(values[rng.random_range(0..values.len())].into());
            }
        }
    }
    args
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_xorshift::XorShiftRng;

    use super::*;

    #[test]
    fn a_rebuilt_glb_splits_back_into_its_padded_chunks() {
        let glb = build_glb(b"{\"asset\":1}", &[1, 2, 3, 4, 5]);
        assert_eq!(glb.len() % 4, 0);
        let (json, bin) = split_glb(&glb).unwrap();
        assert_eq!(json, b"{\"asset\":1} ");
        assert_eq!(bin, [1, 2, 3, 4, 5, 0, 0, 0]);
        assert_eq!(build_glb(&json, &bin), glb);
        assert!(split_glb(b"glTF\x02\0\0\0").is_none());
        assert!(split_glb(b"not a glb at all, not at all").is_none());
    }

    #[test]
    fn numbers_are_replaced_whole_with_their_sign() {
        let mut rng = XorShiftRng::seed_from_u64(7);
        for _ in 0..50 {
            let mut text = b"size = -12.5e3\n".to_vec();
            replace_number(&mut text, &mut rng);
            let text = String::from_utf8(text).unwrap();
            let value = text
                .strip_prefix("size = ")
                .and_then(|t| t.strip_suffix('\n'))
                .unwrap();
            assert!(EXTREME_NUMBERS.contains(&value), "{text:?}");
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_inputs() {
        let corpus = Corpus {
            scenes: vec![Seed {
                path: "a.toml".into(),
                bytes: b"[[object]]\nmesh = { shape = \"sphere\", segments = 12 }\n".to_vec(),
            }],
            ..Corpus::default()
        };
        let run = |seed| {
            let mut rng = XorShiftRng::seed_from_u64(seed);
            (0..20)
                .map(|_| input_for(Target::Scene, &corpus, &mut rng).bytes)
                .collect::<Vec<_>>()
        };
        assert_eq!(run(1), run(1));
        assert_ne!(run(1), run(2));
    }
}

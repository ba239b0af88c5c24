//! The binary glTF container (GLB): a 12-byte header, a JSON chunk and an
//! optional BIN chunk. Parsed here, with every length checked, rather than
//! by the gltf crate (whose parser trusts the header's length field).

/// The chunks of a GLB file.
#[derive(Debug)]
pub(crate) struct Glb<'a> {
    /// The JSON chunk.
    pub json: &'a [u8],
    /// The BIN chunk, if present.
    pub bin: Option<&'a [u8]>,
}

const MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn u32_at(data: &[u8], offset: usize) -> Option<u32> {
    let bytes = data.get(offset..offset.checked_add(4)?)?;
    Some(u32::from_le_bytes(bytes.try_into().ok()?))
}

/// Whether `data` starts like a GLB file.
pub(crate) fn is_glb(data: &[u8]) -> bool {
    data.starts_with(MAGIC)
}

/// Splits a GLB file into its chunks; the error says what is wrong with it.
pub(crate) fn parse(data: &[u8]) -> Result<Glb<'_>, String> {
    if data.is_empty() {
        return Err("empty file: not a binary glTF (GLB) file".into());
    }
    if !is_glb(data) {
        let shown: String = data
            .iter()
            .take(4)
            .map(|&b| {
                if b.is_ascii_graphic() {
                    (b as char).to_string()
                } else {
                    format!("\\x{b:02x}")
                }
            })
            .collect();
        return Err(format!(
            "not a binary glTF (GLB) file: it starts with \"{shown}\" instead of \"glTF\""
        ));
    }
    let (Some(version), Some(length)) = (u32_at(data, 4), u32_at(data, 8)) else {
        return Err(format!(
            "truncated GLB header: {} bytes, the header alone has 12",
            data.len()
        ));
    };
    if version != 2 {
        return Err(format!(
            "GLB version {version} is not supported (only glTF 2.0)"
        ));
    }
    let length = length as usize;
    if length < 20 {
        return Err(format!(
            "bad GLB header: it declares a total length of {length} bytes, too short for a JSON chunk"
        ));
    }
    if length > data.len() {
        return Err(format!(
            "truncated GLB file: the header declares {length} bytes, but the file has {}",
            data.len()
        ));
    }
    let data = &data[..length];
    let mut offset = 12;
    let mut json = None;
    let mut bin = None;
    let mut index = 0;
    while offset < data.len() {
        let (Some(chunk_length), Some(chunk_type)) =
            (u32_at(data, offset), u32_at(data, offset + 4))
        else {
            return Err(format!(
                "truncated GLB chunk header {index} at byte {offset}"
            ));
        };
        let start = offset + 8;
        let end = start
            .checked_add(chunk_length as usize)
            .filter(|&end| end <= data.len())
            .ok_or_else(|| {
                format!(
                    "GLB chunk {index} declares {chunk_length} bytes, but only {} remain",
                    data.len() - start.min(data.len())
                )
            })?;
        let chunk = &data[start..end];
        match (index, chunk_type) {
            (0, CHUNK_JSON) => json = Some(chunk),
            (0, _) => return Err("bad GLB file: the first chunk is not JSON".into()),
            (1, CHUNK_BIN) => bin = Some(chunk),
            // Other chunks are reserved; readers must ignore them.
            _ => {}
        }
        // Chunks are 4-byte aligned; tolerate writers that forget the padding.
        offset = end.saturating_add(3) & !3;
        index += 1;
    }
    let json = json.ok_or("bad GLB file: no JSON chunk")?;
    Ok(Glb { json, bin })
}

/// Builds a GLB file from a JSON document and a binary buffer (used by tests
/// and by anyone who wants to write one).
#[cfg(test)]
pub(crate) fn build(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| (4 - n % 4) % 4;
    let json_length = json.len() + pad(json.len());
    let bin_length = bin.len() + pad(bin.len());
    let total = 12 + 8 + json_length + if bin.is_empty() { 0 } else { 8 + bin_length };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_length as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_JSON.to_le_bytes());
    out.extend_from_slice(json);
    out.extend(std::iter::repeat_n(b' ', pad(json.len())));
    if !bin.is_empty() {
        out.extend_from_slice(&(bin_length as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
        out.extend_from_slice(bin);
        out.extend(std::iter::repeat_n(0, pad(bin.len())));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_well_formed_glb_splits_into_json_and_bin() {
        let file = build(b"{\"asset\":{}}", &[1, 2, 3]);
        let glb = parse(&file).unwrap();
        assert!(glb.json.starts_with(b"{\"asset\":{}}"));
        assert_eq!(&glb.bin.unwrap()[..3], &[1, 2, 3]);
    }

    #[test]
    fn broken_glb_files_say_what_is_wrong() {
        let good = build(b"{}", &[0; 8]);
        let mut version_3 = good.clone();
        version_3[4] = 3;
        let mut short_length = good.clone();
        short_length[8..12].copy_from_slice(&4u32.to_le_bytes());
        let mut long_length = good.clone();
        long_length[8..12].copy_from_slice(&1000u32.to_le_bytes());
        let mut huge_chunk = good.clone();
        huge_chunk[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        let mut bin_first = good.clone();
        bin_first[16..20].copy_from_slice(&CHUNK_BIN.to_le_bytes());
        let cases: [(&[u8], &str); 8] = [
            (b"", "empty file"),
            (b"\x89PNG\r\n", "starts with \"\\x89PNG\""),
            (b"glTF\x02\x00", "truncated GLB header"),
            (&version_3, "version 3"),
            (&short_length, "total length of 4"),
            (&long_length, "declares 1000 bytes"),
            (&huge_chunk, "chunk 0 declares 4294967295 bytes"),
            (&bin_first, "first chunk is not JSON"),
        ];
        for (data, needle) in cases {
            let message = parse(data).unwrap_err();
            assert!(message.contains(needle), "{needle}: {message}");
        }
    }
}

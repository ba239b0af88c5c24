//! Reading accessors with every offset, stride and count checked against the
//! bytes that are really there, so that a malformed or hostile file is an
//! error, never a panic or a huge allocation.

use gltf::accessor::{DataType, Dimensions};

/// The most elements one accessor may have (2^24, about 16.7 million): more
/// than any mesh Umbra can draw interactively. Accessors backed by a buffer
/// view are further bounded by the bytes really there.
pub(crate) const MAX_ELEMENTS: usize = 1 << 24;

/// The most elements of an accessor without a buffer view (all zeros unless
/// sparse): such accessors cost memory without costing file size.
pub(crate) const MAX_UNBACKED_ELEMENTS: usize = 1 << 20;

fn component_size(ty: DataType) -> usize {
    match ty {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// One component, decoded (normalized integers per the glTF 2.0 spec,
/// §3.11 "Animations"/"Meshes": `max(c / (2^(n-1) - 1), -1)` and
/// `c / (2^n - 1)`).
fn decode(bytes: &[u8], ty: DataType, normalized: bool) -> f64 {
    let b = |i: usize| bytes.get(i).copied().unwrap_or(0);
    match ty {
        DataType::I8 => {
            let c = f64::from(b(0) as i8);
            if normalized { (c / 127.0).max(-1.0) } else { c }
        }
        DataType::U8 => {
            let c = f64::from(b(0));
            if normalized { c / 255.0 } else { c }
        }
        DataType::I16 => {
            let c = f64::from(i16::from_le_bytes([b(0), b(1)]));
            if normalized {
                (c / 32767.0).max(-1.0)
            } else {
                c
            }
        }
        DataType::U16 => {
            let c = f64::from(u16::from_le_bytes([b(0), b(1)]));
            if normalized { c / 65535.0 } else { c }
        }
        DataType::U32 => {
            let c = f64::from(u32::from_le_bytes([b(0), b(1), b(2), b(3)]));
            if normalized { c / 4_294_967_295.0 } else { c }
        }
        DataType::F32 => f64::from(f32::from_le_bytes([b(0), b(1), b(2), b(3)])),
    }
}

/// Components per element of the dimensions we read (matrices are not).
fn components(dims: Dimensions) -> Option<usize> {
    match dims {
        Dimensions::Scalar => Some(1),
        Dimensions::Vec2 => Some(2),
        Dimensions::Vec3 => Some(3),
        Dimensions::Vec4 => Some(4),
        Dimensions::Mat2 | Dimensions::Mat3 | Dimensions::Mat4 => None,
    }
}

/// The bytes of a buffer view.
fn view_bytes<'b>(
    view: &gltf::buffer::View<'_>,
    buffers: &'b [Vec<u8>],
) -> Result<&'b [u8], String> {
    let buffer_index = view.buffer().index();
    let buffer = buffers.get(buffer_index).ok_or_else(|| {
        format!(
            "buffer view {} uses missing buffer {buffer_index}",
            view.index()
        )
    })?;
    let start = view.offset();
    start
        .checked_add(view.length())
        .and_then(|end| buffer.get(start..end))
        .ok_or_else(|| {
            format!(
                "buffer view {} (bytes {start}..{}) runs past the end of buffer {buffer_index} ({} bytes)",
                view.index(),
                start.saturating_add(view.length()),
                buffer.len()
            )
        })
}

/// `count` elements of `element_size` bytes, `stride` apart from `offset`
/// in `bytes`, or an error naming what does not fit.
fn elements<'b>(
    bytes: &'b [u8],
    offset: usize,
    stride: usize,
    element_size: usize,
    count: usize,
    what: &str,
) -> Result<impl Iterator<Item = &'b [u8]> + 'b, String> {
    if count > 0 {
        let needed = (count - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(offset))
            .and_then(|n| n.checked_add(element_size));
        match needed {
            Some(needed) if needed <= bytes.len() => {}
            _ => {
                return Err(format!(
                    "{what} declares {count} elements of {element_size} bytes (stride {stride}, offset {offset}), which need {} bytes, but its buffer view has {}",
                    needed.map_or_else(|| "more than 2^64".to_owned(), |n| n.to_string()),
                    bytes.len()
                ));
            }
        }
    }
    Ok((0..count).map(move |i| &bytes[offset + i * stride..offset + i * stride + element_size]))
}

/// All components of an accessor as `f64`, `components` per element,
/// sparse substitutions applied. `what` names it in errors.
pub(crate) fn read(
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
    expected_components: usize,
    what: &str,
) -> Result<Vec<f64>, String> {
    let what = format!("{what} (accessor {})", accessor.index());
    let n = components(accessor.dimensions())
        .filter(|&n| n == expected_components)
        .ok_or_else(|| {
            format!(
                "{what} has type {:?}, expected {} components",
                accessor.dimensions(),
                expected_components
            )
        })?;
    let count = accessor.count();
    if count > MAX_ELEMENTS {
        return Err(format!(
            "{what} declares {count} elements, more than the {MAX_ELEMENTS} Umbra reads"
        ));
    }
    let ty = accessor.data_type();
    let normalized = accessor.normalized();
    let size = component_size(ty);
    let element_size = size * n;
    let mut values = Vec::new();
    match accessor.view() {
        Some(view) => {
            let bytes = view_bytes(&view, buffers)?;
            let stride = view.stride().unwrap_or(element_size);
            if stride < element_size {
                return Err(format!(
                    "{what}: byteStride {stride} is smaller than one element ({element_size} bytes)"
                ));
            }
            let elements = elements(bytes, accessor.offset(), stride, element_size, count, &what)?;
            // Only now that the bytes are known to be there.
            values.reserve_exact(count * n);
            for element in elements {
                values.extend((0..n).map(|c| decode(&element[c * size..], ty, normalized)));
            }
        }
        None if count > MAX_UNBACKED_ELEMENTS => {
            return Err(format!(
                "{what} declares {count} elements without a buffer view, more than the {MAX_UNBACKED_ELEMENTS} Umbra fills with zeros"
            ));
        }
        None => values.resize(count * n, 0.0),
    }
    if let Some(sparse) = accessor.sparse() {
        let sparse_count = sparse.count();
        if sparse_count > count {
            return Err(format!(
                "{what}: {sparse_count} sparse substitutions for {count} elements"
            ));
        }
        let indices = sparse.indices();
        let index_type = match indices.index_type() {
            gltf::accessor::sparse::IndexType::U8 => DataType::U8,
            gltf::accessor::sparse::IndexType::U16 => DataType::U16,
            gltf::accessor::sparse::IndexType::U32 => DataType::U32,
        };
        let index_size = component_size(index_type);
        let index_bytes = view_bytes(&indices.view(), buffers)?;
        let value_bytes = view_bytes(&sparse.values().view(), buffers)?;
        let sparse_what = format!("{what} sparse indices");
        let slots = elements(
            index_bytes,
            indices.offset(),
            index_size,
            index_size,
            sparse_count,
            &sparse_what,
        )?;
        let sparse_what = format!("{what} sparse values");
        let substitutes = elements(
            value_bytes,
            sparse.values().offset(),
            element_size,
            element_size,
            sparse_count,
            &sparse_what,
        )?;
        for (slot, substitute) in slots.zip(substitutes) {
            let index = decode(slot, index_type, false) as usize;
            if index >= count {
                return Err(format!(
                    "{what}: sparse index {index} is out of range for {count} elements"
                ));
            }
            for c in 0..n {
                values[index * n + c] = decode(&substitute[c * size..], ty, normalized);
            }
        }
    }
    Ok(values)
}

/// An index accessor as `u32`s (unsigned integer types only).
pub(crate) fn read_indices(
    accessor: &gltf::Accessor<'_>,
    buffers: &[Vec<u8>],
    what: &str,
) -> Result<Vec<u32>, String> {
    if !matches!(
        accessor.data_type(),
        DataType::U8 | DataType::U16 | DataType::U32
    ) || accessor.normalized()
    {
        return Err(format!(
            "{what} (accessor {}) has component type {:?}; indices must be unsigned integers",
            accessor.index(),
            accessor.data_type()
        ));
    }
    // Every u32 is exact in f64.
    Ok(read(accessor, buffers, 1, what)?
        .into_iter()
        .map(|v| v as u32)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A document over one buffer, with the given accessors and views.
    fn document(buffer_length: usize, views: &str, accessors: &str) -> gltf::Document {
        let json = format!(
            r#"{{"asset": {{"version": "2.0"}}, "buffers": [{{"byteLength": {buffer_length}}}],
                "bufferViews": [{views}], "accessors": [{accessors}]}}"#
        );
        gltf::Document::from_json(gltf::json::Root::from_slice(json.as_bytes()).unwrap()).unwrap()
    }

    fn floats(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    #[test]
    fn strided_normalized_and_sparse_accessors_read_what_the_spec_says() {
        // Two interleaved vertices: position (3 f32) then two normalized u8s and padding.
        let mut bytes = Vec::new();
        for (p, uv) in [([1.0, 2.0, 3.0], [0u8, 255]), ([4.0, 5.0, 6.0], [51, 102])] {
            bytes.extend(floats(&p));
            bytes.extend([uv[0], uv[1], 0, 0]);
        }
        let sparse_start = bytes.len();
        bytes.extend(1u16.to_le_bytes()); // sparse index 1
        bytes.extend([0, 0]);
        bytes.extend(floats(&[7.0, 8.0, 9.0]));
        let doc = document(
            bytes.len(),
            &format!(
                r#"{{"buffer": 0, "byteLength": 32, "byteStride": 16}},
                   {{"buffer": 0, "byteOffset": {sparse_start}, "byteLength": 4}},
                   {{"buffer": 0, "byteOffset": {}, "byteLength": 12}}"#,
                sparse_start + 4
            ),
            r#"{"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"},
               {"bufferView": 0, "byteOffset": 12, "componentType": 5121, "normalized": true, "count": 2, "type": "VEC2"},
               {"componentType": 5126, "count": 3, "type": "VEC3",
                "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
                           "values": {"bufferView": 2}}}"#,
        );
        let buffers = vec![bytes];
        let accessors: Vec<_> = doc.accessors().collect();
        assert_eq!(
            read(&accessors[0], &buffers, 3, "POSITION").unwrap(),
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        );
        assert_eq!(
            read(&accessors[1], &buffers, 2, "TEXCOORD_0").unwrap(),
            [0.0, 1.0, 0.2, 0.4]
        );
        assert_eq!(
            read(&accessors[2], &buffers, 3, "POSITION").unwrap(),
            [0.0, 0.0, 0.0, 7.0, 8.0, 9.0, 0.0, 0.0, 0.0]
        );
        assert!(
            read(&accessors[0], &buffers, 2, "TEXCOORD_0")
                .unwrap_err()
                .contains("Vec3")
        );
        assert!(
            read_indices(&accessors[0], &buffers, "indices")
                .unwrap_err()
                .contains("unsigned")
        );
    }

    #[test]
    fn accessors_that_do_not_fit_their_bytes_are_errors() {
        let cases = [
            // More elements than the view holds.
            (
                r#"{"buffer": 0, "byteLength": 24}"#,
                r#"{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}"#,
                "need 36 bytes, but its buffer view has 24",
            ),
            // An offset that pushes the last element out.
            (
                r#"{"buffer": 0, "byteLength": 24}"#,
                r#"{"bufferView": 0, "byteOffset": 4, "componentType": 5126, "count": 2, "type": "VEC3"}"#,
                "need 28 bytes",
            ),
            // A view past the end of its buffer.
            (
                r#"{"buffer": 0, "byteOffset": 16, "byteLength": 24}"#,
                r#"{"bufferView": 0, "componentType": 5126, "count": 1, "type": "VEC3"}"#,
                "runs past the end of buffer 0 (24 bytes)",
            ),
            // A count far beyond any limit.
            (
                r#"{"buffer": 0, "byteLength": 24}"#,
                r#"{"bufferView": 0, "componentType": 5126, "count": 4000000000, "type": "VEC3"}"#,
                "declares 4000000000 elements",
            ),
            // Zeros without a view, too many to fill.
            (
                r#"{"buffer": 0, "byteLength": 24}"#,
                r#"{"componentType": 5126, "count": 2000000, "type": "VEC3", "sparse": {"count": 1,
                    "indices": {"bufferView": 0, "componentType": 5123}, "values": {"bufferView": 0}}}"#,
                "without a buffer view",
            ),
        ];
        for (view, accessor, needle) in cases {
            let doc = document(24, view, accessor);
            let accessor = doc.accessors().next().unwrap();
            let message = read(&accessor, &[vec![0; 24]], 3, "POSITION").unwrap_err();
            assert!(message.contains(needle), "{message}");
        }
    }
}

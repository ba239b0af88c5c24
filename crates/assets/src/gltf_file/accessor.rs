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

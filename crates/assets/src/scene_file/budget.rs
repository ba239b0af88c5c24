//! The scene's meshes against the memory limit, and built-in shapes built
//! once for every object that asks for the same one.
//!
//! Every built-in shape is sized from its parameters before any is built
//! ([`shapes_fit`]), so a scene of three hundred 1024 × 1024 tori is
//! refused in a millisecond rather than after gigabytes; identical shapes
//! share one mesh, so they count once. Model files are counted as they
//! load.

use std::collections::HashMap;
use std::path::Path;

use umbra_scene::{Bytes, MeshSize, Shape, shapes};

use super::MAX_SHAPE_DETAIL;
use super::schema::{MeshDef, S, SceneDoc, ShapeDef, ShapeKind};
use crate::error::{AssetError, Location};

/// A built-in shape with its defaults filled in: what it is built from,
/// and (by its bits) what identical shapes share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ShapeParams {
    pub kind: ShapeKind,
    pub radius: f32,
    pub segments: u32,
    pub size: f32,
    pub subdivisions: u32,
    pub major_radius: f32,
    pub minor_radius: f32,
    pub sides: u32,
}

/// What makes two shapes the same mesh: their kind and parameters' bits.
pub(crate) type ShapeKey = (ShapeKind, [u32; 7]);

impl ShapeParams {
    /// The parameters `def` gives, each default where it gives none.
    pub fn of(def: &ShapeDef) -> Self {
        let kind = *def.shape.get_ref();
        let value = |key: &Option<S<f32>>, default| key.as_ref().map_or(default, |v| *v.get_ref());
        let count = |key: &Option<S<u32>>, default| key.as_ref().map_or(default, |v| *v.get_ref());
        Self {
            kind,
            radius: value(&def.radius, 1.0),
            segments: count(
                &def.segments,
                if kind == ShapeKind::Torus { 48 } else { 32 },
            ),
            size: value(&def.size, 1.0),
            subdivisions: count(&def.subdivisions, 1),
            major_radius: value(&def.major_radius, 1.0),
            minor_radius: value(&def.minor_radius, 0.25),
            sides: count(&def.sides, 24),
        }
    }

    /// The key identical shapes share (the parameters the kind ignores
    /// included: a scene naming them is refused before any is built).
    pub fn key(&self) -> ShapeKey {
        (
            self.kind,
            [
                self.radius.to_bits(),
                self.segments,
                self.size.to_bits(),
                self.subdivisions,
                self.major_radius.to_bits(),
                self.minor_radius.to_bits(),
                self.sides,
            ],
        )
    }

    /// The size of its mesh, with every detail clamped to the scene
    /// format's limit (a larger one is refused when the shape is built).
    pub fn size(&self) -> MeshSize {
        let detail = |n: u32| n.min(MAX_SHAPE_DETAIL);
        match self.kind {
            ShapeKind::Sphere => shapes::sphere_size(detail(self.segments).max(3)),
            ShapeKind::Plane => shapes::plane_size(detail(self.subdivisions).max(1)),
            ShapeKind::Cube => shapes::cube_size(),
            ShapeKind::Torus => {
                shapes::torus_size(detail(self.segments).max(3), detail(self.sides).max(3))
            }
        }
    }

    /// The shape component of an object built from it.
    pub fn shape(&self) -> Shape {
        match self.kind {
            ShapeKind::Sphere => Shape::Sphere {
                radius: self.radius,
                segments: self.segments,
            },
            ShapeKind::Plane => Shape::Plane {
                size: self.size,
                subdivisions: self.subdivisions,
            },
            ShapeKind::Cube => Shape::Cube { size: self.size },
            ShapeKind::Torus => Shape::Torus {
                major_radius: self.major_radius,
                minor_radius: self.minor_radius,
                segments: self.segments,
                sides: self.sides,
            },
        }
    }

    /// "a torus of 1024 × 512 segments × sides", for messages.
    pub fn describe(&self) -> String {
        match self.kind {
            ShapeKind::Sphere => format!("a sphere of {} segments", self.segments),
            ShapeKind::Plane => format!("a plane of {} subdivisions", self.subdivisions),
            ShapeKind::Cube => "a cube".to_owned(),
            ShapeKind::Torus => format!(
                "a torus of {} segments × {} sides",
                self.segments, self.sides
            ),
        }
    }
}

/// The bytes the distinct built-in shapes of `doc` will take, if they fit
/// `limit`; otherwise an error that says how many there are, which is
/// the largest, and by how much they are over.
pub(crate) fn shapes_fit(
    doc: &SceneDoc,
    file: &Path,
    at: impl Fn(std::ops::Range<usize>) -> Option<Location>,
    limit: u64,
) -> Result<u64, AssetError> {
    let mut distinct: HashMap<ShapeKey, u64> = HashMap::new();
    // (bytes, object index, span, description) of the largest.
    let mut largest: Option<(u64, usize, std::ops::Range<usize>, String)> = None;
    for (index, object) in doc.object.iter().enumerate() {
        let MeshDef::Shape(def) = object.get_ref().mesh.get_ref() else {
            continue;
        };
        let params = ShapeParams::of(def);
        let bytes = params.size().mesh_bytes();
        distinct.insert(params.key(), bytes);
        if largest.as_ref().is_none_or(|(b, ..)| bytes > *b) {
            let span = object.get_ref().mesh.span();
            largest = Some((bytes, index, span, params.describe()));
        }
    }
    let needed = distinct
        .values()
        .fold(0u64, |sum, &b| sum.saturating_add(b));
    match largest {
        Some((bytes, index, span, description)) if needed > limit => Err(AssetError::OverBudget {
            file: file.to_owned(),
            at: at(span),
            needed,
            limit,
            what: format!(
                "{} distinct built-in shape(s), the largest object[{index}], {description}, at {}",
                distinct.len(),
                Bytes(bytes)
            ),
        }),
        _ => Ok(needed),
    }
}

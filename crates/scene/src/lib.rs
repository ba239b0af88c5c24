//! The Umbra scene: plain hecs components for meshes, materials, lights,
//! the camera and transforms.
//!
//! A scene is a [`hecs::World`]: an entity with a [`Transform`], a [`Mesh`]
//! and a [`Material`] (and optionally [`Shading`] and [`ShadowFlags`]) is a
//! visible object; an entity with an [`AmbientLight`], [`DirectionalLight`],
//! [`PointLight`] or [`SpotLight`] is a light (docs/MODEL.md §4). Constrained values
//! are validated when they are built, and a [`FieldError`] names the field
//! at fault; wrap it with the entity's [`Name`] to report it.
//!
//! Modules, lowest layer first (each uses only those above it):
//! - `bytes`, `error`, `name`, `transform`, `shading`, `solid`: byte
//!   counts for messages, [`FieldError`], names, placement, shading and
//!   shadow flags, whether triangles bound solids —
//!   no dependency inside the crate;
//! - `mesh`: mesh data, its box and its size;
//! - `camera`, `light`, `material`, `settings`: validated components;
//! - [`shapes`]: built-in meshes;
//! - `shape`: the [`Shape`] component, the built-in shape a mesh was
//!   built from.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod bytes;
mod camera;
mod error;
mod light;
mod material;
mod mesh;
mod name;
mod settings;
mod shading;
mod shape;
pub mod shapes;
mod solid;
mod transform;

pub use bytes::Bytes;
pub use camera::{Camera, Projection, least_aligned_axis};
pub use error::FieldError;
pub use hecs;
pub use light::{
    AmbientLight, Attenuation, DirectionalLight, LightShadows, PointLight, SpotCone, SpotLight,
};
pub use material::{Material, MaterialParams};
pub use mesh::{Aabb, Mesh, MeshData, MeshError, MeshSize};
pub use name::Name;
pub use settings::{Encoding, RenderSettings};
pub use shading::{DoubleSided, Shading, ShadowFlags};
pub use shape::Shape;
pub use transform::Transform;

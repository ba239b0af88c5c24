//! The Umbra scene: hecs components for meshes, materials, lights, camera
//! and transforms.
//!
//! Step 2 fills this crate; for now it only states what it will own:
//! `Transform`, `Mesh` (shared vertex and index data), `Material` (SPEC §5),
//! `Shading`, `Camera`, and the light kinds of SPEC §4, each validated at
//! construction.

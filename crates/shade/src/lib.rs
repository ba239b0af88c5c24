//! Umbra's shading systems: the illumination model of SPEC §6, flat, Gouraud
//! and Phong shading (SPEC §7), the frame renderer and its planner.
//!
//! Step 2 fills this crate.

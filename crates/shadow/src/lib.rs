//! Umbra's shadow system: two-pass shadow maps (docs/MODEL.md §8) with umbra and
//! penumbra, for directional, spot and point lights.
//!
//! ```text
//! phase 1 (per shadowed light, only when needed):
//!   casters in reach ──Rasterizer::draw (depth only)──► ShadowMap
//!      directional: orthographic, fitted to casters ∩ visible receivers
//!      spot (α ≤ 60°): perspective covering the cone
//!      point (and wider spots): cube map, six 90° faces, radial distance
//! phase 2 (per shaded point):
//!   ShadowMaps::visibility(slot, pos_world, normal_world) ∈ [0, 1]
//!      hard (1 tap) │ PCF k×k │ PCSS (blocker search → penumbra → PCF)
//! ```
//!
//! Lookups are fast without changing what they compute: the taps of one
//! lookup are stepped on the receiver's tangent plane in the map's texel
//! space (one projection per lookup, not per tap; `taps.rs`), and a
//! min/max pyramid of each map (`pyramid.rs`) tells when none or all of a
//! lookup's taps can be occluded, so they need not be taken — or, on a
//! convex receiver, that only its own surface can be, which cannot shadow
//! it (docs/MODEL.md §8.8).
//! [`ShadowMap::visibility_reference`] is the tap-by-tap reference they
//! are tested against.
//!
//! - [`ShadowLight`] is the part of a light that shadowing needs.
//! - [`ShadowMaps`] keeps one map per shadowed light between frames and
//!   re-renders a map only when its light, its fitted projection or a
//!   caster in its reach changed ([`PassOutcome`] says which).
//! - [`ShadowBias`] is the depth bias, in shadow-map texels.
//!
//! Stored values are distances in world units, not projected depth:
//! along the light's direction for a directional light, from the light for
//! spot and point lights. Radial distance is the same whichever cube face
//! sees a point, so cube seams need no special care, and the PCSS formula
//! uses the distances directly.
//!
//! Invariants: no NaN comes out of a lookup (every visibility is in
//! [0, 1]); a point outside every map is lit; nothing here panics on a
//! scene's content; the maps are bit-identical for any thread count.
//!
//! Modules, lowest layer first (each uses only those above it):
//! - `light`: the part of a light shadowing needs;
//! - `bias`, `filter`: the depth bias and the lookup filter settings;
//! - `texels`: a map's stored distances, per face the window its
//!   casters reached;
//! - `pyramid`, `taps`: a map's min/max pyramid, the tap stepping;
//! - `plane_lanes`: the stepped taps of a batch of lookups on SIMD lanes;
//! - `fitting`: the casters in a light's reach of the visible receivers,
//!   and the map projection fitted to them;
//! - `cache`: the key that tells when a map must be re-rendered;
//! - `render`: phase 1, drawing the casters' depth;
//! - `map`: one map and its lookups (phase 2);
//! - `steps_lanes`: the filters' early-out tests of a batch on SIMD lanes;
//! - `map_lanes`: one map's lookups for a batch, receivers on SIMD lanes;
//! - `maps`: every shadowed light's map, kept between frames.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod bias;
mod cache;
mod filter;
mod fitting;
mod light;
mod map;
mod map_lanes;
mod maps;
mod plane_lanes;
mod pyramid;
mod render;
mod steps_lanes;
mod taps;
mod texels;

pub use bias::ShadowBias;
pub use filter::ShadowFilter;
pub use fitting::{FlatPlane, SceneObject, ShadowScene};
pub use light::{LightShape, ShadowLight};
pub use map::{ConvexReceiver, MAX_PCSS_TEXELS, PCSS_BOX_FRACTION, ShadowMap};
pub use maps::{PassOutcome, ShadowLightEntry, ShadowMaps, ShadowPassReport, ShadowsOn};
pub use texels::MAP_HEADROOM_BYTES;

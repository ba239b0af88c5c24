//! What a shadow map was built from, to tell whether it can be reused.

use hecs::Entity;
use umbra_scene::Transform;

use crate::fitting::{MapProjection, SceneObject};
use crate::light::LightShape;

/// Everything a map's texels depend on: the light's shape, the map size,
/// the fitted projection and every caster drawn (entity, transform, and
/// mesh by pointer: meshes are shared `Arc`s, so a new mesh is a new
/// pointer) — and whether the map keeps the summaries that filtered
/// lookups read (the pyramid and the casters' claims, which a map for the
/// one hard tap goes without). The filter and bias otherwise only affect
/// lookups and are not part of it.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct MapKey {
    pub shape: Option<LightShape>,
    pub size: u32,
    pub projection: Option<MapProjection>,
    pub casters: Vec<(Entity, Transform, usize)>,
    pub summaries: bool,
}

impl MapKey {
    /// Refills the key for a map of `shape` and `size` with `projection`,
    /// drawing `casters` of `objects`, with its lookups' summaries where
    /// `summaries`.
    pub fn set(
        &mut self,
        shape: LightShape,
        size: u32,
        projection: MapProjection,
        (objects, casters): (&[SceneObject], &[usize]),
        summaries: bool,
    ) {
        self.summaries = summaries;
        self.shape = Some(shape);
        self.size = size;
        self.projection = Some(projection);
        self.casters.clear();
        self.casters.extend(casters.iter().map(|&c| {
            let o = &objects[c];
            (
                o.entity,
                o.transform,
                std::sync::Arc::as_ptr(&o.mesh) as usize,
            )
        }));
    }

    /// Whether a map built from `self` serves as the map `wanted`
    /// describes: the same texels, and the summaries if `wanted` needs
    /// them (a map with them serves a hard lookup too).
    pub fn serves(&self, wanted: &Self) -> bool {
        self.shape == wanted.shape
            && self.size == wanted.size
            && self.projection == wanted.projection
            && self.casters == wanted.casters
            && (self.summaries || !wanted.summaries)
    }
}

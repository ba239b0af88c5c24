//! What a shadow map was built from, to tell whether it can be reused.

use hecs::Entity;
use umbra_scene::Transform;

use crate::fitting::{MapProjection, SceneObject};
use crate::light::LightShape;

/// Everything a map's texels depend on: the light's shape, the map size,
/// the fitted projection and every caster drawn (entity, transform, and
/// mesh by pointer: meshes are shared `Arc`s, so a new mesh is a new
/// pointer). The filter and bias only affect lookups and are not part of
/// it.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct MapKey {
    pub shape: Option<LightShape>,
    pub size: u32,
    pub projection: Option<MapProjection>,
    pub casters: Vec<(Entity, Transform, usize)>,
}

impl MapKey {
    /// Refills the key for a map of `shape` and `size` with `projection`,
    /// drawing `casters` of `objects`.
    pub fn set(
        &mut self,
        shape: LightShape,
        size: u32,
        projection: MapProjection,
        objects: &[SceneObject],
        casters: &[usize],
    ) {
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
}

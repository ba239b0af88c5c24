//! What a frame reads of a world: the one definition that the planner, the
//! renderer, the light gathering and [`FrameInputs`](crate::FrameInputs)
//! share, so that what is captured to detect a change cannot drift apart
//! from what is drawn.
//!
//! A drawn entity is read through [`DrawnQuery`] only, each light through
//! a [`LightSink`] only. [`FrameInputs`](crate::FrameInputs) destructures
//! [`Drawn`] without `..` and implements [`LightSink`], so a component
//! added here does not compile until it is captured too;
//! [`READ_COMPONENTS`] names them all, and a test of the root package
//! checks that no other component is queried anywhere in `umbra-shade` or
//! `umbra-shadow`.

use hecs::{Entity, World};
use umbra_scene::{
    AmbientLight, DirectionalLight, DoubleSided, Material, Mesh, PointLight, Shading, ShadowFlags,
    SpotLight, Transform,
};

/// The names of every component type a frame reads (besides the camera,
/// which is passed in): those of [`DrawnQuery`], then the four light kinds.
pub const READ_COMPONENTS: [&str; 10] = [
    "Transform",
    "Mesh",
    "Material",
    "Shading",
    "ShadowFlags",
    "DoubleSided",
    "AmbientLight",
    "DirectionalLight",
    "PointLight",
    "SpotLight",
];

/// The query of a drawn entity: one with a [`Transform`], a [`Mesh`] and a
/// [`Material`], and its optional [`Shading`], [`ShadowFlags`] and
/// [`DoubleSided`].
pub type DrawnQuery<'w> = (
    Entity,
    &'w Transform,
    &'w Mesh,
    &'w Material,
    Option<&'w Shading>,
    Option<&'w ShadowFlags>,
    Option<&'w DoubleSided>,
);

/// One drawn entity as a frame reads it.
#[derive(Debug, Clone, Copy)]
pub struct Drawn<'w> {
    /// The entity.
    pub entity: Entity,
    /// Its placement.
    pub transform: &'w Transform,
    /// Its mesh.
    pub mesh: &'w Mesh,
    /// Its material.
    pub material: &'w Material,
    /// Its own shading mode, if it has one.
    pub shading: Option<&'w Shading>,
    /// Its shadow flags, if it has them (else it casts and receives).
    pub shadow_flags: Option<&'w ShadowFlags>,
    /// Whether it is [`DoubleSided`].
    pub double_sided: bool,
}

impl<'w> Drawn<'w> {
    /// The drawn entity of one item of [`DrawnQuery`].
    #[inline]
    pub fn new(
        (entity, transform, mesh, material, shading, shadow_flags, double_sided): DrawnQuery<'w>,
    ) -> Self {
        Self {
            entity,
            transform,
            mesh,
            material,
            shading,
            shadow_flags,
            double_sided: double_sided.is_some(),
        }
    }
}

/// Calls `f` for every drawn entity of `world`, in query order.
pub fn for_each_drawn(world: &World, mut f: impl FnMut(Drawn<'_>)) {
    for item in world.query::<DrawnQuery<'_>>().iter() {
        f(Drawn::new(item));
    }
}

/// Calls `f` with the drawn entity `entity`, if it is one.
pub fn with_drawn<R>(world: &World, entity: Entity, f: impl FnOnce(Drawn<'_>) -> R) -> Option<R> {
    let mut query = world.query_one::<DrawnQuery<'_>>(entity);
    query.get().ok().map(|item| f(Drawn::new(item)))
}

/// What receives a frame's lights, one call per light component.
pub trait LightSink {
    /// An [`AmbientLight`] of `entity`.
    fn ambient(&mut self, entity: Entity, light: &AmbientLight);
    /// A [`DirectionalLight`] of `entity`.
    fn directional(&mut self, entity: Entity, light: &DirectionalLight);
    /// A [`PointLight`] of `entity`.
    fn point(&mut self, entity: Entity, light: &PointLight);
    /// A [`SpotLight`] of `entity`.
    fn spot(&mut self, entity: Entity, light: &SpotLight);
}

/// Passes every light of `world` to `sink`: the ambient lights, then the
/// directional, point and spot lights, each kind in query order.
pub fn read_lights(world: &World, sink: &mut impl LightSink) {
    for (entity, light) in world.query::<(Entity, &AmbientLight)>().iter() {
        sink.ambient(entity, light);
    }
    for (entity, light) in world.query::<(Entity, &DirectionalLight)>().iter() {
        sink.directional(entity, light);
    }
    for (entity, light) in world.query::<(Entity, &PointLight)>().iter() {
        sink.point(entity, light);
    }
    for (entity, light) in world.query::<(Entity, &SpotLight)>().iter() {
        sink.spot(entity, light);
    }
}

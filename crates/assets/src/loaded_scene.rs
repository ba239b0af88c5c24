//! What loading produces: the world, camera and settings of one scene. Its
//! own module so that both the scene file reader and the bare-model path
//! can build one without depending on each other.

use std::fmt;
use std::path::PathBuf;

use hecs::World;
use umbra_scene::{Camera, RenderSettings};

/// A loaded scene, ready to render.
///
/// Objects are entities with ([`Name`], [`Transform`], [`Mesh`],
/// [`Material`], [`Shading`], [`ShadowFlags`]); lights are entities with
/// ([`Name`], one of [`AmbientLight`], [`DirectionalLight`],
/// [`PointLight`], [`SpotLight`]).
///
/// [`Name`]: umbra_scene::Name
/// [`Transform`]: umbra_scene::Transform
/// [`Mesh`]: umbra_scene::Mesh
/// [`Material`]: umbra_scene::Material
/// [`Shading`]: umbra_scene::Shading
/// [`ShadowFlags`]: umbra_scene::ShadowFlags
/// [`AmbientLight`]: umbra_scene::AmbientLight
/// [`DirectionalLight`]: umbra_scene::DirectionalLight
/// [`PointLight`]: umbra_scene::PointLight
/// [`SpotLight`]: umbra_scene::SpotLight
pub struct LoadedScene {
    /// The objects and lights.
    pub world: World,
    /// The camera: the scene's own, or one that frames the objects.
    pub camera: Camera,
    /// Image size, background and encoding.
    pub settings: RenderSettings,
    /// What was mapped, defaulted or skipped on the way, one line each,
    /// each naming its file.
    pub warnings: Vec<String>,
    /// The file the scene came from (for a scene built from text, its name
    /// inside the base folder it was given).
    pub source: PathBuf,
}

impl fmt::Debug for LoadedScene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LoadedScene")
            .field("entities", &self.world.len())
            .field("camera", &self.camera)
            .field("settings", &self.settings)
            .field("warnings", &self.warnings)
            .field("source", &self.source)
            .finish()
    }
}

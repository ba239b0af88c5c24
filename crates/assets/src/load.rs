//! Loading entry points: a scene file, or a bare model framed by a camera
//! and lit by the default rig.

use std::fmt;
use std::path::{Path, PathBuf};

use hecs::World;
use umbra_scene::{Aabb, Camera, Name, RenderSettings, Shading, ShadowFlags, Transform};

use crate::error::AssetError;
use crate::model::{self, Model};
use crate::{framing, gltf_file, obj, scene_file};

/// How paths inside files are treated.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Allow paths inside scene and glTF files that are absolute or climb
    /// out of the referencing file's folder (`../x` beyond it). Off by
    /// default: a scene then reads only files beside or below it.
    pub allow_outside_paths: bool,
}

/// A loaded scene, ready to render.
///
/// Objects are entities with ([`Name`], [`Transform`], [`Mesh`],
/// [`Material`], [`Shading`], [`ShadowFlags`]); lights are entities with
/// ([`Name`], one of [`AmbientLight`], [`DirectionalLight`],
/// [`PointLight`], [`SpotLight`]).
///
/// [`Mesh`]: umbra_scene::Mesh
/// [`Material`]: umbra_scene::Material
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
    /// The file the scene came from (for [`load_scene_str`], its name
    /// inside `base_dir`).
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

/// The kinds of file [`load`] reads, by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Scene,
    Obj,
    Gltf,
}

fn format_of(path: &Path) -> Result<Format, AssetError> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("toml") => Ok(Format::Scene),
        Some("obj") => Ok(Format::Obj),
        Some("gltf" | "glb") => Ok(Format::Gltf),
        _ => Err(AssetError::UnsupportedFormat {
            file: path.to_owned(),
            extension,
        }),
    }
}

/// Loads a scene file (`.toml`) or a bare model (`.obj`, `.gltf`, `.glb`).
///
/// A bare model gets the render defaults, a camera that frames its bounds
/// ([`framing::framing_camera`]) and the default light rig
/// ([`framing::spawn_default_rig`]) — unless it is a glTF file with its own
/// camera or lights: then those are used, and only what it lacks is added
/// (a framing camera when it has lights but no camera, the rig when it has
/// a camera but no lights).
pub fn load(path: &Path, options: &LoadOptions) -> Result<LoadedScene, AssetError> {
    match format_of(path)? {
        Format::Scene => scene_file::load_file(path, options),
        Format::Obj | Format::Gltf => {
            let model = load_model(path, options)?;
            Ok(bare_model(path, model))
        }
    }
}

/// Builds a scene from TOML text, e.g. a scene embedded in a binary. Paths
/// in it resolve relative to `base_dir` (and may not leave it, unless
/// `options` allow); `name` is how messages call it.
pub fn load_scene_str(
    toml_text: &str,
    base_dir: &Path,
    name: &str,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
    let mut scene = scene_file::build(toml_text, Path::new(name), base_dir, options)?;
    scene.source = base_dir.join(name);
    Ok(scene)
}

/// Loads a model file by extension.
pub(crate) fn load_model(path: &Path, options: &LoadOptions) -> Result<Model, AssetError> {
    match format_of(path)? {
        Format::Obj => obj::load(path, options),
        Format::Gltf => gltf_file::load(path, options),
        Format::Scene => Err(AssetError::UnsupportedFormat {
            file: path.to_owned(),
            extension: Some("toml".into()),
        }),
    }
}

/// A scene of one model: its parts, its lights or the rig, its camera or a
/// framing one.
fn bare_model(path: &Path, model: Model) -> LoadedScene {
    let mut world = World::new();
    let settings = RenderSettings::default();
    let mut warnings = model.warnings;
    for part in &model.parts {
        match model::place(&Transform::default(), part) {
            Ok((transform, mesh)) => {
                world.spawn((
                    Name::new(part.name.clone()),
                    transform,
                    mesh,
                    part.material,
                    Shading::default(),
                    ShadowFlags::default(),
                ));
            }
            Err(error) => warnings.push(format!(
                "{}: part \"{}\" skipped: {error}",
                path.display(),
                part.name
            )),
        }
    }
    let bounds = framing::world_bounds(&world).unwrap_or(Aabb {
        min: glam::Vec3::splat(-1.0),
        max: glam::Vec3::splat(1.0),
    });
    if model.lights.is_empty() {
        framing::spawn_default_rig(&mut world, &bounds);
    }
    for light in &model.lights {
        light.light.spawn(&mut world, Name::new(light.name.clone()));
    }
    let camera = match model.camera {
        Some((_, camera)) => camera,
        None => framing::framing_camera(&bounds, settings.aspect()),
    };
    LoadedScene {
        world,
        camera,
        settings,
        warnings,
        source: path.to_owned(),
    }
}

//! TOML scene files: render settings, a camera, lights and objects (see
//! `SCENE_FORMAT.md` for every key and default).
//!
//! Parsing is serde's; every value keeps its span, so errors found while
//! building the world — a value out of range, a key that does not belong to
//! a light's kind, a missing model file — name the line and column of the
//! key, the entity (`object[2]`, `light[0]`) and the field.

mod budget;
mod messages;
mod schema;

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use glam::Vec3;
use hecs::World;
use umbra_scene::{
    AmbientLight, Attenuation, Bytes, Camera, DirectionalLight, DoubleSided, Encoding, FieldError,
    LightShadows, Material, Mesh, Name, PointLight, Projection, RenderSettings, Shading,
    ShadowFlags, SpotCone, SpotLight, Transform,
};

use crate::error::{AssetError, Location};
use crate::format::{self, Format};
use crate::framing;
use crate::loaded_scene::LoadedScene;
use crate::model::{self, Model, Part};
use crate::options::{LoadOptions, UpAxis};
use crate::paths::{self, FileKind, Reference};
use budget::{ShapeKey, ShapeParams};
use schema::*;

#[cfg(test)]
pub(crate) use schema::TABLES;

/// The most segments, sides or subdivisions a built-in shape may ask for.
pub(crate) const MAX_SHAPE_DETAIL: u32 = 1024;

/// Default ambient intensity when `[ambient]` has no `intensity`.
const DEFAULT_AMBIENT: f32 = 0.1;
/// Default spot exponent c.
const DEFAULT_SPOT_EXPONENT: f32 = 1.0;
/// Default near plane.
const DEFAULT_NEAR: f32 = 0.1;
/// Default far plane of an orthographic camera (a perspective one's is
/// infinite).
const DEFAULT_ORTHOGRAPHIC_FAR: f32 = 100.0;
/// Default vertical field of view.
const DEFAULT_FOV_Y_DEG: f32 = 50.0;

/// Loads a scene file.
pub(crate) fn load_file(file: &Path, options: &LoadOptions) -> Result<LoadedScene, AssetError> {
    let text = paths::read_text(file, FileKind::Scene)?;
    build(&text, file, paths::folder_of(file), options)
}

/// Builds a scene from TOML text; `file` names it in messages, `base_dir`
/// is where its paths resolve.
pub(crate) fn build(
    text: &str,
    file: &Path,
    base_dir: &Path,
    options: &LoadOptions,
) -> Result<LoadedScene, AssetError> {
    let doc: SceneDoc = toml::from_str(text).map_err(|e| toml_error(text, file, &e))?;
    let mut builder = Builder {
        text,
        file,
        base_dir,
        options,
        models: HashMap::new(),
        shapes: HashMap::new(),
        mesh_bytes: 0,
        warnings: Vec::new(),
        world: World::new(),
    };
    let settings = builder.settings(doc.render.as_ref())?;
    if doc.object.is_empty() {
        return Err(AssetError::Syntax {
            file: file.to_owned(),
            at: None,
            message:
                "the scene has no [[object]]: nothing to render (add an [[object]] with a mesh)"
                    .into(),
        });
    }
    builder.mesh_bytes =
        budget::shapes_fit(&doc, file, |span| builder.at(span), options.memory_limit)?;
    for (index, object) in doc.object.iter().enumerate() {
        builder.object(index, object)?;
    }
    if let Some(ambient) = &doc.ambient {
        builder.ambient(ambient)?;
    }
    for (index, light) in doc.light.iter().enumerate() {
        builder.light(index, light)?;
    }
    let bounds = framing::world_bounds(&builder.world);
    let camera = match &doc.camera {
        Some(camera) => builder.camera(camera)?,
        None => framing::framing_camera_for_world(&builder.world, settings.aspect()),
    };
    if doc.ambient.is_none() && doc.light.is_empty() {
        if let Some(bounds) = bounds {
            framing::spawn_default_rig(&mut builder.world, &bounds);
        }
        builder.warnings.push(format!(
            "{}: no [ambient] and no [[light]]: using the default light rig",
            file.display()
        ));
    }
    Ok(LoadedScene {
        world: builder.world,
        camera,
        settings,
        warnings: builder.warnings,
        source: file.to_owned(),
    })
}

/// A toml parse or type error as an [`AssetError`] with line, column and key.
fn toml_error(text: &str, file: &Path, error: &toml::de::Error) -> AssetError {
    let span = error.span();
    let at = span.clone().map(|s| Location::from_offset(text, s.start));
    let spanned = span.clone().and_then(|s| text.get(s)).unwrap_or("");
    let key = span.and_then(|s| messages::key_before(text, s.start));
    AssetError::Syntax {
        file: file.to_owned(),
        at,
        message: messages::rewrite(error.message().trim(), spanned, key.as_deref()),
    }
}

/// The value of an optional spanned key.
fn value<T: Copy>(key: &Option<S<T>>) -> Option<T> {
    key.as_ref().map(|k| *k.get_ref())
}

/// The optional keys of one table, each with its span when the file
/// writes it: what kind-dependent checks look keys up in.
type KeySpans<'k> = [(&'k str, Option<Range<usize>>)];

/// Where the file writes `key`, if it does.
fn written_span(keys: &KeySpans<'_>, key: &str) -> Option<Range<usize>> {
    keys.iter()
        .find(|(k, _)| *k == key)
        .and_then(|(_, span)| span.clone())
}

/// The first written key that `allowed` does not list, with its span: a key
/// that belongs to another kind of shape or light.
fn foreign_key<'k>(keys: &KeySpans<'k>, allowed: &[&str]) -> Option<(&'k str, Range<usize>)> {
    keys.iter().find_map(|(key, span)| match span {
        Some(span) if !allowed.contains(key) => Some((*key, span.clone())),
        _ => None,
    })
}

/// State of one scene file's conversion.
struct Builder<'a> {
    text: &'a str,
    file: &'a Path,
    base_dir: &'a Path,
    options: &'a LoadOptions,
    /// Model files by canonical path: each is loaded once.
    models: HashMap<PathBuf, Rc<Model>>,
    /// Built-in shapes by their parameters: each is built once.
    shapes: HashMap<ShapeKey, Rc<Model>>,
    /// Bytes of the meshes counted against the memory limit so far: every
    /// distinct shape (sized first), then each model file as it loads.
    mesh_bytes: u64,
    warnings: Vec<String>,
    world: World,
}

impl Builder<'_> {
    fn at(&self, span: Range<usize>) -> Option<Location> {
        Some(Location::from_offset(self.text, span.start))
    }

    fn invalid(
        &self,
        span: Range<usize>,
        entity: impl Into<String>,
        error: FieldError,
    ) -> AssetError {
        AssetError::Invalid {
            file: self.file.to_owned(),
            at: self.at(span),
            entity: entity.into(),
            error,
        }
    }

    fn entity_error(
        &self,
        span: Range<usize>,
        entity: impl Into<String>,
        message: impl Into<String>,
    ) -> AssetError {
        AssetError::Entity {
            file: self.file.to_owned(),
            at: self.at(span),
            entity: entity.into(),
            message: message.into(),
        }
    }

    fn settings(&self, render: Option<&S<RenderDef>>) -> Result<RenderSettings, AssetError> {
        let defaults = RenderSettings::default();
        let Some(render) = render else {
            return Ok(defaults);
        };
        let def = render.get_ref();
        let encoding = match value(&def.encoding) {
            None => defaults.encoding,
            Some(EncodingDef::Srgb) => Encoding::Srgb,
            Some(EncodingDef::Linear) => Encoding::Linear,
        };
        RenderSettings::new(
            value(&def.width).unwrap_or(defaults.width),
            value(&def.height).unwrap_or(defaults.height),
            value(&def.background).map_or(defaults.background, |c| c.0),
            encoding,
        )
        .map_err(|e| {
            let span = match e.field {
                "width" => def.width.as_ref().map(S::span),
                "height" => def.height.as_ref().map(S::span),
                _ => def.background.as_ref().map(S::span),
            };
            self.invalid(span.unwrap_or(render.span()), "render", e)
        })
    }

    /// Loads (or reuses) the model file an object names.
    fn model_file(
        &mut self,
        index: usize,
        written: &str,
        span: Range<usize>,
    ) -> Result<Rc<Model>, AssetError> {
        let entity = format!("object[{index}].mesh");
        let reference = Reference {
            file: self.file,
            base_dir: self.base_dir,
            at: self.at(span.clone()),
        };
        let path = reference.resolve(written, self.options)?;
        let key = path.canonicalize().unwrap_or_else(|_| path.clone());
        if let Some(model) = self.models.get(&key) {
            return Ok(model.clone());
        }
        if matches!(Format::of(&path), Ok(Format::Scene)) {
            return Err(self.entity_error(
                span,
                entity,
                format!(
                    "\"{written}\" is a scene file; a mesh must be an .obj, .gltf or .glb model"
                ),
            ));
        }
        let model =
            format::load_model(&path, self.options).map_err(|inner| AssetError::Referenced {
                file: self.file.to_owned(),
                at: self.at(span.clone()),
                entity: entity.clone(),
                inner: Box::new(inner),
            })?;
        let model_bytes = model::unique_mesh_bytes(&model.parts);
        self.mesh_bytes = self.mesh_bytes.saturating_add(model_bytes);
        if self.mesh_bytes > self.options.memory_limit {
            return Err(AssetError::OverBudget {
                file: self.file.to_owned(),
                at: self.at(span),
                needed: self.mesh_bytes,
                limit: self.options.memory_limit,
                what: format!("{entity}: \"{written}\" alone holds {}", Bytes(model_bytes)),
            });
        }
        self.warnings.extend(model.warnings.iter().cloned());
        if !model.lights.is_empty() || model.camera.is_some() {
            self.warnings.push(format!(
                "{}{}: {entity}: \"{written}\" brings {} light(s){}, which a scene file does not use: declare lights in [[light]] and the view in [camera]",
                self.file.display(),
                crate::error::At(self.at(span)),
                model.lights.len(),
                if model.camera.is_some() { " and a camera" } else { "" },
            ));
        }
        let model = Rc::new(model);
        self.models.insert(key, model.clone());
        Ok(model)
    }

    /// A built-in shape as a one-part model.
    fn shape(&self, index: usize, def: &ShapeDef, span: Range<usize>) -> Result<Model, AssetError> {
        let kind = *def.shape.get_ref();
        let entity = format!("object[{index}].mesh");
        let allowed: &[&str] = match kind {
            ShapeKind::Sphere => &["radius", "segments"],
            ShapeKind::Plane => &["size", "subdivisions"],
            ShapeKind::Cube => &["size"],
            ShapeKind::Torus => &["major_radius", "minor_radius", "segments", "sides"],
        };
        let given: [(&str, Option<Range<usize>>); 7] = [
            ("radius", def.radius.as_ref().map(S::span)),
            ("segments", def.segments.as_ref().map(S::span)),
            ("size", def.size.as_ref().map(S::span)),
            ("subdivisions", def.subdivisions.as_ref().map(S::span)),
            ("major_radius", def.major_radius.as_ref().map(S::span)),
            ("minor_radius", def.minor_radius.as_ref().map(S::span)),
            ("sides", def.sides.as_ref().map(S::span)),
        ];
        if let Some((key, key_span)) = foreign_key(&given, allowed) {
            return Err(self.entity_error(
                key_span,
                format!("{entity}.{key}"),
                format!(
                    "not a parameter of a {} (it takes: {})",
                    kind.name(),
                    allowed.join(", ")
                ),
            ));
        }
        for (key, detail) in [
            ("segments", &def.segments),
            ("subdivisions", &def.subdivisions),
            ("sides", &def.sides),
        ] {
            if let Some(detail) = detail {
                if *detail.get_ref() > MAX_SHAPE_DETAIL {
                    return Err(self.invalid(
                        detail.span(),
                        entity.clone(),
                        FieldError {
                            field: key,
                            value: detail.get_ref().to_string(),
                            rule: "must be at most 1024",
                        },
                    ));
                }
            }
        }
        let params = ShapeParams::of(def);
        if kind == ShapeKind::Torus {
            // The outer radius must stay finite, or the torus's vertices would not.
            let (major, minor) = (params.major_radius, params.minor_radius);
            if !(major + minor).is_finite() {
                return Err(self.invalid(
                    def.major_radius.as_ref().map_or(span.clone(), S::span),
                    entity,
                    FieldError {
                        field: "major_radius",
                        value: major.to_string(),
                        rule: "is too large: major_radius + minor_radius must be finite",
                    },
                ));
            }
        }
        let data = params.shape().mesh().map_err(|e| {
            let key_span = written_span(&given, e.field);
            self.invalid(key_span.unwrap_or(span.clone()), entity.clone(), e)
        })?;
        Ok(Model {
            parts: vec![Part {
                name: kind.name().to_owned(),
                mesh: Mesh::new(data),
                material: Material::default(),
                double_sided: false,
                local: glam::Mat4::IDENTITY,
            }],
            lights: Vec::new(),
            camera: None,
            warnings: Vec::new(),
        })
    }

    fn transform(&self, index: usize, def: &ObjectDef) -> Result<Transform, AssetError> {
        let entity = format!("object[{index}]");
        let check = |key: &'static str,
                     v: Option<(Vec3, Range<usize>)>,
                     non_zero: bool|
         -> Result<Option<Vec3>, AssetError> {
            let Some((v, span)) = v else { return Ok(None) };
            let rule = if !v.is_finite() {
                Some("must be finite")
            } else if non_zero && (v.x == 0.0 || v.y == 0.0 || v.z == 0.0) {
                Some("must not be zero in any axis (that would flatten the mesh)")
            } else {
                None
            };
            match rule {
                Some(rule) => Err(self.invalid(
                    span,
                    entity.clone(),
                    FieldError {
                        field: key,
                        value: format!("[{}, {}, {}]", v.x, v.y, v.z),
                        rule,
                    },
                )),
                None => Ok(Some(v)),
            }
        };
        let translation = check(
            "translation",
            def.translation.as_ref().map(|t| (t.get_ref().0, t.span())),
            false,
        )?;
        let rotation = check(
            "rotation_deg",
            def.rotation_deg.as_ref().map(|r| (r.get_ref().0, r.span())),
            false,
        )?;
        let scale = check(
            "scale",
            def.scale.as_ref().map(|s| (s.get_ref().0, s.span())),
            true,
        )?;
        Ok(
            Transform::from_translation(translation.unwrap_or(Vec3::ZERO))
                .with_rotation_deg(rotation.unwrap_or(Vec3::ZERO))
                .with_scale(scale.unwrap_or(Vec3::ONE)),
        )
    }

    fn material(
        &self,
        index: usize,
        base: Material,
        def: &S<MaterialDef>,
    ) -> Result<Material, AssetError> {
        let m = def.get_ref();
        let mut p = base.params();
        if let Some(ka) = value(&m.ka) {
            p.ka = ka;
        }
        if let Some(kd) = value(&m.kd) {
            p.kd = kd;
        }
        if let Some(ks) = value(&m.ks) {
            p.ks = ks;
        }
        if let Some(diffuse) = value(&m.diffuse) {
            p.diffuse = diffuse.0;
        }
        if let Some(specular) = value(&m.specular) {
            p.specular = specular.0;
        }
        if let Some(shininess) = value(&m.shininess) {
            p.shininess = shininess;
        }
        Material::new(p).map_err(|e| {
            let key_span = match e.field {
                "k_a" => m.ka.as_ref().map(S::span),
                "k_d" => m.kd.as_ref().map(S::span),
                "k_s" => m.ks.as_ref().map(S::span),
                "O_d" => m.diffuse.as_ref().map(S::span),
                "O_s" => m.specular.as_ref().map(S::span),
                "O_e" => m.shininess.as_ref().map(S::span),
                _ => None,
            };
            self.invalid(
                key_span.unwrap_or(def.span()),
                format!("object[{index}].material"),
                e,
            )
        })
    }

    fn object(&mut self, index: usize, object: &S<ObjectDef>) -> Result<(), AssetError> {
        let def = object.get_ref();
        let shape = match def.mesh.get_ref() {
            MeshDef::Path(_) => None,
            MeshDef::Shape(shape) => Some(ShapeParams::of(shape).shape()),
        };
        let model = match def.mesh.get_ref() {
            MeshDef::Path(written) => self.model_file(index, written, def.mesh.span())?,
            MeshDef::Shape(shape) => {
                // Identical shapes share one mesh (and were counted once
                // against the memory limit).
                let key = ShapeParams::of(shape).key();
                match self.shapes.get(&key) {
                    Some(model) => model.clone(),
                    None => {
                        let model = Rc::new(self.shape(index, shape, def.mesh.span())?);
                        self.shapes.insert(key, model.clone());
                        model
                    }
                }
            }
        };
        let transform = self.transform(index, def)?;
        let shading = match value(&def.shading) {
            None => Shading::default(),
            Some(ShadingDef::Flat) => Shading::Flat,
            Some(ShadingDef::Gouraud) => Shading::Gouraud,
            Some(ShadingDef::Phong) => Shading::Phong,
        };
        let flags = ShadowFlags {
            casts: value(&def.casts_shadows).unwrap_or(true),
            receives: value(&def.receives_shadows).unwrap_or(true),
        };
        let up = match value(&def.up) {
            None | Some(UpDef::Y) => UpAxis::Y,
            Some(UpDef::Z) => UpAxis::Z,
        };
        // The object's own key, else each part's (glTF `doubleSided`).
        let double_sided = value(&def.double_sided);
        let name = def
            .name
            .as_ref()
            .map_or_else(|| format!("object[{index}]"), |n| n.get_ref().clone());
        let single = model.parts.len() == 1;
        for part in &model.parts {
            let material = match &def.material {
                Some(m) => self.material(index, part.material, m)?,
                None => part.material,
            };
            let (placed, mesh) =
                model::place(&transform, &part.upright(up)).map_err(|error| AssetError::Mesh {
                    file: self.file.to_owned(),
                    mesh: format!("object[{index}]/{}", part.name),
                    error,
                })?;
            let entity_name = if single {
                name.clone()
            } else {
                format!("{name}/{}", part.name)
            };
            let entity = self.world.spawn((
                Name::new(entity_name),
                placed,
                mesh,
                material,
                shading,
                flags,
            ));
            if double_sided.unwrap_or(part.double_sided) {
                self.world
                    .insert_one(entity, DoubleSided)
                    .expect("the entity was spawned just above");
            }
            if let Some(shape) = shape {
                // A shape's model is its one part, in the object's space.
                self.world
                    .insert_one(entity, shape)
                    .expect("the entity was spawned just above");
            }
        }
        Ok(())
    }

    fn ambient(&mut self, ambient: &S<AmbientDef>) -> Result<(), AssetError> {
        let def = ambient.get_ref();
        let intensity = value(&def.intensity).map_or(Vec3::splat(DEFAULT_AMBIENT), |c| c.0);
        let light = AmbientLight::new(intensity).map_err(|e| {
            let span = def.intensity.as_ref().map_or(ambient.span(), S::span);
            self.invalid(span, "ambient", e)
        })?;
        self.world.spawn((Name::new("ambient"), light));
        Ok(())
    }

    fn light(&mut self, index: usize, light: &S<LightDef>) -> Result<(), AssetError> {
        let def = light.get_ref();
        let kind = *def.kind.get_ref();
        let entity = format!("light[{index}]");
        let keys: [(&str, Option<Range<usize>>); 12] = [
            ("direction", def.direction.as_ref().map(S::span)),
            ("position", def.position.as_ref().map(S::span)),
            ("attenuation", def.attenuation.as_ref().map(S::span)),
            ("range", def.range.as_ref().map(S::span)),
            ("cutoff_deg", def.cutoff_deg.as_ref().map(S::span)),
            ("exponent", def.exponent.as_ref().map(S::span)),
            ("shadows", def.shadows.as_ref().map(S::span)),
            ("radius", def.radius.as_ref().map(S::span)),
            ("shadow_map_size", def.shadow_map_size.as_ref().map(S::span)),
            ("shadow_filter", def.shadow_filter.as_ref().map(S::span)),
            ("pcf_kernel", def.pcf_kernel.as_ref().map(S::span)),
            ("pcss_taps", def.pcss_taps.as_ref().map(S::span)),
        ];
        const SHADOW_KEYS: [&str; 6] = [
            "shadows",
            "radius",
            "shadow_map_size",
            "shadow_filter",
            "pcf_kernel",
            "pcss_taps",
        ];
        let (own, required): (&[&str], &[(&str, &str)]) = match kind {
            LightKind::Directional => (
                &["direction"],
                &[("direction", "the direction the light travels")],
            ),
            LightKind::Point => (
                &["position", "attenuation", "range"],
                &[("position", "where the light is")],
            ),
            LightKind::Spot => (
                &[
                    "position",
                    "direction",
                    "attenuation",
                    "range",
                    "cutoff_deg",
                    "exponent",
                ],
                &[
                    ("position", "where the light is"),
                    ("direction", "the axis of the cone"),
                    ("cutoff_deg", "the cone's half-angle in degrees"),
                ],
            ),
        };
        let allowed: Vec<&str> = own.iter().chain(&SHADOW_KEYS).copied().collect();
        if let Some((key, span)) = foreign_key(&keys, &allowed) {
            return Err(self.entity_error(
                span,
                format!("{entity}.{key}"),
                format!(
                    "not allowed for a {} light (it takes: name, kind, intensity, {})",
                    kind.name(),
                    allowed.join(", ")
                ),
            ));
        }
        for (key, what) in required {
            if written_span(&keys, key).is_none() {
                return Err(self.entity_error(
                    light.span(),
                    format!("{entity}.{key}"),
                    format!("required for a {} light ({what})", kind.name()),
                ));
            }
        }
        let span_of = |field: &str| -> Range<usize> {
            let key = match field {
                "C_1" | "C_2" => "attenuation",
                other => other,
            };
            written_span(&keys, key)
                .or_else(|| {
                    (key == "intensity")
                        .then(|| def.intensity.as_ref().map(S::span))
                        .flatten()
                })
                .unwrap_or(light.span())
        };
        let fail = |e: FieldError| {
            let entity = if matches!(e.field, "C_1" | "C_2") {
                format!("{entity}.attenuation")
            } else {
                entity.clone()
            };
            self.invalid(span_of(e.field), entity, e)
        };
        let intensity = value(&def.intensity).map_or(Vec3::ONE, |c| c.0);
        let direction = value(&def.direction).map_or(Vec3::NEG_Y, |d| d.0);
        let position = value(&def.position).map_or(Vec3::ZERO, |p| p.0);
        let attenuation = value(&def.attenuation)
            .map_or(Ok(Attenuation::NONE), |Pair([c1, c2])| {
                Attenuation::new(c1, c2)
            })
            .and_then(|a| match value(&def.range) {
                Some(range) => a.with_range(range),
                None => Ok(a),
            });
        let defaults = LightShadows::default();
        let kernel = value(&def.pcf_kernel).unwrap_or(defaults.pcf_kernel);
        let (soft, kernel) = match value(&def.shadow_filter).unwrap_or(ShadowFilterDef::Pcss) {
            ShadowFilterDef::Hard => (false, 1),
            ShadowFilterDef::Pcf => (false, kernel),
            ShadowFilterDef::Pcss => (true, kernel),
        };
        let shadows = LightShadows::new(
            value(&def.shadows).unwrap_or(false),
            value(&def.radius).unwrap_or(0.0),
        )
        .and_then(|s| s.with_map_size(value(&def.shadow_map_size).unwrap_or(defaults.map_size)))
        .and_then(|s| s.with_filter(soft, kernel))
        .and_then(|s| s.with_pcss_taps(value(&def.pcss_taps).unwrap_or(defaults.pcss_taps)))
        .map_err(fail)?;
        let name = Name::new(
            def.name
                .as_ref()
                .map_or_else(|| entity.clone(), |n| n.get_ref().clone()),
        );
        match kind {
            LightKind::Directional => {
                let mut l = DirectionalLight::new(direction, intensity).map_err(fail)?;
                l.shadows = shadows;
                self.world.spawn((name, l));
            }
            LightKind::Point => {
                let mut l = PointLight::new(position, intensity, attenuation.map_err(fail)?)
                    .map_err(fail)?;
                l.shadows = shadows;
                self.world.spawn((name, l));
            }
            LightKind::Spot => {
                let cone = SpotCone::new(
                    value(&def.cutoff_deg).unwrap_or(f32::NAN),
                    value(&def.exponent).unwrap_or(DEFAULT_SPOT_EXPONENT),
                )
                .map_err(fail)?;
                let mut l = SpotLight::new(
                    position,
                    direction,
                    intensity,
                    attenuation.map_err(fail)?,
                    cone,
                )
                .map_err(fail)?;
                l.shadows = shadows;
                self.world.spawn((name, l));
            }
        }
        Ok(())
    }

    fn camera(&self, camera: &S<CameraDef>) -> Result<Camera, AssetError> {
        let def = camera.get_ref();
        let projection_kind = value(&def.projection).unwrap_or(ProjectionDef::Perspective);
        let misplaced = match projection_kind {
            ProjectionDef::Perspective => def.height.as_ref().map(|h| {
                (
                    "height",
                    h.span(),
                    "only for an orthographic camera (a perspective one uses fov_y_deg)",
                )
            }),
            ProjectionDef::Orthographic => def.fov_y_deg.as_ref().map(|f| {
                (
                    "fov_y_deg",
                    f.span(),
                    "only for a perspective camera (an orthographic one uses height)",
                )
            }),
        };
        if let Some((key, span, message)) = misplaced {
            return Err(self.entity_error(span, format!("camera.{key}"), message));
        }
        let required = |key: &str, v: Option<Vec3>, what: &str| {
            v.ok_or_else(|| {
                self.entity_error(
                    camera.span(),
                    format!("camera.{key}"),
                    format!("required ({what})"),
                )
            })
        };
        let eye = required("eye", value(&def.eye).map(|x| x.0), "where the camera is")?;
        let target = required(
            "target",
            value(&def.target).map(|x| x.0),
            "the point it looks at",
        )?;
        let projection = match projection_kind {
            ProjectionDef::Perspective => Projection::Perspective {
                fov_y_deg: value(&def.fov_y_deg).unwrap_or(DEFAULT_FOV_Y_DEG),
            },
            ProjectionDef::Orthographic => Projection::Orthographic {
                height: value(&def.height).ok_or_else(|| {
                    self.entity_error(
                        camera.span(),
                        "camera.height",
                        "required for an orthographic camera (the world units visible vertically)",
                    )
                })?,
            },
        };
        let far = value(&def.far)
            .map(|f| f.0)
            .unwrap_or(match projection_kind {
                ProjectionDef::Perspective => f32::INFINITY,
                ProjectionDef::Orthographic => DEFAULT_ORTHOGRAPHIC_FAR,
            });
        Camera::new(
            eye,
            target,
            value(&def.up).map_or(Vec3::Y, |u| u.0),
            projection,
            value(&def.near).unwrap_or(DEFAULT_NEAR),
            far,
        )
        .map_err(|e| {
            let span = match e.field {
                "eye" => def.eye.as_ref().map(S::span),
                "target" => def.target.as_ref().map(S::span),
                "up" => def.up.as_ref().map(S::span),
                "fov_y_deg" => def.fov_y_deg.as_ref().map(S::span),
                "height" => def.height.as_ref().map(S::span),
                "near" => def.near.as_ref().map(S::span),
                "far" => def.far.as_ref().map(S::span),
                _ => None,
            };
            self.invalid(span.unwrap_or(camera.span()), "camera", e)
        })
    }
}

#[cfg(test)]
mod tests;

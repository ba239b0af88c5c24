//! The scene file's shape, as serde types. Every value is [`Spanned`], so
//! that validation after parsing can still point at the line and column of
//! the key at fault. Unknown keys are refused (`deny_unknown_fields`).
//!
//! Kind-dependent rules (a spot light needs `cutoff_deg`, a directional
//! light has no `position`) are checked when the scene is built, not here:
//! flat tables with optional keys give far better messages than serde's
//! tagged enums.

use std::fmt;

use glam::Vec3;
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

/// A spanned value.
pub(crate) type S<T> = Spanned<T>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneDoc {
    pub render: Option<S<RenderDef>>,
    pub camera: Option<S<CameraDef>>,
    pub ambient: Option<S<AmbientDef>>,
    #[serde(default)]
    pub light: Vec<S<LightDef>>,
    #[serde(default)]
    pub object: Vec<S<ObjectDef>>,
}

/// `[render]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RenderDef {
    pub width: Option<S<u32>>,
    pub height: Option<S<u32>>,
    pub background: Option<S<Rgb>>,
    pub encoding: Option<S<EncodingDef>>,
}

/// `encoding = "srgb" | "linear"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum EncodingDef {
    Srgb,
    Linear,
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraDef {
    pub eye: Option<S<Xyz>>,
    pub target: Option<S<Xyz>>,
    pub up: Option<S<Xyz>>,
    pub projection: Option<S<ProjectionDef>>,
    pub fov_y_deg: Option<S<f32>>,
    pub height: Option<S<f32>>,
    pub near: Option<S<f32>>,
    pub far: Option<S<Far>>,
}

/// `projection = "perspective" | "orthographic"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ProjectionDef {
    Perspective,
    Orthographic,
}

/// `[ambient]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AmbientDef {
    pub intensity: Option<S<Rgb>>,
}

/// One `[[light]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LightDef {
    pub name: Option<S<String>>,
    pub kind: S<LightKind>,
    pub direction: Option<S<Xyz>>,
    pub position: Option<S<Xyz>>,
    pub intensity: Option<S<Rgb>>,
    pub attenuation: Option<S<Pair>>,
    pub range: Option<S<f32>>,
    pub cutoff_deg: Option<S<f32>>,
    pub exponent: Option<S<f32>>,
    pub shadows: Option<S<bool>>,
    pub radius: Option<S<f32>>,
    pub shadow_map_size: Option<S<u32>>,
    pub shadow_filter: Option<S<ShadowFilterDef>>,
    pub pcf_kernel: Option<S<u32>>,
    pub pcss_taps: Option<S<u32>>,
}

/// `shadow_filter = "hard" | "pcf" | "pcss"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ShadowFilterDef {
    Hard,
    Pcf,
    Pcss,
}

/// `kind = "directional" | "point" | "spot"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum LightKind {
    Directional,
    Point,
    Spot,
}

impl LightKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Directional => "directional",
            Self::Point => "point",
            Self::Spot => "spot",
        }
    }
}

/// One `[[object]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObjectDef {
    pub name: Option<S<String>>,
    pub mesh: S<MeshDef>,
    pub translation: Option<S<Xyz>>,
    pub rotation_deg: Option<S<Xyz>>,
    pub scale: Option<S<ScaleDef>>,
    pub shading: Option<S<ShadingDef>>,
    pub casts_shadows: Option<S<bool>>,
    pub receives_shadows: Option<S<bool>>,
    pub double_sided: Option<S<bool>>,
    pub up: Option<S<UpDef>>,
    pub material: Option<S<MaterialDef>>,
}

/// `up = "y" | "z"`: which axis of the object's mesh points up.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum UpDef {
    Y,
    Z,
}

/// `shading = "flat" | "gouraud" | "phong"`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ShadingDef {
    Flat,
    Gouraud,
    Phong,
}

/// `[object.material]`: every key optional, overriding the mesh's own.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialDef {
    pub ka: Option<S<f32>>,
    pub kd: Option<S<f32>>,
    pub ks: Option<S<f32>>,
    pub diffuse: Option<S<Rgb>>,
    pub specular: Option<S<Rgb>>,
    pub shininess: Option<S<f32>>,
}

/// `mesh = "path"` or `mesh = { shape = ..., ... }`.
#[derive(Debug)]
pub(crate) enum MeshDef {
    Path(String),
    Shape(Box<ShapeDef>),
}

/// A built-in shape table. Which keys each shape takes is checked when the
/// scene is built.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ShapeDef {
    pub shape: S<ShapeKind>,
    pub radius: Option<S<f32>>,
    pub segments: Option<S<u32>>,
    pub size: Option<S<f32>>,
    pub subdivisions: Option<S<u32>>,
    pub major_radius: Option<S<f32>>,
    pub minor_radius: Option<S<f32>>,
    pub sides: Option<S<u32>>,
}

/// `shape = "sphere" | "plane" | "cube" | "torus"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ShapeKind {
    Sphere,
    Plane,
    Cube,
    Torus,
}

impl ShapeKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Plane => "plane",
            Self::Cube => "cube",
            Self::Torus => "torus",
        }
    }
}

impl<'de> Deserialize<'de> for MeshDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct MeshVisitor;
        impl<'de> Visitor<'de> for MeshVisitor {
            type Value = MeshDef;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a model path (\"models/x.obj\") or a shape table ({ shape = \"sphere\", ... })")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<MeshDef, E> {
                Ok(MeshDef::Path(v.to_owned()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<MeshDef, A::Error> {
                ShapeDef::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(|shape| MeshDef::Shape(Box::new(shape)))
            }
        }
        deserializer.deserialize_any(MeshVisitor)
    }
}

/// Reads exactly `N` numbers from a sequence.
fn numbers<'de, A: SeqAccess<'de>, const N: usize>(
    mut seq: A,
    expecting: &dyn de::Expected,
) -> Result<[f32; N], A::Error> {
    let mut out = [0.0; N];
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = seq
            .next_element::<f64>()?
            .ok_or_else(|| de::Error::invalid_length(i, expecting))? as f32;
    }
    if seq.next_element::<de::IgnoredAny>()?.is_some() {
        return Err(de::Error::invalid_length(N + 1, expecting));
    }
    Ok(out)
}

macro_rules! number_visits {
    ($make:expr) => {
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            Ok($make(v as f32))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            Ok($make(v as f32))
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            Ok($make(v as f32))
        }
    };
}

/// `[x, y, z]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Xyz(pub Vec3);

impl<'de> Deserialize<'de> for Xyz {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct XyzVisitor;
        impl<'de> Visitor<'de> for XyzVisitor {
            type Value = Xyz;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an array of three numbers [x, y, z]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Xyz, A::Error> {
                numbers::<A, 3>(seq, &self).map(|v| Xyz(Vec3::from(v)))
            }
        }
        deserializer.deserialize_any(XyzVisitor)
    }
}

/// A colour or intensity: `[r, g, b]`, or one number for grey.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rgb(pub Vec3);

impl<'de> Deserialize<'de> for Rgb {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RgbVisitor;
        impl<'de> Visitor<'de> for RgbVisitor {
            type Value = Rgb;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number (grey) or an array of three numbers [r, g, b]")
            }
            number_visits!(|v| Rgb(Vec3::splat(v)));
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Rgb, A::Error> {
                numbers::<A, 3>(seq, &self).map(|v| Rgb(Vec3::from(v)))
            }
        }
        deserializer.deserialize_any(RgbVisitor)
    }
}

/// `scale`: one number (uniform) or `[x, y, z]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ScaleDef(pub Vec3);

impl<'de> Deserialize<'de> for ScaleDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ScaleVisitor;
        impl<'de> Visitor<'de> for ScaleVisitor {
            type Value = ScaleDef;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number (uniform scale) or an array of three numbers [x, y, z]")
            }
            number_visits!(|v| ScaleDef(Vec3::splat(v)));
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<ScaleDef, A::Error> {
                numbers::<A, 3>(seq, &self).map(|v| ScaleDef(Vec3::from(v)))
            }
        }
        deserializer.deserialize_any(ScaleVisitor)
    }
}

/// `attenuation = [C_1, C_2]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pair(pub [f32; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct PairVisitor;
        impl<'de> Visitor<'de> for PairVisitor {
            type Value = Pair;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an array of two numbers [C_1, C_2]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Pair, A::Error> {
                numbers::<A, 2>(seq, &self).map(Pair)
            }
        }
        deserializer.deserialize_any(PairVisitor)
    }
}

/// `far`: a number, or `"inf"` for an infinite far plane (perspective only).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Far(pub f32);

impl<'de> Deserialize<'de> for Far {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct FarVisitor;
        impl<'de> Visitor<'de> for FarVisitor {
            type Value = Far;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or \"inf\"")
            }
            number_visits!(Far);
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Far, E> {
                match v {
                    "inf" | "infinity" => Ok(Far(f32::INFINITY)),
                    _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
        }
        deserializer.deserialize_any(FarVisitor)
    }
}

/// The keys each table accepts, for "expected one of" messages and the
/// table's name in them. Kept in sync with the structs by a test.
pub(crate) const TABLES: &[(&str, &[&str])] = &[
    (
        "the top level",
        &["render", "camera", "ambient", "light", "object"],
    ),
    ("[render]", &["width", "height", "background", "encoding"]),
    (
        "[camera]",
        &[
            "eye",
            "target",
            "up",
            "projection",
            "fov_y_deg",
            "height",
            "near",
            "far",
        ],
    ),
    ("[ambient]", &["intensity"]),
    (
        "[[light]]",
        &[
            "name",
            "kind",
            "direction",
            "position",
            "intensity",
            "attenuation",
            "range",
            "cutoff_deg",
            "exponent",
            "shadows",
            "radius",
            "shadow_map_size",
            "shadow_filter",
            "pcf_kernel",
            "pcss_taps",
        ],
    ),
    (
        "[[object]]",
        &[
            "name",
            "mesh",
            "translation",
            "rotation_deg",
            "scale",
            "shading",
            "casts_shadows",
            "receives_shadows",
            "double_sided",
            "up",
            "material",
        ],
    ),
    (
        "[object.material]",
        &["ka", "kd", "ks", "diffuse", "specular", "shininess"],
    ),
    (
        "the mesh shape table",
        &[
            "shape",
            "radius",
            "segments",
            "size",
            "subdivisions",
            "major_radius",
            "minor_radius",
            "sides",
        ],
    ),
];

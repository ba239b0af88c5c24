//! MTL material libraries: checked before tobj parses them, then mapped onto
//! docs/MODEL.md §5's materials.
//!
//! # The mapping
//!
//! MTL's illumination model 2 computes `Ka·I_a + Kd·I·cos + Ks·I·cos^Ns`;
//! docs/MODEL.md §6 computes `k_a·I_a·O_d + k_d·I·O_d·cos + k_s·I·O_s·cos^O_e`. Each
//! MTL colour `K` is split into a magnitude `m(K) = max(K_r, K_g, K_b)` and a
//! hue `K / m(K)` (white when `m(K) = 0`), so that `k·O = K`:
//!
//! | Umbra | from MTL | when missing |
//! |---|---|---|
//! | `O_d` | `Kd / m(Kd)` | `Kd = (0.8, 0.8, 0.8)` |
//! | `k_d` | `m(Kd)` | |
//! | `O_s` | `Ks / m(Ks)` | white |
//! | `k_s` | `m(Ks)`, or 0 for `illum 0` and `illum 1` (no highlights) | 0 |
//! | `k_a` | `m(Ka)` (the ambient term takes `O_d`'s hue, not `Ka`'s) | 0.1 |
//! | `O_e` | `Ns` | 16 |
//!
//! Each `k` is clamped into `[0, 1]` (negative → 0). When `k_a + k_d + k_s`
//! then exceeds 1 — common: many exporters write `Ka 1 1 1` — all three are
//! divided by their sum, which keeps their ratios. One warning per file lists
//! the materials that needed either step. Textures (`map_*`, `bump`) and
//! `d`, `Ni`, `Ke`, `Tf` are ignored, with one warning per file for textures.

use std::path::Path;

use glam::Vec3;
use umbra_scene::{Material, MaterialParams};

use crate::error::Location;

/// Rewrites an MTL file so that tobj cannot choke on it: every colour line
/// gets exactly three numbers (`Kd 0.5` means `Kd 0.5 0.5 0.5`), spectral
/// and CIE-XYZ colours are dropped, and every number tobj will parse is
/// checked first. Line numbers are kept, so errors can name them.
pub(crate) fn sanitize(text: &str) -> Result<String, (Location, String)> {
    let mut out = String::with_capacity(text.len());
    for (index, raw_line) in text.lines().enumerate() {
        let at = Location::line(index + 1);
        let line = raw_line.trim();
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let numbers = |words: std::str::SplitWhitespace<'_>| -> Result<Vec<f32>, String> {
            words
                .map(|w| {
                    w.parse::<f32>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| format!("{keyword}: \"{w}\" is not a finite number"))
                })
                .collect()
        };
        match keyword {
            "Ka" | "Kd" | "Ks" | "Ke" => {
                let rest: Vec<&str> = words.clone().collect();
                if matches!(rest.first(), Some(&"spectral") | Some(&"xyz")) {
                    // Spectral and CIE-XYZ colours: not modelled; keep the line count.
                    out.push_str("# ");
                    out.push_str(line);
                } else {
                    let values = numbers(words).map_err(|e| (at, e))?;
                    let rgb = match values[..] {
                        [grey] => [grey; 3],
                        [r, g, b] => [r, g, b],
                        _ => {
                            return Err((
                                at,
                                format!(
                                    "{keyword} needs one number (grey) or three (r g b), found {}",
                                    values.len()
                                ),
                            ));
                        }
                    };
                    out.push_str(&format!("{keyword} {} {} {}", rgb[0], rgb[1], rgb[2]));
                }
            }
            "Ns" | "Ni" | "d" => {
                let values = numbers(words).map_err(|e| (at, e))?;
                if values.len() != 1 {
                    return Err((
                        at,
                        format!("{keyword} needs one number, found {}", values.len()),
                    ));
                }
                out.push_str(&format!("{keyword} {}", values[0]));
            }
            "illum" => {
                let model = words.next().and_then(|w| w.parse::<u8>().ok());
                match model {
                    Some(model) => out.push_str(&format!("illum {model}")),
                    None => {
                        return Err((
                            at,
                            "illum needs an illumination model number (0 to 10)".into(),
                        ));
                    }
                }
            }
            "newmtl" => {
                let name = line["newmtl".len()..].trim();
                if name.is_empty() {
                    return Err((at, "newmtl needs a material name".into()));
                }
                out.push_str("newmtl ");
                out.push_str(name);
            }
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    Ok(out)
}

/// What mapping a file's materials needed, for its one warning.
#[derive(Debug, Default)]
pub(crate) struct MappingReport {
    /// Materials whose coefficients were clamped or scaled.
    pub scaled: Vec<String>,
    /// Whether any material names a texture.
    pub has_textures: bool,
}

impl MappingReport {
    /// The warnings for `file`: at most one about scaling, one about textures.
    pub fn warnings(&self, file: &Path) -> Vec<String> {
        let mut warnings = Vec::new();
        if !self.scaled.is_empty() {
            let names: Vec<String> = self.scaled.iter().map(|n| format!("\"{n}\"")).collect();
            warnings.push(format!(
                "{}: k_a + k_d + k_s (from Ka, Kd, Ks) of {} material{} ({}) exceeded 1 or left [0, 1] and {} mapped into range (docs/MODEL.md §5)",
                file.display(),
                names.len(),
                if names.len() == 1 { "" } else { "s" },
                names.join(", "),
                if names.len() == 1 { "was" } else { "were" },
            ));
        }
        if self.has_textures {
            warnings.push(format!(
                "{}: texture maps are ignored (Umbra shades with material colours only)",
                file.display()
            ));
        }
        warnings
    }
}

/// The magnitude and hue of an MTL colour (see the module docs).
fn split(colour: [f32; 3]) -> (f32, Vec3) {
    let c = Vec3::from(colour).max(Vec3::ZERO);
    let m = c.max_element();
    if m > 0.0 {
        (m, (c / m).min(Vec3::ONE))
    } else {
        (0.0, Vec3::ONE)
    }
}

/// Maps one tobj material onto a valid [`Material`] (see the module docs),
/// noting in `report` what needed mapping.
pub(crate) fn map_material(mtl: &tobj::Material, report: &mut MappingReport) -> Material {
    let (kd, diffuse) = split(mtl.diffuse.unwrap_or([0.8; 3]));
    let (ks, specular) = match mtl.illumination_model {
        Some(0 | 1) => (0.0, Vec3::ONE),
        _ => mtl.specular.map_or((0.0, Vec3::ONE), split),
    };
    let ka = mtl.ambient.map_or(0.1, |a| split(a).0);
    let mut k = [ka, kd, ks];
    let mut mapped = false;
    for k in &mut k {
        if *k > 1.0 {
            *k = 1.0;
            mapped = true;
        }
    }
    let negative = [mtl.ambient, mtl.diffuse, mtl.specular]
        .iter()
        .flatten()
        .any(|c| c.iter().any(|&v| v < 0.0));
    let sum: f32 = k.iter().sum();
    if sum > 1.0 {
        k = k.map(|k| k / sum);
        mapped = true;
    }
    if mapped || negative {
        report.scaled.push(mtl.name.clone());
    }
    report.has_textures |= [
        &mtl.ambient_texture,
        &mtl.diffuse_texture,
        &mtl.specular_texture,
        &mtl.normal_texture,
        &mtl.shininess_texture,
        &mtl.dissolve_texture,
    ]
    .iter()
    .any(|t| t.is_some());
    let params = MaterialParams {
        ka: k[0],
        kd: k[1],
        ks: k[2],
        diffuse,
        specular,
        shininess: mtl.shininess.unwrap_or(16.0).max(0.0),
    };
    // The division above can leave the sum a rounding error above 1; shave
    // it off rather than fail.
    Material::new(params)
        .or_else(|_| {
            Material::new(MaterialParams {
                ka: params.ka * 0.999_99,
                kd: params.kd * 0.999_99,
                ks: params.ks * 0.999_99,
                ..params
            })
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mtl(ka: Option<[f32; 3]>, kd: Option<[f32; 3]>, ks: Option<[f32; 3]>) -> tobj::Material {
        tobj::Material {
            name: "m".into(),
            ambient: ka,
            diffuse: kd,
            specular: ks,
            shininess: Some(50.0),
            ..Default::default()
        }
    }

    #[test]
    fn mtl_colours_split_into_coefficient_and_hue() {
        // (Ka, Kd, Ks) → (k_a, k_d, k_s, O_d, O_s, needed mapping)
        let cases = [
            (
                mtl(Some([0.1; 3]), Some([0.6, 0.3, 0.0]), Some([0.2; 3])),
                [0.1, 0.6, 0.2],
                Vec3::new(1.0, 0.5, 0.0),
                Vec3::ONE,
                false,
            ),
            (
                // Blender's Ka 1 1 1: the sum 1 + 0.8 + 0.5 = 2.3 is divided out.
                mtl(Some([1.0; 3]), Some([0.8; 3]), Some([0.5; 3])),
                [1.0 / 2.3, 0.8 / 2.3, 0.5 / 2.3],
                Vec3::ONE,
                Vec3::ONE,
                true,
            ),
            (
                mtl(None, None, None),
                [0.1, 0.8, 0.0],
                Vec3::ONE,
                Vec3::ONE,
                false,
            ),
            (
                mtl(Some([0.0; 3]), Some([2.0, 1.0, 0.0]), Some([0.0, 0.0, 0.4])),
                [0.0, 1.0 / 1.4, 0.4 / 1.4],
                Vec3::new(1.0, 0.5, 0.0),
                Vec3::Z,
                true,
            ),
        ];
        for (input, k, diffuse, specular, mapped) in cases {
            let mut report = MappingReport::default();
            let m = map_material(&input, &mut report);
            let got = [m.ka(), m.kd(), m.ks()];
            for (g, e) in got.iter().zip(k) {
                assert!((g - e).abs() < 1e-5, "{input:?}: {got:?} vs {k:?}");
            }
            assert!((m.diffuse() - diffuse).length() < 1e-6, "{input:?}");
            assert!((m.specular() - specular).length() < 1e-6, "{input:?}");
            assert_eq!(m.shininess(), 50.0);
            assert_eq!(report.scaled.len(), usize::from(mapped), "{input:?}");
        }
    }

    #[test]
    fn illumination_models_without_highlights_drop_k_s() {
        let mut input = mtl(Some([0.1; 3]), Some([0.5; 3]), Some([0.4; 3]));
        input.illumination_model = Some(1);
        let m = map_material(&input, &mut MappingReport::default());
        assert_eq!(m.ks(), 0.0);
    }

    #[test]
    fn sanitizing_completes_grey_colours_and_names_bad_lines() {
        let good = sanitize("newmtl a\nKd 0.5\nKa spectral x.rfl\nNs 10\n").unwrap();
        assert_eq!(
            good,
            "newmtl a\nKd 0.5 0.5 0.5\n# Ka spectral x.rfl\nNs 10\n"
        );
        let cases = [
            ("newmtl a\nKd 0.5 0.5\n", 2, "found 2"),
            ("newmtl a\n\nKs 1 nan 1\n", 3, "not a finite number"),
            ("Ns\n", 1, "needs one number"),
            ("illum x\n", 1, "illum"),
            ("newmtl   \n", 1, "material name"),
        ];
        for (text, line, needle) in cases {
            let (at, message) = sanitize(text).unwrap_err();
            assert_eq!(at.line, line, "{text:?}");
            assert!(message.contains(needle), "{text:?}: {message}");
        }
    }
}

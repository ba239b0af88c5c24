//! glTF's metallic-roughness materials mapped onto docs/MODEL.md §5's Phong
//! materials.
//!
//! # The mapping
//!
//! With base colour `B` (linear RGB, the factor only: textures are ignored),
//! metallic `m` and roughness `ρ` (both clamped into `[0, 1]`):
//!
//! | Umbra | formula | why |
//! |---|---|---|
//! | `O_d` | `B` | the albedo |
//! | `O_s` | `(1 − m) · white + m · B` | dielectrics reflect white highlights, metals tinted ones |
//! | `O_e` | `clamp(2 / ρ⁴ − 2, 1, 1024)`, with `ρ ≥ 0.05` | the usual Blinn-Phong ↔ GGX correspondence `n = 2/α² − 2`, `α = ρ²` |
//! | `k_s` | `0.9 · (1 − ρ)² · (0.25 + 0.75 · m)` | smooth surfaces show strong highlights, metals stronger than dielectrics |
//! | `k_d` | `(0.9 − k_s) · (1 − m · (1 − ρ))` | smooth metals have no diffuse term; rough ones scatter like a diffuse surface |
//! | `k_a` | `0.1` | a little ambient, as Umbra's presets have |
//!
//! `k_a + k_d + k_s ≤ 1` always holds. glTF's defaults (no material at all)
//! give Umbra's default white matte material instead of the spec's
//! fully-metallic rough white, which the mapping would turn into nearly the
//! same thing.

use glam::Vec3;
use umbra_scene::{Material, MaterialParams};

/// Maps the factors of a metallic-roughness material (see the module docs).
pub(crate) fn map_pbr(base_colour: [f32; 4], metallic: f32, roughness: f32) -> Material {
    let unit = |v: f32| {
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            1.0
        }
    };
    let base = Vec3::new(
        unit(base_colour[0]),
        unit(base_colour[1]),
        unit(base_colour[2]),
    );
    let m = unit(metallic);
    let rho = unit(roughness);
    let ks = 0.9 * (1.0 - rho).powi(2) * (0.25 + 0.75 * m);
    let kd = (0.9 - ks) * (1.0 - m * (1.0 - rho));
    let alpha = rho.max(0.05).powi(2);
    let shininess = (2.0 / (alpha * alpha) - 2.0).clamp(1.0, 1024.0);
    Material::new(MaterialParams {
        ka: 0.1,
        kd,
        ks,
        diffuse: base,
        specular: Vec3::ONE.lerp(base, m),
        shininess,
    })
    .expect("the mapping stays inside docs/MODEL.md §5's ranges")
}

/// The Umbra material of a glTF material.
pub(crate) fn map(material: &gltf::Material<'_>) -> Material {
    if material.index().is_none() {
        return Material::default();
    }
    let pbr = material.pbr_metallic_roughness();
    map_pbr(
        pbr.base_color_factor(),
        pbr.metallic_factor(),
        pbr.roughness_factor(),
    )
}

/// Whether a material uses any texture (which Umbra ignores).
pub(crate) fn has_textures(material: &gltf::Material<'_>) -> bool {
    let pbr = material.pbr_metallic_roughness();
    pbr.base_color_texture().is_some()
        || pbr.metallic_roughness_texture().is_some()
        || material.normal_texture().is_some()
        || material.occlusion_texture().is_some()
        || material.emissive_texture().is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metallic_roughness_maps_into_spec_5_ranges() {
        // (metallic, roughness) → (k_d, k_s, O_e)
        let cases = [
            (0.0, 1.0, 0.9, 0.0, 1.0),
            (0.0, 0.5, 0.9 - 0.05625, 0.05625, 30.0),
            (1.0, 0.0, 0.0, 0.9, 1024.0),
            (1.0, 1.0, 0.9, 0.0, 1.0),
            (
                0.5,
                0.3,
                (0.9 - 0.9 * 0.49 * 0.625) * 0.65,
                0.9 * 0.49 * 0.625,
                2.0 / 0.3f32.powi(4) - 2.0,
            ),
        ];
        for (m, rho, kd, ks, shininess) in cases {
            let material = map_pbr([0.8, 0.4, 0.2, 1.0], m, rho);
            assert!(
                (material.kd() - kd).abs() < 1e-5,
                "m {m} ρ {rho}: k_d {}",
                material.kd()
            );
            assert!(
                (material.ks() - ks).abs() < 1e-5,
                "m {m} ρ {rho}: k_s {}",
                material.ks()
            );
            assert!(
                (material.shininess() - shininess).abs() < 1e-2 * shininess,
                "m {m} ρ {rho}: {}",
                material.shininess()
            );
            assert_eq!(material.ka(), 0.1);
            assert_eq!(material.diffuse(), Vec3::new(0.8, 0.4, 0.2));
        }
        // Metals tint their highlights.
        assert_eq!(
            map_pbr([0.8, 0.4, 0.2, 1.0], 1.0, 0.2).specular(),
            Vec3::new(0.8, 0.4, 0.2)
        );
        // Out-of-range factors are clamped, not refused.
        let wild = map_pbr([2.0, -1.0, f32::NAN, 1.0], 7.0, -3.0);
        assert_eq!(wild.diffuse(), Vec3::new(1.0, 0.0, 1.0));
    }
}

//! The raster core on its own: a checkered floor that runs behind the camera
//! (near-plane clipping), a cube with a colour per face (depth test), and a
//! fan of 360 slivers (watertight shared edges), written to a PNG.
//!
//! ```text
//! cargo run --release --example triangles -- [OUT.png] [--affine]
//! ```
//!
//! With `--affine` the attributes are interpolated in screen space instead of
//! perspective-correctly: the floor's checkers visibly bend.

use std::f32::consts::TAU;

use glam::{Mat4, Vec3, Vec4};
use umbra::raster::{
    ClipVertex, CullMode, DrawState, Fragment, FragmentShader, Framebuffer, Interpolation,
    Rasterizer,
};

/// Attributes: texture coordinates (u, v) and a linear RGB colour.
const ATTRS: usize = 5;

/// A checker pattern in (u, v) times the interpolated colour.
struct Checker;

impl FragmentShader<ATTRS> for Checker {
    fn shade(&self, fragment: &Fragment<ATTRS>) -> Vec4 {
        let [u, v, r, g, b] = fragment.attrs;
        let odd = (u.floor() as i64 + v.floor() as i64).rem_euclid(2) == 1;
        let shade = if odd { 0.35 } else { 1.0 };
        Vec4::new(r * shade, g * shade, b * shade, 1.0)
    }
}

/// A mesh in world space with per-vertex attributes.
#[derive(Default)]
struct Mesh {
    positions: Vec<Vec3>,
    attrs: Vec<[f32; ATTRS]>,
    triangles: Vec<[u32; 3]>,
}

impl Mesh {
    fn vertex(&mut self, pos: Vec3, attrs: [f32; ATTRS]) -> u32 {
        self.positions.push(pos);
        self.attrs.push(attrs);
        self.positions.len() as u32 - 1
    }

    fn quad(&mut self, corners: [Vec3; 4], uv_scale: f32, rgb: [f32; 3]) {
        let uv = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let ids: Vec<u32> = corners
            .iter()
            .zip(uv)
            .map(|(&p, [u, v])| {
                self.vertex(p, [u * uv_scale, v * uv_scale, rgb[0], rgb[1], rgb[2]])
            })
            .collect();
        self.triangles.push([ids[0], ids[1], ids[2]]);
        self.triangles.push([ids[0], ids[2], ids[3]]);
    }

    fn clip_vertices(&self, view_projection: Mat4) -> Vec<ClipVertex<ATTRS>> {
        self.positions
            .iter()
            .zip(&self.attrs)
            .map(|(p, a)| ClipVertex::new(view_projection * p.extend(1.0), *a))
            .collect()
    }
}

fn floor() -> Mesh {
    let mut mesh = Mesh::default();
    let (near, far, half) = (6.0, -40.0, 30.0);
    mesh.quad(
        [
            Vec3::new(-half, 0.0, near),
            Vec3::new(half, 0.0, near),
            Vec3::new(half, 0.0, far),
            Vec3::new(-half, 0.0, far),
        ],
        23.0,
        [0.9, 0.9, 0.85],
    );
    mesh
}

fn cube(centre: Vec3, half: f32) -> Mesh {
    let mut mesh = Mesh::default();
    let faces: [(Vec3, Vec3, [f32; 3]); 6] = [
        (Vec3::X, Vec3::Y, [0.9, 0.25, 0.2]),
        (Vec3::NEG_X, Vec3::Y, [0.2, 0.8, 0.3]),
        (Vec3::Y, Vec3::Z, [0.95, 0.85, 0.2]),
        (Vec3::NEG_Y, Vec3::Z, [0.5, 0.5, 0.5]),
        (Vec3::Z, Vec3::Y, [0.25, 0.4, 0.95]),
        (Vec3::NEG_Z, Vec3::Y, [0.8, 0.3, 0.9]),
    ];
    for (normal, up, rgb) in faces {
        let right = up.cross(normal);
        let corner = |s: f32, t: f32| centre + (normal + right * s + up * t) * half;
        mesh.quad(
            [
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
            ],
            2.0,
            rgb,
        );
    }
    mesh
}

fn sliver_fan(centre: Vec3, radius: f32, count: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let hub = mesh.vertex(centre, [0.5, 0.5, 1.0, 1.0, 1.0]);
    let rim: Vec<u32> = (0..count)
        .map(|i| {
            let angle = TAU * i as f32 / count as f32;
            let hue = i as f32 / count as f32;
            let rgb = [
                0.5 + 0.5 * (TAU * hue).cos(),
                0.5 + 0.5 * (TAU * (hue + 1.0 / 3.0)).cos(),
                0.5 + 0.5 * (TAU * (hue + 2.0 / 3.0)).cos(),
            ];
            let p = centre + Vec3::new(angle.cos(), angle.sin(), 0.0) * radius;
            mesh.vertex(p, [0.5, 0.5, rgb[0], rgb[1], rgb[2]])
        })
        .collect();
    for i in 0..count as usize {
        mesh.triangles
            .push([hub, rim[i], rim[(i + 1) % count as usize]]);
    }
    mesh
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut out = String::from("triangles.png");
    let mut interpolation = Interpolation::Perspective;
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--affine" => interpolation = Interpolation::Affine,
            "-h" | "--help" => {
                println!("usage: triangles [OUT.png] [--affine]");
                return Ok(());
            }
            path => out = path.to_owned(),
        }
    }

    let (width, height) = (960u32, 540u32);
    let mut framebuffer = Framebuffer::new(width, height)?;
    framebuffer.clear_color(Vec4::new(0.05, 0.06, 0.09, 1.0));

    let eye = Vec3::new(0.5, 3.4, 5.0);
    let view = Mat4::look_at_rh(eye, Vec3::new(0.0, 0.9, -4.0), Vec3::Y);
    let projection = Mat4::perspective_infinite_reverse_rh(
        60f32.to_radians(),
        width as f32 / height as f32,
        0.1,
    );
    let view_projection = projection * view;

    let meshes = [
        (floor(), CullMode::None),
        (cube(Vec3::new(-1.6, 1.0, -3.0), 1.0), CullMode::Back),
        (
            sliver_fan(Vec3::new(2.2, 2.2, -6.0), 1.8, 360),
            CullMode::None,
        ),
    ];
    let mut rasterizer = Rasterizer::default();
    for (mesh, cull) in &meshes {
        let state = DrawState {
            cull: *cull,
            interpolation,
            ..DrawState::default()
        };
        let stats = rasterizer.draw(
            &mut framebuffer,
            &mesh.clip_vertices(view_projection),
            &mesh.triangles,
            &state,
            &Checker,
        )?;
        println!(
            "{:>4} triangles: {:>3} clipped, {:>3} culled, {:>4} rasterized, {:>7} fragments",
            stats.submitted, stats.clipped, stats.culled, stats.rasterized, stats.fragments_shaded
        );
    }

    let srgb: Vec<u8> = framebuffer
        .color_rows()
        .iter()
        .flat_map(|c| [c.x, c.y, c.z].map(linear_to_srgb8))
        .collect();
    image::save_buffer(&out, &srgb, width, height, image::ColorType::Rgb8)?;
    println!("wrote {out}");
    Ok(())
}

/// Encodes a linear channel as 8-bit sRGB (IEC 61966-2-1).
fn linear_to_srgb8(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

//! The frame renderer: from a world and a camera to a framebuffer.
//!
//! A frame is: gather the lights into a [`LightSet`], clear, then for each
//! visible entity run the vertex stage (world and clip space, vertex
//! lighting where the shading mode lights vertices) and one draw call with
//! the shader of its shading mode or of the debug view.

use std::time::{Duration, Instant};

use glam::{Mat4, Vec3, Vec4};
use hecs::World;
use umbra_raster::{
    ClipVertex, CullMode, DepthTest, DrawState, DrawStats, FragmentShader, Framebuffer, Rasterizer,
};
use umbra_scene::{Camera, Material, Mesh, MeshData, Shading, ShadowFlags, Transform};
use umbra_shadow::{ShadowMaps, ShadowPassReport};

use crate::illumination::{Eye, MaterialTerms};
use crate::light_set::LightSet;
use crate::options::{RenderOptions, ShadowQuality, View};
use crate::shaders::{
    DepthShader, FlatShader, GouraudShader, LightCountShader, NormalShader, OverdrawShader,
    PHONG_ATTRS, PhongShader, ShadowMaskShader, flat_triangle_colors, gouraud_attrs,
    light_vertices, light_vertices_shadowed, phong_attrs,
};
use crate::stats::{FrameStats, PassStats};
use crate::world_mesh::WorldMesh;

/// Renders frames of a world, keeping its working memory between frames.
///
/// Owns a [`Rasterizer`] (and its thread pool, when
/// [`RenderOptions::threads`] asks for one) and the per-frame buffers —
/// the light set, world-space and clip-space vertices, vertex and triangle
/// colours — so that a steady stream of frames allocates almost nothing.
///
/// Entities with a [`Transform`], a [`Mesh`] and a [`Material`] are drawn
/// (others are not), each with its [`Shading`] component, Phong without
/// one, or [`RenderOptions::shading`] for all. Back-face culling is on;
/// depth is reversed-Z. [`RenderOptions::shadows`] overrides the lights'
/// shadow settings.
#[derive(Debug, Default)]
pub struct Renderer {
    rasterizer: Rasterizer,
    /// What `rasterizer` was built for.
    threads: Option<usize>,
    lights: LightSet,
    shadows: ShadowMaps,
    buffers: DrawBuffers,
}

/// The per-draw buffers, reused from draw to draw.
#[derive(Debug, Default)]
struct DrawBuffers {
    mesh: WorldMesh,
    vertex_colors: Vec<Vec3>,
    triangle_colors: Vec<Vec4>,
    clip0: Vec<ClipVertex<0>>,
    clip3: Vec<ClipVertex<3>>,
    clip6: Vec<ClipVertex<PHONG_ATTRS>>,
}

/// What stays fixed for all draws of a frame.
struct FrameContext {
    view_projection: Mat4,
    eye: Eye,
    state: DrawState,
}

/// Time spent per stage, summed over the draws.
#[derive(Default)]
struct StageTimes {
    vertex: Duration,
    raster: Duration,
}

/// The vertex stage and shader of one draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pipeline {
    Flat,
    Gouraud,
    Phong,
    Depth,
    Normals,
    Overdraw,
    LightCount,
    ShadowMask,
}

impl Pipeline {
    fn new(view: View, shading: Shading) -> Self {
        match (view, shading) {
            (View::Color, Shading::Flat) => Pipeline::Flat,
            (View::Color, Shading::Gouraud) => Pipeline::Gouraud,
            (View::Color, Shading::Phong) => Pipeline::Phong,
            (View::Depth, _) => Pipeline::Depth,
            (View::Normals, _) => Pipeline::Normals,
            (View::Overdraw, _) => Pipeline::Overdraw,
            (View::LightCount, _) => Pipeline::LightCount,
            (View::ShadowMask, _) => Pipeline::ShadowMask,
        }
    }

    /// Whether the shader falls back to face normals.
    fn needs_face_normals(self) -> bool {
        matches!(
            self,
            Pipeline::Phong | Pipeline::Normals | Pipeline::LightCount | Pipeline::ShadowMask
        )
    }
}

impl Renderer {
    /// Renders `world` seen by `camera` into `framebuffer` (cleared first)
    /// and reports what the frame did.
    pub fn render(
        &mut self,
        world: &World,
        camera: &Camera,
        framebuffer: &mut Framebuffer,
        options: &RenderOptions,
    ) -> FrameStats {
        self.use_threads(options.threads);

        let gather_start = Instant::now();
        self.lights.gather_with(world, &options.shadows);
        let gather = gather_start.elapsed();

        let clear_start = Instant::now();
        let clear_color = match options.view {
            View::Color => options.background.extend(1.0),
            _ => Vec4::new(0.0, 0.0, 0.0, 1.0),
        };
        framebuffer.clear_color(clear_color);
        framebuffer.clear_depth(0.0);
        let clear = clear_start.elapsed();

        let shadow_start = Instant::now();
        let aspect = framebuffer.width() as f32 / framebuffer.height() as f32;
        let needs_shadows = matches!(options.view, View::Color | View::ShadowMask);
        let shadow_reports = if needs_shadows && self.lights.shadowed() > 0 {
            self.shadows.update(
                world,
                camera,
                aspect,
                self.lights.shadow_lights(),
                &mut self.rasterizer,
            )
        } else {
            self.shadows.clear();
            Vec::new()
        };
        let shadow = shadow_start.elapsed();
        let overdraw = options.view == View::Overdraw;
        let frame = FrameContext {
            view_projection: camera.view_projection(aspect),
            eye: Eye::from_camera(camera),
            state: DrawState {
                cull: CullMode::Back,
                depth_test: if overdraw {
                    DepthTest::Off
                } else {
                    DepthTest::Greater
                },
                depth_write: !overdraw,
                interpolation: options.interpolation,
            },
        };

        let mut times = StageTimes::default();
        let mut raster = DrawStats::default();
        let mut draws = 0;
        let mut query = world.query::<(
            &Transform,
            &Mesh,
            &Material,
            Option<&Shading>,
            Option<&ShadowFlags>,
        )>();
        for (transform, mesh, material, shading, flags) in query.iter() {
            let receives = flags.is_none_or(|f| f.receives) && !shadow_reports.is_empty();
            let shading = options
                .shading
                .or_else(|| shading.copied())
                .unwrap_or_default();
            let pipeline = Pipeline::new(options.view, shading);
            let draw = self.draw_entity(
                framebuffer,
                &frame,
                pipeline,
                (transform, &**mesh, material),
                receives,
                &mut times,
            );
            raster += draw;
            draws += 1;
        }

        let mut passes = self.shadow_passes(
            options.view,
            options.shadows.quality == ShadowQuality::Off,
            &shadow_reports,
        );
        passes.push(PassStats::new(
            "main",
            true,
            format!("{} view", options.view.name()),
        ));
        FrameStats {
            width: framebuffer.width(),
            height: framebuffer.height(),
            threads: self.rasterizer.threads(),
            draws,
            raster,
            timings_ms: vec![
                ("gather", milliseconds(gather)),
                ("clear", milliseconds(clear)),
                ("shadow", milliseconds(shadow)),
                ("vertex", milliseconds(times.vertex)),
                ("raster+shade", milliseconds(times.raster)),
            ],
            passes,
        }
    }

    /// The lights of the last frame.
    pub fn lights(&self) -> &LightSet {
        &self.lights
    }

    /// The shadow maps of the last frame (kept for reuse by the next).
    pub fn shadows(&self) -> &ShadowMaps {
        &self.shadows
    }

    /// The shadow passes of a frame: first a summary named `"shadow"`,
    /// then one record per non-ambient light, `"shadow:light[i]"` in the
    /// order of [`LightSet::for_each_arriving`], whose reason is
    /// `"rendered"`, `"cached"`, `"no casters in reach"`, `"shadows off"`
    /// or that the view needs no shadows.
    fn shadow_passes(
        &self,
        view: View,
        shadows_off: bool,
        reports: &[ShadowPassReport],
    ) -> Vec<PassStats> {
        let shadowed = self.lights.shadowed();
        let count = |outcome| reports.iter().filter(|r| r.outcome == outcome).count();
        let rendered = count(umbra_shadow::PassOutcome::Rendered);
        let summary = if shadows_off {
            "shadows off (quality override)".to_owned()
        } else if shadowed == 0 {
            "no shadowed lights".to_owned()
        } else if reports.is_empty() {
            format!(
                "{shadowed} shadowed light(s), not needed for the {} view",
                view.name()
            )
        } else {
            format!(
                "{shadowed} shadowed light(s): {rendered} rendered, {} cached, {} without \
                 casters in reach",
                count(umbra_shadow::PassOutcome::Cached),
                count(umbra_shadow::PassOutcome::NoCastersInReach)
            )
        };
        let mut passes = vec![PassStats::new("shadow", rendered > 0, summary)];
        for (index, slot) in self.lights.shadow_slots().enumerate() {
            let name = format!("shadow:light[{index}]");
            passes.push(match slot.and_then(|s| reports.get(s as usize)) {
                Some(report) => PassStats::new(
                    name,
                    report.outcome == umbra_shadow::PassOutcome::Rendered,
                    report.outcome.reason(),
                ),
                None if slot.is_some() => PassStats::new(name, false, "not needed for this view"),
                None => PassStats::new(name, false, "shadows off"),
            });
        }
        passes
    }

    /// Rebuilds the rasterizer when the thread count changes. A pool that
    /// cannot be built leaves rayon's global pool in use (the image is the
    /// same; [`FrameStats::threads`] tells).
    fn use_threads(&mut self, threads: Option<usize>) {
        if self.threads == threads {
            return;
        }
        self.rasterizer = match threads {
            Some(count) => Rasterizer::with_threads(count).unwrap_or_default(),
            None => Rasterizer::default(),
        };
        self.threads = threads;
    }

    /// The vertex stage and the draw call of one entity.
    fn draw_entity(
        &mut self,
        framebuffer: &mut Framebuffer,
        frame: &FrameContext,
        pipeline: Pipeline,
        (transform, mesh, material): (&Transform, &MeshData, &Material),
        receives: bool,
        times: &mut StageTimes,
    ) -> DrawStats {
        let vertex_start = Instant::now();
        let Self {
            rasterizer,
            lights,
            shadows,
            buffers,
            ..
        } = self;
        let shadows = receives.then_some(&*shadows);
        let DrawBuffers {
            mesh: world_mesh,
            vertex_colors,
            triangle_colors,
            clip0,
            clip3,
            clip6,
        } = buffers;
        world_mesh.load(
            mesh,
            transform,
            frame.view_projection,
            pipeline.needs_face_normals(),
        );
        let world_mesh = &*world_mesh;
        let triangles = world_mesh.triangles(mesh);
        let material = MaterialTerms::new(material);
        let face_normals = &world_mesh.face_normal_world[..];
        let mut draw = DrawCall {
            rasterizer,
            framebuffer,
            triangles,
            state: &frame.state,
            times,
            vertex_start,
        };
        match pipeline {
            Pipeline::Flat => {
                light_all_vertices(
                    world_mesh,
                    &frame.eye,
                    &material,
                    lights,
                    shadows,
                    vertex_colors,
                );
                flat_triangle_colors(vertex_colors, triangles, triangle_colors);
                fill_vertices(clip0, &world_mesh.pos_clip, |_| []);
                draw.run(clip0, &FlatShader::new(triangle_colors))
            }
            Pipeline::Gouraud => {
                light_all_vertices(
                    world_mesh,
                    &frame.eye,
                    &material,
                    lights,
                    shadows,
                    vertex_colors,
                );
                fill_vertices(clip3, &world_mesh.pos_clip, |i| {
                    gouraud_attrs(vertex_colors[i])
                });
                draw.run(clip3, &GouraudShader)
            }
            Pipeline::Phong | Pipeline::LightCount => {
                fill_vertices(clip6, &world_mesh.pos_clip, |i| {
                    phong_attrs(world_mesh.normal_world[i], world_mesh.pos_world[i])
                });
                if pipeline == Pipeline::Phong {
                    let shader = PhongShader::new(lights, material, frame.eye, face_normals)
                        .with_shadows(shadows);
                    draw.run(clip6, &shader)
                } else {
                    let shader = LightCountShader::new(lights, material, frame.eye, face_normals);
                    draw.run(clip6, &shader)
                }
            }
            Pipeline::Normals => {
                fill_vertices(clip3, &world_mesh.pos_clip, |i| {
                    world_mesh.normal_world[i].to_array()
                });
                draw.run(clip3, &NormalShader::new(face_normals))
            }
            Pipeline::Depth => {
                fill_vertices(clip0, &world_mesh.pos_clip, |_| []);
                draw.run(clip0, &DepthShader)
            }
            Pipeline::Overdraw => {
                fill_vertices(clip0, &world_mesh.pos_clip, |_| []);
                draw.run(clip0, &OverdrawShader)
            }
            Pipeline::ShadowMask => {
                fill_vertices(clip6, &world_mesh.pos_clip, |i| {
                    phong_attrs(world_mesh.normal_world[i], world_mesh.pos_world[i])
                });
                draw.run(clip6, &ShadowMaskShader::new(lights, shadows, face_normals))
            }
        }
    }
}

/// One draw call about to run, its vertex stage timed from `vertex_start`.
struct DrawCall<'a> {
    rasterizer: &'a mut Rasterizer,
    framebuffer: &'a mut Framebuffer,
    triangles: &'a [[u32; 3]],
    state: &'a DrawState,
    times: &'a mut StageTimes,
    vertex_start: Instant,
}

impl DrawCall<'_> {
    /// Ends the vertex stage and draws `vertices` with `shader`.
    fn run<const N: usize, S: FragmentShader<N>>(
        &mut self,
        vertices: &[ClipVertex<N>],
        shader: &S,
    ) -> DrawStats {
        let raster_start = Instant::now();
        self.times.vertex += raster_start - self.vertex_start;
        let stats = self
            .rasterizer
            .draw(
                self.framebuffer,
                vertices,
                self.triangles,
                self.state,
                shader,
            )
            .expect("triangle indices come from validated mesh data or are built in range");
        self.times.raster += raster_start.elapsed();
        stats
    }
}

/// The vertex colours of flat and Gouraud shading, with per-vertex shadows
/// when `shadows` is given.
fn light_all_vertices(
    mesh: &WorldMesh,
    eye: &Eye,
    material: &MaterialTerms,
    lights: &LightSet,
    shadows: Option<&ShadowMaps>,
    out: &mut Vec<Vec3>,
) {
    match shadows {
        Some(shadows) => light_vertices_shadowed(
            &mesh.pos_world,
            &mesh.normal_world,
            eye,
            material,
            lights,
            shadows,
            out,
        ),
        None => light_vertices(
            &mesh.pos_world,
            &mesh.normal_world,
            eye,
            material,
            lights,
            out,
        ),
    }
}

/// `out[i]` = the clip vertex at `pos_clip[i]` with attributes `attrs(i)`.
fn fill_vertices<const N: usize>(
    out: &mut Vec<ClipVertex<N>>,
    pos_clip: &[Vec4],
    attrs: impl Fn(usize) -> [f32; N],
) {
    out.clear();
    out.extend(
        pos_clip
            .iter()
            .enumerate()
            .map(|(i, &pos)| ClipVertex::new(pos, attrs(i))),
    );
}

fn milliseconds(duration: Duration) -> f64 {
    duration.as_secs_f64() * 1e3
}

/// Renders one frame with a fresh [`Renderer`]: a convenience for single
/// images; a frame loop should keep a `Renderer` instead.
pub fn render(
    world: &World,
    camera: &Camera,
    framebuffer: &mut Framebuffer,
    options: &RenderOptions,
) -> FrameStats {
    Renderer::default().render(world, camera, framebuffer, options)
}

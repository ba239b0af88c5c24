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
use umbra_scene::{Camera, Material, MeshData, Shading, Transform};
use umbra_shadow::{PassOutcome, ShadowMaps, ShadowsOn};

use crate::lights::{LightList, LightSet, TileLights};
use crate::options::{DepthPrepass, Kernel, RenderOptions, ShadowQuality, View};
use crate::planner::{DrawTerms, FramePlan, PlanInput, PlannedDraw};
use crate::reads::with_drawn;
use crate::shaders::{
    DepthShader, FlatShader, GouraudShader, LightCountShader, NormalShader, OverdrawShader,
    PHONG_ATTRS, PhongShader, ShadowMaskShader, VertexInput, flat_triangle_colors, gouraud_attrs,
    light_vertices_planned, phong_attrs,
};
use crate::stats::{FrameStats, Pass, PassReason, PassStats, Stage, StageTimings};
use crate::terms::{Eye, MaterialTerms};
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
    plan: FramePlan,
    buffers: DrawBuffers,
    /// The last frame's overdraw: fragments shaded per pixel drawn, as
    /// they would be without a depth pre-pass (`None` before a frame that
    /// could tell).
    overdraw: Option<f64>,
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
    /// Per triangle of a double-sided draw: 1 front, −1 back.
    facing: Vec<f32>,
}

/// The depth plane's clear value: reversed-Z's far.
const DEPTH_CLEAR: f32 = 0.0;

/// What stays fixed for all draws of a frame.
struct FrameContext {
    view_projection: Mat4,
    eye: Eye,
    state: DrawState,
    kernel: Kernel,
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
        let mut stats = FrameStats::default();
        self.render_into(world, camera, framebuffer, options, &mut stats);
        stats
    }

    /// [`Renderer::render`], writing what the frame did into `stats`
    /// (replacing it, keeping its memory): a stream of frames rendered
    /// this way allocates nothing once its buffers are sized.
    pub fn render_into(
        &mut self,
        world: &World,
        camera: &Camera,
        framebuffer: &mut Framebuffer,
        options: &RenderOptions,
        stats: &mut FrameStats,
    ) {
        self.use_threads(options.threads);
        // The whole frame on the rasterizer's threads: its draws and
        // passes then start there directly (no hand-over, no allocation).
        let workers = self.rasterizer.workers();
        workers.install(|| self.render_frame(world, camera, framebuffer, options, stats));
    }

    /// [`Renderer::render_into`] on the rasterizer's threads.
    fn render_frame(
        &mut self,
        world: &World,
        camera: &Camera,
        framebuffer: &mut Framebuffer,
        options: &RenderOptions,
        stats: &mut FrameStats,
    ) {
        let gather_start = Instant::now();
        self.lights.gather_with(world, &options.shadows);
        let gather = gather_start.elapsed();

        let clear_start = Instant::now();
        let clear_color = match options.view {
            View::Color => options.background.extend(1.0),
            _ => Vec4::new(0.0, 0.0, 0.0, 1.0),
        };
        self.rasterizer.install(|| {
            framebuffer.clear_color(clear_color);
            framebuffer.clear_depth(DEPTH_CLEAR);
        });
        let clear = clear_start.elapsed();

        let shadow_start = Instant::now();
        let aspect = framebuffer.width() as f32 / framebuffer.height() as f32;
        let needs_shadows = matches!(options.view, View::Color | View::ShadowMask);
        if needs_shadows && self.lights.shadowed() > 0 {
            self.shadows.update(
                world,
                camera,
                aspect,
                self.lights.shadow_lights(),
                &mut self.rasterizer,
            );
        } else {
            self.shadows.clear();
        }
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
            kernel: options.kernel,
        };

        let plan_start = Instant::now();
        self.plan.build(
            world,
            &PlanInput {
                view_projection: frame.view_projection,
                inverse_view_projection: frame.view_projection.inverse(),
                width: framebuffer.width(),
                height: framebuffer.height(),
                lights: &self.lights,
                options,
                shadows_ready: !self.shadows.reports().is_empty(),
            },
        );
        let plan = plan_start.elapsed();

        let mut times = StageTimes::default();
        // Whether `Auto` weighs a pre-pass this frame (decided once: the
        // plan and the maps are fixed for the frame).
        let auto_weighs = options.depth_prepass == DepthPrepass::Auto
            && Self::prepass_possible(&frame.state)
            && self.shades_filtered_shadows(options.view);
        let wanted = Self::prepass_possible(&frame.state)
            && match options.depth_prepass {
                DepthPrepass::On => true,
                DepthPrepass::Off => false,
                DepthPrepass::Auto => {
                    auto_weighs
                        && self
                            .overdraw
                            .is_some_and(|overdraw| overdraw >= DepthPrepass::AUTO_OVERDRAW)
                }
            };
        let prepass = wanted.then(|| self.depth_prepass(world, framebuffer, &frame, &mut times));
        let mut raster = DrawStats::default();
        let mut draws = 0;
        for index in 0..self.plan.draws().len() {
            let draw = self.plan.draws()[index];
            if !draw.visible {
                continue;
            }
            // The plan was built from this very world a moment ago: the
            // entity and its components are there.
            let pipeline = Pipeline::new(options.view, draw.shading);
            let drawn = with_drawn(world, draw.entity, |drawn| {
                self.draw_entity(
                    framebuffer,
                    &frame,
                    pipeline,
                    &draw,
                    (drawn.transform, &**drawn.mesh, drawn.material),
                    &mut times,
                )
            });
            if let Some(stats) = drawn {
                raster += stats;
                draws += 1;
            }
        }

        self.overdraw = match prepass {
            Some(prepass) => {
                Some(prepass.fragments_shaded as f64 / raster.fragments_shaded.max(1) as f64)
            }
            // Counting the pixels drawn costs a pass over the depth
            // plane: only where the next frame may decide on it.
            None if auto_weighs => {
                let drawn = self
                    .rasterizer
                    .install(|| framebuffer.count_depth_other_than(DEPTH_CLEAR));
                Some(raster.fragments_shaded as f64 / drawn.max(1) as f64)
            }
            None => None,
        };

        let mut passes = std::mem::take(&mut stats.passes);
        passes.clear();
        self.shadow_passes(
            options.view,
            options.shadows.quality == ShadowQuality::Off,
            &mut passes,
        );
        passes.push(PassStats::new(
            Pass::Main,
            true,
            PassReason::View(options.view.name()),
        ));
        *stats = FrameStats {
            width: framebuffer.width(),
            height: framebuffer.height(),
            threads: self.rasterizer.threads(),
            draws,
            raster,
            prepass,
            timings_ms: StageTimings::from_fn(|stage| {
                milliseconds(match stage {
                    Stage::Gather => gather,
                    Stage::Clear => clear,
                    Stage::Shadow => shadow,
                    Stage::Plan => plan,
                    Stage::Vertex => times.vertex,
                    Stage::RasterShade => times.raster,
                })
            }),
            passes,
            plan: *self.plan.stats(),
        };
    }

    /// Whether a frame with draw state `state` can have a depth
    /// pre-pass: its test must be strict and write depth, so that the
    /// fragment a single pass keeps is the first at the final depth.
    fn prepass_possible(state: &DrawState) -> bool {
        state.depth_test == DepthTest::Greater && state.depth_write
    }

    /// Whether a Phong draw of the plan looks up shadows and some map is
    /// filtered (PCF or PCSS): the shading that costs several hundred
    /// nanoseconds a fragment, against which a pre-pass (a second setup
    /// and traversal of every triangle, measured at 10–20 ns a fragment)
    /// pays. Without it, the shading a pre-pass saves costs about what the
    /// pre-pass does (measured on the showcase: more instructions with it).
    fn shades_filtered_shadows(&self, view: View) -> bool {
        let filtered = (0..self.lights.shadowed()).any(|slot| {
            self.shadows
                .map(slot)
                .is_some_and(|map| map.filter() != umbra_shadow::ShadowFilter::Hard)
        });
        filtered
            && view == View::Color
            && (self.plan.draws().iter())
                .any(|d| d.visible && d.terms.shadows && d.shading == Shading::Phong)
    }

    /// The depth pre-pass: every visible draw of the plan, in its order,
    /// with its own triangles and culling, into the depth plane only;
    /// then the plane is readied for the full draws
    /// ([`Framebuffer::step_depth_towards`]). Its vertex stage and
    /// rasterization count into those of the frame.
    fn depth_prepass(
        &mut self,
        world: &World,
        framebuffer: &mut Framebuffer,
        frame: &FrameContext,
        times: &mut StageTimes,
    ) -> DrawStats {
        let mut stats = DrawStats::default();
        for index in 0..self.plan.draws().len() {
            let draw = self.plan.draws()[index];
            if !draw.visible {
                continue;
            }
            let Self {
                rasterizer,
                buffers,
                ..
            } = self;
            // The plan was built from this very world a moment ago.
            let drawn = with_drawn(world, draw.entity, |drawn| {
                let vertex_start = Instant::now();
                let mesh = &**drawn.mesh;
                // The same clip positions as the full draw's: the same
                // load, so the same arithmetic.
                buffers
                    .mesh
                    .load(mesh, drawn.transform, frame.view_projection, false);
                fill_vertices(&mut buffers.clip0, &buffers.mesh.pos_clip, |_| []);
                let raster_start = Instant::now();
                times.vertex += raster_start - vertex_start;
                let state = DrawState {
                    cull: draw.cull,
                    ..frame.state
                };
                let drawn = rasterizer
                    .draw_depth_only(
                        framebuffer,
                        &buffers.clip0,
                        buffers.mesh.triangles(mesh),
                        &state,
                    )
                    .expect("triangle indices come from validated mesh data or are built in range");
                times.raster += raster_start.elapsed();
                drawn
            });
            if let Some(drawn) = drawn {
                stats += drawn;
            }
        }
        let raster_start = Instant::now();
        self.rasterizer
            .install(|| framebuffer.step_depth_towards(DEPTH_CLEAR));
        times.raster += raster_start.elapsed();
        stats
    }

    /// The plan of the last frame: what each drawable entity evaluated.
    pub fn plan(&self) -> &FramePlan {
        &self.plan
    }

    /// The lights of the last frame.
    pub fn lights(&self) -> &LightSet {
        &self.lights
    }

    /// The shadow maps of the last frame (kept for reuse by the next).
    pub fn shadows(&self) -> &ShadowMaps {
        &self.shadows
    }

    /// Makes the next frame render every shadow map again instead of
    /// reusing those whose light and casters did not change, as renderers
    /// without a shadow cache do every frame (`umbra bench --cold`). The
    /// maps' memory is kept.
    pub fn forget_shadow_maps(&mut self) {
        self.shadows.forget();
    }

    /// The shadow passes of a frame: first a summary named `"shadow"`,
    /// then one record per non-ambient light, `"shadow:light[i]"` in the
    /// order of [`LightSet::for_each_arriving`], whose reason is
    /// `"rendered"`, `"cached"`, `"no casters in reach"`, `"shadows off"`
    /// or that the view needs no shadows.
    fn shadow_passes(&self, view: View, shadows_off: bool, passes: &mut Vec<PassStats>) {
        let reports = self.shadows.reports();
        let shadowed = self.lights.shadowed();
        let count = |outcome| reports.iter().filter(|r| r.outcome == outcome).count();
        let rendered = count(PassOutcome::Rendered);
        let summary = if shadows_off {
            PassReason::ShadowsOverriddenOff
        } else if shadowed == 0 {
            PassReason::NoShadowedLights
        } else if reports.is_empty() {
            PassReason::NotNeededForView {
                shadowed,
                view: view.name(),
            }
        } else {
            PassReason::ShadowLights {
                shadowed,
                rendered,
                cached: count(PassOutcome::Cached),
                no_casters: count(PassOutcome::NoCastersInReach),
            }
        };
        passes.push(PassStats::new(Pass::Shadow, rendered > 0, summary));
        for (index, slot) in self.lights.shadow_slots().enumerate() {
            let pass = Pass::ShadowMap(index);
            passes.push(match slot.and_then(|s| reports.get(s as usize)) {
                Some(report) => PassStats::new(
                    pass,
                    report.outcome == PassOutcome::Rendered,
                    PassReason::Map(report.outcome),
                ),
                None if slot.is_some() => PassStats::new(pass, false, PassReason::MapNotNeeded),
                None => PassStats::new(pass, false, PassReason::MapShadowsOff),
            });
        }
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

    /// The vertex stage and the draw call of one entity, as `planned`.
    fn draw_entity(
        &mut self,
        framebuffer: &mut Framebuffer,
        frame: &FrameContext,
        pipeline: Pipeline,
        planned: &PlannedDraw,
        (transform, mesh, material): (&Transform, &MeshData, &Material),
        times: &mut StageTimes,
    ) -> DrawStats {
        let vertex_start = Instant::now();
        let Self {
            rasterizer,
            lights,
            shadows,
            plan,
            buffers,
            ..
        } = self;
        let on_entity = shadows.on(Some(planned.entity), planned.double_sided);
        let receiver_shadows = planned.receives.then_some(on_entity);
        let lit_shadows = planned.terms.shadows.then_some(on_entity);
        let DrawBuffers {
            mesh: world_mesh,
            vertex_colors,
            triangle_colors,
            clip0,
            clip3,
            clip6,
            facing,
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
        let state = DrawState {
            cull: planned.cull,
            ..frame.state
        };
        let mut draw = DrawCall {
            rasterizer,
            framebuffer,
            triangles,
            state: &state,
            times,
            vertex_start,
        };
        let vertices = VertexInput {
            pos_world: &world_mesh.pos_world,
            normal_world: &world_mesh.normal_world,
            double_sided: planned.double_sided,
        };
        let lit = VertexLighting {
            vertices: &vertices,
            eye: &frame.eye,
            material: &material,
            lights,
            list: plan.lights_of(planned),
            shadows: lit_shadows,
            terms: planned.terms,
        };
        match pipeline {
            Pipeline::Flat => {
                lit.run(vertex_colors);
                flat_triangle_colors(vertex_colors, triangles, triangle_colors);
                fill_vertices(clip0, &world_mesh.pos_clip, |_| []);
                draw.run(clip0, &FlatShader::new(triangle_colors))
            }
            Pipeline::Gouraud => {
                lit.run(vertex_colors);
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
                    facing.clear();
                    if planned.double_sided {
                        facing.extend(triangles.iter().zip(face_normals).map(|(tri, n)| {
                            let corner = world_mesh.pos_world[tri[0] as usize];
                            if n.dot(frame.eye.direction_from(corner)) < 0.0 {
                                -1.0
                            } else {
                                1.0
                            }
                        }));
                    }
                    let phong = PhongDraw {
                        lights,
                        material,
                        eye: frame.eye,
                        face_normals,
                        tiles: plan.tiles_of(planned),
                        shadows: lit_shadows,
                        facing,
                        kernel: frame.kernel,
                    };
                    phong.run_diffuse(&mut draw, clip6, planned)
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
                draw.run(
                    clip6,
                    &ShadowMaskShader::new(lights, receiver_shadows, face_normals),
                )
            }
        }
    }
}

/// The vertex lighting of one flat or Gouraud draw.
struct VertexLighting<'a> {
    vertices: &'a VertexInput<'a>,
    eye: &'a Eye,
    material: &'a MaterialTerms,
    lights: &'a LightSet,
    list: LightList<'a>,
    shadows: Option<ShadowsOn<'a>>,
    terms: DrawTerms,
}

impl VertexLighting<'_> {
    /// Lights the vertices into `out` with the loop specialized for the
    /// draw's terms.
    fn run(&self, out: &mut Vec<Vec3>) {
        let Self {
            vertices,
            eye,
            material,
            lights,
            list,
            shadows,
            terms,
        } = *self;
        let light = match (terms.diffuse, terms.specular, terms.shadows) {
            (true, true, true) => light_vertices_planned::<true, true, true>,
            (true, true, false) => light_vertices_planned::<true, true, false>,
            (true, false, true) => light_vertices_planned::<true, false, true>,
            (true, false, false) => light_vertices_planned::<true, false, false>,
            (false, true, true) => light_vertices_planned::<false, true, true>,
            (false, true, false) => light_vertices_planned::<false, true, false>,
            (false, false, _) => light_vertices_planned::<false, false, false>,
        };
        light(vertices, eye, material, lights, list, shadows, out);
    }
}

/// A Phong draw about to pick its specialized shader: one generic step
/// per planned term, so each combination gets its own inner loop.
struct PhongDraw<'a> {
    lights: &'a LightSet,
    material: MaterialTerms,
    eye: Eye,
    face_normals: &'a [Vec3],
    tiles: TileLights<'a>,
    shadows: Option<ShadowsOn<'a>>,
    facing: &'a [f32],
    kernel: Kernel,
}

impl PhongDraw<'_> {
    fn run_diffuse(
        &self,
        draw: &mut DrawCall<'_>,
        clip: &[ClipVertex<PHONG_ATTRS>],
        planned: &PlannedDraw,
    ) -> DrawStats {
        if planned.terms.diffuse {
            self.run_specular::<true>(draw, clip, planned)
        } else {
            self.run_specular::<false>(draw, clip, planned)
        }
    }

    fn run_specular<const D: bool>(
        &self,
        draw: &mut DrawCall<'_>,
        clip: &[ClipVertex<PHONG_ATTRS>],
        planned: &PlannedDraw,
    ) -> DrawStats {
        if planned.terms.specular {
            self.run_shadows::<D, true>(draw, clip, planned)
        } else {
            self.run_shadows::<D, false>(draw, clip, planned)
        }
    }

    fn run_shadows<const D: bool, const S: bool>(
        &self,
        draw: &mut DrawCall<'_>,
        clip: &[ClipVertex<PHONG_ATTRS>],
        planned: &PlannedDraw,
    ) -> DrawStats {
        if planned.terms.shadows {
            self.run_sides::<D, S, true>(draw, clip, planned)
        } else {
            self.run_sides::<D, S, false>(draw, clip, planned)
        }
    }

    fn run_sides<const D: bool, const S: bool, const SH: bool>(
        &self,
        draw: &mut DrawCall<'_>,
        clip: &[ClipVertex<PHONG_ATTRS>],
        planned: &PlannedDraw,
    ) -> DrawStats {
        if planned.double_sided {
            draw.run(clip, &self.shader::<D, S, SH, true>())
        } else {
            draw.run(clip, &self.shader::<D, S, SH, false>())
        }
    }

    fn shader<const D: bool, const S: bool, const SH: bool, const DS: bool>(
        &self,
    ) -> PhongShader<'_, D, S, SH, DS> {
        PhongShader::<D, S, SH, DS>::new(
            self.lights,
            self.material,
            self.eye,
            self.face_normals,
            self.tiles,
        )
        .with_shadows(self.shadows)
        .with_facing(self.facing)
        .with_kernel(self.kernel)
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

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use umbra_scene::{LightShadows, Mesh, PointLight, shapes};

    use super::*;

    /// The reasons of a frame's per-light shadow passes.
    fn shadow_reasons(renderer: &mut Renderer, world: &World) -> Vec<String> {
        let camera =
            Camera::perspective(Vec3::new(0.0, 4.0, 6.0), Vec3::ZERO, 50.0, 0.1, 50.0).unwrap();
        let mut framebuffer = Framebuffer::new(32, 24).unwrap();
        let stats = renderer.render(world, &camera, &mut framebuffer, &RenderOptions::default());
        stats
            .passes
            .into_iter()
            .filter(|p| matches!(p.pass, Pass::ShadowMap(_)))
            .map(|p| p.reason.to_string())
            .collect()
    }

    #[test]
    fn forgotten_shadow_maps_are_rendered_again() {
        let mut world = World::new();
        world.spawn((
            Transform::default(),
            Mesh::new(shapes::plane(6.0, 2).unwrap()),
            Material::default(),
        ));
        world.spawn((
            Transform::from_translation(Vec3::new(0.0, 0.5, 0.0)),
            Mesh::new(shapes::cube(1.0).unwrap()),
            Material::default(),
        ));
        for x in [-1.0, 1.0] {
            let mut lamp =
                PointLight::new(Vec3::new(x, 3.0, 1.0), Vec3::ONE, Default::default()).unwrap();
            lamp.shadows = LightShadows::new(true, 0.0).unwrap();
            world.spawn((lamp,));
        }
        let mut renderer = Renderer::default();
        assert_eq!(shadow_reasons(&mut renderer, &world), ["rendered"; 2]);
        assert_eq!(shadow_reasons(&mut renderer, &world), ["cached"; 2]);
        for _ in 0..2 {
            renderer.forget_shadow_maps();
            assert_eq!(shadow_reasons(&mut renderer, &world), ["rendered"; 2]);
        }
        assert_eq!(shadow_reasons(&mut renderer, &world), ["cached"; 2]);
    }
}

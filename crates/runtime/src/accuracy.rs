//! The window's accuracy figures: the lit frame's error against the exact
//! reference (docs/MODEL.md §12), for the accuracy panel (F10) and the
//! error view, with the reference traced in the background.
//!
//! The reference depends on the world, the camera, the size, the shadows
//! asked for, the background and the encoding — not on any of the
//! renderer's cheap-versus-accurate choices (shading, interpolation, map
//! size, filter, planner, threads, kernel), so changing one of those
//! measures the new frame against the same reference at once. When
//! something the reference depends on changes, the trace in progress is
//! cancelled; a new one starts once the scene has held still for
//! [`STILL_STEPS`] fixed steps, so an orbiting camera costs nothing.
//!
//! The trace runs on its own thread with a rayon pool of one thread fewer
//! than the machine has (at least one) and never blocks the frame loop:
//! the loop only takes the rows finished so far. It runs while the scene
//! holds still, when the renderer is idle; once the scene moves it stops
//! within a row per thread (each row checks the cancel flag). Rows
//! come in the order of [`progressive_rows`], a batch at a time, so the
//! error over the rows done estimates the whole image's from the first
//! batch on. The built-in shapes are traced as their exact surfaces
//! ([`Geometry::Analytic`]) with the default samples, as `umbra render
//! --view error` and `umbra accuracy` do.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::Instant;

use glam::Vec3;
use hecs::World;
use umbra_reference::{
    Geometry, ImageError, ReferenceOptions, ReferenceScene, ShadowMode, encode, false_colour_pixel,
    pixel_difference, progressive_rows, render_rows,
};
use umbra_scene::{Camera, Encoding};
use umbra_shade::{FrameInputs, ShadowOverrides, ShadowQuality};

/// Fixed steps (a quarter of a second at 64 Hz) the scene must hold
/// still before a reference is traced.
pub(crate) const STILL_STEPS: u64 = 16;

/// Rows the trace finishes before it hands them over.
const ROWS_PER_BATCH: usize = 8;

/// The reference's shadows for a shadow setting, as `umbra render --view
/// error` and `umbra reference` take them: PCF filters the scene's own
/// lights (so the truth is theirs); soft shadows give every shadowed light
/// of radius 0 the default radius.
pub fn reference_shadow_mode(quality: ShadowQuality) -> ShadowMode {
    match quality {
        ShadowQuality::Off => ShadowMode::Off,
        ShadowQuality::Hard => ShadowMode::Hard,
        ShadowQuality::Scene | ShadowQuality::Pcf => ShadowMode::Scene,
        ShadowQuality::Soft => ShadowMode::Soft {
            radius: ShadowOverrides::DEFAULT_RADIUS,
            directional_radius: ShadowOverrides::DEFAULT_DIRECTIONAL_RADIUS,
        },
    }
}

/// What a reference is traced from besides the world and the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ReferenceKey {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Which shadows it casts.
    pub shadows: ShadowMode,
    /// Linear RGB where no surface is seen.
    pub background: Vec3,
    /// The lit frame's encoding, which the reference is encoded in.
    pub encoding: Encoding,
}

/// Where the reference stands, for the panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ReferenceProgress {
    /// Waiting for the scene to hold still.
    Waiting,
    /// Being traced: the fraction of rows done, and seconds since it
    /// started.
    Tracing {
        /// From 0 to 1.
        done: f64,
        /// Since the trace started.
        seconds: f64,
    },
    /// Every row is in.
    Complete,
    /// The trace stopped before the end (its thread failed).
    Failed,
}

/// What one trace's thread and the frame loop share.
#[derive(Debug, Default)]
struct Shared {
    /// Set to stop the trace after the rows under way.
    cancel: AtomicBool,
    /// Rows finished and not yet collected, with their linear colours.
    finished: Mutex<Vec<(u32, Vec<[f64; 3]>)>>,
}

/// A trace in progress.
#[derive(Debug)]
struct Trace {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
    started: Instant,
    /// Threads of its pool.
    threads: usize,
}

impl Drop for Trace {
    /// Stops the trace; its thread ends after the rows under way, without
    /// the frame loop waiting for it.
    fn drop(&mut self) {
        self.shared.cancel.store(true, Ordering::Relaxed);
    }
}

/// The lit frame the error is of.
#[derive(Debug, Default)]
struct Frame {
    /// Row-major `0x00RRGGBB`, as presented (before the overlay).
    words: Vec<u32>,
    size: (u32, u32),
    /// Whether `words` is a lit (colour view) frame.
    lit: bool,
}

/// The reference in hand, the trace that fills it, and the error of the
/// last lit frame against it: see the module documentation.
#[derive(Debug, Default)]
pub(crate) struct Accuracy {
    /// What the reference in hand was traced from.
    inputs: FrameInputs,
    key: Option<ReferenceKey>,
    /// The last capture, compared with `inputs`.
    scratch: FrameInputs,
    /// The fixed step at which the inputs or key last changed.
    still_since: u64,
    trace: Option<Trace>,
    /// The reference's pixels, encoded; valid on the rows `done` marks.
    reference: Vec<[u8; 3]>,
    done: Vec<bool>,
    rows_done: u32,
    /// Whether a trace stopped before its end.
    failed: bool,
    frame: Frame,
    /// The frame's error over the rows done; `None` before a row or
    /// without a lit frame.
    error: Option<ImageError>,
    /// Whether `error` is out of date.
    stale: bool,
}

impl Accuracy {
    /// Brings the reference up to date for a frame of `world` seen by
    /// `camera` with `key` at fixed step `step`: drops it if what it
    /// depends on changed, starts a trace with `threads` threads once the
    /// scene has held still (and `may_start`; not again after a trace
    /// failed, until something changes), and takes the rows finished
    /// since the last call. Returns whether anything the panel or the
    /// error view shows changed.
    pub(crate) fn poll(
        &mut self,
        world: &World,
        camera: &Camera,
        key: ReferenceKey,
        step: u64,
        threads: usize,
        may_start: bool,
    ) -> bool {
        let mut changed = false;
        self.scratch.capture(world, camera);
        if self.scratch != self.inputs || self.key != Some(key) {
            std::mem::swap(&mut self.scratch, &mut self.inputs);
            self.restart(key, step);
            changed = true;
        }
        if may_start
            && self.trace.is_none()
            && !self.failed
            && !self.is_complete()
            && step.saturating_sub(self.still_since) >= STILL_STEPS
        {
            self.start(world, camera, threads);
            changed = true;
        }
        changed |= self.collect();
        changed
    }

    /// Stops any trace (nothing asks for the error any more); the rows in
    /// hand are kept for when something asks again.
    pub(crate) fn pause(&mut self) {
        self.trace = None;
    }

    /// Traces the rest of the reference for `world`, `camera` and `key`
    /// now, without waiting for the scene to hold still, and waits for it
    /// (the headless driver's last frame).
    pub(crate) fn complete(
        &mut self,
        world: &World,
        camera: &Camera,
        key: ReferenceKey,
        step: u64,
        threads: usize,
    ) {
        self.poll(world, camera, key, step, threads, true);
        if self.trace.as_ref().is_some_and(|t| t.threads < threads) {
            // Waiting anyway: the rest on every thread asked for (the
            // batch under way on the fewer is dropped).
            self.trace = None;
        }
        if self.trace.is_none() && !self.is_complete() {
            self.start(world, camera, threads);
        }
        if let Some(thread) = self.trace.as_mut().and_then(|t| t.thread.take()) {
            // A failed thread leaves its rows missing, which the panel says.
            let _ = thread.join();
        }
        self.collect();
    }

    /// Takes the lit frame just rendered (`words`, `size`; `lit` false for
    /// a debug view, which has no error), and marks the error out of date.
    pub(crate) fn set_frame(&mut self, words: &[u32], size: (u32, u32), lit: bool) {
        self.frame.words.clear();
        self.frame.words.extend_from_slice(words);
        self.frame.size = size;
        self.frame.lit = lit;
        self.stale = true;
    }

    /// The last lit frame's error over the rows of the reference done,
    /// brought up to date.
    pub(crate) fn error(&mut self) -> Option<ImageError> {
        if self.stale {
            self.stale = false;
            self.error = self.measure();
        }
        self.error
    }

    /// Where the reference stands.
    pub(crate) fn progress(&self) -> ReferenceProgress {
        let height = self.key.map_or(0, |k| k.size.1);
        match &self.trace {
            _ if self.is_complete() => ReferenceProgress::Complete,
            Some(trace) => ReferenceProgress::Tracing {
                done: f64::from(self.rows_done) / f64::from(height.max(1)),
                seconds: trace.started.elapsed().as_secs_f64(),
            },
            None if self.failed => ReferenceProgress::Failed,
            None => ReferenceProgress::Waiting,
        }
    }

    /// Whether the frame taken is lit (has an error to show).
    pub(crate) fn frame_is_lit(&self) -> bool {
        self.frame.lit
    }

    /// Writes the error view of the frame into `out` (row-major
    /// `0x00RRGGBB`): where the reference's row is done, the false colour
    /// of the error ([`false_colour_pixel`]); elsewhere the frame's own
    /// grey at a quarter, so that the rows still to come stand apart.
    pub(crate) fn write_error_view(&self, out: &mut Vec<u32>) {
        let (width, height) = self.frame.size;
        out.clear();
        out.resize(width as usize * height as usize, 0);
        if self.frame.words.len() != out.len() {
            return;
        }
        let reference_ready = self.key.is_some_and(|k| k.size == self.frame.size);
        for (y, row) in out.chunks_exact_mut(width.max(1) as usize).enumerate() {
            let start = y * width as usize;
            let frame = &self.frame.words[start..start + row.len()];
            let done = reference_ready && self.done.get(y).copied().unwrap_or(false);
            for (x, (out, &word)) in row.iter_mut().zip(frame).enumerate() {
                let rgb = rgb_of(word);
                *out = if done {
                    word_of(false_colour_pixel(rgb, self.reference[start + x]))
                } else {
                    let luma = (0.2126 * f64::from(rgb[0])
                        + 0.7152 * f64::from(rgb[1])
                        + 0.0722 * f64::from(rgb[2]))
                        / 4.0;
                    let grey = luma.round() as u8;
                    word_of([grey; 3])
                };
            }
        }
    }

    /// Forgets the reference in hand: it is now of `key`, from step `step`.
    fn restart(&mut self, key: ReferenceKey, step: u64) {
        self.trace = None;
        self.key = Some(key);
        self.still_since = step;
        let (width, height) = key.size;
        self.reference.clear();
        self.reference
            .resize(width as usize * height as usize, [0; 3]);
        self.done.clear();
        self.done.resize(height as usize, false);
        self.rows_done = 0;
        self.failed = false;
        self.stale = true;
    }

    /// Whether every row of the reference is in.
    fn is_complete(&self) -> bool {
        self.key.is_some() && self.rows_done as usize == self.done.len()
    }

    /// Starts tracing the rows not yet done on a thread of its own.
    fn start(&mut self, world: &World, camera: &Camera, threads: usize) {
        let Some(key) = self.key else { return };
        let rows: Vec<u32> = progressive_rows(key.size.1)
            .into_iter()
            .filter(|&y| !self.done[y as usize])
            .collect();
        let scene = ReferenceScene::new(
            world,
            camera,
            key.size,
            key.background,
            key.shadows,
            Geometry::Analytic,
        );
        let shared = Arc::new(Shared::default());
        let worker = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("umbra-reference".to_owned())
            .spawn(move || trace_rows(&scene, &rows, threads, &worker));
        self.failed = thread.is_err();
        self.trace = thread.ok().map(|thread| Trace {
            shared,
            thread: Some(thread),
            started: Instant::now(),
            threads,
        });
    }

    /// Moves the rows the trace has finished into the reference; ends the
    /// trace when its thread has. Returns whether a row came in.
    fn collect(&mut self) -> bool {
        let Some(trace) = &self.trace else {
            return false;
        };
        let Some(key) = self.key else { return false };
        let finished = trace.thread.as_ref().is_none_or(|t| t.is_finished());
        let mut rows = std::mem::take(
            &mut *trace
                .shared
                .finished
                .lock()
                .unwrap_or_else(PoisonError::into_inner),
        );
        let width = key.size.0 as usize;
        let came = !rows.is_empty();
        for (y, linear) in rows.drain(..) {
            let y = y as usize;
            if linear.len() != width || self.done.get(y) != Some(&false) {
                continue;
            }
            for (out, rgb) in self.reference[y * width..(y + 1) * width]
                .iter_mut()
                .zip(&linear)
            {
                *out = rgb.map(|c| encode(c, key.encoding));
            }
            self.done[y] = true;
            self.rows_done += 1;
        }
        if finished {
            self.trace = None;
            self.failed = !self.is_complete();
        }
        self.stale |= came;
        came || finished
    }

    /// The frame's error over the rows done.
    fn measure(&self) -> Option<ImageError> {
        let (width, _) = self.frame.size;
        if !self.frame.lit || self.key.map(|k| k.size) != Some(self.frame.size) {
            return None;
        }
        let width = width as usize;
        let rows = self.done.iter().enumerate().filter(|&(_, &d)| d);
        ImageError::from_differences(rows.flat_map(|(y, _)| {
            let range = y * width..(y + 1) * width;
            self.frame.words[range.clone()]
                .iter()
                .zip(&self.reference[range])
                .map(|(&word, &reference)| pixel_difference(rgb_of(word), reference))
        }))
    }
}

/// The trace's thread: `rows` of `scene` on a pool of `threads`, a batch
/// at a time into `shared`, until done or cancelled.
fn trace_rows(scene: &ReferenceScene, rows: &[u32], threads: usize, shared: &Shared) {
    let Ok(pool) = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .thread_name(|i| format!("umbra-reference-{i}"))
        .build()
    else {
        return;
    };
    let options = ReferenceOptions::default();
    for batch in rows.chunks(ROWS_PER_BATCH.max(threads)) {
        let Some(traced) = pool.install(|| render_rows(scene, &options, batch, &shared.cancel))
        else {
            return;
        };
        shared
            .finished
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .extend(batch.iter().copied().zip(traced));
    }
}

/// The channels of a `0x00RRGGBB` word.
fn rgb_of(word: u32) -> [u8; 3] {
    let [_, r, g, b] = word.to_be_bytes();
    [r, g, b]
}

/// The `0x00RRGGBB` word of `rgb`.
fn word_of([r, g, b]: [u8; 3]) -> u32 {
    u32::from_be_bytes([0, r, g, b])
}

#[cfg(test)]
mod tests {
    use umbra_scene::{AmbientLight, DirectionalLight, Material, Mesh, Transform, shapes};

    use super::*;
    use crate::test_camera::camera_at;

    fn world() -> World {
        let mut world = World::new();
        world.spawn((AmbientLight::new(Vec3::splat(0.2)).unwrap(),));
        world.spawn((DirectionalLight::new(Vec3::new(-1.0, -2.0, -1.0), Vec3::ONE).unwrap(),));
        world.spawn((
            Transform::default(),
            Mesh::new(shapes::sphere(1.0, 8).unwrap()),
            Material::matte(Vec3::new(0.8, 0.5, 0.3)),
        ));
        world
    }

    fn key(size: (u32, u32)) -> ReferenceKey {
        ReferenceKey {
            size,
            shadows: ShadowMode::Scene,
            background: Vec3::ZERO,
            encoding: Encoding::Srgb,
        }
    }

    /// No trace before the scene has held still for [`STILL_STEPS`]; a
    /// frame equal to the reference has no error; a change of the camera
    /// drops the reference and waits again.
    #[test]
    fn the_reference_waits_for_stillness_and_follows_the_scene() {
        let world = world();
        let camera = camera_at(Vec3::new(0.0, 0.5, 4.0));
        let mut accuracy = Accuracy::default();
        assert!(accuracy.poll(&world, &camera, key((16, 12)), 0, 1, true));
        assert!(!accuracy.poll(&world, &camera, key((16, 12)), 3, 1, true));
        assert_eq!(accuracy.progress(), ReferenceProgress::Waiting);
        accuracy.complete(&world, &camera, key((16, 12)), STILL_STEPS - 1, 1);
        assert_eq!(accuracy.progress(), ReferenceProgress::Complete);
        // A frame that is the reference itself has no error.
        let words: Vec<u32> = accuracy.reference.iter().map(|&rgb| word_of(rgb)).collect();
        accuracy.set_frame(&words, (16, 12), true);
        let error = accuracy.error().unwrap();
        assert_eq!((error.pixels, error.max), (16 * 12, 0));
        // One pixel 9 levels off in red.
        let mut off = words.clone();
        off[5] = word_of({
            let [r, g, b] = accuracy.reference[5];
            [if r >= 128 { r - 9 } else { r + 9 }, g, b]
        });
        accuracy.set_frame(&off, (16, 12), true);
        let error = accuracy.error().unwrap();
        assert_eq!((error.max, error.p99), (9, 0), "{error:?}");
        let mut view = Vec::new();
        accuracy.write_error_view(&mut view);
        assert_eq!(
            rgb_of(view[5]),
            false_colour_pixel(rgb_of(off[5]), accuracy.reference[5])
        );
        // A debug view has no error.
        accuracy.set_frame(&words, (16, 12), false);
        assert!(accuracy.error().is_none());
        // The camera moves: the reference is dropped and traced again only
        // after the scene holds still.
        let moved = camera_at(Vec3::new(0.0, 0.5, 5.0));
        assert!(accuracy.poll(&world, &moved, key((16, 12)), 100, 1, true));
        assert_eq!(accuracy.progress(), ReferenceProgress::Waiting);
        assert!(accuracy.poll(&world, &moved, key((16, 12)), 100 + STILL_STEPS, 1, true));
        assert!(matches!(
            accuracy.progress(),
            ReferenceProgress::Tracing { .. } | ReferenceProgress::Complete
        ));
    }

    /// The error view shows the rows not yet traced as the frame's dimmed
    /// grey, and the reference's rows as they come.
    #[test]
    fn the_error_view_marks_the_rows_still_to_come() {
        let world = world();
        let camera = camera_at(Vec3::new(0.0, 0.5, 4.0));
        let mut accuracy = Accuracy::default();
        accuracy.poll(&world, &camera, key((8, 4)), 0, 1, true);
        accuracy.set_frame(&[0x0080_8080; 32], (8, 4), true);
        let mut view = Vec::new();
        accuracy.write_error_view(&mut view);
        // 128 grey at a quarter.
        assert_eq!(view, vec![0x0020_2020; 32]);
        assert!(accuracy.error().is_none(), "no row traced");
    }
}

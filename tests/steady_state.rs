//! A window's frame in the steady state allocates nothing: once the first
//! frames have sized every buffer (framebuffer, attribute stores, bins,
//! shadow maps, the planner's lists, the frame statistics and the
//! overlay's lines), orbiting the showcase with its own shadows, hard
//! shadows or none allocates not one block. dhat counts every allocation
//! of the process (it is the global allocator here; one test, so nothing
//! else runs beside it).

mod common;

use std::time::Duration;

use umbra::runtime::{
    ActiveCamera, FrameOutcome, OrbitController, Quality, Session, ShadowsArg, System, Turntable,
    orbit_camera, turn_table,
};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// The showcase orbiting at 30°/s, as `umbra view --turntable 30` runs it.
fn showcase_session(shadows: ShadowsArg) -> Session {
    let scene = common::scenes::showcase();
    let mut world = scene.world;
    world.spawn((
        scene.camera,
        ActiveCamera,
        OrbitController::from_camera(&scene.camera),
    ));
    world.spawn((Turntable { deg_per_s: 30.0 },));
    let systems: Vec<System> = vec![turn_table, orbit_camera];
    let mut quality = Quality::new(2);
    quality.shadows.quality = shadows.quality();
    Session::new(
        "steady state",
        world,
        scene.camera,
        scene.settings,
        systems,
        quality,
    )
}

#[test]
fn an_orbiting_frame_allocates_nothing_once_warm() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let step = Duration::from_secs_f64(1.0 / 30.0);
    for shadows in [ShadowsArg::Scene, ShadowsArg::Hard, ShadowsArg::Off] {
        let mut session = showcase_session(shadows);
        let (width, height) = (320, 180);
        // Warm-up: the first frames size the buffers; the camera has moved
        // a few degrees, so the directional map has been refitted too.
        for _ in 0..4 {
            session.update(step);
            session.render(width, height).unwrap();
        }
        let before = dhat::HeapStats::get();
        let frames = 12;
        for _ in 0..frames {
            session.update(step);
            let outcome = session.render(width, height).unwrap();
            assert_eq!(outcome, FrameOutcome::Rendered, "the camera orbits");
        }
        let after = dhat::HeapStats::get();
        let (blocks, bytes) = (
            after.total_blocks - before.total_blocks,
            after.total_bytes - before.total_bytes,
        );
        println!("{shadows:?}: {blocks} allocations, {bytes} bytes in {frames} frames");
        assert_eq!(
            (blocks, bytes),
            (0, 0),
            "{shadows:?}: allocations (blocks, bytes) in {frames} orbiting frames"
        );
    }
}

//! The window: winit 0.30's [`ApplicationHandler`] drives a [`Session`]
//! and presents its pixels through a softbuffer surface.
//!
//! Every frame the whole buffer is written (softbuffer's buffer age is not
//! relied on). A window of zero size (minimized) renders nothing and asks
//! for no redraws until it is resized.
//!
//! On the wall clock, the clock advances between events: when the fixed
//! steps changed nothing the image depends on ([`Session::is_current`]),
//! no frame is drawn and the loop sleeps until the next step is due, so an
//! idle scene costs (almost) no CPU; otherwise a redraw is requested and
//! the loop keeps polling. With `--fixed-dt` every frame advances the clock
//! by exactly that and is presented, like the headless driver's frames.

use std::num::NonZeroU32;
use std::rc::Rc;
use std::time::{Duration, Instant};

use glam::Vec2;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, KeyEvent, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

use crate::args::RunArgs;
use crate::error::RuntimeError;
use crate::quality::KeyAction;
use crate::session::Session;
use crate::terminal::one_line;

/// Pixels of a wheel's pixel delta counted as one line.
const PIXELS_PER_LINE: f64 = 40.0;

type Surface = softbuffer::Surface<Rc<Window>, Rc<Window>>;

/// The window and its surface, once the event loop has resumed.
struct Presenter {
    window: Rc<Window>,
    surface: Surface,
    /// The size the surface was last resized to.
    surface_size: (u32, u32),
}

struct Driver<'a> {
    session: Session,
    args: &'a RunArgs,
    presenter: Option<Presenter>,
    /// The window's inner size in physical pixels, as last reported.
    size: (u32, u32),
    cursor: Option<Vec2>,
    /// When the clock last advanced (wall-clock mode).
    last_update: Option<Instant>,
    /// Frames shown: presented, or idle (nothing changed).
    frames: u64,
    error: Option<RuntimeError>,
}

/// Opens the window and runs `session` in it until the user quits, the
/// window closes or `args.frames` frames were presented; then writes
/// `args.screenshot`.
pub fn run(session: Session, args: &RunArgs) -> Result<(), RuntimeError> {
    let event_loop = EventLoop::new().map_err(|e| RuntimeError::Window(e.to_string()))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut driver = Driver {
        session,
        args,
        presenter: None,
        size: args.size,
        cursor: None,
        last_update: None,
        frames: 0,
        error: None,
    };
    event_loop
        .run_app(&mut driver)
        .map_err(|e| RuntimeError::Window(e.to_string()))?;
    if let Some(error) = driver.error {
        return Err(error);
    }
    if let Some(summary) = driver.session.summary() {
        eprintln!("{summary}");
    }
    driver
        .session
        .write_run_files(args.screenshot.as_deref(), args.stats.as_deref())?;
    Ok(())
}

impl Driver<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: RuntimeError) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Presenter, RuntimeError> {
        let (width, height) = self.args.size;
        let attributes = Window::default_attributes()
            .with_title(self.session.title())
            .with_inner_size(PhysicalSize::new(width, height));
        let window = Rc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| RuntimeError::Window(e.to_string()))?,
        );
        let context = softbuffer::Context::new(window.clone())
            .map_err(|e| RuntimeError::Window(e.to_string()))?;
        let surface = softbuffer::Surface::new(&context, window.clone())
            .map_err(|e| RuntimeError::Window(e.to_string()))?;
        let size = window.inner_size();
        self.size = (size.width, size.height);
        self.session.set_scale_factor(window.scale_factor());
        Ok(Presenter {
            window,
            surface,
            surface_size: (0, 0),
        })
    }

    /// One displayed frame: advance the clock (in fixed-dt mode; on the
    /// wall clock `about_to_wait` has), render if anything changed,
    /// present.
    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let (width, height) = self.size;
        let (Some(w), Some(h)) = (NonZeroU32::new(width), NonZeroU32::new(height)) else {
            // Minimized: nothing to draw into.
            return;
        };
        if let Some(dt) = self.args.fixed_dt {
            self.session.update(dt);
        }
        if self.args.frames.is_some_and(|n| self.frames + 1 >= n) {
            // A scripted run's last frame shows the whole reference, as
            // the headless driver's does (when anything shows it).
            self.session.complete_reference(width, height);
        }
        if let Err(error) = self.session.render(width, height) {
            return self.fail(event_loop, error);
        }
        let Some(presenter) = self.presenter.as_mut() else {
            return;
        };
        let present_start = Instant::now();
        if presenter.surface_size != (width, height) {
            if let Err(e) = presenter.surface.resize(w, h) {
                return self.fail(event_loop, RuntimeError::Window(e.to_string()));
            }
            presenter.surface_size = (width, height);
        }
        let result = presenter.surface.buffer_mut().and_then(|mut buffer| {
            let (pixels, _, _) = self.session.pixels();
            if buffer.len() == pixels.len() {
                buffer.copy_from_slice(pixels);
            } else {
                // The surface disagrees with the size we rendered at
                // (a resize in flight): fill what fits, black the rest.
                let n = buffer.len().min(pixels.len());
                buffer[..n].copy_from_slice(&pixels[..n]);
                buffer[n..].fill(0);
            }
            buffer.present()
        });
        if let Err(e) = result {
            return self.fail(event_loop, RuntimeError::Window(e.to_string()));
        }
        self.session.set_present_time(present_start.elapsed());
        self.count_frame(event_loop);
    }

    fn count_frame(&mut self, event_loop: &ActiveEventLoop) {
        self.frames += 1;
        if self.args.frames.is_some_and(|n| self.frames >= n) {
            event_loop.exit();
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, event: &KeyEvent) {
        let PhysicalKey::Code(code) = event.physical_key else {
            return;
        };
        match event.state {
            ElementState::Pressed => {
                self.session.input_mut().key_down(code);
                if event.repeat {
                    return;
                }
                match self.session.press(code) {
                    KeyAction::None => {}
                    KeyAction::Quit => event_loop.exit(),
                    KeyAction::Screenshot => {
                        let path = format!("umbra-{:05}.png", self.session.frame());
                        match self.session.screenshot(path.as_ref()) {
                            Ok(()) => eprintln!("saved {path}"),
                            Err(error) => {
                                eprintln!("{}", one_line(&format!("screenshot: {error}")))
                            }
                        }
                    }
                }
            }
            ElementState::Released => self.session.input_mut().key_up(code),
        }
    }
}

impl ApplicationHandler for Driver<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.presenter.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(presenter) => {
                presenter.window.request_redraw();
                self.presenter = Some(presenter);
            }
            Err(error) => self.fail(event_loop, error),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Destroyed => {
                // Gone: never touch the window again.
                self.presenter = None;
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                self.size = (size.width, size.height);
                if let Some(presenter) = &self.presenter {
                    presenter.window.request_redraw();
                }
            }
            WindowEvent::ScaleFactorChanged { scale_factor, .. } => {
                // The new physical size follows as a `Resized`.
                self.session.set_scale_factor(scale_factor);
            }
            WindowEvent::Focused(false) => self.session.input_mut().release_all(),
            WindowEvent::KeyboardInput { event, .. } => self.key(event_loop, &event),
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed => self.session.input_mut().button_down(button),
                ElementState::Released => self.session.input_mut().button_up(button),
            },
            WindowEvent::CursorMoved { position, .. } => {
                let at = Vec2::new(position.x as f32, position.y as f32);
                if let Some(last) = self.cursor {
                    self.session.input_mut().mouse_moved(at - last);
                }
                self.cursor = Some(at);
                self.session.input_mut().cursor_at(Some(at));
            }
            WindowEvent::CursorLeft { .. } => {
                self.cursor = None;
                self.session.input_mut().cursor_at(None);
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => (p.y / PIXELS_PER_LINE) as f32,
                };
                self.session.input_mut().wheel_turned(lines);
            }
            WindowEvent::RedrawRequested => self.frame(event_loop),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(presenter) = &self.presenter else {
            return;
        };
        let (width, height) = self.size;
        if width == 0 || height == 0 {
            // Minimized: sleep until an event (a resize) wakes the loop.
            event_loop.set_control_flow(ControlFlow::Wait);
            return;
        }
        if self.args.fixed_dt.is_some() {
            // Deterministic mode: every frame steps and presents.
            presenter.window.request_redraw();
            return;
        }
        let now = Instant::now();
        let dt = self.last_update.map_or(Duration::ZERO, |last| now - last);
        self.last_update = Some(now);
        self.session.update(dt);
        // A scripted run's last frame is always drawn (it may wait for the
        // reference: see `frame`).
        let last = self.args.frames.is_some_and(|n| self.frames + 1 >= n);
        if !last && self.session.is_current(width, height) {
            // Idle: the window keeps showing the last frame.
            self.session.skip_frame();
            self.count_frame(event_loop);
            let step = self.session.step_length();
            event_loop.set_control_flow(ControlFlow::WaitUntil(now + step));
        } else {
            presenter.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Poll);
        }
    }
}

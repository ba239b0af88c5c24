//! Input state for systems: keys and mouse buttons held, pressed and
//! released this frame, mouse motion and the wheel.

use std::collections::HashSet;

use glam::Vec2;
pub use winit::event::MouseButton;
pub use winit::keyboard::KeyCode;

/// What the user did, as of this frame. The runtime feeds window events in
/// and calls [`Input::end_frame`] after each fixed step, so a press, a
/// mouse motion or a wheel turn is seen by exactly one step (the first one
/// after it happened), however many steps a displayed frame runs.
#[derive(Debug, Clone, Default)]
pub struct Input {
    keys_held: HashSet<KeyCode>,
    keys_pressed: HashSet<KeyCode>,
    keys_released: HashSet<KeyCode>,
    buttons_held: HashSet<MouseButton>,
    buttons_pressed: HashSet<MouseButton>,
    mouse_delta: Vec2,
    /// Motion while each button was held, this frame.
    drags: Vec<(MouseButton, Vec2)>,
    wheel: f32,
    cursor: Option<Vec2>,
}

impl Input {
    /// A key went down. Auto-repeat (a key already held) is not a new press.
    pub fn key_down(&mut self, key: KeyCode) {
        if self.keys_held.insert(key) {
            self.keys_pressed.insert(key);
        }
    }

    /// A key went up.
    pub fn key_up(&mut self, key: KeyCode) {
        if self.keys_held.remove(&key) {
            self.keys_released.insert(key);
        }
    }

    /// A mouse button went down.
    pub fn button_down(&mut self, button: MouseButton) {
        if self.buttons_held.insert(button) {
            self.buttons_pressed.insert(button);
        }
    }

    /// A mouse button went up.
    pub fn button_up(&mut self, button: MouseButton) {
        self.buttons_held.remove(&button);
    }

    /// The mouse moved by `delta` (physical pixels, y down).
    pub fn mouse_moved(&mut self, delta: Vec2) {
        if !delta.is_finite() {
            return;
        }
        self.mouse_delta += delta;
        for &button in &self.buttons_held {
            match self.drags.iter_mut().find(|(b, _)| *b == button) {
                Some((_, drag)) => *drag += delta,
                None => self.drags.push((button, delta)),
            }
        }
    }

    /// The cursor is now at `position` in the window (physical pixels), or
    /// left it (`None`).
    pub fn cursor_at(&mut self, position: Option<Vec2>) {
        self.cursor = position.filter(|p| p.is_finite());
    }

    /// The wheel turned by `lines` (positive away from the user).
    pub fn wheel_turned(&mut self, lines: f32) {
        if lines.is_finite() {
            self.wheel += lines;
        }
    }

    /// The window lost focus: nothing is held any more.
    pub fn release_all(&mut self) {
        for key in std::mem::take(&mut self.keys_held) {
            self.keys_released.insert(key);
        }
        self.buttons_held.clear();
    }

    /// Forgets this frame's presses, releases, motion and wheel.
    pub fn end_frame(&mut self) {
        self.keys_pressed.clear();
        self.keys_released.clear();
        self.buttons_pressed.clear();
        self.mouse_delta = Vec2::ZERO;
        self.drags.clear();
        self.wheel = 0.0;
    }

    /// Whether `key` is down.
    pub fn held(&self, key: KeyCode) -> bool {
        self.keys_held.contains(&key)
    }

    /// Whether `key` went down this frame.
    pub fn pressed(&self, key: KeyCode) -> bool {
        self.keys_pressed.contains(&key)
    }

    /// Whether `key` went up this frame.
    pub fn released(&self, key: KeyCode) -> bool {
        self.keys_released.contains(&key)
    }

    /// Whether `button` is down.
    pub fn button_held(&self, button: MouseButton) -> bool {
        self.buttons_held.contains(&button)
    }

    /// Whether `button` went down this frame.
    pub fn button_pressed(&self, button: MouseButton) -> bool {
        self.buttons_pressed.contains(&button)
    }

    /// Mouse motion this frame, physical pixels, y down.
    pub fn mouse_delta(&self) -> Vec2 {
        self.mouse_delta
    }

    /// Mouse motion this frame made while `button` was held — also when
    /// the button went down and up again within the frame, so a quick drag
    /// is not lost between two steps.
    pub fn drag_delta(&self, button: MouseButton) -> Vec2 {
        self.drags
            .iter()
            .find(|(b, _)| *b == button)
            .map_or(Vec2::ZERO, |(_, d)| *d)
    }

    /// Wheel lines this frame.
    pub fn wheel(&self) -> f32 {
        self.wheel
    }

    /// Where the cursor is, if it is in the window.
    pub fn cursor(&self) -> Option<Vec2> {
        self.cursor
    }

    /// −1, 0 or +1 along one axis from a pair of keys held.
    pub fn axis(&self, negative: KeyCode, positive: KeyCode) -> f32 {
        f32::from(u8::from(self.held(positive))) - f32::from(u8::from(self.held(negative)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presses_last_one_frame_and_holds_until_release() {
        let mut input = Input::default();
        input.key_down(KeyCode::KeyW);
        assert!(input.held(KeyCode::KeyW) && input.pressed(KeyCode::KeyW));
        input.end_frame();
        // Auto-repeat while held is not a new press.
        input.key_down(KeyCode::KeyW);
        assert!(input.held(KeyCode::KeyW) && !input.pressed(KeyCode::KeyW));
        input.key_up(KeyCode::KeyW);
        assert!(!input.held(KeyCode::KeyW) && input.released(KeyCode::KeyW));
        input.end_frame();
        assert!(!input.released(KeyCode::KeyW));
    }

    #[test]
    fn a_tap_within_one_frame_is_seen_as_pressed_and_released() {
        let mut input = Input::default();
        input.key_down(KeyCode::Space);
        input.key_up(KeyCode::Space);
        assert!(
            input.pressed(KeyCode::Space)
                && input.released(KeyCode::Space)
                && !input.held(KeyCode::Space)
        );
    }

    #[test]
    fn motion_and_wheel_sum_over_a_frame_and_reset() {
        let mut input = Input::default();
        input.mouse_moved(Vec2::new(3.0, -1.0));
        input.mouse_moved(Vec2::new(2.0, 4.0));
        input.mouse_moved(Vec2::NAN);
        input.wheel_turned(1.0);
        input.wheel_turned(0.5);
        assert_eq!(
            (input.mouse_delta(), input.wheel()),
            (Vec2::new(5.0, 3.0), 1.5)
        );
        input.end_frame();
        assert_eq!((input.mouse_delta(), input.wheel()), (Vec2::ZERO, 0.0));
    }

    #[test]
    fn a_drag_within_one_frame_is_kept_for_its_button() {
        let mut input = Input::default();
        input.mouse_moved(Vec2::new(7.0, 0.0));
        input.button_down(MouseButton::Left);
        input.mouse_moved(Vec2::new(3.0, 1.0));
        input.button_down(MouseButton::Right);
        input.mouse_moved(Vec2::new(1.0, 1.0));
        input.button_up(MouseButton::Left);
        input.button_up(MouseButton::Right);
        input.mouse_moved(Vec2::new(100.0, 0.0));
        assert_eq!(input.drag_delta(MouseButton::Left), Vec2::new(4.0, 2.0));
        assert_eq!(input.drag_delta(MouseButton::Right), Vec2::new(1.0, 1.0));
        assert_eq!(input.drag_delta(MouseButton::Middle), Vec2::ZERO);
        assert_eq!(input.mouse_delta(), Vec2::new(111.0, 2.0));
        input.end_frame();
        assert_eq!(input.drag_delta(MouseButton::Left), Vec2::ZERO);
    }

    #[test]
    fn losing_focus_releases_everything() {
        let mut input = Input::default();
        input.key_down(KeyCode::KeyA);
        input.button_down(MouseButton::Left);
        input.release_all();
        assert!(!input.held(KeyCode::KeyA) && input.released(KeyCode::KeyA));
        assert!(!input.button_held(MouseButton::Left));
        assert_eq!(input.axis(KeyCode::KeyA, KeyCode::KeyD), 0.0);
    }
}

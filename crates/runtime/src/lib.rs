//! Umbra's windowed runtime: the window (winit) and its presentation
//! (softbuffer), the fixed-step frame loop, input, systems and the overlay.
//! The only crate that opens a window.
//!
//! Step 4 fills this crate.

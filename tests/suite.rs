//! The root package's integration tests, as one test binary.
//!
//! Every test binary links the whole engine, so each file of `tests/`
//! used to cost a link of its own (22 of them, minutes of every fresh
//! build); here they are modules of one binary instead, and their tests
//! run side by side on the test harness's threads. Each module writes
//! under its own `CARGO_TARGET_TMPDIR` subfolder. The two tests whose
//! global allocator counts every allocation of the process
//! (`steady_state.rs`, `memory_budget.rs`) stay binaries of their own.

mod common;

mod accuracy;
mod accuracy_orderings;
mod architecture;
mod budget;
mod cli;
mod depth_prepass;
mod example_logic;
mod hostile_input;
mod model_golden;
mod planner;
mod readme_scenes;
mod reference;
mod shade_analytic;
mod shade_golden;
mod shade_robustness;
mod shade_spec;
mod shade_views;
mod shadow_golden;
mod shadow_hard_cases;
mod shadow_overrides;
mod shadow_passes;
mod soft_shadow_budget;
mod window;

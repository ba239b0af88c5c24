//! Quality for a frame budget (`--target-fps N`, Tab): the window picks,
//! from settings it has measured on this scene and this machine, the most
//! accurate whose frame time fits the budget, and steps down or up as the
//! frame time it measures while running misses the budget or leaves room.
//!
//! The candidates are the [`RUNGS`], a ladder of the live knobs (shading,
//! shadows, shadow map size) from the cheapest to the most accurate, as
//! `umbra accuracy` orders them on the showcase. Calibration renders each
//! rung twice, one per frame (the first frame re-renders its shadow maps,
//! the second is timed as a steady frame is), so the first frames of a
//! budgeted run show the rungs in turn. Its error is the accuracy's:
//! against the exact reference, once that is complete; the ladder is then
//! calibrated once more with the errors, and from then on the choice is
//! made on measured error, not on the ladder's order. No reference is
//! traced while the rungs' times are measured (nothing competes with the
//! frames timed), and once every rung's error is measured the budget asks
//! for no more references; a set left incomplete (the scene moved midway)
//! is measured again at the next complete reference.
//!
//! While running, the chosen rung's frame time is measured on every
//! rendered frame, and the other rungs' times are scaled by the ratio of
//! its live time to its calibrated one (a frame that costs more because
//! the view changed costs more at every rung alike). The chosen rung
//! keeps its place while it stays within 110 % of the budget; another is
//! taken only when it fits within 90 % — the gap keeps the choice from
//! flickering between two rungs on the edge.
//!
//! Only the settings the window can switch live are rungs: tessellation
//! (a load-time choice) and resolution (the window's size) are not.

use umbra_scene::Shading;
use umbra_shade::ShadowQuality;

use crate::quality::Quality;

/// One candidate setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rung {
    /// Its name in the overlay.
    pub name: &'static str,
    /// Shading of every object (`None`: each object's own).
    pub shading: Option<Shading>,
    /// Shadows of every light.
    pub shadows: ShadowQuality,
    /// Shadow map size (`None`: each light's own).
    pub map_size: Option<u32>,
}

/// The ladder, cheapest first.
pub(crate) const RUNGS: [Rung; 8] = [
    rung(
        "flat, no shadows",
        Some(Shading::Flat),
        ShadowQuality::Off,
        None,
    ),
    rung(
        "flat, hard 512",
        Some(Shading::Flat),
        ShadowQuality::Hard,
        Some(512),
    ),
    rung(
        "gouraud, hard 1024",
        Some(Shading::Gouraud),
        ShadowQuality::Hard,
        Some(1024),
    ),
    rung(
        "gouraud, pcf 1024",
        Some(Shading::Gouraud),
        ShadowQuality::Pcf,
        Some(1024),
    ),
    rung("scene's own", None, ShadowQuality::Scene, None),
    rung(
        "phong, scene shadows",
        Some(Shading::Phong),
        ShadowQuality::Scene,
        None,
    ),
    rung(
        "phong, scene shadows 2048",
        Some(Shading::Phong),
        ShadowQuality::Scene,
        Some(2048),
    ),
    rung(
        "phong, soft 2048",
        Some(Shading::Phong),
        ShadowQuality::Soft,
        Some(2048),
    ),
];

const fn rung(
    name: &'static str,
    shading: Option<Shading>,
    shadows: ShadowQuality,
    map_size: Option<u32>,
) -> Rung {
    Rung {
        name,
        shading,
        shadows,
        map_size,
    }
}

/// Of the budget, what the chosen rung may take before the window steps
/// down.
const KEEP_FRACTION: f64 = 1.1;
/// Of the budget, what another rung must fit in to be taken.
const TAKE_FRACTION: f64 = 0.9;

/// What is known of one rung.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Point {
    /// Milliseconds per frame at calibration.
    pub ms: Option<f64>,
    /// Mean error in levels against the complete reference.
    pub error: Option<f64>,
}

/// Why a rung was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Reason {
    /// The rungs are being measured.
    Calibrating,
    /// The least error of the rungs that fit.
    LeastErrorThatFits,
    /// No error measured yet: the highest rung on the ladder that fits.
    HighestThatFits,
    /// None fits: the fastest.
    NoneFits,
}

/// Of `points` (one per rung, times scaled by `scale`), the rung to use
/// for a budget of `budget_ms` while rung `current` is in use, and why:
/// see the module documentation. Pure, so that the choice is tested
/// apart from any timing.
pub(crate) fn choose(
    points: &[Point],
    scale: f64,
    budget_ms: f64,
    current: usize,
) -> (usize, Reason) {
    let fits = |i: usize| {
        let limit = if i == current {
            KEEP_FRACTION
        } else {
            TAKE_FRACTION
        };
        points[i]
            .ms
            .is_some_and(|ms| ms * scale <= budget_ms * limit)
    };
    // Called every rendered frame while a budget is on: iterators, not a
    // list of the fitting rungs.
    let fitting = || (0..points.len()).filter(|&i| fits(i));
    let Some(highest) = fitting().next_back() else {
        let fastest = (0..points.len())
            .filter(|&i| points[i].ms.is_some())
            .min_by(|&a, &b| {
                points[a]
                    .ms
                    .partial_cmp(&points[b].ms)
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
        return (fastest.unwrap_or(0), Reason::NoneFits);
    };
    if fitting().all(|i| points[i].error.is_some()) {
        // Least error; of equal errors the faster.
        let best = fitting().min_by(|&a, &b| {
            let key = |i: usize| {
                (
                    points[i].error.unwrap_or(f64::INFINITY),
                    points[i].ms.unwrap_or(f64::INFINITY),
                )
            };
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        return (best.unwrap_or(current), Reason::LeastErrorThatFits);
    }
    (highest, Reason::HighestThatFits)
}

/// Where calibration stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Rendering rung `rung`, for the `frame`th time (0 warms, 1 is timed).
    Calibrating {
        rung: usize,
        frame: u8,
        with_errors: bool,
    },
    /// Choosing.
    Running,
}

/// The budget's state: see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Budget {
    /// Frames per second asked for.
    pub target_fps: f64,
    /// Whether the budget drives the settings (Tab toggles).
    pub active: bool,
    points: [Point; RUNGS.len()],
    phase: Phase,
    current: usize,
    reason: Reason,
    /// The chosen rung's live time over its calibrated time.
    scale: f64,
    /// The chosen rung's last measured frame time.
    live_ms: f64,
    /// Whether the rungs have been measured against a complete reference.
    errors_measured: bool,
    /// The settings before the budget took over, given back when it is
    /// turned off.
    saved: Option<(Option<Shading>, ShadowQuality, Option<u32>)>,
    /// Whether the next rendered frame is the first of a newly chosen
    /// rung (not timed: it re-renders that rung's shadow maps).
    switched: bool,
}

impl Budget {
    /// A budget of `target_fps` frames per second, active.
    pub(crate) fn new(target_fps: f64) -> Self {
        Self {
            target_fps,
            active: true,
            points: [Point::default(); RUNGS.len()],
            phase: Phase::Calibrating {
                rung: 0,
                frame: 0,
                with_errors: false,
            },
            current: 0,
            reason: Reason::Calibrating,
            scale: 1.0,
            live_ms: 0.0,
            errors_measured: false,
            saved: None,
            switched: false,
        }
    }

    /// Milliseconds per frame the budget allows.
    pub(crate) fn budget_ms(&self) -> f64 {
        1e3 / self.target_fps
    }

    /// Turns the budget on or off; off gives the settings back.
    pub(crate) fn toggle(&mut self, quality: &mut Quality) {
        self.active = !self.active;
        if !self.active {
            if let Some((shading, shadows, map_size)) = self.saved.take() {
                quality.shading = shading;
                quality.shadows.quality = shadows;
                quality.shadows.map_size = map_size;
            }
        }
    }

    /// Puts the rung to render next into `quality`.
    pub(crate) fn apply(&mut self, quality: &mut Quality) {
        if !self.active {
            return;
        }
        self.saved.get_or_insert((
            quality.shading,
            quality.shadows.quality,
            quality.shadows.map_size,
        ));
        let rung = RUNGS[self.rendering()];
        quality.shading = rung.shading;
        quality.shadows.quality = rung.shadows;
        quality.shadows.map_size = rung.map_size;
    }

    /// A frame with the rung [`Budget::apply`] put in was rendered in
    /// `ms` milliseconds, with `error` its mean error against the
    /// complete reference (`None` while the reference is not complete).
    pub(crate) fn rendered(&mut self, ms: f64, error: Option<f64>) {
        if !self.active {
            return;
        }
        match self.phase {
            Phase::Calibrating {
                rung,
                frame,
                with_errors,
            } => {
                if frame == 1 {
                    self.points[rung].ms = Some(ms);
                    if with_errors {
                        self.points[rung].error = error;
                    }
                }
                self.phase = match (frame, rung + 1 < RUNGS.len()) {
                    (0, _) => Phase::Calibrating {
                        rung,
                        frame: 1,
                        with_errors,
                    },
                    (_, true) => Phase::Calibrating {
                        rung: rung + 1,
                        frame: 0,
                        with_errors,
                    },
                    (_, false) => {
                        // Only a full set counts (the reference may have
                        // been dropped, or the view was not lit, midway);
                        // else the next complete reference measures again.
                        self.errors_measured |=
                            with_errors && self.points.iter().all(|p| p.error.is_some());
                        self.scale = 1.0;
                        Phase::Running
                    }
                };
                if self.phase == Phase::Running {
                    self.rechoose();
                    // The last rung calibrated has its maps; any other
                    // re-renders them on its first frame.
                    self.switched = self.current != RUNGS.len() - 1;
                }
            }
            Phase::Running if self.switched => self.switched = false,
            Phase::Running => {
                self.live_ms = ms;
                if let Some(calibrated) = self.points[self.current].ms.filter(|&c| c > 0.0) {
                    self.scale = ms / calibrated;
                }
                self.rechoose();
            }
        }
    }

    /// Whether to measure the rungs' errors now: the reference has just
    /// become complete and they have not been measured against one.
    pub(crate) fn reference_complete(&mut self) {
        if self.active && !self.errors_measured && self.phase == Phase::Running {
            self.phase = Phase::Calibrating {
                rung: 0,
                frame: 0,
                with_errors: true,
            };
        }
    }

    /// Calls `item` with the overlay's text: the budget, the rung in use
    /// and why.
    pub(crate) fn describe_with(&self, mut item: impl FnMut(std::fmt::Arguments<'_>)) {
        let budget_ms = self.budget_ms();
        if !self.active {
            item(format_args!("Tab target {:.0} fps: off", self.target_fps));
            return;
        }
        item(format_args!(
            "Tab target {:.0} fps ({budget_ms:.1} ms):",
            self.target_fps
        ));
        match self.phase {
            Phase::Calibrating {
                rung, with_errors, ..
            } => {
                let what = if with_errors { "errors" } else { "times" };
                item(format_args!(
                    "measuring the {what} of {} settings, {}/{}",
                    RUNGS.len(),
                    rung + 1,
                    RUNGS.len()
                ));
            }
            Phase::Running => {
                let point = self.points[self.current];
                item(format_args!("{}", RUNGS[self.current].name));
                item(format_args!("{:.1} ms", self.live_ms.max(0.0)));
                if let Some(error) = point.error {
                    item(format_args!("error {error:.2}"));
                }
                let why = match self.reason {
                    Reason::LeastErrorThatFits => "the least error that fits",
                    Reason::HighestThatFits => {
                        "the highest rung that fits (errors not yet measured)"
                    }
                    Reason::NoneFits => "none fits: the fastest",
                    Reason::Calibrating => "calibrating",
                };
                item(format_args!("- {why}"));
            }
        }
    }

    /// Whether the budget needs a reference: while on, until its rungs'
    /// errors are measured.
    pub(crate) fn wants_reference(&self) -> bool {
        self.active && !self.errors_measured
    }

    /// Whether the rungs' times are being measured (no reference is traced
    /// meanwhile, so that nothing competes with the frames timed).
    pub(crate) fn timing(&self) -> bool {
        self.active
            && matches!(
                self.phase,
                Phase::Calibrating {
                    with_errors: false,
                    ..
                }
            )
    }

    /// The shadows asked for before the budget took over (what its rungs'
    /// errors are measured against), while it is on.
    pub(crate) fn user_shadows(&self) -> Option<ShadowQuality> {
        self.saved
            .filter(|_| self.active)
            .map(|(_, shadows, _)| shadows)
    }

    /// The budget as the `--stats` JSON records it: the target, the rung
    /// in use and why, and every rung's measured time and error.
    pub(crate) fn to_json(&self) -> serde_json::Value {
        let reason = match (self.phase, self.reason) {
            (Phase::Calibrating { .. }, _) | (_, Reason::Calibrating) => "calibrating",
            (_, Reason::LeastErrorThatFits) => "least_error_that_fits",
            (_, Reason::HighestThatFits) => "highest_that_fits",
            (_, Reason::NoneFits) => "none_fits",
        };
        let points: Vec<serde_json::Value> = RUNGS
            .iter()
            .zip(&self.points)
            .map(|(rung, point)| {
                serde_json::json!({ "name": rung.name, "ms": point.ms, "error": point.error })
            })
            .collect();
        serde_json::json!({
            "target_fps": self.target_fps,
            "active": self.active,
            "rung": RUNGS[self.current].name,
            "reason": reason,
            "points": points,
        })
    }

    /// The chosen rung's index.
    #[cfg(test)]
    pub(crate) fn current(&self) -> usize {
        self.current
    }

    /// What is known of each rung.
    #[cfg(test)]
    pub(crate) fn points(&self) -> &[Point] {
        &self.points
    }

    /// Whether the rungs are being measured.
    pub(crate) fn calibrating(&self) -> bool {
        matches!(self.phase, Phase::Calibrating { .. })
    }

    /// The rung the next frame renders.
    fn rendering(&self) -> usize {
        match self.phase {
            Phase::Calibrating { rung, .. } => rung,
            Phase::Running => self.current,
        }
    }

    /// Chooses again from what is measured.
    fn rechoose(&mut self) {
        let (next, reason) = choose(&self.points, self.scale, self.budget_ms(), self.current);
        if next != self.current {
            // The new rung's time is its calibrated one until measured.
            if let (Some(from), Some(to)) = (self.points[self.current].ms, self.points[next].ms) {
                self.live_ms = self.live_ms * to / from.max(1e-9);
            }
            self.current = next;
            self.switched = true;
        }
        self.reason = reason;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(ms: &[f64], errors: &[Option<f64>]) -> Vec<Point> {
        ms.iter()
            .zip(errors)
            .map(|(&ms, &error)| Point {
                ms: Some(ms),
                error,
            })
            .collect()
    }

    /// The least error that fits, whatever the ladder's order; the
    /// highest rung that fits before errors are known; the fastest when
    /// none fits.
    #[test]
    fn the_choice_is_the_least_error_that_fits() {
        let errors = [Some(5.0), Some(2.0), Some(2.5), Some(0.5)];
        let p = points(&[3.0, 20.0, 25.0, 120.0], &errors);
        assert_eq!(choose(&p, 1.0, 33.3, 0), (1, Reason::LeastErrorThatFits));
        assert_eq!(choose(&p, 1.0, 200.0, 0), (3, Reason::LeastErrorThatFits));
        assert_eq!(choose(&p, 1.0, 2.0, 1), (0, Reason::NoneFits));
        let unknown = points(&[3.0, 20.0, 25.0, 120.0], &[None; 4]);
        assert_eq!(choose(&unknown, 1.0, 33.3, 0), (2, Reason::HighestThatFits));
        // Times scale with the live frame: at twice the cost only the
        // first two fit 60 ms.
        assert_eq!(choose(&p, 2.0, 60.0, 0), (1, Reason::LeastErrorThatFits));
    }

    /// The rung in use stays up to 110 % of the budget; another is taken
    /// only within 90 %.
    #[test]
    fn the_choice_does_not_flicker_at_the_edge() {
        let p = points(&[10.0, 32.0], &[Some(2.0), Some(1.0)]);
        // 32 ms of 33.3: kept if in use, not taken otherwise.
        assert_eq!(choose(&p, 1.0, 33.3, 1).0, 1);
        assert_eq!(choose(&p, 1.0, 33.3, 0).0, 0);
        // Past 110 %: stepped down.
        assert_eq!(choose(&p, 1.2, 33.3, 1).0, 0);
    }

    /// An error calibration that missed a rung's error (the scene moved
    /// midway) does not count: the next complete reference measures
    /// again, and until then the budget still wants references.
    #[test]
    fn an_incomplete_set_of_errors_is_measured_again() {
        let mut quality = Quality::new(2);
        let mut budget = Budget::new(20.0);
        let mut calibrate = |budget: &mut Budget, error: &dyn Fn(usize) -> Option<f64>| {
            for i in 0..RUNGS.len() {
                for frame in 0..2 {
                    budget.apply(&mut quality);
                    budget.rendered(if frame == 0 { 500.0 } else { 1.0 + i as f64 }, error(i));
                }
            }
        };
        assert!(budget.timing());
        calibrate(&mut budget, &|_| None);
        assert!(!budget.timing() && budget.wants_reference());
        budget.reference_complete();
        calibrate(&mut budget, &|i| (i != 3).then_some(1.0));
        assert!(budget.wants_reference(), "rung 3's error is missing");
        budget.reference_complete();
        assert!(budget.calibrating());
        calibrate(&mut budget, &|i| Some(8.0 - i as f64));
        assert!(!budget.wants_reference() && !budget.calibrating());
        budget.reference_complete();
        assert!(!budget.calibrating(), "measured once is enough");
    }

    /// Calibration renders each rung twice and times the second; then the
    /// budget runs, and once the reference is complete measures errors.
    #[test]
    fn calibration_visits_every_rung_then_runs() {
        let mut quality = Quality::new(2);
        let mut budget = Budget::new(1000.0 / 50.0);
        let ms = [2.0, 5.0, 8.0, 12.0, 30.0, 40.0, 60.0, 90.0];
        for (i, &t) in ms.iter().enumerate() {
            for frame in 0..2 {
                assert!(budget.calibrating());
                budget.apply(&mut quality);
                assert_eq!(quality.shading, RUNGS[i].shading, "rung {i} frame {frame}");
                assert_eq!(quality.shadows.map_size, RUNGS[i].map_size);
                budget.rendered(if frame == 0 { 500.0 } else { t }, None);
            }
        }
        assert!(!budget.calibrating());
        // 50 ms budget: 40 ms fits within 90 %, 60 does not.
        assert_eq!(budget.current(), 5);
        assert_eq!(budget.points()[5].ms, Some(40.0));
        // The first frame after a switch re-renders shadow maps: not timed.
        budget.apply(&mut quality);
        budget.rendered(500.0, None);
        assert_eq!(budget.current(), 5);
        // The view gets 1.5× dearer: 60 ms > 55 ms, step down to 30 × 1.5 = 45.
        budget.apply(&mut quality);
        budget.rendered(60.0, None);
        assert_eq!(budget.current(), 4);
        budget.reference_complete();
        assert!(budget.calibrating());
        for (i, &t) in ms.iter().enumerate() {
            for frame in 0..2 {
                budget.apply(&mut quality);
                let error = 8.0 - i as f64;
                budget.rendered(if frame == 0 { 500.0 } else { t }, Some(error));
            }
        }
        assert_eq!(budget.points()[0].error, Some(8.0));
        assert_eq!(budget.current(), 5);
        // Off gives the user's settings back.
        budget.toggle(&mut quality);
        assert_eq!(quality, Quality::new(2));
    }
}

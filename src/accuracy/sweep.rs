//! The points `umbra accuracy` measures: each a change of one accuracy
//! knob from the scene's own settings, and the combinations made of each
//! knob's fastest and most accurate values.

use umbra::raster::Interpolation;
use umbra::scene::Shading;
use umbra::shade::{RenderOptions, ShadowOverrides, ShadowQuality};

/// How shadow maps are filtered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filter {
    /// Each light's own filter.
    Scene,
    /// One tap (docs/MODEL.md §8's two-pass test).
    Hard,
    /// PCF with a kernel of this side.
    Pcf(u32),
    /// PCSS umbra and penumbra.
    Pcss,
}

/// The frame planner's error budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Planner {
    /// [`RenderOptions::DEFAULT_SKIP_LEVELS`].
    Default,
    /// This many levels before rounding.
    Levels(f32),
    /// Nothing skipped.
    Exhaustive,
}

/// One setting of every knob.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Shading for every object; `None` keeps each object's own.
    pub shading: Option<Shading>,
    /// Factor on the built-in shapes' segments (1 = the scene's own).
    pub tessellation: f32,
    /// Attribute interpolation.
    pub interpolation: Interpolation,
    /// Texels per side of every shadow map; `None` keeps each light's.
    pub map_size: Option<u32>,
    /// The shadow filter.
    pub filter: Filter,
    /// The planner's budget.
    pub planner: Planner,
    /// Rasterizer threads; `None` one per core.
    pub threads: Option<usize>,
}

impl Settings {
    /// The scene's own settings.
    pub const OWN: Settings = Settings {
        shading: None,
        tessellation: 1.0,
        interpolation: Interpolation::Perspective,
        map_size: None,
        filter: Filter::Scene,
        planner: Planner::Default,
        threads: None,
    };

    /// The renderer's options for these settings (the tessellation is
    /// applied to the world, not here), over `base`.
    pub fn options(&self, base: &RenderOptions) -> RenderOptions {
        let (quality, pcf_kernel) = match self.filter {
            Filter::Scene => (ShadowQuality::Scene, None),
            Filter::Hard => (ShadowQuality::Hard, None),
            Filter::Pcf(k) => (ShadowQuality::Pcf, Some(k)),
            Filter::Pcss => (ShadowQuality::Soft, None),
        };
        RenderOptions {
            shading: self.shading,
            interpolation: self.interpolation,
            threads: self.threads,
            shadows: ShadowOverrides {
                quality,
                map_size: self.map_size,
                pcf_kernel,
                ..base.shadows
            },
            exhaustive: self.planner == Planner::Exhaustive,
            skip_levels: match self.planner {
                Planner::Levels(levels) => levels,
                _ => RenderOptions::DEFAULT_SKIP_LEVELS,
            },
            ..*base
        }
    }
}

/// The knobs, in the report's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Knob {
    /// The scene's own settings.
    Own,
    /// Flat, Gouraud or Phong for every object.
    Shading,
    /// The built-in shapes' segments.
    Tessellation,
    /// Affine or perspective-correct.
    Interpolation,
    /// Shadow map texels per side.
    MapSize,
    /// The shadow filter.
    Filter,
    /// The planner's error budget.
    Planner,
    /// Threads (time only: the image must not change).
    Threads,
    /// Each knob's fastest value, together.
    Cheapest,
    /// Each knob's most accurate value, together.
    Best,
}

impl Knob {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Knob::Own => "own",
            Knob::Shading => "shading",
            Knob::Tessellation => "tessellation",
            Knob::Interpolation => "interpolation",
            Knob::MapSize => "shadow map",
            Knob::Filter => "filter",
            Knob::Planner => "planner",
            Knob::Threads => "threads",
            Knob::Cheapest => "cheapest",
            Knob::Best => "best",
        }
    }
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Its name, also the stem of its error image (`error-<name>.png`).
    pub name: String,
    /// The knob it turns.
    pub knob: Knob,
    /// The value, as the report shows it.
    pub value: String,
    /// Its settings.
    pub settings: Settings,
}

impl Point {
    fn new(knob: Knob, value: &str, settings: Settings) -> Self {
        let name = match knob {
            Knob::Own | Knob::Cheapest | Knob::Best => knob.name().to_owned(),
            _ => format!("{}-{value}", knob.name().replace(' ', "-")),
        };
        Self {
            name,
            knob,
            value: value.to_owned(),
            settings,
        }
    }
}

/// The one-knob points: the scene's own settings first, then each knob's
/// values (a coarse subset when `quick`).
pub fn points(quick: bool) -> Vec<Point> {
    let own = Settings::OWN;
    let mut out = vec![Point::new(Knob::Own, "", own)];
    for (shading, name) in [
        (Shading::Flat, "flat"),
        (Shading::Gouraud, "gouraud"),
        (Shading::Phong, "phong"),
    ] {
        if quick && shading == Shading::Gouraud {
            continue;
        }
        let settings = Settings {
            shading: Some(shading),
            ..own
        };
        out.push(Point::new(Knob::Shading, name, settings));
    }
    let factors: &[(f32, &str)] = if quick {
        &[(0.5, "0.5x"), (2.0, "2x")]
    } else {
        &[(0.25, "0.25x"), (0.5, "0.5x"), (2.0, "2x"), (4.0, "4x")]
    };
    for &(tessellation, name) in factors {
        let settings = Settings {
            tessellation,
            ..own
        };
        out.push(Point::new(Knob::Tessellation, name, settings));
    }
    let settings = Settings {
        interpolation: Interpolation::Affine,
        ..own
    };
    out.push(Point::new(Knob::Interpolation, "affine", settings));
    let sizes: &[u32] = if quick {
        &[256, 1024, 4096]
    } else {
        &[256, 512, 1024, 2048, 4096]
    };
    for &size in sizes {
        let settings = Settings {
            map_size: Some(size),
            ..own
        };
        out.push(Point::new(Knob::MapSize, &size.to_string(), settings));
    }
    let filters: &[(Filter, &str)] = if quick {
        &[
            (Filter::Hard, "hard"),
            (Filter::Pcf(5), "pcf5"),
            (Filter::Pcss, "pcss"),
        ]
    } else {
        &[
            (Filter::Hard, "hard"),
            (Filter::Pcf(3), "pcf3"),
            (Filter::Pcf(5), "pcf5"),
            (Filter::Pcf(7), "pcf7"),
            (Filter::Pcss, "pcss"),
        ]
    };
    for &(filter, name) in filters {
        let settings = Settings { filter, ..own };
        out.push(Point::new(Knob::Filter, name, settings));
    }
    let budgets: &[f32] = if quick { &[8.0] } else { &[1.0, 2.0, 4.0, 8.0] };
    for &levels in budgets {
        let settings = Settings {
            planner: Planner::Levels(levels),
            ..own
        };
        out.push(Point::new(Knob::Planner, &format!("{levels}"), settings));
    }
    let settings = Settings {
        planner: Planner::Exhaustive,
        ..own
    };
    out.push(Point::new(Knob::Planner, "exhaustive", settings));
    for threads in [1, 2] {
        let settings = Settings {
            threads: Some(threads),
            ..own
        };
        out.push(Point::new(Knob::Threads, &threads.to_string(), settings));
    }
    out
}

/// What a measured point contributes to the combinations: its knob, its
/// settings, its frame time and its mean error.
#[derive(Debug, Clone, Copy)]
pub struct Measured<'a> {
    /// The point.
    pub point: &'a Point,
    /// Median milliseconds per frame.
    pub ms: f64,
    /// Mean error in levels.
    pub mean: f64,
}

/// The two combinations: for every knob but the threads, its fastest
/// value (`cheapest`) and its most accurate one (`best`), the scene's own
/// settings counted among each knob's values.
pub fn combinations(measured: &[Measured<'_>]) -> [Point; 2] {
    let own = measured.iter().find(|m| m.point.knob == Knob::Own);
    let pick = |better: &dyn Fn(&Measured<'_>, &Measured<'_>) -> bool| {
        let mut settings = Settings::OWN;
        for knob in [
            Knob::Shading,
            Knob::Tessellation,
            Knob::Interpolation,
            Knob::MapSize,
            Knob::Filter,
            Knob::Planner,
        ] {
            let mut chosen = own.copied();
            for m in measured.iter().filter(|m| m.point.knob == knob) {
                if chosen.is_none_or(|c| better(m, &c)) {
                    chosen = Some(*m);
                }
            }
            let Some(chosen) = chosen else { continue };
            let from = chosen.point.settings;
            match knob {
                Knob::Shading => settings.shading = from.shading,
                Knob::Tessellation => settings.tessellation = from.tessellation,
                Knob::Interpolation => settings.interpolation = from.interpolation,
                Knob::MapSize => settings.map_size = from.map_size,
                Knob::Filter => settings.filter = from.filter,
                Knob::Planner => settings.planner = from.planner,
                _ => {}
            }
        }
        settings
    };
    // Ties go to the other figure: the cheaper of two equally accurate
    // values, the more accurate of two equally fast ones.
    let cheapest = pick(&|a, b| a.ms < b.ms || (a.ms == b.ms && a.mean < b.mean));
    let best = pick(&|a, b| a.mean < b.mean || (a.mean == b.mean && a.ms < b.ms));
    [
        Point::new(Knob::Cheapest, "", cheapest),
        Point::new(Knob::Best, "", best),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_has_its_own_name_and_changes_one_knob() {
        for quick in [false, true] {
            let points = points(quick);
            let mut names: Vec<&str> = points.iter().map(|p| p.name.as_str()).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), points.len(), "{names:?}");
            assert_eq!(points[0].settings, Settings::OWN);
            for p in &points[1..] {
                let s = p.settings;
                let own = Settings::OWN;
                let changed = [
                    s.shading != own.shading,
                    s.tessellation != own.tessellation,
                    s.interpolation != own.interpolation,
                    s.map_size != own.map_size,
                    s.filter != own.filter,
                    s.planner != own.planner,
                    s.threads != own.threads,
                ];
                assert_eq!(changed.iter().filter(|&&c| c).count(), 1, "{}", p.name);
            }
        }
        assert!(points(true).len() < points(false).len());
    }

    #[test]
    fn the_combinations_take_each_knobs_fastest_and_most_accurate_value() {
        let points = points(false);
        let find = |name: &str| points.iter().find(|p| p.name == name).unwrap();
        let m = |name: &str, ms: f64, mean: f64| Measured {
            point: find(name),
            ms,
            mean,
        };
        let measured = [
            m("own", 10.0, 1.0),
            m("shading-flat", 8.0, 3.0),
            m("shading-phong", 12.0, 0.5),
            m("tessellation-4x", 15.0, 0.8),
            m("tessellation-0.25x", 9.0, 2.0),
            m("filter-hard", 9.5, 1.0),
        ];
        let [cheapest, best] = combinations(&measured);
        assert_eq!(cheapest.settings.shading, Some(Shading::Flat));
        assert_eq!(cheapest.settings.tessellation, 0.25);
        assert_eq!(cheapest.settings.filter, Filter::Hard);
        assert_eq!(best.settings.shading, Some(Shading::Phong));
        assert_eq!(best.settings.tessellation, 4.0);
        // As accurate as the scene's own and faster: the hard filter is
        // also the more accurate choice on a tie of error.
        assert_eq!(best.settings.filter, Filter::Hard);
        // Knobs without measured values keep the scene's own.
        assert_eq!(best.settings.map_size, None);
        assert_eq!(
            (cheapest.name.as_str(), best.name.as_str()),
            ("cheapest", "best")
        );
    }
}

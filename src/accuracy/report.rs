//! The sweep's results as `umbra accuracy` writes them: the Pareto front
//! of error against time, the Markdown table with each column's best
//! figure marked, and the CSV of every point.

use umbra::reference::ImageError;

use super::sweep::{Knob, Point};

/// What was measured of one point.
#[derive(Debug, Clone)]
pub struct Row {
    /// The point.
    pub point: Point,
    /// Median milliseconds per frame (shadow maps rendered every frame).
    pub ms_median: f64,
    /// The fastest frame.
    pub ms_min: f64,
    /// The slowest frame.
    pub ms_max: f64,
    /// Its error against the reference.
    pub error: ImageError,
    /// The mean distance in pixels between its shadow edges and the
    /// reference's (`None` where neither has one).
    pub edge_px: Option<f64>,
    /// Whether its image is bit for bit that of the scene's own settings
    /// (for the threads points, which must not change the image).
    pub same_as_own: bool,
}

/// The indices of the rows on the Pareto front of (time, mean error): no
/// other row is at least as fast and as accurate and better in one. In
/// order of time.
pub fn pareto_front(rows: &[Row]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| {
        rows[a]
            .ms_median
            .total_cmp(&rows[b].ms_median)
            .then(rows[a].error.mean.total_cmp(&rows[b].error.mean))
    });
    let mut front = Vec::new();
    let mut best_error = f64::INFINITY;
    for i in order {
        // Sorted by time: a row is on the front if it beats every faster
        // one's error.
        if rows[i].error.mean < best_error {
            best_error = rows[i].error.mean;
            front.push(i);
        }
    }
    front
}

/// What the report's heading says.
#[derive(Debug, Clone)]
pub struct Heading {
    /// The scene's name.
    pub scene: String,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Timed frames per point.
    pub frames: u64,
    /// Strata per side of the reference's soft lights.
    pub samples: u32,
    /// Seconds the reference took.
    pub reference_seconds: f64,
    /// Threads the machine offers.
    pub threads: usize,
    /// Rounds the points were timed in, interleaved.
    pub rounds: u64,
    /// The median ms of the scene's own settings in each round.
    pub own_rounds_ms: Vec<f64>,
    /// The machine's noise: over the points, the median of how far apart
    /// each point's round medians lie, relative to their middle one (0 if
    /// timed in one round).
    pub noise: f64,
}

/// The report: heading, the table (best figure per column in bold, the
/// Pareto front starred) and how to read it.
pub fn markdown(heading: &Heading, rows: &[Row]) -> String {
    let front = pareto_front(rows);
    let best = |key: &dyn Fn(&Row) -> f64| {
        rows.iter()
            .map(key)
            .fold(f64::INFINITY, |a, b| if b < a { b } else { a })
    };
    let best_ms = best(&|r| r.ms_median);
    let best_mean = best(&|r| r.error.mean);
    let best_p99 = best(&|r| f64::from(r.error.p99));
    let best_max = best(&|r| f64::from(r.error.max));
    let best_over = best(&|r| r.error.over_one_percent);
    let best_edge = best(&|r| r.edge_px.unwrap_or(f64::INFINITY));
    let mark = |text: String, value: f64, best: f64| {
        if value == best {
            format!("**{text}**")
        } else {
            text
        }
    };
    let h = heading;
    let mut out = format!(
        "# Accuracy against time: {}\n\n\
         {}×{}, {} timed frames per point (the median; shadow maps rendered every frame), \
         {} threads. The reference: docs/MODEL.md §12, ray traced in f64 with the built-in \
         shapes' exact surfaces and {}² samples per soft light ({:.1} s). Error: per pixel the \
         largest 8-bit channel difference from the reference, in levels.\n\n\
         Each point changes one knob from the scene's own settings; `cheapest` and `best` \
         take every knob's fastest and most accurate value together. ★ marks the Pareto \
         front (no point is both faster and more accurate); the best figure of each column \
         is in bold. `error-<point>.png` shows each point's error (scale: \
         `error-scale.png`), `pareto.png` the plot, `points.csv` the figures. Shadow edges: \
         the mean distance between where Umbra's shadow mask and the reference's cross one \
         half (— where neither has a shadow edge).\n\n",
        h.scene, h.width, h.height, h.frames, h.threads, h.samples, h.reference_seconds
    );
    if h.own_rounds_ms.len() > 1 {
        let rounds: Vec<String> = h
            .own_rounds_ms
            .iter()
            .map(|ms| format!("{ms:.1}"))
            .collect();
        out += &format!(
            "Timing: every point is timed in {} interleaved rounds, so that a slow spell of the \
             machine falls on all alike. Noise: the scene's own settings took {} ms a frame in \
             the rounds; a point's rounds lie {:.0} % apart (the median over the points), so \
             differences of time below {:.0} % are read as noise below.\n\n",
            h.rounds,
            rounds.join(", "),
            100.0 * h.noise,
            100.0 * threshold(h.noise)
        );
    }
    out += "| point | knob | ms / frame | mean | p99 | max | > 1 level | shadow edges | |\n";
    out += "|---|---|---|---|---|---|---|---|---|\n";
    for (i, r) in rows.iter().enumerate() {
        let star = if front.contains(&i) { "★" } else { "" };
        let note = if r.point.knob == Knob::Threads {
            if r.same_as_own {
                " image identical"
            } else {
                " IMAGE CHANGED"
            }
        } else {
            ""
        };
        let edge = match r.edge_px {
            Some(px) => mark(format!("{px:.2} px"), px, best_edge),
            None => "—".to_owned(),
        };
        out += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {edge} | {star}{note} |\n",
            r.point.name,
            r.point.knob.name(),
            mark(format!("{:.1}", r.ms_median), r.ms_median, best_ms),
            mark(format!("{:.3}", r.error.mean), r.error.mean, best_mean),
            mark(r.error.p99.to_string(), f64::from(r.error.p99), best_p99),
            mark(r.error.max.to_string(), f64::from(r.error.max), best_max),
            mark(
                format!("{:.2} %", r.error.over_one_percent),
                r.error.over_one_percent,
                best_over
            ),
        );
    }
    out += &reading(rows, threshold(heading.noise));
    out
}

/// The relative difference of time the reading counts: 10 %, or twice
/// the measured noise if that is more.
fn threshold(noise: f64) -> f64 {
    (2.0 * noise).max(0.1)
}

/// A few sentences on the figures: what buys the most accuracy per
/// millisecond from the scene's own settings, and what costs time for no
/// visible gain.
fn reading(rows: &[Row], threshold: f64) -> String {
    let Some(own) = rows.iter().find(|r| r.point.knob == Knob::Own) else {
        return String::new();
    };
    let one_knob = |r: &&Row| !matches!(r.point.knob, Knob::Own | Knob::Cheapest | Knob::Best);
    let mut out = String::from("\n## Reading\n\n");
    // The largest fall of the mean error per millisecond added, a cost
    // within the noise counted as the noise (a fall at no measurable
    // cost is not infinitely cheap), among falls of a hundredth of a
    // level or more.
    let floor_ms = (threshold * own.ms_median).max(0.01);
    let gain = |r: &Row| {
        let fall = own.error.mean - r.error.mean;
        fall / (r.ms_median - own.ms_median).max(floor_ms)
    };
    let better: Vec<&Row> = rows
        .iter()
        .filter(one_knob)
        .filter(|r| own.error.mean - r.error.mean >= 0.01)
        .collect();
    match better.iter().max_by(|a, b| gain(a).total_cmp(&gain(b))) {
        Some(r) => {
            out += &format!(
                "- Most accuracy per millisecond: `{}` takes the mean error from {:.3} to {:.3} \
                 levels (pixels more than a level off {:.2} % → {:.2} %) for {:+.1} ms a frame.\n",
                r.point.name,
                own.error.mean,
                r.error.mean,
                own.error.over_one_percent,
                r.error.over_one_percent,
                r.ms_median - own.ms_median
            )
        }
        None => out += "- No single knob makes the scene's own settings more accurate.\n",
    }
    // Dearer by more than the threshold, and no more than a hundredth of
    // a level better: time for nothing visible.
    let wasted: Vec<&Row> = rows
        .iter()
        .filter(one_knob)
        .filter(|r| r.point.knob != Knob::Threads)
        .filter(|r| {
            r.ms_median > own.ms_median * (1.0 + threshold) && own.error.mean - r.error.mean < 0.01
        })
        .collect();
    if wasted.is_empty() {
        out += &format!(
            "- Every knob that costs over {:.0} % more time buys some accuracy.\n",
            100.0 * threshold
        );
    } else {
        let list: Vec<String> = wasted
            .iter()
            .map(|r| {
                format!(
                    "`{}` ({:+.1} ms, mean {:.3})",
                    r.point.name,
                    r.ms_median - own.ms_median,
                    r.error.mean
                )
            })
            .collect();
        out += &format!(
            "- Time for no visible gain (over {:.0} % dearer, mean error not 0.01 level lower): {}.\n",
            100.0 * threshold,
            list.join(", ")
        );
    }
    let cheaper: Vec<&Row> = rows
        .iter()
        .filter(one_knob)
        .filter(|r| r.point.knob != Knob::Threads)
        .filter(|r| {
            r.ms_median < own.ms_median * (1.0 - threshold) && r.error.mean - own.error.mean < 0.01
        })
        .collect();
    if !cheaper.is_empty() {
        let list: Vec<String> = cheaper
            .iter()
            .map(|r| {
                format!(
                    "`{}` ({:+.1} ms)",
                    r.point.name,
                    r.ms_median - own.ms_median
                )
            })
            .collect();
        out += &format!(
            "- Time saved for no visible loss (over {:.0} % cheaper, mean error not 0.01 level higher): {}.\n",
            100.0 * threshold,
            list.join(", ")
        );
    }
    out
}

/// Every point as a CSV row, with a header.
pub fn csv(rows: &[Row]) -> String {
    let front = pareto_front(rows);
    let mut out = String::from(
        "point,knob,value,ms_median,ms_min,ms_max,mean_levels,p99_levels,max_levels,\
         over_one_level_percent,shadow_edge_px,pareto,same_image_as_own\n",
    );
    for (i, r) in rows.iter().enumerate() {
        out += &format!(
            "{},{},{},{:.3},{:.3},{:.3},{:.4},{},{},{:.4},{},{},{}\n",
            r.point.name,
            r.point.knob.name(),
            r.point.value,
            r.ms_median,
            r.ms_min,
            r.ms_max,
            r.error.mean,
            r.error.p99,
            r.error.max,
            r.error.over_one_percent,
            r.edge_px.map_or(String::new(), |px| format!("{px:.3}")),
            front.contains(&i),
            r.same_as_own
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accuracy::sweep::points;

    fn row(point: &Point, ms: f64, mean: f64) -> Row {
        Row {
            point: point.clone(),
            ms_median: ms,
            ms_min: ms,
            ms_max: ms,
            error: ImageError {
                pixels: 100,
                mean,
                p99: (mean * 10.0) as u8,
                max: 50,
                over_one_percent: mean,
            },
            edge_px: Some(mean),
            same_as_own: true,
        }
    }

    #[test]
    fn the_front_holds_the_undominated_points_in_order_of_time() {
        let p = points(false);
        let rows = [
            row(&p[0], 10.0, 1.0),
            row(&p[1], 8.0, 3.0),
            row(&p[2], 12.0, 0.5),
            row(&p[3], 11.0, 2.0), // slower and worse than p[0]
            row(&p[4], 20.0, 0.5), // as accurate as p[2], slower
            row(&p[5], 10.0, 1.0), // a tie with p[0]: the first stays
        ];
        assert_eq!(pareto_front(&rows), vec![1, 0, 2]);
        let md = markdown(
            &Heading {
                scene: "test".into(),
                width: 4,
                height: 2,
                frames: 3,
                samples: 8,
                reference_seconds: 1.0,
                threads: 2,
                rounds: 3,
                own_rounds_ms: vec![10.0, 11.0, 10.5],
                noise: 0.1,
            },
            &rows,
        );
        // A header, a rule and one line per row.
        assert_eq!(
            md.lines().filter(|l| l.starts_with('|')).count(),
            2 + rows.len()
        );
        assert!(md.contains("| **8.0** |"), "{md}");
        assert!(md.contains("Most accuracy per millisecond"), "{md}");
        // 10 % noise, read at 20 %.
        assert!(
            md.contains(
                "10 % apart (the median over the points), so differences of time below 20 %"
            ),
            "{md}"
        );
        let csv = csv(&rows);
        assert_eq!(csv.lines().count(), 1 + rows.len());
        assert!(csv.lines().nth(2).unwrap().ends_with(",true,true"), "{csv}");
    }
}

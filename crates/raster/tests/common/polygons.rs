//! Polygons for the triangulation tests and benchmark
//! (`benches/triangulate.rs`): hand-made families (regular, star, comb,
//! spiral) and seeded random ones (stars, monotone polygons, mazes).

use std::collections::HashMap;
use std::f64::consts::TAU;

use glam::DVec2;

/// SplitMix64: a tiny deterministic generator, so every table is fixed.
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [low, high).
    pub fn range(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }

    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Points from coordinate pairs.
pub fn pts(coords: &[(f64, f64)]) -> Vec<DVec2> {
    coords.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
}

/// `points` in the opposite order: the other winding.
pub fn reversed(mut points: Vec<DVec2>) -> Vec<DVec2> {
    points.reverse();
    points
}

/// A regular `n`-gon of circumradius `radius` around `center`,
/// counter-clockwise from angle 0.
pub fn regular(n: usize, radius: f64, center: DVec2) -> Vec<DVec2> {
    (0..n)
        .map(|k| {
            let angle = TAU * k as f64 / n as f64;
            center + radius * DVec2::new(angle.cos(), angle.sin())
        })
        .collect()
}

/// A star with `tips` points, alternating outer and inner radius.
pub fn star(tips: usize, outer: f64, inner: f64) -> Vec<DVec2> {
    (0..2 * tips)
        .map(|k| {
            let angle = TAU * k as f64 / (2 * tips) as f64;
            let radius = if k % 2 == 0 { outer } else { inner };
            radius * DVec2::new(angle.cos(), angle.sin())
        })
        .collect()
}

/// The star polygon {n/step}: every `step`-th corner of a regular `n`-gon
/// on the unit circle, which crosses itself for 1 < step < n/2.
pub fn star_polygon(n: usize, step: usize) -> Vec<DVec2> {
    (0..n)
        .map(|k| {
            let angle = TAU * (step * k) as f64 / n as f64;
            DVec2::new(angle.cos(), angle.sin())
        })
        .collect()
}

/// A comb: a base bar with `teeth` teeth standing on it, counter-clockwise.
pub fn comb(teeth: usize) -> Vec<DVec2> {
    let (tooth_width, gap, base, top) = (1.0, 0.5, 1.0, 10.0);
    let width = teeth as f64 * (tooth_width + gap) - gap;
    let left = |i: usize| i as f64 * (tooth_width + gap);
    let mut points = vec![DVec2::new(0.0, 0.0), DVec2::new(width, 0.0)];
    for i in (0..teeth).rev() {
        points.push(DVec2::new(left(i) + tooth_width, top));
        points.push(DVec2::new(left(i), top));
        if i > 0 {
            points.push(DVec2::new(left(i), base));
            points.push(DVec2::new(left(i - 1) + tooth_width, base));
        }
    }
    points
}

/// A band wound into a spiral: out along the outer wall, back along the inner.
pub fn spiral(turns: f64, segments_per_turn: usize) -> Vec<DVec2> {
    let (start_radius, pitch, width) = (1.0, 1.0, 0.5);
    let steps = (turns * segments_per_turn as f64) as usize;
    let wall = |k: usize, offset: f64| {
        let angle = TAU * k as f64 / segments_per_turn as f64;
        let radius = start_radius + pitch * angle / TAU + offset;
        radius * DVec2::new(angle.cos(), angle.sin())
    };
    let mut points: Vec<DVec2> = (0..=steps).map(|k| wall(k, width / 2.0)).collect();
    points.extend((0..=steps).rev().map(|k| wall(k, -width / 2.0)));
    points
}

/// A star-shaped polygon: sorted random angles, random radii.
pub fn random_star(n: usize, rng: &mut SplitMix) -> Vec<DVec2> {
    let mut angles: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    angles
        .iter()
        .map(|&angle| rng.range(0.2, 1.0) * DVec2::new(angle.cos(), angle.sin()))
        .collect()
}

/// A random x-monotone polygon: lower chain left to right, upper chain back.
pub fn random_monotone(n: usize, rng: &mut SplitMix) -> Vec<DVec2> {
    let mut xs: Vec<f64> = (0..n).map(|_| rng.range(0.0, 100.0)).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let (first, last) = (xs[0], xs[xs.len() - 1]);
    let mut lower = vec![DVec2::new(first, 0.0)];
    let mut upper = vec![];
    for &x in &xs[1..xs.len() - 1] {
        if rng.below(2) == 0 {
            lower.push(DVec2::new(x, rng.range(-10.0, -0.1)));
        } else {
            upper.push(DVec2::new(x, rng.range(0.1, 10.0)));
        }
    }
    lower.push(DVec2::new(last, 0.0));
    lower.extend(upper.into_iter().rev());
    lower
}

/// The boundary of a random tree-shaped maze on a `k × k` lattice of unit
/// cells: rooms at odd cells, corridors between them. Rectilinear, with every
/// unit step a vertex, so it is full of collinear runs; deeply non-convex and
/// not star-shaped.
pub fn maze(k: usize, rng: &mut SplitMix) -> Vec<DVec2> {
    let size = 2 * k + 1;
    let mut filled = vec![false; size * size];
    let cell = |x: usize, y: usize| y * size + x;
    // Randomised depth-first spanning tree.
    let mut visited = vec![false; k * k];
    let mut stack = vec![(0usize, 0usize)];
    visited[0] = true;
    filled[cell(1, 1)] = true;
    while let Some(&(i, j)) = stack.last() {
        let mut options = vec![];
        if i > 0 && !visited[j * k + i - 1] {
            options.push((i - 1, j));
        }
        if i + 1 < k && !visited[j * k + i + 1] {
            options.push((i + 1, j));
        }
        if j > 0 && !visited[(j - 1) * k + i] {
            options.push((i, j - 1));
        }
        if j + 1 < k && !visited[(j + 1) * k + i] {
            options.push((i, j + 1));
        }
        if options.is_empty() {
            stack.pop();
            continue;
        }
        let (ni, nj) = options[rng.below(options.len())];
        visited[nj * k + ni] = true;
        filled[cell(2 * ni + 1, 2 * nj + 1)] = true;
        filled[cell(i + ni + 1, j + nj + 1)] = true;
        stack.push((ni, nj));
    }
    // Directed boundary edges with the filled side on the left.
    let is_filled = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < size
            && (y as usize) < size
            && filled[cell(x as usize, y as usize)]
    };
    let mut next_corner: HashMap<(i64, i64), (i64, i64)> = HashMap::new();
    for y in 0..size as i64 {
        for x in 0..size as i64 {
            if !is_filled(x, y) {
                continue;
            }
            if !is_filled(x, y - 1) {
                next_corner.insert((x, y), (x + 1, y));
            }
            if !is_filled(x + 1, y) {
                next_corner.insert((x + 1, y), (x + 1, y + 1));
            }
            if !is_filled(x, y + 1) {
                next_corner.insert((x + 1, y + 1), (x, y + 1));
            }
            if !is_filled(x - 1, y) {
                next_corner.insert((x, y + 1), (x, y));
            }
        }
    }
    let start = (1, 1);
    let mut corner = start;
    let mut points = vec![];
    loop {
        points.push(DVec2::new(corner.0 as f64, corner.1 as f64));
        corner = next_corner[&corner];
        if corner == start {
            return points;
        }
    }
}

/// `points` without the vertices inside straight runs.
pub fn without_straight_runs(points: &[DVec2]) -> Vec<DVec2> {
    let n = points.len();
    (0..n)
        .filter(|&i| {
            let (a, b, c) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            (b - a).perp_dot(c - b) != 0.0
        })
        .map(|i| points[i])
        .collect()
}

/// Every vertex moved by up to `amount` in x and y: general position.
pub fn jittered(points: &[DVec2], amount: f64, rng: &mut SplitMix) -> Vec<DVec2> {
    points
        .iter()
        .map(|&p| p + DVec2::new(rng.range(-amount, amount), rng.range(-amount, amount)))
        .collect()
}

/// Random points: heavily self-intersecting.
pub fn random_points(n: usize, rng: &mut SplitMix) -> Vec<DVec2> {
    (0..n)
        .map(|_| DVec2::new(rng.range(0.0, 1.0), rng.range(0.0, 1.0)))
        .collect()
}

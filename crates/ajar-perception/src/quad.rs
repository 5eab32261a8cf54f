//! From an instance mask to the quadrilateral of the front.
//!
//! A front seen in perspective is a convex quadrilateral, so: boundary pixels -> convex hull ->
//! four corners. Ours takes the largest-area quadrilateral with vertices on the hull (exact for a
//! quadrilateral mask, and robust to a handle or a chipped corner changing the hull's shape);
//! the authors' recipe simplifies the hull with Douglas-Peucker at epsilon = 0.02 x perimeter.
//! A minimum-area rectangle is wrong under perspective and is not offered.

/// A 2-D point in pixels.
pub(crate) type Px = [f64; 2];

fn cross(o: Px, a: Px, b: Px) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// The rows and columns (inclusive) a row-major mask touches, `None` if it is empty.
pub(crate) fn mask_bounds(mask: &[bool], width: usize) -> Option<(usize, usize, usize, usize)> {
    // An OR-fold without early exit vectorises; most rows of a detection's mask are empty.
    let occupied = |row: &[bool]| row.iter().fold(false, |a, &b| a | b);
    let v0 = mask.chunks(width).position(occupied)?;
    let v1 = mask.chunks(width).rposition(occupied)?;
    let (mut u0, mut u1) = (width, 0);
    for row in mask.chunks(width).take(v1 + 1).skip(v0) {
        if let (Some(a), Some(b)) = (row.iter().position(|&m| m), row.iter().rposition(|&m| m)) {
            (u0, u1) = (u0.min(a), u1.max(b));
        }
    }
    Some((u0, v0, u1, v1))
}

/// Pixel centres on the mask's boundary (mask pixels with a 4-neighbour outside the mask).
pub(crate) fn boundary(mask: &[bool], width: usize, height: usize) -> Vec<Px> {
    match mask_bounds(mask, width) {
        Some(bounds) => boundary_within(mask, width, height, bounds),
        None => Vec::new(),
    }
}

/// [`boundary`] for a mask whose bounds (from [`mask_bounds`]) are known.
pub(crate) fn boundary_within(
    mask: &[bool],
    width: usize,
    height: usize,
    (u0, v0, u1, v1): (usize, usize, usize, usize),
) -> Vec<Px> {
    let mut out = Vec::new();
    for v in v0..=v1.min(height - 1) {
        let row = v * width;
        for u in u0..=u1.min(width - 1) {
            let i = row + u;
            if !mask[i] {
                continue;
            }
            let edge = u == 0
                || u + 1 == width
                || v == 0
                || v + 1 == height
                || !mask[i - 1]
                || !mask[i + 1]
                || !mask[i - width]
                || !mask[i + width];
            if edge {
                out.push([u as f64, v as f64]);
            }
        }
    }
    out
}

/// Convex hull (Andrew's monotone chain), counter-clockwise in image coordinates' sense.
pub(crate) fn convex_hull(points: &[Px]) -> Vec<Px> {
    let mut p: Vec<Px> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<Px> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Px>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

fn area(q: &[Px]) -> f64 {
    let mut twice = 0.0;
    for i in 0..q.len() {
        let (a, b) = (q[i], q[(i + 1) % q.len()]);
        twice += a[0] * b[1] - b[0] * a[1];
    }
    twice.abs() / 2.0
}

/// The largest-area quadrilateral with vertices on `hull` (in hull order), or `None` for fewer
/// than four hull vertices. Long hulls are thinned to at most 64 evenly spaced vertices for the
/// search, and each corner is then refined on the full hull.
pub(crate) fn max_area_quad(hull: &[Px]) -> Option<[Px; 4]> {
    if hull.len() < 4 {
        return None;
    }
    let step = hull.len().div_ceil(64);
    let h: Vec<Px> = hull.iter().step_by(step.max(1)).copied().collect();
    let n = h.len();
    if n < 4 {
        return None;
    }
    let tri = |a: usize, b: usize, c: usize| cross(h[a], h[b], h[c]).abs() / 2.0;
    let mut best = (0.0, [0usize; 4]);
    // On a convex polygon the area of (i, j, k) is unimodal in j, and the best j moves forward
    // with k: climb from the previous best instead of scanning (O(n^2) overall).
    for i in 0..n {
        let mut j = i + 1;
        let mut l = i + 3;
        for k in i + 2..n {
            if j >= k {
                j = k - 1;
            }
            while j + 1 < k && tri(i, j + 1, k) >= tri(i, j, k) {
                j += 1;
            }
            if l <= k {
                l = k + 1;
            }
            // l runs over k+1 .. i+n (indices wrap).
            while l + 1 < i + n && tri(k, (l + 1) % n, i) >= tri(k, l % n, i) {
                l += 1;
            }
            if l >= i + n {
                continue;
            }
            let total = tri(i, j, k) + tri(k, l % n, i);
            if total > best.0 {
                best = (total, [i, j, k, l % n]);
            }
        }
    }
    // Refine each corner on the full hull near its thinned position.
    let mut corners = best.1.map(|k| k * step.max(1));
    for _ in 0..2 {
        for c in 0..4 {
            let mut best_idx = corners[c];
            let mut best_area = area(&corners.map(|k| hull[k]));
            for delta in 0..=2 * step {
                let candidate = (corners[c] + hull.len() + delta - step) % hull.len();
                let mut trial = corners;
                trial[c] = candidate;
                let a = area(&trial.map(|k| hull[k]));
                if a > best_area {
                    (best_idx, best_area) = (candidate, a);
                }
            }
            corners[c] = best_idx;
        }
    }
    Some(corners.map(|k| hull[k]))
}

/// Douglas-Peucker simplification of a closed polygon.
pub(crate) fn douglas_peucker(polygon: &[Px], epsilon: f64) -> Vec<Px> {
    fn simplify(points: &[Px], epsilon: f64, out: &mut Vec<Px>) {
        let (a, b) = (points[0], points[points.len() - 1]);
        let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2))
            .sqrt()
            .max(1e-12);
        let (mut worst, mut index) = (0.0, 0);
        for (i, p) in points.iter().enumerate().take(points.len() - 1).skip(1) {
            let d = cross(a, b, *p).abs() / length;
            if d > worst {
                (worst, index) = (d, i);
            }
        }
        if worst > epsilon {
            simplify(&points[..=index], epsilon, out);
            simplify(&points[index..], epsilon, out);
        } else {
            out.push(a);
        }
    }
    if polygon.len() < 3 {
        return polygon.to_vec();
    }
    // Split the closed ring at its farthest pair so both halves are open chains.
    let far = (1..polygon.len())
        .max_by(|&i, &j| {
            let d = |k: usize| {
                (polygon[k][0] - polygon[0][0]).powi(2) + (polygon[k][1] - polygon[0][1]).powi(2)
            };
            d(i).total_cmp(&d(j))
        })
        .unwrap_or(1);
    let mut out = Vec::new();
    simplify(&polygon[..=far], epsilon, &mut out);
    let mut second: Vec<Px> = polygon[far..].to_vec();
    second.push(polygon[0]);
    simplify(&second, epsilon, &mut out);
    out
}

/// Perimeter of a closed polygon.
pub(crate) fn perimeter(polygon: &[Px]) -> f64 {
    (0..polygon.len())
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .sum()
}

/// Moves each corner to the intersection of lines fitted to the boundary pixels along its two
/// sides, which puts corners at sub-pixel accuracy even where a sharp corner has no pixel.
pub(crate) fn refine_corners(corners: [Px; 4], boundary: &[Px]) -> [Px; 4] {
    // (point on the line, unit direction) per side i = corner i -> corner i + 1.
    let mut lines = Vec::with_capacity(4);
    for i in 0..4 {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = dx.hypot(dy).max(1e-9);
        let (ux, uy) = (dx / length, dy / length);
        let near: Vec<Px> = boundary
            .iter()
            .filter(|p| {
                let (px, py) = (p[0] - a[0], p[1] - a[1]);
                let along = px * ux + py * uy;
                let off = (px * uy - py * ux).abs();
                off < 1.5 && along > 0.15 * length && along < 0.85 * length
            })
            .copied()
            .collect();
        if near.len() < 3 {
            lines.push(None);
            continue;
        }
        let n = near.len() as f64;
        let (mx, my) = (
            near.iter().map(|p| p[0]).sum::<f64>() / n,
            near.iter().map(|p| p[1]).sum::<f64>() / n,
        );
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for p in &near {
            let (x, y) = (p[0] - mx, p[1] - my);
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
        }
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        lines.push(Some(([mx, my], [angle.cos(), angle.sin()])));
    }
    let mut out = corners;
    for (i, corner) in out.iter_mut().enumerate() {
        let (Some((p, d)), Some((q, e))) = (lines[(i + 3) % 4], lines[i]) else {
            continue;
        };
        let denom = d[0] * e[1] - d[1] * e[0];
        if denom.abs() < 1e-6 {
            continue;
        }
        let t = ((q[0] - p[0]) * e[1] - (q[1] - p[1]) * e[0]) / denom;
        let candidate = [p[0] + d[0] * t, p[1] + d[1] * t];
        // Keep the refinement local: a far jump means a side's fit went wrong.
        if (candidate[0] - corner[0]).hypot(candidate[1] - corner[1]) < 4.0 {
            *corner = candidate;
        }
    }
    out
}

/// Ours: the largest quadrilateral on the mask's hull, its corners refined by intersecting lines
/// fitted to the mask's sides.
#[cfg(test)]
pub(crate) fn quad_largest_on_hull(mask: &[bool], width: usize, height: usize) -> Option<[Px; 4]> {
    quad_largest_on_hull_within(mask, width, height, mask_bounds(mask, width)?)
}

/// [`quad_largest_on_hull`] for a mask whose bounds are known.
pub(crate) fn quad_largest_on_hull_within(
    mask: &[bool],
    width: usize,
    height: usize,
    bounds: (usize, usize, usize, usize),
) -> Option<[Px; 4]> {
    let edge = boundary_within(mask, width, height, bounds);
    let corners = max_area_quad(&convex_hull(&edge))?;
    Some(refine_corners(corners, &edge))
}

/// The authors': Douglas-Peucker on the hull at 0.02 x perimeter, falling back to ours when that
/// does not give four corners.
pub(crate) fn quad_paper_recipe(mask: &[bool], width: usize, height: usize) -> Option<[Px; 4]> {
    let hull = convex_hull(&boundary(mask, width, height));
    let simplified = douglas_peucker(&hull, 0.02 * perimeter(&hull));
    if simplified.len() == 4 {
        return Some([simplified[0], simplified[1], simplified[2], simplified[3]]);
    }
    max_area_quad(&hull)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Rasterises a convex quadrilateral (pixel centres inside).
    fn raster(q: &[Px; 4], w: usize, h: usize) -> Vec<bool> {
        let mut mask = vec![false; w * h];
        for v in 0..h {
            for u in 0..w {
                let p = [u as f64, v as f64];
                let signs: Vec<f64> = (0..4).map(|i| cross(q[i], q[(i + 1) % 4], p)).collect();
                if signs.iter().all(|s| *s >= 0.0) || signs.iter().all(|s| *s <= 0.0) {
                    mask[v * w + u] = true;
                }
            }
        }
        mask
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(60))]
        #[test]
        fn any_convex_quadrilateral_comes_back_within_two_pixels(
            cx in 72.0..128.0f64, cy in 64.0..76.0f64, w in 25.0..50.0f64, h in 20.0..40.0f64,
            skew in -8.0..8.0f64, taper in -6.0..6.0f64, tilt in -0.3..0.3f64,
        ) {
            // Centres keep the whole quadrilateral inside the 200 x 140 raster: it reaches at
            // most w + taper + (h + skew) sin(tilt) = 70 px across and h + skew + w sin(tilt) =
            // 63 px up or down from its centre (a corner outside the image cannot come back).
            // A perspective-like quadrilateral: a rectangle with a tapered, skewed top edge, turned.
            let raw = [[-w, -h + skew], [w, -h - skew], [w + taper, h], [-w - taper, h]];
            let (s, c) = tilt.sin_cos();
            let q = raw.map(|[x, y]| [cx + x * c - y * s, cy + x * s + y * c]);
            let mask = raster(&q, 200, 140);
            let found = quad_largest_on_hull(&mask, 200, 140).unwrap();
            for corner in q {
                let d = found.iter().map(|f| (f[0] - corner[0]).hypot(f[1] - corner[1])).fold(f64::INFINITY, f64::min);
                prop_assert!(d < 2.0, "corner {corner:?} missed by {d}: {found:?}");
            }
        }
    }

    #[test]
    fn douglas_peucker_keeps_a_square() {
        let ring: Vec<Px> = (0..40)
            .map(|i| {
                let t = i as f64 / 10.0;
                match i / 10 {
                    0 => [t * 10.0, 0.0],
                    1 => [10.0, (t - 1.0) * 10.0],
                    2 => [10.0 - (t - 2.0) * 10.0, 10.0],
                    _ => [0.0, 10.0 - (t - 3.0) * 10.0],
                }
            })
            .collect();
        assert_eq!(douglas_peucker(&ring, 0.5).len(), 4);
    }
}

//! Plane fitting to depth points.
//!
//! Total least squares: the plane through the centroid whose normal is the eigenvector of the
//! points' covariance with the smallest eigenvalue. [`ransac`] finds the dominant plane among
//! outliers (handle, carcass edges, neighbouring fronts, depth noise at edges) by sampling point
//! triples, then refines on its inliers by least squares.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Unit, Vector3};
use rand::Rng;

/// A plane `n . x = d` with unit normal `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Plane {
    /// Unit normal.
    pub normal: Unit<Vector3<f64>>,
    /// Offset along the normal.
    pub offset: f64,
}

impl Plane {
    /// Signed distance of a point.
    pub(crate) fn distance(&self, p: &Point3<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }

    /// Where the ray from the origin along `direction` meets the plane (`None` if parallel or
    /// behind).
    pub(crate) fn intersect_ray(&self, direction: &Vector3<f64>) -> Option<Point3<f64>> {
        let denom = self.normal.dot(direction);
        if denom.abs() < 1e-9 {
            return None;
        }
        let t = self.offset / denom;
        (t > 0.0).then(|| Point3::from(direction * t))
    }
}

/// Least-squares plane through points (`None` for fewer than 3 or a degenerate set).
pub(crate) fn fit(points: &[Point3<f64>]) -> Option<Plane> {
    if points.len() < 3 {
        return None;
    }
    let centroid = points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p.coords - centroid;
        cov += d * d.transpose();
    }
    let eigen = SymmetricEigen::new(cov);
    let (k, _) = eigen
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    let sorted = {
        let mut v: Vec<f64> = eigen.eigenvalues.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        v
    };
    if sorted[1] < 1e-12 {
        return None; // collinear
    }
    let normal = Unit::new_normalize(eigen.eigenvectors.column(k).into_owned());
    Some(Plane {
        normal,
        offset: normal.dot(&centroid),
    })
}

/// RANSAC plane: `iterations` random triples, inliers within `threshold`, then a least-squares
/// refit on the best inlier set (twice, re-selecting inliers).
pub(crate) fn ransac(
    points: &[Point3<f64>],
    threshold: f64,
    iterations: usize,
    rng: &mut impl Rng,
) -> Option<Plane> {
    if points.len() < 3 {
        return None;
    }
    let mut best: Option<(usize, Plane)> = None;
    for _ in 0..iterations {
        let (a, b, c) = (
            points[rng.random_range(0..points.len())],
            points[rng.random_range(0..points.len())],
            points[rng.random_range(0..points.len())],
        );
        let n = (b - a).cross(&(c - a));
        if n.norm() < 1e-9 {
            continue;
        }
        let normal = Unit::new_normalize(n);
        let plane = Plane {
            normal,
            offset: normal.dot(&a.coords),
        };
        let count = points
            .iter()
            .filter(|p| plane.distance(p).abs() < threshold)
            .count();
        if best.as_ref().is_none_or(|(c, _)| count > *c) {
            best = Some((count, plane));
        }
    }
    let (_, mut plane) = best?;
    for _ in 0..2 {
        let inliers: Vec<Point3<f64>> = points
            .iter()
            .filter(|p| plane.distance(p).abs() < threshold)
            .copied()
            .collect();
        plane = fit(&inliers).unwrap_or(plane);
    }
    Some(plane)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_noisy_plane_with_outliers_recovers_its_normal_within_half_a_degree() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let normal = Unit::new_normalize(Vector3::new(0.3, -0.2, -1.0));
        let (u, v) = {
            let u = normal.cross(&Vector3::x()).normalize();
            (u, normal.cross(&u))
        };
        let origin = Point3::new(0.1, 0.0, 1.5);
        let mut points: Vec<Point3<f64>> = (0..2000)
            .map(|_| {
                let (a, b): (f64, f64) = (rng.random_range(-0.3..0.3), rng.random_range(-0.2..0.2));
                // ~6 mm noise, as a D435 gives at 1.5 m.
                let noise = (rng.random::<f64>() - 0.5) * 0.02;
                origin + u * a + v * b + normal.into_inner() * noise
            })
            .collect();
        // 20% outliers (a handle standing 4 cm proud, depth spikes).
        for p in points.iter_mut().take(400) {
            *p += normal.into_inner() * rng.random_range(0.03..0.3);
        }
        let plane = ransac(&points, 0.01, 200, &mut rng).unwrap();
        let angle = plane.normal.dot(&normal).abs().min(1.0).acos().to_degrees();
        assert!(angle < 0.5, "{angle} degrees");
        assert!(fit(&[
            Point3::origin(),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0)
        ])
        .is_none());
    }
}

//! Bearing geometry (`docs/theory.md` §1): heights, bonded area, second moment of area, shape
//! factor rules, the annular geometry coefficient and the exact strip areas of the
//! vertical springs.

use std::f64::consts::PI;

/// Geometry of a circular (optionally annular) laminated bearing, in the model's length
/// unit (mm in the thesis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Outer diameter `Do`.
    pub outer_diameter: f64,
    /// Inner diameter `Di` (mandrel hole or lead core; 0 for a solid bearing).
    pub inner_diameter: f64,
    /// Single rubber layer thickness `tr`.
    pub layer_thickness: f64,
    /// Number of rubber layers `N`.
    pub layers: u32,
    /// Steel shim thickness `ts`.
    pub shim_thickness: f64,
}

impl Geometry {
    /// Total rubber thickness `Tr = N·tr`.
    pub fn rubber_thickness(&self) -> f64 {
        f64::from(self.layers) * self.layer_thickness
    }

    /// Column height `H = N·tr + (N−1)·ts` (117 mm for the thesis specimens).
    pub fn height(&self) -> f64 {
        self.rubber_thickness() + f64::from(self.layers.saturating_sub(1)) * self.shim_thickness
    }

    /// Bonded area `Ab = π(Do²−Di²)/4`.
    pub fn bonded_area(&self) -> f64 {
        PI * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2)) / 4.0
    }

    /// Second moment of area `I = π(Do⁴−Di⁴)/64` (the bending one; the thesis's
    /// pseudocode prints the polar `/32`, its code uses `/64`).
    pub fn inertia(&self) -> f64 {
        PI * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4)) / 64.0
    }

    /// Shape factor with the hole free to bulge, `S = (Do−Di)/(4 tr)` (elastomeric
    /// bearing, 10.17 for the specimen).
    pub fn shape_factor_hole_free(&self) -> f64 {
        (self.outer_diameter - self.inner_diameter) / (4.0 * self.layer_thickness)
    }

    /// Shape factor with a lead-filled hole, `S = (Do²−Di²)/(4 Do tr)` (LRB, 12.17).
    pub fn shape_factor_lead_filled(&self) -> f64 {
        (self.outer_diameter.powi(2) - self.inner_diameter.powi(2))
            / (4.0 * self.outer_diameter * self.layer_thickness)
    }

    /// Annular geometry coefficient of Constantinou et al. (1992),
    /// `F = (r²+1)/(r−1)² + (1+r)/((1−r) ln r)`, `r = Do/Di`; `F = 1` for a solid bearing
    /// (0.6934 for the specimens).
    pub fn annular_factor(&self) -> f64 {
        if self.inner_diameter <= 0.0 {
            return 1.0;
        }
        let r = self.outer_diameter / self.inner_diameter;
        (r * r + 1.0) / (r - 1.0).powi(2) + (1.0 + r) / ((1.0 - r) * r.ln())
    }

    /// The `n` vertical springs of one set (`docs/theory.md` §1): spring `j` (0-based) stands for
    /// the strip of the annulus between the chords at `y = −Do/2 + j·Do/n` and
    /// `−Do/2 + (j+1)·Do/n`, sits at the strip's mid-line `y_j`, and carries the strip's
    /// **exact** area (outer disc strip minus hole strip). Returns `(areas, positions)`,
    /// ordered by increasing `y`. The areas sum to `Ab` to round-off.
    pub fn spring_strips(&self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let d = self.outer_diameter;
        let ro = d / 2.0;
        let ri = self.inner_diameter / 2.0;
        // Chord j at y = ro·(2j − n)/n: exact at both edges (j = 0, n), where the strip
        // area is most sensitive to rounding of y.
        let chord = |j: usize| ro * (2.0 * j as f64 - n as f64) / n as f64;
        let mut areas = Vec::with_capacity(n);
        let mut ys = Vec::with_capacity(n);
        for j in 0..n {
            let (a, b) = (chord(j), chord(j + 1));
            areas.push(disc_strip_area(ro, a, b) - disc_strip_area(ri, a, b));
            ys.push(ro * (2.0 * j as f64 + 1.0 - n as f64) / n as f64);
        }
        (areas, ys)
    }
}

impl Geometry {
    /// The material fibres of the 3-D section: the cells of the `n × n` grid over the
    /// square `[−Do/2, Do/2]²` whose lines are the strips' chords, each with the **exact**
    /// area of its intersection with the annulus, at its centre (the strips' mid-lines).
    /// Cells outside the annulus are dropped; the cells of a row (or column) sum to the
    /// strip's area, so along the grid axes the fibres are the strips.
    pub fn grid_cells(&self, n: usize) -> Vec<super::section::Fibre> {
        let ro = self.outer_diameter / 2.0;
        let ri = self.inner_diameter / 2.0;
        let chord = |j: usize| ro * (2.0 * j as f64 - n as f64) / n as f64;
        let mid = |j: usize| ro * (2.0 * j as f64 + 1.0 - n as f64) / n as f64;
        let mut cells = Vec::new();
        for i in 0..n {
            for k in 0..n {
                let (y0, y1, z0, z1) = (chord(i), chord(i + 1), chord(k), chord(k + 1));
                let area = rect_disc_area(ro, y0, y1, z0, z1) - rect_disc_area(ri, y0, y1, z0, z1);
                if area > 0.0 {
                    cells.push(super::section::Fibre {
                        r: nalgebra::Vector2::new(mid(i), mid(k)),
                        area,
                    });
                }
            }
        }
        cells
    }
}

/// `∫_0^y √(r²−t²) dt` for `|y| ≤ r` (through `atan2`, accurate near `±r`).
fn half_chord_integral(r: f64, y: f64) -> f64 {
    let y = y.clamp(-r, r);
    let root = ((r - y) * (r + y)).max(0.0).sqrt();
    0.5 * (y * root + r * r * y.atan2(root))
}

/// Area of the intersection of the rectangle `[y0, y1] × [z0, z1]` with the disc of
/// radius `r` centred at 0, exactly: `∫ (min(z1, c) − max(z0, −c))⁺ dy` with
/// `c(y) = √(r² − y²)`, piecewise in closed form between the points where `c = |z0|` or
/// `c = |z1|`.
pub fn rect_disc_area(r: f64, y0: f64, y1: f64, z0: f64, z1: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    let (a, b) = (y0.max(-r), y1.min(r));
    if a >= b {
        return 0.0;
    }
    let mut cuts = vec![a, b];
    for z in [z0, z1] {
        if z.abs() < r {
            let y = (r * r - z * z).sqrt();
            cuts.extend([-y, y].into_iter().filter(|&c| c > a && c < b));
        }
    }
    cuts.sort_by(f64::total_cmp);
    let c = |y: f64| ((r - y) * (r + y)).max(0.0).sqrt();
    let integral = |y: f64| half_chord_integral(r, y);
    let mut area = 0.0;
    for w in cuts.windows(2) {
        let (p, q) = (w[0], w[1]);
        let m = c(0.5 * (p + q));
        // Between cuts the upper limit is z1 or c and the lower one z0 or −c throughout.
        let upper_is_c = m < z1;
        let lower_is_c = -m > z0;
        if (if upper_is_c { m } else { z1 }) <= (if lower_is_c { -m } else { z0 }) {
            continue;
        }
        let (ci, len) = (integral(q) - integral(p), q - p);
        area += match (upper_is_c, lower_is_c) {
            (true, true) => 2.0 * ci,
            (true, false) => ci - z0 * len,
            (false, true) => z1 * len + ci,
            (false, false) => (z1 - z0) * len,
        };
    }
    area
}

/// Area of the disc of radius `r` (centred at 0) between the chords `y = a` and `y = b`,
/// `a ≤ b`. Zero for `r = 0`.
pub fn disc_strip_area(r: f64, a: f64, b: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    // C(y) = ∫_0^y 2√(r²−t²) dt = y·√(r²−y²) + r²·asin(y/r), y clamped to [−r, r];
    // asin through atan2 with √((r−y)(r+y)) stays accurate near the edges y = ±r.
    let c = |y: f64| {
        let y = y.clamp(-r, r);
        let root = ((r - y) * (r + y)).max(0.0).sqrt();
        y * root + r * r * y.atan2(root)
    };
    c(b) - c(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn specimen() -> Geometry {
        Geometry {
            outer_diameter: 152.0,
            inner_diameter: 30.0,
            layer_thickness: 3.0,
            layers: 20,
            shim_thickness: 3.0,
        }
    }

    #[test]
    fn specimen_quantities_match_the_thesis_values() {
        let g = specimen();
        assert_eq!(g.rubber_thickness(), 60.0);
        assert_eq!(g.height(), 117.0);
        assert!((g.bonded_area() - 17_439.0).abs() < 1.0);
        assert!((g.annular_factor() - 0.6934).abs() < 1e-4);
        assert!((g.shape_factor_hole_free() - 10.1667).abs() < 1e-4);
        assert!((g.shape_factor_lead_filled() - 12.173).abs() < 1e-3);
    }

    #[test]
    fn strips_sum_to_bonded_area_and_are_symmetric() {
        let g = specimen();
        for n in [4, 6, 20, 40, 100] {
            let (a, y) = g.spring_strips(n);
            let sum: f64 = a.iter().sum();
            assert!(
                (sum - g.bonded_area()).abs() < 1e-9 * g.bonded_area(),
                "n = {n}: {sum}"
            );
            for j in 0..n {
                assert!((a[j] - a[n - 1 - j]).abs() < 1e-9 * a[j].abs().max(1.0));
                assert!((y[j] + y[n - 1 - j]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn grid_cells_sum_to_the_strips_along_both_axes() {
        let g = specimen();
        for n in [4, 20, 40] {
            let cells = g.grid_cells(n);
            let (areas, ys) = g.spring_strips(n);
            for (j, (&a, &y)) in areas.iter().zip(&ys).enumerate() {
                let row: f64 = cells.iter().filter(|c| c.r.x == y).map(|c| c.area).sum();
                let col: f64 = cells.iter().filter(|c| c.r.y == y).map(|c| c.area).sum();
                assert!((row - a).abs() < 1e-10 * a, "n = {n} row {j}: {row} vs {a}");
                assert!(
                    (col - a).abs() < 1e-10 * a,
                    "n = {n} column {j}: {col} vs {a}"
                );
            }
            let total: f64 = cells.iter().map(|c| c.area).sum();
            assert!((total - g.bonded_area()).abs() < 1e-10 * g.bonded_area());
        }
        // A cell inside the disc has the full area; a cell straddling the edge less.
        assert!((rect_disc_area(10.0, -1.0, 1.0, -1.0, 1.0) - 4.0).abs() < 1e-12);
        let q = rect_disc_area(1.0, 0.0, 1.0, 0.0, 1.0);
        assert!((q - std::f64::consts::PI / 4.0).abs() < 1e-14, "{q}");
    }

    #[test]
    fn solid_disc_strip_area() {
        let full = disc_strip_area(2.0, -5.0, 5.0);
        assert!((full - PI * 4.0).abs() < 1e-12);
        let half = disc_strip_area(2.0, 0.0, 2.0);
        assert!((half - PI * 2.0).abs() < 1e-12);
        assert_eq!(disc_strip_area(0.0, -1.0, 1.0), 0.0);
    }
}

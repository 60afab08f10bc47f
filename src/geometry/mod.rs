//! Hull geometry: where the hull lines come from and the two shapes every later part uses.
//!
//! * [`Section`]: a transverse section (station) as its half contour, from the keel at the
//!   centreline up to the deck edge. Strip theory (sectional added mass and damping) and the
//!   NR 667 Sec 1 [1.2.3] waterplane work read sections.
//! * [`Mesh`]: a closed, outward-oriented triangle mesh of the whole hull **up to the deck**. The
//!   hydrostatics integrate over it, and the time-domain Froude-Krylov integration of NR 667
//!   Sec 1 [3.1.2] (pressure on every wet panel at every time step) uses the same panels.
//!
//! Sources: an offset table ([`offsets`], CSV) or a closed STL surface ([`stl`]) sliced into
//! sections ([`slice`]). Either can be scaled (unit and affine per axis) and shifted into the body
//! frame (see the crate docs: x forward from the AP, y to port, z up from the base line). Sections
//! that stop below the deck are extended to the depth D with vertical sides.

pub mod mesh;
pub mod offsets;
pub mod orientation;
pub mod slice;
pub mod stl;

pub use mesh::Mesh;

use thiserror::Error;

/// Errors from reading or building hull geometry. Each names the file and what is wrong.
#[derive(Debug, Error)]
pub enum GeometryError {
    /// A file could not be read.
    #[error("cannot read hull file {path}: {cause}")]
    Io { path: String, cause: std::io::Error },
    /// The file's content is not what its format requires.
    #[error("hull file {path}: {message}")]
    Format { path: String, message: String },
    /// The geometry is readable but unusable (open surface, sections out of order…).
    #[error("hull geometry{}: {message}", path.as_ref().map(|p| format!(" ({p})")).unwrap_or_default())]
    Invalid {
        path: Option<String>,
        message: String,
    },
}

impl GeometryError {
    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        GeometryError::Invalid {
            path: None,
            message: message.into(),
        }
    }
}

/// A point of a section's half contour: half-breadth `y_m` ≥ 0 and height `z_m` above the base
/// line, both in metres (body frame).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SectionPoint {
    /// Half-breadth (distance from the centreline), m, ≥ 0.
    pub y_m: f64,
    /// Height above the base line, m.
    pub z_m: f64,
}

/// One transverse section of the hull at `x_m` (body frame, forward of the AP).
///
/// `points` is the starboard/port half contour (symmetric hull), ordered from the keel **on the
/// centreline** (`y_m == 0`) upward to the deck edge; `z_m` never decreases along it. A flat bottom
/// is the horizontal run from the first point; a gap in the section (above a bulb, below a
/// counter) is a run along `y_m == 0`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Section {
    /// Longitudinal position, m forward of the aft perpendicular.
    pub x_m: f64,
    /// Half contour from keel (centreline) to deck edge, z non-decreasing.
    pub points: Vec<SectionPoint>,
}

impl Section {
    /// Checks the invariants (finite values, y ≥ 0, starts on the centreline, z non-decreasing,
    /// at least two points) and says which one fails.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let at = |msg: String| {
            GeometryError::invalid(format!("section at x = {:.3} m: {msg}", self.x_m))
        };
        if self.points.len() < 2 {
            return Err(at("needs at least two points".into()));
        }
        if !self.x_m.is_finite() {
            return Err(at("x is not finite".into()));
        }
        for (i, p) in self.points.iter().enumerate() {
            if !p.y_m.is_finite() || !p.z_m.is_finite() {
                return Err(at(format!("point {i} is not finite")));
            }
            if p.y_m < 0.0 {
                return Err(at(format!(
                    "point {i} has negative half-breadth {} m",
                    p.y_m
                )));
            }
        }
        if self.points[0].y_m != 0.0 {
            return Err(at("the contour must start on the centreline (y = 0)".into()));
        }
        for (i, w) in self.points.windows(2).enumerate() {
            if w[1].z_m < w[0].z_m {
                return Err(at(format!(
                    "heights out of order: point {} at z = {} m is below point {} at z = {} m",
                    i + 1,
                    w[1].z_m,
                    i,
                    w[0].z_m
                )));
            }
        }
        Ok(())
    }

    /// Height of the keel (lowest point) of this section, m.
    pub fn keel_z_m(&self) -> f64 {
        self.points[0].z_m
    }

    /// Height of the top of the contour (deck edge), m.
    pub fn top_z_m(&self) -> f64 {
        self.points[self.points.len() - 1].z_m
    }

    /// Half-breadth at height `z_m` (outer contour, linear between points), m; 0 outside the
    /// section's height range.
    pub fn half_breadth_at(&self, z_m: f64) -> f64 {
        let p = &self.points;
        if z_m < p[0].z_m || z_m > p[p.len() - 1].z_m {
            return 0.0;
        }
        let mut best: f64 = 0.0;
        for w in p.windows(2) {
            let (a, b) = (w[0], w[1]);
            if z_m >= a.z_m && z_m <= b.z_m {
                let y = if b.z_m > a.z_m {
                    a.y_m + (b.y_m - a.y_m) * (z_m - a.z_m) / (b.z_m - a.z_m)
                } else {
                    a.y_m.max(b.y_m)
                };
                best = best.max(y);
            }
        }
        best
    }

    /// Immersed area of the full section (both sides) below height `z_m`, m², exact for the
    /// polyline contour.
    pub fn area_below(&self, z_m: f64) -> f64 {
        let mut area = 0.0;
        for w in self.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            if a.z_m >= z_m {
                break;
            }
            if b.z_m <= z_m {
                area += 0.5 * (a.y_m + b.y_m) * (b.z_m - a.z_m);
            } else {
                let yb = a.y_m + (b.y_m - a.y_m) * (z_m - a.z_m) / (b.z_m - a.z_m);
                area += 0.5 * (a.y_m + yb) * (z_m - a.z_m);
            }
        }
        2.0 * area
    }

    /// Applies an affine scale per axis (about the body origin) to the contour and position.
    pub fn scaled(&self, sx: f64, sy: f64, sz: f64) -> Section {
        Section {
            x_m: self.x_m * sx,
            points: self
                .points
                .iter()
                .map(|p| SectionPoint {
                    y_m: p.y_m * sy,
                    z_m: p.z_m * sz,
                })
                .collect(),
        }
    }

    /// The section extended with vertical sides up to `depth_m` when it stops below, or cut at
    /// `depth_m` when it goes above, so that every section ends at the deck (NR 667 Sec 1
    /// [3.1.2]: the mesh includes the hull above the mean waterline).
    pub fn to_deck(&self, depth_m: f64) -> Section {
        let top = self.top_z_m();
        let mut points = Vec::with_capacity(self.points.len() + 1);
        if top < depth_m {
            points.extend_from_slice(&self.points);
            let y_top = self.points[self.points.len() - 1].y_m;
            points.push(SectionPoint {
                y_m: y_top,
                z_m: depth_m,
            });
        } else {
            for w in self.points.windows(2) {
                let (a, b) = (w[0], w[1]);
                if points.is_empty() {
                    points.push(a);
                }
                if b.z_m < depth_m {
                    points.push(b);
                } else {
                    let y = if b.z_m > a.z_m {
                        a.y_m + (b.y_m - a.y_m) * (depth_m - a.z_m) / (b.z_m - a.z_m)
                    } else {
                        b.y_m
                    };
                    points.push(SectionPoint {
                        y_m: y,
                        z_m: depth_m,
                    });
                    break;
                }
            }
        }
        Section {
            x_m: self.x_m,
            points,
        }
    }
}

/// The hull: its sections (aft to fore) up to the deck, and the closed panel mesh built on them.
#[derive(Debug, Clone)]
pub struct Hull {
    /// Sections sorted by x (aft to fore), each ending at the deck height `depth_m`.
    pub sections: Vec<Section>,
    /// Moulded depth D (deck height above the base line), m.
    pub depth_m: f64,
    /// Closed triangle mesh of the whole hull up to the deck, outward normals.
    pub mesh: Mesh,
}

impl Hull {
    /// A box barge L × B × D (m) as `n_stations` ≥ 2 equal rectangular sections from x = 0 to
    /// x = L: the analytic case of the hydrostatics and restoring checks (a prism is exact for
    /// the ruled mesh; more stations only resolve a wave profile along the length).
    pub fn box_barge(
        length_m: f64,
        breadth_m: f64,
        depth_m: f64,
        n_stations: usize,
    ) -> Result<Hull, GeometryError> {
        if !(length_m > 0.0 && breadth_m > 0.0 && depth_m > 0.0) || n_stations < 2 {
            return Err(GeometryError::invalid(format!(
                "box barge {length_m} × {breadth_m} × {depth_m} m with {n_stations} stations: \
                 dimensions must be > 0 and stations ≥ 2"
            )));
        }
        let sec = |x: f64| Section {
            x_m: x,
            points: vec![
                SectionPoint { y_m: 0.0, z_m: 0.0 },
                SectionPoint {
                    y_m: 0.5 * breadth_m,
                    z_m: 0.0,
                },
                SectionPoint {
                    y_m: 0.5 * breadth_m,
                    z_m: depth_m,
                },
            ],
        };
        let n = n_stations;
        Hull::from_sections(
            (0..n)
                .map(|i| sec(length_m * i as f64 / (n - 1) as f64))
                .collect(),
            depth_m,
        )
    }

    /// Builds the hull from sections: validates them, sorts by x, extends/cuts each to the deck
    /// and builds the closed panel mesh (see [`mesh::Mesh::from_sections`]).
    pub fn from_sections(mut sections: Vec<Section>, depth_m: f64) -> Result<Hull, GeometryError> {
        if !(depth_m.is_finite() && depth_m > 0.0) {
            return Err(GeometryError::invalid(format!(
                "depth must be a positive number of metres, got {depth_m}"
            )));
        }
        if sections.len() < 2 {
            return Err(GeometryError::invalid("a hull needs at least two sections"));
        }
        for s in &sections {
            s.validate()?;
        }
        sections.sort_by(|a, b| a.x_m.total_cmp(&b.x_m));
        for w in sections.windows(2) {
            if w[1].x_m <= w[0].x_m {
                return Err(GeometryError::invalid(format!(
                    "two sections at the same x = {} m",
                    w[0].x_m
                )));
            }
        }
        for s in &sections {
            if s.keel_z_m() >= depth_m {
                return Err(GeometryError::invalid(format!(
                    "section at x = {:.3} m starts at z = {} m, at or above the deck (D = {depth_m} m)",
                    s.x_m,
                    s.keel_z_m()
                )));
            }
        }
        let sections: Vec<Section> = sections.iter().map(|s| s.to_deck(depth_m)).collect();
        let mesh = Mesh::from_sections(&sections);
        Ok(Hull {
            sections,
            depth_m,
            mesh,
        })
    }

    /// Aftmost and foremost x of the hull, m.
    pub fn x_range_m(&self) -> (f64, f64) {
        (
            self.sections[0].x_m,
            self.sections[self.sections.len() - 1].x_m,
        )
    }

    /// The section at `x_m`, interpolated linearly between the two neighbouring sections at equal
    /// normalised arc length (the same ruled surface the mesh uses). `None` outside the hull.
    pub fn section_at(&self, x_m: f64) -> Option<Section> {
        let s = &self.sections;
        let (x0, x1) = self.x_range_m();
        if x_m < x0 || x_m > x1 {
            return None;
        }
        let i = s.partition_point(|q| q.x_m <= x_m).clamp(1, s.len() - 1);
        let (a, b) = (&s[i - 1], &s[i]);
        let w = (x_m - a.x_m) / (b.x_m - a.x_m);
        let (pa, pb) = mesh::resample_pair(a, b);
        let points = pa
            .iter()
            .zip(&pb)
            .map(|(p, q)| SectionPoint {
                y_m: p.y_m + w * (q.y_m - p.y_m),
                z_m: p.z_m + w * (q.z_m - p.z_m),
            })
            .collect();
        Some(Section { x_m, points })
    }

    /// The same hull on a coarser (or finer) panel mesh of about `target_panels` triangles:
    /// sections re-cut at equal spacing Δ along x and each half contour resampled at about the
    /// same spacing Δ of arc length, keeping its corners (turns of more than 20°), then the
    /// closed deck-capped mesh of [`mesh::Mesh::from_sections`] on them. The reference
    /// integration of the time-domain restoring uses it to make the panel count a choice
    /// (`--panels`); the panels are near-square, so a panel's height is about Δ.
    ///
    /// The end sections (transom, stem) are kept where they are. Between stations the new hull
    /// is the ruled surface of this one, so the error is that of the coarser sampling of its
    /// curvature (measured by the caller against the full mesh, `tests/restoring_panels.rs`).
    pub fn with_panel_count(&self, target_panels: usize) -> Result<Hull, GeometryError> {
        if target_panels < 200 {
            return Err(GeometryError::invalid(format!(
                "a panel mesh of {target_panels} panels: need at least 200"
            )));
        }
        let (x0, x1) = self.x_range_m();
        let length = x1 - x0;
        let girth = |s: &Section| -> f64 {
            s.points
                .windows(2)
                .map(|w| (w[1].y_m - w[0].y_m).hypot(w[1].z_m - w[0].z_m))
                .sum()
        };
        let mean_girth = self.sections.iter().map(girth).sum::<f64>() / self.sections.len() as f64;
        // Triangles ≈ 4·girth·L/Δ² on the sides + 2·L/Δ on the deck: solve for Δ, then correct
        // once by the count obtained.
        let n = target_panels as f64;
        let mut spacing = (4.0 * mean_girth * length / n).sqrt().max(1e-3);
        let mut best: Option<(f64, Hull)> = None;
        for _ in 0..8 {
            // The hull's own sections, one wherever `spacing` has passed since the last kept
            // (the ends always): no new interpolation along x where the hull has a section.
            let mut kept: Vec<&Section> = vec![&self.sections[0]];
            for (i, sec) in self.sections.iter().enumerate().skip(1) {
                let last = kept[kept.len() - 1].x_m;
                let end = i + 1 == self.sections.len();
                if end || sec.x_m - last >= spacing - 1e-9 {
                    kept.push(sec);
                } else {
                    continue;
                }
            }
            // Gaps wider than the spacing (a coarse offset table) are filled by the ruled
            // surface between the hull's sections.
            let mut sections = Vec::with_capacity(kept.len());
            for w in kept.windows(2) {
                let (a, b) = (w[0].x_m, w[1].x_m);
                let parts = ((b - a) / spacing).round().max(1.0) as usize;
                sections.push(w[0].resampled(spacing));
                for j in 1..parts {
                    let x = a + (b - a) * j as f64 / parts as f64;
                    let sec = self.section_at(x).ok_or_else(|| {
                        GeometryError::invalid(format!("no section at x = {x} m"))
                    })?;
                    sections.push(sec.resampled(spacing));
                }
            }
            sections.push(kept[kept.len() - 1].resampled(spacing));
            let hull = Hull::from_sections(sections, self.depth_m)?;
            let got = hull.mesh.triangles.len() as f64;
            let miss = (got / n - 1.0).abs();
            spacing *= (got / n).sqrt();
            if best.as_ref().is_none_or(|(m, _)| miss < *m) {
                best = Some((miss, hull));
            }
            if miss < 0.05 {
                break;
            }
        }
        best.map(|(_, h)| h)
            .ok_or_else(|| GeometryError::invalid("panel mesh not built"))
    }
}

impl Section {
    /// The half contour resampled along its arc: a point wherever `spacing_m` of arc has
    /// passed since the last one, at every corner (a turn of more than 20°), and wherever the
    /// contour has turned by 10° since the last point (so a bilge of small radius keeps its
    /// shape on a coarse mesh); the points lie on the original contour.
    pub fn resampled(&self, spacing_m: f64) -> Section {
        let p = &self.points;
        let spacing = spacing_m.max(1e-6);
        let dir = |a: SectionPoint, b: SectionPoint| (b.z_m - a.z_m).atan2(b.y_m - a.y_m);
        let mut out = vec![p[0]];
        let (mut run, mut turned) = (0.0, 0.0);
        for j in 1..p.len() {
            let (a, b) = (p[j - 1], p[j]);
            let seg = (b.y_m - a.y_m).hypot(b.z_m - a.z_m);
            // Points inside this segment, every `spacing` of arc from the last one.
            let mut at = spacing - run;
            while at < seg - 1e-9 * spacing.max(seg) {
                let w = at / seg;
                out.push(SectionPoint {
                    y_m: a.y_m + w * (b.y_m - a.y_m),
                    z_m: a.z_m + w * (b.z_m - a.z_m),
                });
                turned = 0.0;
                at += spacing;
            }
            run = seg - (at - spacing);
            if j + 1 == p.len() {
                out.push(b);
                break;
            }
            let c = p[j + 1];
            if seg == 0.0 || (c.y_m == b.y_m && c.z_m == b.z_m) {
                continue;
            }
            let mut turn = (dir(b, c) - dir(a, b)).abs();
            if turn > std::f64::consts::PI {
                turn = 2.0 * std::f64::consts::PI - turn;
            }
            turned += turn;
            if turn > 20f64.to_radians() || turned > 10f64.to_radians() {
                out.push(b);
                run = 0.0;
                turned = 0.0;
            }
        }
        Section {
            x_m: self.x_m,
            points: out,
        }
    }
}

//! The panel reference of the Froude-Krylov + hydrostatic load (NR 667 App 2 [3.2.3]: the
//! incident-wave and hydrostatic pressure integrated over the instantaneous wetted hull), the
//! exact counterpart of the sectional model of [`super`]: `--restoring panels`.
//!
//! At every Runge-Kutta stage the deck-closed panel mesh of the hull (coarsened to a chosen
//! panel count, [`crate::geometry::Hull::with_panel_count`]) is placed at the body's pose, the
//! pressure head per ρg
//!
//! P(x, y, z, t) = Hs·r(t)·Σᵢ aᵢ·e^{kᵢ·min(z, 0)}·cos(kₓᵢ x + k_yᵢ y − ωₑᵢ t + φᵢ) − z
//!
//! is evaluated at its vertices from the **same wave components** (amplitudes, wavenumbers,
//! encounter frequencies, phases) as the sectional path's station input, and the wetted part
//! (P > 0) is clipped and integrated exactly as [`crate::hydrostatics::integrate_head`] does
//! (pressure linear over each panel). r(t) is the ramp-in, x, y, z are the earth coordinates of
//! the vertex in the ship's steadily moving frame (the frame of the station input).
//!
//! **Above the mean level** the treatment is the sectional path's: the dynamic head is
//! continued constantly above z = 0 (its value at z = 0 is η, so P = η − z there: hydrostatic
//! under the local crest, zero on the free surface). **Below**, where the sectional path takes
//! the chord of e^{kz} over each station's draft and a planar head across the station, the
//! panels take e^{kz} and the wave's shape across the breadth as they are. There is no
//! correction for the decay of the transverse slope with depth: the panels have it exactly.
//!
//! **Cost**: one exponential and one cosine per (vertex, component) at every stage, on the
//! vertices of panels that can be wet (those with a corner below the highest crest the sea can
//! raise, Σ|aᵢ|·Hs); the rest is the clipping of the mesh. Both functions are evaluated by
//! branch-free polynomials (relative error below 10⁻¹³, tested against `libm`) in a loop the
//! compiler vectorises, with an AVX2/FMA version chosen at run time where the processor has it.

use crate::geometry::{Hull, Mesh};
use crate::hydrostatics::{Pose, integrate, integrate_signed};
use crate::units::G;
use crate::waves::EncounterComponent;
use nalgebra::Vector3;

use super::PressureLoad;

/// Smallest and largest panel counts of the reference mesh.
pub const PANELS_MIN: usize = 200;
/// Largest panel count of the reference mesh (the cost grows linearly with it).
pub const PANELS_MAX: usize = 200_000;

/// The panel mesh of the hull, ready for the incident-pressure integration at any pose.
#[derive(Debug, Clone)]
pub struct PanelRestoring {
    mesh: Mesh,
    rho_g: f64,
    /// Triangles of the full hull mesh the coarse one stands for (for reports).
    full_panels: usize,
}

/// The wave components of one realization, prepared for the vertex sums: amplitude, k, kx, ky,
/// ωe, φ as separate arrays (structure of arrays, for the vectorised kernel).
#[derive(Debug, Clone, Default)]
pub struct PanelSea {
    amp: Vec<f64>,
    k: Vec<f64>,
    kx: Vec<f64>,
    ky: Vec<f64>,
    omega_e: Vec<f64>,
    phase: Vec<f64>,
    /// Σ |aᵢ| (m per m of Hs): no crest of the unit sea is higher.
    crest_bound: f64,
}

impl PanelSea {
    /// The components of an encounter field (unit Hs).
    pub fn new(components: &[EncounterComponent]) -> PanelSea {
        let col = |f: fn(&EncounterComponent) -> f64| components.iter().map(f).collect();
        PanelSea {
            amp: col(|c| c.amplitude_m),
            k: col(|c| c.k),
            kx: col(|c| c.kx),
            ky: col(|c| c.ky),
            omega_e: col(|c| c.omega_e),
            phase: col(|c| c.phase_rad),
            crest_bound: components.iter().map(|c| c.amplitude_m.abs()).sum(),
        }
    }

    /// The same sea without the decay of the dynamic pressure with depth (e^{kz} taken as 1:
    /// the "hydrostatic wave", see [`crate::timedomain::input::WaveInput::hydrostatic_only`]).
    pub fn without_decay(mut self) -> PanelSea {
        self.k.fill(0.0);
        self
    }

    /// The unit-Hs dynamic head Σᵢ aᵢ e^{kᵢ zᵥ} cos(kₓᵢ xᵥ + k_yᵢ yᵥ − ωₑᵢ t + φᵢ) at time `t_s`
    /// at the points (xᵥ, yᵥ, zᵥ) into `head` (m per m of Hs); `zs` must be ≤ 0 (the caller
    /// clamps: constant continuation above the calm level) and sorted with the zeros first
    /// (they need no exponential). The kernel of [`PanelRestoring::load`].
    ///
    /// # Panics
    /// If the slices differ in length (a programming error).
    pub fn heads(&self, t_s: f64, xs: &[f64], ys: &[f64], zs: &[f64], head: &mut [f64]) {
        assert!(xs.len() == ys.len() && ys.len() == zs.len() && zs.len() == head.len());
        head.fill(0.0);
        // Phases at t, reduced once: θᵢ = φᵢ − ωₑᵢ t.
        let theta: Vec<f64> = self
            .phase
            .iter()
            .zip(&self.omega_e)
            .map(|(p, w)| reduce_2pi::<false>(p - w * t_s))
            .collect();
        vertex_heads(self, &theta, xs, ys, zs, head);
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.amp.len()
    }

    /// True without components (calm water).
    pub fn is_empty(&self) -> bool {
        self.amp.is_empty()
    }
}

impl PanelRestoring {
    /// The reference on the hull's mesh coarsened to about `panels` triangles (see
    /// [`Hull::with_panel_count`]), `panels` in [`PANELS_MIN`]…[`PANELS_MAX`]; water density
    /// `rho_kg_m3`.
    pub fn new(hull: &Hull, panels: usize, rho_kg_m3: f64) -> Result<PanelRestoring, String> {
        if !(PANELS_MIN..=PANELS_MAX).contains(&panels) {
            return Err(format!(
                "the panel count must be in {PANELS_MIN}…{PANELS_MAX}, got {panels}"
            ));
        }
        if !(rho_kg_m3.is_finite() && rho_kg_m3 > 0.0) {
            return Err(format!(
                "water density must be a positive number of kg/m³, got {rho_kg_m3}"
            ));
        }
        let coarse = hull.with_panel_count(panels).map_err(|e| e.to_string())?;
        Ok(PanelRestoring {
            mesh: coarse.mesh,
            rho_g: rho_kg_m3 * G,
            full_panels: hull.mesh.triangles.len(),
        })
    }

    /// Panels (triangles) of the reference mesh.
    pub fn n_panels(&self) -> usize {
        self.mesh.triangles.len()
    }

    /// Panels of the full hull mesh it was made from.
    pub fn n_full_panels(&self) -> usize {
        self.full_panels
    }

    /// The reference mesh (body frame).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Hydrostatic load in calm water at `pose`: buoyancy (N) and its moment about the earth
    /// origin (N·m).
    pub fn load_calm(&self, pose: &Pose) -> PressureLoad {
        let w = integrate(&self.mesh, pose, |_, _| 0.0);
        PressureLoad {
            force_n: w.force * self.rho_g,
            moment_nm: w.moment * self.rho_g,
        }
    }

    /// Incident-wave + hydrostatic load at `pose` and time `t_s` (s, the time of the wave
    /// input) in the sea `sea` scaled by `scale` (Hs × ramp, m): force N and moment about the
    /// earth origin N·m. A non-finite pose gives a NaN load.
    pub fn load(&self, pose: &Pose, sea: &PanelSea, scale: f64, t_s: f64) -> PressureLoad {
        let r = pose.rotation();
        let n = self.mesh.vertices.len();
        let earth: Vec<[f64; 3]> = self
            .mesh
            .vertices
            .iter()
            .map(|v| {
                let e = r * Vector3::new(v[0], v[1], v[2]);
                [e.x, e.y, e.z + pose.heave_m]
            })
            .collect();
        // Vertices of panels that can be wet: a corner below the highest possible crest.
        let crest = sea.crest_bound * scale.abs();
        let mut needed = vec![false; n];
        for t in &self.mesh.triangles {
            if t.iter().any(|&i| earth[i as usize][2] < crest) {
                for &i in t {
                    needed[i as usize] = true;
                }
            }
        }
        // Those above the calm level first (no decay to evaluate there).
        let mut idx: Vec<usize> = (0..n).filter(|&i| needed[i]).collect();
        idx.sort_by_key(|&i| earth[i][2] < 0.0);
        let xs: Vec<f64> = idx.iter().map(|&i| earth[i][0]).collect();
        let ys: Vec<f64> = idx.iter().map(|&i| earth[i][1]).collect();
        let zs: Vec<f64> = idx.iter().map(|&i| earth[i][2].min(0.0)).collect();
        let mut head = vec![0.0; idx.len()];
        if scale != 0.0 {
            sea.heads(t_s, &xs, &ys, &zs, &mut head);
        }
        // Signed height above the zero of P: d = z − scale·h (wet where d < 0). Vertices of no
        // possibly-wet panel are dry (any positive d).
        let mut d = vec![1.0; n];
        for (k, &i) in idx.iter().enumerate() {
            d[i] = earth[i][2] - scale * head[k];
        }
        if !(pose.heave_m + pose.heel_rad + pose.trim_rad).is_finite() {
            let nan = Vector3::from_element(f64::NAN);
            return PressureLoad {
                force_n: nan,
                moment_nm: nan,
            };
        }
        let w = integrate_signed(&self.mesh, &earth, &d);
        PressureLoad {
            force_n: w.force * self.rho_g,
            moment_nm: w.moment * self.rho_g,
        }
    }
}

/// Σᵢ aᵢ e^{kᵢ zᵥ} cos(kₓᵢ xᵥ + k_yᵢ yᵥ + θᵢ) for every vertex v (zᵥ ≤ 0), into `head`.
fn vertex_heads(
    sea: &PanelSea,
    theta: &[f64],
    xs: &[f64],
    ys: &[f64],
    zs: &[f64],
    head: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the processor has AVX2 and FMA (checked just above).
            unsafe { vertex_heads_avx2(sea, theta, xs, ys, zs, head) };
            return;
        }
    }
    vertex_heads_generic::<false>(sea, theta, xs, ys, zs, head);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn vertex_heads_avx2(
    sea: &PanelSea,
    theta: &[f64],
    xs: &[f64],
    ys: &[f64],
    zs: &[f64],
    head: &mut [f64],
) {
    vertex_heads_generic::<true>(sea, theta, xs, ys, zs, head);
}

/// The kernel: components outer, vertices inner (independent updates, vectorised). The
/// vertices come sorted with those above the calm level (z = 0 after the clamp, no decay)
/// first: they need no exponential.
#[inline(always)]
fn vertex_heads_generic<const FMA: bool>(
    sea: &PanelSea,
    theta: &[f64],
    xs: &[f64],
    ys: &[f64],
    zs: &[f64],
    head: &mut [f64],
) {
    let n_above = zs.partition_point(|&z| z >= 0.0);
    let (head_up, head_down) = head.split_at_mut(n_above);
    let (xs_up, xs_down) = xs.split_at(n_above);
    let (ys_up, ys_down) = ys.split_at(n_above);
    let zs_down = &zs[n_above..];
    for (i, &th) in theta.iter().enumerate().take(sea.amp.len()) {
        let (a, k, kx, ky) = (sea.amp[i], sea.k[i], sea.kx[i], sea.ky[i]);
        for (h, (&x, &y)) in head_up.iter_mut().zip(xs_up.iter().zip(ys_up)) {
            *h += a * cos_poly::<FMA>(madd::<FMA>(kx, x, madd::<FMA>(ky, y, th)));
        }
        for ((h, (&x, &y)), &z) in head_down
            .iter_mut()
            .zip(xs_down.iter().zip(ys_down))
            .zip(zs_down)
        {
            *h += a
                * exp_neg::<FMA>(k * z)
                * cos_poly::<FMA>(madd::<FMA>(kx, x, madd::<FMA>(ky, y, th)));
        }
    }
}

const TWO_PI_HI: f64 = std::f64::consts::TAU;
const TWO_PI_LO: f64 = 2.449_293_598_294_706_4e-16;
/// 1.5·2⁵²: adding and subtracting it rounds an f64 of magnitude below 2⁵¹ to an integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// a·b + c, fused where the processor has FMA (`FMA`: the AVX2/FMA build of the kernel; a
/// fused multiply-add without the instruction would be a slow library call).
#[inline(always)]
fn madd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// `a` reduced to [−π, π] (Cody-Waite with 2π in two parts).
#[inline(always)]
fn reduce_2pi<const FMA: bool>(a: f64) -> f64 {
    let n = (a * (1.0 / TWO_PI_HI) + ROUND_MAGIC) - ROUND_MAGIC;
    madd::<FMA>(-n, TWO_PI_LO, madd::<FMA>(-n, TWO_PI_HI, a))
}

/// cos(a) for |a| below about 10⁶ rad, branch-free: reduction to [−π, π], folding to
/// [0, π/2] (cos(π − s) = −cos s) and the Taylor series to s¹⁸ (remainder < 4·10⁻¹⁵).
#[inline(always)]
fn cos_poly<const FMA: bool>(a: f64) -> f64 {
    let r = reduce_2pi::<FMA>(a).abs();
    let flip = r > std::f64::consts::FRAC_PI_2;
    let s = if flip { std::f64::consts::PI - r } else { r };
    let sign = if flip { -1.0 } else { 1.0 };
    let u = -(s * s);
    // Σ uⁿ/(2n)!, u = −s², n = 0…9, by Horner.
    let mut p = 1.0 / 6_402_373_705_728_000.0; // 1/18!
    p = madd::<FMA>(p, u, 1.0 / 20_922_789_888_000.0); // 1/16!
    p = madd::<FMA>(p, u, 1.0 / 87_178_291_200.0); // 1/14!
    p = madd::<FMA>(p, u, 1.0 / 479_001_600.0); // 1/12!
    p = madd::<FMA>(p, u, 1.0 / 3_628_800.0); // 1/10!
    p = madd::<FMA>(p, u, 1.0 / 40_320.0); // 1/8!
    p = madd::<FMA>(p, u, 1.0 / 720.0); // 1/6!
    p = madd::<FMA>(p, u, 1.0 / 24.0); // 1/4!
    p = madd::<FMA>(p, u, 0.5); // 1/2!
    p = madd::<FMA>(p, u, 1.0);
    sign * p
}

/// e^x for x ≤ 0, branch-free: 2ⁿ·e^r with n = round(x/ln 2), r in [−ln 2/2, ln 2/2] and the
/// Taylor series to r¹¹ (remainder < 10⁻¹⁴); 0 below x = −700.
#[inline(always)]
fn exp_neg<const FMA: bool>(x: f64) -> f64 {
    const LN2_HI: f64 = 0.693_147_180_369_123_8;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let x = x.max(-700.0);
    let nm = x * std::f64::consts::LOG2_E + ROUND_MAGIC;
    let n = nm - ROUND_MAGIC;
    let r = madd::<FMA>(-n, LN2_LO, madd::<FMA>(-n, LN2_HI, x));
    let mut p = 1.0 / 39_916_800.0; // 1/11!
    p = madd::<FMA>(p, r, 1.0 / 3_628_800.0);
    p = madd::<FMA>(p, r, 1.0 / 362_880.0);
    p = madd::<FMA>(p, r, 1.0 / 40_320.0);
    p = madd::<FMA>(p, r, 1.0 / 5_040.0);
    p = madd::<FMA>(p, r, 1.0 / 720.0);
    p = madd::<FMA>(p, r, 1.0 / 120.0);
    p = madd::<FMA>(p, r, 1.0 / 24.0);
    p = madd::<FMA>(p, r, 1.0 / 6.0);
    p = madd::<FMA>(p, r, 0.5);
    p = madd::<FMA>(p, r, 1.0);
    p = madd::<FMA>(p, r, 1.0);
    // 2ⁿ from the integer in the low bits of n + magic (n ≥ −1011 here).
    let bits = (nm.to_bits().wrapping_add(1023)) << 52;
    p * f64::from_bits(bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_match_libm() {
        let mut worst_cos: f64 = 0.0;
        let mut worst_exp: f64 = 0.0;
        for i in 0..200_001 {
            let a = -700.0 + 1400.0 * i as f64 / 200_000.0;
            for c in [cos_poly::<false>(a), cos_poly::<true>(a)] {
                worst_cos = worst_cos.max((c - libm::cos(a)).abs());
            }
            let x = -60.0 * i as f64 / 200_000.0;
            let e = libm::exp(x);
            for v in [exp_neg::<false>(x), exp_neg::<true>(x)] {
                worst_exp = worst_exp.max(((v - e) / e).abs());
            }
        }
        assert!(worst_cos < 1e-13, "cos error {worst_cos:e}");
        assert!(worst_exp < 1e-13, "exp error {worst_exp:e}");
        assert_eq!(exp_neg::<false>(0.0), 1.0);
        assert!(exp_neg::<false>(-800.0) < 1e-300);
    }
}

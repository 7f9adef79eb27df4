//! A system typed in a scenario file (`example = "custom"`): a manifold of the catalogue
//! (`math::manifold::catalogue`), the plant's b_i(p) of eq. (16) as expressions (or the
//! catalogue's "tangent" and "body" fields), W(p) and the family V_q(p) of Definition 6 as
//! expressions (or the rotation family Φ_q(p) = exp(c_q W(p) K) p, V_q = W ∘ Φ_q, of the circle's
//! eq. (22), the sphere's and SO(3)'s families). Everything else (the law (11), the q-logic (19),
//! the θ schedule, the pull, the studies) is the built-in examples' own.
//!
//! The ambient dimension N is a type parameter of the simulation (it is compiled for each N);
//! [`Custom`] is compiled for N in 1..=[`MAX_AMBIENT`] and the scenario's builder picks the one
//! its manifold needs.

use std::sync::Arc;

use nalgebra::{RealField, SVector, Vector3};

use super::{Example, Initial, StudyExample, TrackingMetric};
use crate::example::scene::{PaperLayout, Projection, Scene, SceneDim, SceneItem};
use crate::math::expression::Set;
use crate::math::manifold::catalogue::{Catalogued, Factor};
use crate::math::plant::{Plant, drive_sum};
use crate::math::synergy::{PotentialFamily, c};
use crate::math::uncertainty::Rng;
use crate::math::uncertainty::displacement::{BodyRotation, CircleRotation, Displacement, SphereRotation, TorusRotations};

/// The largest ambient dimension a typed system may have (SO(3) needs 9).
pub const MAX_AMBIENT: usize = 9;

/// The plant's vector fields b_i(p).
#[derive(Debug, Clone)]
pub enum Fields {
    /// b_i(p) = P_T(p) e_i, i = 1..N: the coordinate axes projected onto the tangent space (the
    /// sphere's b_i of Section 4.3); N inputs.
    Tangent,
    /// b_i(R) = vec(R ê_i), i = 1..3, on SO(3) (Section 4.4): the body's angular velocities.
    Body,
    /// b_i as expressions: r inputs, N expressions each, in one set (input i's are i N..(i+1) N).
    Expressions {
        /// The r N expressions.
        set: Set,
        /// r.
        inputs: usize,
    },
}

/// How the family V_q is given.
#[derive(Debug, Clone)]
pub enum FamilyForm {
    /// V_1, ..., V_m as expressions.
    Expressions(Set),
    /// V_q(p) = W(Φ_q(p)), Φ_q(p) = exp(c_q W(p) K) p with K the rotation the manifold has: S S1's
    /// S of eq. (22), S2's `[axis]x`, SO(3)'s left `[axis]x`.
    Rotation {
        /// c_q, one per mode.
        gains: Vec<f64>,
        /// The rotation axis (a unit vector of R^3; unused on S1).
        axis: Vector3<f64>,
    },
    /// W alone: one mode, μ ≡ 0 (the law without synergy).
    Single,
}

/// What a typed system is, independent of N (shared by every run of a scenario).
#[derive(Debug, Clone)]
pub struct Spec {
    /// M.
    pub manifold: Catalogued,
    /// Its name as given, for messages and the recordings' titles.
    pub manifold_name: &'static str,
    /// The b_i.
    pub fields: Fields,
    /// W as one expression.
    pub w: Set,
    /// The family.
    pub family: FamilyForm,
    /// The open interval of δ for which the family was found δ-gap synergistic (0, Δ*).
    pub delta_range: (f64, f64),
    /// The coordinates drawn (0-based; two for the plane, three for space).
    pub display: Vec<usize>,
    /// Half the side of the box a Monte Carlo start is drawn in on each R^n factor.
    pub spread: f64,
}

/// A typed system in R^N: its spec and its points.
#[derive(Debug, Clone)]
pub struct Custom<const N: usize> {
    /// The system.
    pub spec: Arc<Spec>,
    /// p(0).
    pub p0: SVector<f64, N>,
    /// p*.
    pub target: SVector<f64, N>,
    /// p#.
    pub bad: SVector<f64, N>,
}

impl<const N: usize> Custom<N> {
    /// b_i(p) of one field (input i) from the catalogue's fields.
    fn catalogued_column(&self, p: &SVector<f64, N>, i: usize) -> [f64; N] {
        match &self.spec.fields {
            Fields::Tangent => {
                let mut e = SVector::<f64, N>::zeros();
                e[i] = 1.0;
                crate::math::manifold::Manifold::<N>::project_tangent(&self.spec.manifold, p, &e).data.0[0]
            }
            Fields::Body => {
                let b = crate::example::AttitudePlant::b_lanes(p.as_slice().try_into().expect("SO(3) has nine coordinates"), i);
                std::array::from_fn(|n| b[n])
            }
            Fields::Expressions { .. } => unreachable!("typed fields are evaluated together (with_columns)"),
        }
    }

    /// `f` of b_i(p) as a function of i, every field from one pass over the typed fields' tape.
    #[inline(always)]
    fn with_columns<R>(&self, p: &SVector<f64, N>, f: impl FnOnce(&dyn Fn(usize) -> [f64; N]) -> R) -> R {
        match &self.spec.fields {
            Fields::Expressions { set, .. } => set.with_eval(p.as_slice(), |value| f(&|i| std::array::from_fn(|n| value(i * N + n)))),
            _ => f(&|i| self.catalogued_column(p, i)),
        }
    }

    /// ∇W(p) by the reverse sweep, with W(p).
    fn w_and_gradient(&self, p: &SVector<f64, N>) -> (f64, SVector<f64, N>) {
        let mut g = SVector::<f64, N>::zeros();
        let w = self.spec.w.value_and_gradient(p.as_slice(), 0, g.as_mut_slice());
        (w, g)
    }

    /// K Φ: the derivative of the rotation family's Φ = exp(a K) p with respect to its angle a,
    /// at Φ (S1's S Φ with the sign of `rotated`, S2's k × Φ, SO(3)'s [k]x R column by column).
    fn generator(&self, phi: &SVector<f64, N>, axis: &Vector3<f64>) -> SVector<f64, N> {
        match self.spec.manifold.factors() {
            [Factor::Sphere(1)] => {
                let mut out = *phi;
                out[0] = phi[1];
                out[1] = -phi[0];
                out
            }
            [Factor::Sphere(2)] => {
                let k = axis.cross(&Vector3::new(phi[0], phi[1], phi[2]));
                SVector::from_fn(|i, _| k[i])
            }
            [Factor::Rotations] => SVector::from_fn(|n, _| {
                let column = Vector3::new(phi[3 * (n / 3)], phi[3 * (n / 3) + 1], phi[3 * (n / 3) + 2]);
                axis.cross(&column)[n % 3]
            }),
            _ => unreachable!("the builder allows the rotation family on S1, S2 and SO(3) only"),
        }
    }

    /// Φ_q(p) of the rotation family, exp(a K) p.
    fn rotated<T: RealField + Copy>(&self, p: &SVector<T, N>, angle: T, axis: &Vector3<f64>) -> SVector<T, N> {
        self.rotated_by(p, angle.sin(), angle.cos(), axis)
    }

    /// exp(a K) p from sin a and cos a (so that exp(a K)ᵀ = exp(-a K) reuses them): S1's turn,
    /// and on S2 and on each column of R ∈ SO(3) Rodrigues' p cos a + k × p sin a + k <k, p> (1 - cos a).
    fn rotated_by<T: RealField + Copy>(&self, p: &SVector<T, N>, s: T, co: T, axis: &Vector3<f64>) -> SVector<T, N> {
        let mut out = *p;
        match self.spec.manifold.factors() {
            [Factor::Sphere(1)] => {
                out[0] = co * p[0] + s * p[1];
                out[1] = -s * p[0] + co * p[1];
            }
            [Factor::Sphere(2)] | [Factor::Rotations] => {
                for j in 0..N / 3 {
                    let r = crate::math::synergy::rodrigues_sin_cos(axis, s, co, &Vector3::new(p[3 * j], p[3 * j + 1], p[3 * j + 2]));
                    out.fixed_rows_mut::<3>(3 * j).copy_from(&r);
                }
            }
            _ => unreachable!("the builder allows the rotation family on S1, S2 and SO(3) only"),
        }
        out
    }
}

impl<const N: usize> Plant<N> for Custom<N> {
    type M = Catalogued;
    fn manifold(&self) -> &Catalogued {
        &self.spec.manifold
    }
    fn inputs(&self) -> usize {
        match &self.spec.fields {
            Fields::Tangent => N,
            Fields::Body => 3,
            Fields::Expressions { inputs, .. } => *inputs,
        }
    }
    fn b(&self, p: &SVector<f64, N>, i: usize) -> SVector<f64, N> {
        SVector::from(self.with_columns(p, |column| column(i)))
    }
    /// Σ_i b_i(p) w_i (eq. (16)) from one evaluation of every field.
    fn weighted(&self, p: &SVector<f64, N>, w: &[f64]) -> SVector<f64, N> {
        SVector::from(self.with_columns(p, |column| drive_sum(self.inputs(), w, column)))
    }
}

impl<const N: usize> PotentialFamily<N> for Custom<N> {
    fn modes(&self) -> usize {
        match &self.spec.family {
            FamilyForm::Expressions(v) => v.len(),
            FamilyForm::Rotation { gains, .. } => gains.len(),
            FamilyForm::Single => 1,
        }
    }

    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, N>, q: usize) -> T {
        match &self.spec.family {
            FamilyForm::Expressions(v) => v.eval(p.as_slice(), q - 1),
            FamilyForm::Rotation { gains, axis } => {
                let angle = c::<T>(gains[q - 1]) * self.w(p);
                self.w(&self.rotated(p, angle, axis))
            }
            FamilyForm::Single => self.w(p),
        }
    }

    fn w<T: RealField + Copy>(&self, p: &SVector<T, N>) -> T {
        self.spec.w.eval(p.as_slice(), 0)
    }

    /// V_q and min_q' V_q' (μ of eq. (19), at every solver step): typed potentials evaluated
    /// together, so that the definitions they share are computed once for all modes.
    fn value_and_min(&self, p: &SVector<f64, N>, q: usize) -> (f64, f64) {
        match &self.spec.family {
            FamilyForm::Expressions(v) => v.with_eval(p.as_slice(), |value| (value(q - 1), (0..v.len()).map(value).fold(f64::INFINITY, f64::min))),
            _ => crate::math::synergy::value_and_min_by_mode(self, p, q),
        }
    }

    /// ∇V_q(p) by the reverse sweep of the tape. For the rotation family V_q = W ∘ Φ_q with
    /// Φ_q(p) = exp(a K) p, a = c_q W(p), the chain rule gives
    /// ∇V_q(p) = exp(a K)ᵀ ∇W(Φ) + c_q <∇W(Φ), K Φ> ∇W(p), and exp(a K)ᵀ = exp(-a K).
    fn gradient(&self, p: &SVector<f64, N>, q: usize) -> SVector<f64, N> {
        match &self.spec.family {
            FamilyForm::Expressions(v) => {
                let mut g = SVector::<f64, N>::zeros();
                v.value_and_gradient(p.as_slice(), q - 1, g.as_mut_slice());
                g
            }
            FamilyForm::Rotation { gains, axis } => {
                let (w, grad_w) = self.w_and_gradient(p);
                let (s, co) = (gains[q - 1] * w).sin_cos();
                let phi = self.rotated_by(p, s, co, axis);
                let (_, g) = self.w_and_gradient(&phi);
                self.rotated_by(&g, -s, co, axis) + grad_w * (gains[q - 1] * g.dot(&self.generator(&phi, axis)))
            }
            FamilyForm::Single => self.w_and_gradient(p).1,
        }
    }

    fn delta_range(&self) -> (f64, f64) {
        self.spec.delta_range
    }
}

impl<const N: usize> Example<N> for Custom<N> {
    type Plant = Custom<N>;
    type Family = Custom<N>;

    fn plant(&self) -> &Custom<N> {
        self
    }
    fn family(&self) -> &Custom<N> {
        self
    }
    fn initial(&self) -> SVector<f64, N> {
        self.p0
    }
    fn target(&self) -> SVector<f64, N> {
        self.target
    }
    fn bad_point(&self) -> SVector<f64, N> {
        self.bad
    }
    fn display(&self, p: &SVector<f64, N>) -> [f32; 3] {
        let d = &self.spec.display;
        [p[d[0]] as f32, p[d[1]] as f32, d.get(2).map_or(0.0, |&k| p[k] as f32)]
    }
    fn attitude(&self, p: &SVector<f64, N>) -> Option<[[f32; 3]; 3]> {
        (self.spec.manifold.factors() == [Factor::Rotations]).then(|| std::array::from_fn(|i| std::array::from_fn(|j| p[i + 3 * j] as f32)))
    }

    fn scene(&self) -> Scene {
        let marker = |name: &str, p: &SVector<f64, N>, color, label: &str| SceneItem::Marker { name: name.into(), position: self.display(p), color, radius: 0.05, label: label.into() };
        let mut items = Vec::new();
        let factors = self.spec.manifold.factors();
        match factors {
            [Factor::Sphere(1)] => {
                let circle = (0..=256)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / 256.0;
                        [a.cos() as f32, a.sin() as f32, 0.0]
                    })
                    .collect();
                items.push(SceneItem::Curve { name: "S1".into(), points: circle, color: [140, 140, 140, 255], width: 0.01, dashed: false });
            }
            [Factor::Sphere(_)] | [Factor::Rotations] if self.spec.display.len() == 3 => items.push(SceneItem::Sphere { name: "sphere".into(), radius: 1.0, color: [150, 150, 150, 40] }),
            _ => {}
        }
        items.push(marker("target", &self.target, [255, 200, 0, 255], "p* (target)"));
        items.push(marker("bad_point", &self.bad, [60, 60, 60, 255], "p# (bad point)"));
        Scene { dim: if self.spec.display.len() == 2 { SceneDim::Two } else { SceneDim::Three }, items, rigid_body: factors == [Factor::Rotations] }
    }

    /// Noise displaces the point by the rotations of a single S1, S2, SO(3) or torus (as the
    /// built-in examples on those spaces do); other manifolds refuse `[noise]`.
    fn displacement(&self) -> Option<Arc<dyn Displacement>> {
        let f = self.spec.manifold.factors();
        match f {
            [Factor::Sphere(1)] => Some(Arc::new(CircleRotation)),
            [Factor::Sphere(2)] => Some(Arc::new(SphereRotation)),
            [Factor::Rotations] => Some(Arc::new(BodyRotation)),
            _ if f.len() <= 3 && f.iter().all(|x| *x == Factor::Sphere(1)) => Some(Arc::new(TorusRotations(f.len()))),
            _ => None,
        }
    }
}

impl<const N: usize> StudyExample<N> for Custom<N> {
    /// Haar (uniform) on each sphere and SO(3), uniform in target ± `spread` on each R^n.
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        Initial { p0: self.spec.manifold.draw(rng, self.target.as_slice(), self.spec.spread), psi0: None }
    }
    fn projection(&self) -> Projection {
        match self.spec.manifold.factors() {
            [Factor::Sphere(n)] if *n >= 2 => Projection::SphereSide,
            [Factor::Rotations] => Projection::SphereSide,
            _ => Projection::Plane,
        }
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::State
    }
    /// A typed circle as the paper draws the circle's runs (Fig. 1, lifted by time); anything
    /// else as it draws itself.
    fn paper_layout(&self) -> PaperLayout {
        match self.spec.manifold.factors() {
            [Factor::Sphere(1)] => PaperLayout::Cylinder,
            _ => crate::example::drawn_as_itself(self),
        }
    }
}

//! The oscillatory minimum-seeking law (11a) with the sign of NOTES erratum 1:
//! u_i = ε⁻¹ sqrt(4πγ / (T_i κ)) <exp(-κ V S) e1, η_i>, where exp(-κVS) e1 = (cos κV, sin κV), so
//! u_i = ε⁻¹ sqrt(4πγ / (T_i κ)) cos(ω_i t + κV) for η_i(0) = (1, 0) and the averaged flow descends V.
//! It uses the measured value V and the oscillator phase only.

use nalgebra::Vector2;

use super::Oscillator;
use crate::math::lanes::Real;
use crate::math::plant::PerInput;

/// How input i is driven: by oscillator `oscillator`, either η_k itself or S η_k (quadrature, used
/// when one oscillator drives two inputs, Section 4.2), or by a constant (u_2 = 2π/ε, Section 4.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EsInput {
    /// Input driven by oscillator `oscillator` (with `quadrature`, by its quarter-period shift S η).
    Dither {
        /// Which oscillator (0-based).
        oscillator: usize,
        /// S η_k instead of η_k.
        quadrature: bool,
    },
    /// A constant input (the nonholonomic vehicle's turning rate).
    Constant(f64),
}

/// The number of oscillators `inputs` use: one more than the largest index a dither names (0 if
/// none does).
pub fn oscillators_used(inputs: &[EsInput]) -> usize {
    inputs.iter().filter_map(|i| if let EsInput::Dither { oscillator, .. } = i { Some(oscillator + 1) } else { None }).max().unwrap_or(0)
}

/// Input i of (11a) with its gain worked out: u_i = gain <exp(-κVS) e1, η_k> (or S η_k), or a
/// constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// u_i = gain ((cos κV) η_k,1 + (sin κV) η_k,2), with η_k replaced by S η_k in quadrature.
    Dither {
        /// ε⁻¹ sqrt(4πγ / (T_k κ)).
        gain: f64,
        /// Which oscillator (0-based).
        oscillator: usize,
        /// S η_k instead of η_k.
        quadrature: bool,
    },
    /// A constant input.
    Constant(f64),
}

impl Drive {
    /// u_i given exp(-κVS) e1 = (cos κV, sin κV) and the oscillators' states.
    pub fn value(&self, phase: (f64, f64), etas: &[Vector2<f64>]) -> f64 {
        let gain = match *self {
            Drive::Constant(u) => u,
            Drive::Dither { gain, .. } => gain,
        };
        self.value_with(gain, phase, |k| [etas[k][0], etas[k][1]])
    }

    /// u_i with `gain` its gain (or, for a constant input, its value) and `eta(k)` oscillator
    /// k's state, for one run or an ensemble's lanes (each lane its own gain and oscillators):
    /// gain ((cos κV) η_k,1 + (sin κV) η_k,2), with S η_k = (η_k,2, -η_k,1) in quadrature.
    #[inline(always)]
    pub fn value_with<R: Real>(&self, gain: R, (c, s): (R, R), eta: impl Fn(usize) -> [R; 2]) -> R {
        match *self {
            Drive::Constant(_) => gain,
            Drive::Dither { oscillator, quadrature, .. } => {
                let [e0, e1] = eta(oscillator);
                let (e0, e1) = if quadrature { (e1, -e0) } else { (e0, e1) };
                gain * (c * e0 + s * e1)
            }
        }
    }
}

/// The drives of every input of a run, from [`MinimumSeeking::drives`].
#[derive(Debug, Clone, PartialEq)]
pub struct Drives {
    drives: PerInput<Drive>,
}

impl Drives {
    /// The drives of the inputs, in order.
    pub fn as_slice(&self) -> &[Drive] {
        &self.drives
    }

    /// Every u_i at once, given the phase of V and the oscillators' states.
    pub fn inputs(&self, phase: (f64, f64), etas: &[Vector2<f64>]) -> PerInput<f64> {
        let mut u: PerInput<f64> = smallvec::smallvec![0.0; self.drives.len()];
        self.inputs_into(phase, etas, &mut u);
        u
    }

    /// Every u_i into `u` (one per input; what each integrator stage asks, without a collection).
    #[inline]
    pub fn inputs_into(&self, phase: (f64, f64), etas: &[Vector2<f64>], u: &mut [f64]) {
        for (ui, d) in u.iter_mut().zip(self.drives.iter()) {
            *ui = d.value(phase, etas);
        }
    }
}

/// exp(-κ V S) e1 = (cos κV, sin κV) in lanes (κ per lane), with the sine that the scalar
/// path uses too (`lanes::trig::sin_cos`), so that both give the same bits.
#[inline(always)]
pub fn phase<R: crate::math::lanes::Real>(kappa: R, v: R) -> (R, R) {
    let (s, c) = crate::math::lanes::trig::sin_cos(kappa * v);
    (c, s)
}

/// The law (11a) for all inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct MinimumSeeking {
    /// γ, the gain of the averaged flow.
    pub gamma: f64,
    /// κ, the dither phase gain.
    pub kappa: f64,
    /// ε: the oscillators' true periods are T_i ε².
    pub epsilon: f64,
    /// The oscillators η_i on S1.
    pub oscillators: Vec<Oscillator>,
    /// How each input is driven.
    pub inputs: Vec<EsInput>,
}

impl MinimumSeeking {
    /// u_i(V, t).
    pub fn input(&self, i: usize, v: f64, t: f64) -> f64 {
        let etas: Vec<Vector2<f64>> = self.oscillators.iter().map(|o| o.eta(t)).collect();
        self.input_with(i, self.phase(v), &etas)
    }

    /// exp(-κ V S) e1 = (cos κV, sin κV): the measured value's part of (11a), the same for every
    /// input (computed once per evaluation of the law).
    pub fn phase(&self, v: f64) -> (f64, f64) {
        phase(self.kappa, v)
    }

    /// u_i given the phase of V and the oscillators' states η_k(t).
    pub fn input_with(&self, i: usize, phase: (f64, f64), etas: &[Vector2<f64>]) -> f64 {
        self.drive(i).value(phase, etas)
    }

    /// Input i with its constant part of (11a) worked out: the gain ε⁻¹ sqrt(4πγ / (T_i κ)).
    pub fn drive(&self, i: usize) -> Drive {
        match self.inputs[i] {
            EsInput::Constant(u) => Drive::Constant(u),
            EsInput::Dither { oscillator, quadrature } => {
                let osc = &self.oscillators[oscillator];
                let gain = (4.0 * std::f64::consts::PI * self.gamma / (osc.period * self.kappa)).sqrt() / self.epsilon;
                Drive::Dither { gain, oscillator, quadrature }
            }
        }
    }

    /// Every input's [`Drive`], worked out once for a run: the gains' square root and divisions
    /// would otherwise run at every integrator stage. Gives the values of `input_with`, bit for bit.
    pub fn drives(&self) -> Drives {
        Drives { drives: (0..self.inputs.len()).map(|i| self.drive(i)).collect() }
    }

    /// The shortest true oscillator period, which the solver step must resolve.
    pub fn fastest_period(&self) -> f64 {
        let mut p = self.oscillators.iter().map(Oscillator::true_period).fold(f64::INFINITY, f64::min);
        for input in &self.inputs {
            if let EsInput::Constant(u) = input {
                if *u != 0.0 {
                    p = p.min(2.0 * std::f64::consts::PI / u.abs());
                }
            }
        }
        p
    }
}

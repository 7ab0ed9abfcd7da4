//! Single-sided amplitude spectrum of a uniformly sampled signal.
//!
//! For samples xₙ, n = 0…N−1, at interval Δt, the mean is removed, an optional window
//! wₙ applied, and the real FFT Xₖ = Σₙ wₙ(xₙ − x̄) e^(−2πikn/N) taken (realfft). The
//! returned amplitudes are
//!
//! Aₖ = cₖ |Xₖ| / Σₙ wₙ,  cₖ = 2 for 0 < k < N/2, cₖ = 1 for k = 0 and k = N/2,
//!
//! so a sinusoid a·sin(2πf t) whose frequency is a bin frequency shows up as Aₖ = a
//! (with either window). Bins are in ascending frequency fₖ = k/(NΔt), k = 0…⌊N/2⌋;
//! the resolution is 1/(NΔt).

use crate::base::error::{Error, Result};
use crate::base::math;
use realfft::RealFftPlanner;
use std::fmt;
use std::str::FromStr;

/// Window applied before the transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Window {
    /// No window (the paper's figures).
    #[default]
    Rectangular,
    /// Hann window wₙ = sin²(πn/N), less leakage between peaks.
    Hann,
}

impl Window {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Window::Rectangular => "rect",
            Window::Hann => "hann",
        }
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Window {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rect" | "rectangular" | "none" => Ok(Window::Rectangular),
            "hann" | "hanning" => Ok(Window::Hann),
            _ => Err(Error::invalid(
                "spectrum_window",
                s,
                "expected rect or hann",
            )),
        }
    }
}

/// A spectral peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Bin frequency, Hz.
    pub frequency_hz: f64,
    /// Amplitude (units of the signal).
    pub amplitude: f64,
}

/// A single-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies fₖ = k/(NΔt), Hz, ascending from 0.
    pub frequencies: Vec<f64>,
    /// Amplitudes Aₖ.
    pub amplitudes: Vec<f64>,
}

impl Spectrum {
    /// Frequency resolution 1/(NΔt), Hz (0 for an empty spectrum).
    pub fn resolution(&self) -> f64 {
        self.frequencies.get(1).copied().unwrap_or(0.0)
    }

    /// Local maxima (excluding the 0 Hz bin) of at least `min_relative` times the
    /// largest amplitude, largest first, at most `max_count`.
    pub fn peaks(&self, max_count: usize, min_relative: f64) -> Vec<Peak> {
        let a = &self.amplitudes;
        let top = a.iter().skip(1).copied().fold(0.0, f64::max);
        if top <= 0.0 {
            return Vec::new();
        }
        let mut peaks: Vec<Peak> = (1..a.len())
            .filter(|&k| {
                let left = a[k - 1];
                let right = a.get(k + 1).copied().unwrap_or(f64::NEG_INFINITY);
                (k == 1 || a[k] > left) && a[k] >= right && a[k] >= min_relative * top
            })
            .map(|k| Peak {
                frequency_hz: self.frequencies[k],
                amplitude: a[k],
            })
            .collect();
        // Stable sort: equal amplitudes keep ascending frequency order.
        peaks.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
        peaks.truncate(max_count);
        peaks
    }

    /// The largest non-zero-frequency bin, if the signal is not constant.
    pub fn dominant(&self) -> Option<Peak> {
        let mut best: Option<Peak> = None;
        for k in 1..self.amplitudes.len() {
            let a = self.amplitudes[k];
            if a > 0.0 && best.is_none_or(|b| a > b.amplitude) {
                best = Some(Peak {
                    frequency_hz: self.frequencies[k],
                    amplitude: a,
                });
            }
        }
        best
    }
}

/// The amplitude spectrum of `samples` taken every `interval` seconds.
pub fn amplitude_spectrum(samples: &[f64], interval: f64, window: Window) -> Result<Spectrum> {
    let n = samples.len();
    if n < 2 {
        return Err(Error::out_of_range(
            "spectrum samples",
            n as f64,
            "need at least 2 samples",
        ));
    }
    crate::base::error::require_positive("sample interval", interval)?;
    let mean = samples.iter().sum::<f64>() / n as f64;
    let weights: Vec<f64> = match window {
        Window::Rectangular => vec![1.0; n],
        Window::Hann => (0..n)
            .map(|i| math::sin(std::f64::consts::PI * i as f64 / n as f64).powi(2))
            .collect(),
    };
    let gain: f64 = weights.iter().sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = samples
        .iter()
        .zip(&weights)
        .map(|(x, w)| (x - mean) * w)
        .collect();
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output)
        .map_err(|e| Error::invalid("spectrum", &e.to_string(), "internal FFT error"))?;
    let df = 1.0 / (n as f64 * interval);
    let last = n / 2;
    let amplitudes = output
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let factor = if k == 0 || (n % 2 == 0 && k == last) {
                1.0
            } else {
                2.0
            };
            factor * c.norm() / gain
        })
        .collect();
    let frequencies = (0..output.len()).map(|k| k as f64 * df).collect();
    Ok(Spectrum {
        frequencies,
        amplitudes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    /// The slow, obviously correct DFT, with the same normalisation.
    fn naive(samples: &[f64], window: Window) -> Vec<f64> {
        let n = samples.len();
        let mean = samples.iter().sum::<f64>() / n as f64;
        let w: Vec<f64> = (0..n)
            .map(|i| match window {
                Window::Rectangular => 1.0,
                Window::Hann => math::sin(PI * i as f64 / n as f64).powi(2),
            })
            .collect();
        let gain: f64 = w.iter().sum();
        (0..=n / 2)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, x) in samples.iter().enumerate() {
                    let ph = -2.0 * PI * (k * i) as f64 / n as f64;
                    re += (x - mean) * w[i] * math::cos(ph);
                    im += (x - mean) * w[i] * math::sin(ph);
                }
                let c = if k == 0 || (n % 2 == 0 && k == n / 2) {
                    1.0
                } else {
                    2.0
                };
                c * (re * re + im * im).sqrt() / gain
            })
            .collect()
    }

    /// Deterministic pseudo-random numbers in [−1, 1) (64-bit LCG, fixed seed).
    fn noise(n: usize, mut seed: u64) -> Vec<f64> {
        (0..n)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    #[test]
    fn fft_matches_naive_dft() {
        for (n, seed) in [(64, 1), (101, 2), (256, 3), (1000, 4)] {
            let x = noise(n, seed);
            for window in [Window::Rectangular, Window::Hann] {
                let fast = amplitude_spectrum(&x, 1e-3, window).unwrap();
                let slow = naive(&x, window);
                assert_eq!(fast.amplitudes.len(), slow.len());
                for (a, b) in fast.amplitudes.iter().zip(&slow) {
                    assert_relative_eq!(a, b, epsilon = 1e-12, max_relative = 1e-9);
                }
            }
        }
    }

    #[test]
    fn sinusoid_amplitude_and_frequency() {
        // 5 s at 1 kHz: bins every 0.2 Hz; 20 Hz and 314.2 Hz lie on bins.
        let dt = 1e-3;
        let x: Vec<f64> = (0..5000)
            .map(|i| {
                let t = i as f64 * dt;
                0.3 + 0.012 * math::sin(2.0 * PI * 20.0 * t)
                    + 0.004 * math::cos(2.0 * PI * 314.2 * t)
            })
            .collect();
        for window in [Window::Rectangular, Window::Hann] {
            let s = amplitude_spectrum(&x, dt, window).unwrap();
            assert_relative_eq!(s.resolution(), 0.2, max_relative = 1e-12);
            let peaks = s.peaks(5, 0.01);
            assert_relative_eq!(peaks[0].frequency_hz, 20.0, max_relative = 1e-12);
            assert_relative_eq!(peaks[0].amplitude, 0.012, max_relative = 1e-9);
            assert_relative_eq!(peaks[1].frequency_hz, 314.2, max_relative = 1e-12);
            assert_relative_eq!(peaks[1].amplitude, 0.004, max_relative = 1e-9);
            assert_eq!(s.dominant().unwrap().frequency_hz, peaks[0].frequency_hz);
            assert!(s.amplitudes[0] < 1e-12, "mean must be removed");
        }
    }

    #[test]
    fn constant_signal_has_no_peak() {
        let s = amplitude_spectrum(&[1.0; 64], 1e-3, Window::Hann).unwrap();
        assert!(s.dominant().is_none());
        assert!(s.peaks(3, 0.0).is_empty());
    }

    #[test]
    fn rejects_too_short_input() {
        assert!(amplitude_spectrum(&[1.0], 1e-3, Window::Rectangular).is_err());
        assert!(amplitude_spectrum(&[1.0, 2.0], 0.0, Window::Rectangular).is_err());
        assert!("blackman".parse::<Window>().is_err());
    }
}

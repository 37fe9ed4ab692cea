//! De-ringing found and proven: the least smoothing of a window family,
//! or Sloan's least-squares change of the coefficients, for which the
//! probe's radiance or irradiance is ≥ 0 over the whole sphere, with that
//! minimum bounded from below by branch and bound, not sampled
//! (docs/environment.md, "De-ringing"). `bound` proves minima, `search`
//! finds the window, `constrained` makes the constrained form.

mod bound;
mod constrained;
mod search;

use serde::Serialize;

use crate::brackets::{Window, WindowKind};
use crate::exact::degree_order;

pub use bound::{Minimum, certified_minimum};
pub use search::find_window;

pub(crate) use bound::target_values;
use bound::window_weights;
use search::CUTOFF_DENOMINATOR;

/// What must stay ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// The reconstructed radiance Σ L_lm·Y_lm.
    Radiance,
    /// The irradiance Σ Â_l·L_lm·Y_lm.
    Irradiance,
}

impl Target {
    /// The name in `auto:NAME`: the irradiance's is the irradiance path's.
    pub fn name(self) -> &'static str {
        match self {
            Target::Radiance => "radiance",
            Target::Irradiance => crate::Path::Irradiance.name(),
        }
    }
}

/// `--window`: a window, or `auto[:radiance|irradiance][:hann|lanczos|sinc4]`,
/// the largest cutoff of the family whose probe is proven ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowChoice {
    /// This window.
    Fixed(Window),
    /// Sloan's constrained form: the least-squares change of the
    /// coefficients for which `target` is proven ≥ 0 (`constrained`).
    Constrained {
        /// What stays ≥ 0.
        target: Target,
    },
    /// Found for the map.
    Auto {
        /// What stays ≥ 0 (irradiance by default).
        target: Target,
        /// The family whose cutoff is searched (sinc4 by default, as
        /// Filament's `windowSH`).
        family: WindowKind,
    },
}

impl WindowChoice {
    /// Reads `auto`, `auto:radiance`, `auto:irradiance:hann`, …,
    /// `constrained[:radiance|irradiance]`, or a window.
    pub fn parse(text: &str) -> Result<WindowChoice, String> {
        let mut parts = text.split(':');
        let constrained = match parts.next() {
            Some("auto") => false,
            Some("constrained") => true,
            _ => return Window::parse(text).map(WindowChoice::Fixed),
        };
        let (mut target, mut family) = (Target::Irradiance, WindowKind::Sinc4);
        for part in parts {
            match [Target::Radiance, Target::Irradiance]
                .into_iter()
                .find(|t| t.name() == part)
            {
                Some(named) => target = named,
                None => {
                    family = WindowKind::parse(part).filter(|_| !constrained).ok_or_else(|| {
                        format!(
                            "window '{}': expected auto[:radiance|irradiance][:hann|lanczos|sinc4] or constrained[:radiance|irradiance]",
                            crate::error::excerpt(text)
                        )
                    })?
                }
            }
        }
        Ok(if constrained {
            WindowChoice::Constrained { target }
        } else {
            WindowChoice::Auto { target, family }
        })
    }
}

/// The `family` of Sloan's constrained form.
pub(super) const LEAST_SQUARES: &str = "least squares";

/// What `--window auto` (or `constrained`) chose, and the minima it proved.
#[derive(Clone, Debug, Serialize)]
pub struct Deringing {
    /// What stays ≥ 0.
    pub target: Target,
    /// How: the window family searched, or `least squares`.
    pub family: &'static str,
    /// The window chosen, or `constrained`.
    pub window: String,
    /// Each channel's minimum of `target` without a window, and with it.
    pub before: [Minimum; 3],
    /// With the window chosen.
    pub after: [Minimum; 3],
    /// The share of each band's energy kept: w_l² for a window.
    pub kept_per_band: Vec<f64>,
}

impl Deringing {
    /// `auto`'s choice for `coefficients` (unwindowed), with its proof.
    pub fn choose(
        coefficients: &[[f64; 3]],
        target: Target,
        family: WindowKind,
    ) -> (Window, Deringing) {
        let window = find_window(coefficients, target, family);
        let bands = crate::exact::band_count(coefficients.len());
        let deringing = Deringing {
            target,
            family: family.name(),
            window: window.to_string(),
            before: certified_minimum(coefficients, Window::NONE, target),
            after: certified_minimum(coefficients, window, target),
            kept_per_band: window_weights(window, bands)
                .iter()
                .map(|w| w * w)
                .collect(),
        };
        (window, deringing)
    }

    /// Sloan's constrained form of `coefficients` (unwindowed): the new
    /// coefficients, with their proof.
    pub fn constrain(coefficients: &[[f64; 3]], target: Target) -> (Vec<[f64; 3]>, Deringing) {
        let constrained = constrained::constrain(coefficients, target);
        let bands = crate::exact::band_count(coefficients.len()) as usize;
        let energy = |c: &[[f64; 3]]| {
            let mut per_band = vec![0.0; bands];
            for (i, rgb) in c.iter().enumerate() {
                per_band[degree_order(i).0 as usize] += rgb.iter().map(|v| v * v).sum::<f64>();
            }
            per_band
        };
        let (before, after) = (energy(coefficients), energy(&constrained));
        let deringing = Deringing {
            target,
            family: LEAST_SQUARES,
            window: format!("constrained:{}", target.name()),
            before: certified_minimum(coefficients, Window::NONE, target),
            after: certified_minimum(&constrained, Window::NONE, target),
            kept_per_band: before
                .iter()
                .zip(&after)
                .map(|(b, a)| if *b > 0.0 { a / b } else { 1.0 })
                .collect(),
        };
        (constrained, deringing)
    }

    /// The report's lines: the window, and each channel's minima as
    /// shares of its peak, before and after.
    pub fn text(&self) -> String {
        let target = self.target.name();
        let mut out = format!(
            "window {} ({target}, {}): {}\n\n| channel | certified min before | sampled min before | certified min after | sampled min after |\n|---|---|---|---|---|\n",
            if self.family == LEAST_SQUARES {
                "constrained"
            } else {
                "auto"
            },
            self.family,
            if self.family == LEAST_SQUARES {
                format!("the least-squares change of the coefficients whose {target} is proven ≥ 0")
            } else {
                format!(
                    "{}, the largest cutoff whose {target} is proven ≥ 0 (to 1/{CUTOFF_DENOMINATOR} band)",
                    self.window
                )
            }
        );
        for (ch, (b, a)) in self.before.iter().zip(&self.after).enumerate() {
            let share = |v: f64, m: &Minimum| v / m.peak;
            out += &format!(
                "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} |\n",
                ["r", "g", "b"][ch],
                share(b.certified, b),
                share(b.sampled, b),
                share(a.certified, a),
                share(a.sampled, a)
            );
        }
        out += "\nMinima as shares of each channel's peak. Energy kept per band:";
        for kept in &self.kept_per_band {
            out += &format!(" {kept:.4}");
        }
        out + "\n\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_parse() {
        assert_eq!(
            WindowChoice::parse("auto").unwrap(),
            WindowChoice::Auto {
                target: Target::Irradiance,
                family: WindowKind::Sinc4
            }
        );
        assert_eq!(
            WindowChoice::parse("auto:radiance:hann").unwrap(),
            WindowChoice::Auto {
                target: Target::Radiance,
                family: WindowKind::Hann
            }
        );
        assert!(WindowChoice::parse("auto:brightness").is_err());
        assert_eq!(
            WindowChoice::parse("hann:9").unwrap(),
            WindowChoice::Fixed(Window::parse("hann:9").unwrap())
        );
        assert_eq!(
            WindowChoice::parse("constrained:radiance").unwrap(),
            WindowChoice::Constrained {
                target: Target::Radiance
            }
        );
        assert!(WindowChoice::parse("constrained:hann").is_err());
    }
}

//! The bench's curves: each series, a method's per-channel `shade` with its
//! diffuse term or the light list, and what it supports.

use serde::Serialize;

use crate::bands::Bands;
use crate::brackets::{ZhTable, ZonalKernel, y_l0_scale};
use crate::methods::Method;

/// How a series computes the diffuse term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Diffuse {
    /// √(4π)·T_0 from the product (Eq. 9).
    FromProduct,
    /// The classical 3-band irradiance map, Σ_{l<3} Â_l·L_lm·Y_lm(n).
    IrradianceMap,
}

/// One curve of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Series {
    /// A method's magenta `shade`, once per colour channel and light, with
    /// the diffuse term of `diffuse`: a per-channel engine.
    PerChannel { method: Method, diffuse: Diffuse },
    /// `shading_point` once per pixel, then `sphere_light` per light: RGB,
    /// with every product on the side shared by the lights and channels.
    Lights,
    /// Eq. 11's per-channel `shade` with the lobe of SHforHLSL's
    /// `ApproximateGGXAsL2ZH` (our rendition, [`fitted_ggx`]) for a GGX
    /// scene's α: 2 and 3 bands, as that fit has.
    FittedGgx,
}

/// SHforHLSL's fitted GGX lobe of roughness α as a zonal lobe: its per-band
/// scales k_0 = 1, k_1 = 1.667/(1.657 + α), k_2 = 1.561/(0.970 + α) − 0.600
/// (`ApproximateGGXAsL2ZH`; `ApproximateGGXAsL1ZH` is its first two) are the
/// Funk–Hecke factors of a lobe of unit integral, so f_l = √((2l+1)/4π)·k_l.
pub fn fitted_ggx(alpha: f64) -> ZonalKernel {
    let scales = [
        1.0,
        1.66711256633276 / (1.65715038133932 + alpha),
        1.56127990596116 / (0.96989757593282 + alpha) - 0.599972342361123,
    ];
    let coefficients = (0u32..)
        .zip(scales)
        .map(|(l, k)| y_l0_scale(l) * k)
        .collect();
    ZonalKernel::Zh(ZhTable::of(
        &format!("ApproximateGGXAsL2ZH({alpha})"),
        coefficients,
    ))
}

impl Series {
    /// The paper's traditional path: Eq. 5 for specular, the irradiance map for diffuse.
    pub const TRADITIONAL: Series = Series::PerChannel {
        method: Method::Eq5,
        diffuse: Diffuse::IrradianceMap,
    };

    /// Every method with diffuse from the product, [`Series::TRADITIONAL`],
    /// then the light list.
    pub fn all() -> Vec<Series> {
        Method::ALL
            .iter()
            .map(|&method| Series::product(method))
            .chain([Series::TRADITIONAL, Series::Lights, Series::FittedGgx])
            .collect()
    }

    pub fn product(method: Method) -> Series {
        Series::PerChannel {
            method,
            diffuse: Diffuse::FromProduct,
        }
    }

    /// The per-channel series' method.
    pub fn method(&self) -> Option<Method> {
        match self {
            Series::PerChannel { method, .. } => Some(*method),
            Series::FittedGgx => Some(Method::Eq11),
            Series::Lights => None,
        }
    }

    /// How the series computes D: the light list reads it from row 0 of K,
    /// which is Eq. 9's √(4π)·T_0.
    pub fn diffuse(&self) -> Diffuse {
        match self {
            Series::PerChannel { diffuse, .. } => *diffuse,
            Series::Lights | Series::FittedGgx => Diffuse::FromProduct,
        }
    }

    /// Whether the series runs at `bands`: its method's range, and the
    /// irradiance map reads the 9 coefficients of 3 bands.
    pub fn supports(&self, bands: Bands) -> bool {
        match self {
            Series::PerChannel { method, diffuse } => {
                let lowest = match diffuse {
                    Diffuse::FromProduct => 1,
                    Diffuse::IrradianceMap => 3,
                };
                (lowest..=method.max_bands()).contains(&bands.get())
            }
            Series::Lights => true,
            Series::FittedGgx => (2..=3).contains(&bands.get()),
        }
    }

    /// Whether the series shades a scene whose lobe is GGX (`ggx`) or
    /// Phong: the light list takes a Phong exponent, and the fitted lobe is GGX's.
    pub fn shades_lobe(&self, ggx: bool) -> bool {
        match self {
            Series::PerChannel { .. } => true,
            Series::Lights => !ggx,
            Series::FittedGgx => ggx,
        }
    }

    /// Whether the series shades through a visibility cone: Eq. 11 with the
    /// cone's cos-cap matrix and D from the product; the comparison
    /// methods, the irradiance map and the light list have no cone.
    pub fn takes_cone(&self) -> bool {
        matches!(
            self,
            Series::PerChannel {
                method: Method::Eq11 | Method::Eq11Rot,
                diffuse: Diffuse::FromProduct,
            }
        )
    }

    /// `eq5`, `eq11-rot`, …, `eq5+irrmap`, `lights` or `eq11+fitted-ggx`.
    pub fn name(&self) -> String {
        match self {
            Series::PerChannel {
                method,
                diffuse: Diffuse::FromProduct,
            } => method.name().to_string(),
            Series::PerChannel {
                method,
                diffuse: Diffuse::IrradianceMap,
            } => format!("{}+irrmap", method.name()),
            Series::Lights => "lights".to_string(),
            Series::FittedGgx => "eq11+fitted-ggx".to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_names() {
        assert_eq!(
            Series::product(Method::Eq10L3).name(),
            Method::Eq10L3.name()
        );
        assert_eq!(Series::TRADITIONAL.name(), "eq5+irrmap");
        assert_eq!(Series::Lights.name(), "lights");
        assert_eq!(Series::all().len(), Method::ALL.len() + 3);
    }

    #[test]
    fn the_fitted_lobe_has_unit_integral_and_the_fits_scales() {
        let ZonalKernel::Zh(table) = fitted_ggx(0.5) else {
            panic!("a zh table");
        };
        let f = table.coefficients();
        let norm = y_l0_scale;
        assert_eq!(f.len(), 3);
        assert!((f[0] - norm(0)).abs() < 1e-15);
        assert!((f[1] / norm(1) - 1.66711256633276 / 2.15715038133932).abs() < 1e-15);
        assert!(
            (f[2] / norm(2) - (1.56127990596116 / 1.46989757593282 - 0.599972342361123)).abs()
                < 1e-15
        );
    }
}

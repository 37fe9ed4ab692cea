//! The bench's curves: each series, a method's per-channel `shade` with its
//! diffuse term or the light list, and what it supports.

use serde::Serialize;

use crate::bands::Bands;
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
            .chain([Series::TRADITIONAL, Series::Lights])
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
            Series::Lights => None,
        }
    }

    /// How the series computes D: the light list reads it from row 0 of K,
    /// which is Eq. 9's √(4π)·T_0.
    pub fn diffuse(&self) -> Diffuse {
        match self {
            Series::PerChannel { diffuse, .. } => *diffuse,
            Series::Lights => Diffuse::FromProduct,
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

    /// `eq5`, `eq11-rot`, …, `eq5+irrmap`, or `lights`.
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
        assert_eq!(Series::all().len(), Method::ALL.len() + 2);
    }
}

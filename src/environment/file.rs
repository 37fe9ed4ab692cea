//! The probe file `shgen project` writes and scenes read (docs/environment.md,
//! "Probe files").

use serde::{Deserialize, Serialize};

use crate::brackets::{monomials, prescale_probe};
use crate::generate::Channels;

use super::deringing::Deringing;
use super::encoding::EncodingError;
use super::engine::EngineLayout;
use super::form::FormValues;
use super::map::Layout;
use super::project::Probe;

/// Where a probe came from.
#[derive(Clone, Debug, Serialize)]
pub struct Source {
    /// The map's file, as given.
    pub file: String,
    /// How its texels cover the sphere.
    pub layout: Layout,
    /// Its width in texels.
    pub width: usize,
    /// Its height in texels.
    pub height: usize,
}

#[derive(Serialize)]
struct ProbeFile<'a> {
    basis: &'static str,
    order: &'static str,
    channels: &'static str,
    window: String,
    source: &'a Source,
    #[serde(flatten)]
    probe: &'a Probe,
    prescaled_irradiance: Prescaled,
    /// The forms asked for (`shgen project --form`).
    #[serde(skip_serializing_if = "<[FormValues]>::is_empty")]
    forms: &'a [FormValues],
    /// The engines' layouts asked for (`shgen project --layout`).
    #[serde(skip_serializing_if = "<[LayoutValues]>::is_empty")]
    layouts: &'a [LayoutValues],
    /// The encodings asked for (`shgen project --encoding`).
    #[serde(skip_serializing_if = "<[EncodedValues]>::is_empty")]
    encodings: &'a [EncodedValues],
    /// What `--window auto` chose, and its proof.
    #[serde(skip_serializing_if = "Option::is_none")]
    deringing: Option<&'a Deringing>,
}

/// A probe in one encoding, as the probe file holds it.
#[derive(Clone, Debug, Serialize)]
pub struct EncodedValues {
    /// The encoding, its bytes and the error it adds.
    #[serde(flatten)]
    pub error: EncodingError,
    /// What the words hold.
    pub layout: &'static str,
    /// The words.
    pub words: Vec<u32>,
}

/// A probe in an engine's layout, as the probe file holds it.
#[derive(Clone, Debug, Serialize)]
pub struct LayoutValues {
    /// The layout.
    pub name: EngineLayout,
    /// The rows the engine stores (vec3s, or Unity's float4s), in f32.
    pub rows: Vec<Vec<f32>>,
}

/// b = P·L for `sh_irradiance_prescaled`: one [r, g, b] per monomial.
#[derive(Serialize)]
struct Prescaled {
    monomials: Vec<[u32; 3]>,
    coefficients: Vec<[f64; 3]>,
}

/// The probe as pretty JSON, ending in a newline, with its `forms`,
/// `layouts` and `encodings`.
pub fn probe_json(
    probe: &Probe,
    window: crate::Window,
    source: &Source,
    forms: &[FormValues],
    layouts: &[LayoutValues],
    encodings: &[EncodedValues],
    deringing: Option<&Deringing>,
) -> String {
    let bands = probe.bands.get();
    let file = ProbeFile {
        basis: "real orthonormal SH with the Condon-Shortley phase: Y_1,-1 = -0.4886 y, Y_10 = 0.4886 z, Y_11 = -0.4886 x",
        order: "ACN: coefficient i = l(l+1)+m",
        channels: Channels::Rgb.name(),
        window: window.to_string(),
        source,
        probe,
        prescaled_irradiance: Prescaled {
            monomials: monomials(bands),
            coefficients: prescale_probe(bands, &probe.coefficients),
        },
        forms,
        layouts,
        encodings,
        deringing,
    };
    serde_json::to_string_pretty(&file).expect("a probe serialises") + "\n"
}

/// The [r, g, b] coefficients of a probe file, or of a bare JSON array of them.
pub fn read_coefficients(text: &str) -> Result<Vec<[f64; 3]>, serde_json::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Written {
        Bare(Vec<[f64; 3]>),
        Probe { coefficients: Vec<[f64; 3]> },
    }
    serde_json::from_str(text).map(|written| match written {
        Written::Bare(c) | Written::Probe { coefficients: c } => c,
    })
}

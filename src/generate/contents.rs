//! What a request's module holds, and which channel forms it keeps.

use crate::bands::Bands;
use crate::brackets::ZonalKernel;
use crate::error::{Error, Result};
use crate::ir::{FunctionId, LightLoop, Module};
use crate::methods::Method;
use crate::methods::lights::LightSet;
use crate::methods::paths::Shading;

crate::vocabulary::vocabulary! {
    "channel set";
    /// The forms kept of each function that comes both per channel and in an
    /// RGB form (`<name>_rgb`, one vec3 per coefficient). A function with one
    /// form only, such as eval or the light-list functions, is always kept.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Channels {
        /// Both forms.
        Both = "both",
        /// The per-channel form, for engines that hold SH one channel at a
        /// time (Unity, Unreal).
        Scalar = "scalar",
        /// The RGB form, for engines that hold one RGB value per coefficient
        /// (Filament, three.js, Godot).
        Rgb = "rgb",
    }
}

// The vocabulary table takes no `#[default]` on a variant.
#[allow(clippy::derivable_impls)]
impl Default for Channels {
    fn default() -> Self {
        Channels::Both
    }
}

impl Channels {
    /// Whether `id`, a whole function of `module`, is kept.
    pub(super) fn keeps(self, id: FunctionId, module: &Module) -> bool {
        // A padded form goes with the form it pads.
        let id = id.unpadded();
        match self {
            Channels::Both => true,
            Channels::Scalar => !id.rgb,
            Channels::Rgb => id.rgb || module.function(id.rgb()).is_none(),
        }
    }
}

/// Which module a request generates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Contents {
    /// The include of every function: eval, dot, Eq. 9, the triple product
    /// and the functions of these methods, each supporting the band count,
    /// with the products by the zonal functions of `zonal`.
    Library {
        bands: Bands,
        methods: Vec<Method>,
        zonal: Vec<ZonalKernel>,
    },
    /// One `shade` for a path of Fig. 3 (what `shgen scene` decides too).
    Path(Shading),
    /// One RGB `shade` over a fixed set of lights, by the light-list
    /// functions (what `shgen scene` emits for lobe and environment lights).
    Lights(LightSet),
}

impl Contents {
    /// The library of `methods` at `bands`, or the first method that does
    /// not support that band count.
    pub fn library(bands: Bands, methods: &[Method]) -> Result<Contents> {
        if let Some(method) = methods.iter().find(|m| bands.get() > m.max_bands()) {
            return Err(Error::usage(format!(
                "method {} supports 1 to {} bands, got {bands}",
                method.name(),
                method.max_bands()
            )));
        }
        let mut methods = methods.to_vec();
        methods.sort();
        methods.dedup();
        Ok(Contents::Library {
            bands,
            methods,
            zonal: Vec::new(),
        })
    }

    /// [`Contents::library`] with the products by `zonal`'s functions.
    pub fn library_with_zonal(
        bands: Bands,
        methods: &[Method],
        zonal: &[ZonalKernel],
    ) -> Result<Contents> {
        let mut contents = Contents::library(bands, methods)?;
        if let Contents::Library { zonal: kernels, .. } = &mut contents {
            kernels.extend(zonal);
            kernels.sort();
            kernels.dedup();
        }
        Ok(contents)
    }

    /// The loop over light buffers that emission adds to the module.
    pub fn light_loop(&self) -> Option<&LightLoop> {
        match self {
            Contents::Lights(set) => set.light_loop(),
            Contents::Library { .. } | Contents::Path(_) => None,
        }
    }

    /// The band count of what is generated.
    pub fn bands(&self) -> Bands {
        match self {
            Contents::Library { bands, .. } => *bands,
            Contents::Path(shading) => shading.bands(),
            Contents::Lights(set) => set.bands(),
        }
    }
}

//! Builders that turn exact brackets into IR functions, one per operation.

mod eval;
mod irradiance;
pub mod lights;
mod low_order;
pub mod paths;
mod products;
pub mod registry;
mod rgb;
mod rotation;
mod splat;
mod triple;
mod zonal;

use crate::brackets::ZonalKernel;
use crate::ir::{Function, Module, Name};

pub use eval::{emit_eval, eval};
pub use irradiance::{
    diffuse_local, irradiance, irradiance_constants, irradiance_prescaled, prescale_irradiance,
};
pub use products::{diffuse_from_product, dot, mul_cos, mul_cos_eq5, mul_cos_eq10};
pub use rgb::{padded_form, rgb_form};
pub use rotation::{
    NORMAL_FRAME_ANGLES_WGSL, column_major, mul_cos_world, normal_frame_angles,
    normal_frame_angles_f64, rotate_direction, rotate_matrix, rotate_matrix_euler, rotate_to_world,
    rotate_zxzxz, rotation_blocks, signed_permutation_band, x90_band, zyz,
};
pub use splat::{band_block_floats, rotate_splat, splat_colour, splat_floats, splat_index};
pub use triple::{TripleProduct, triple};
pub use zonal::{cap_zh, phong_zh, windowed_cap_zh, windowed_phong_zh, zh_rotate};

/// The most bands of what is built on the Gaunt tensor Γ (the triple
/// product, Eq. 5, Eq. 10), whose non-zeros grow as about N⁵.
pub const TRIPLE_MAX_BANDS: u32 = 9;

crate::vocabulary::vocabulary! {
    "method";
    /// The ways to compute T = P_N[L·cos⁺].
    #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
    pub enum Method {
        /// Cosine projected to N bands around n, then the generic triple product.
        Eq5 = "eq5",
        /// Constant brackets Γ·Â_{l_j}, with Y(n) evaluated at run time.
        Eq10 = "eq10",
        /// Eq. 10 with the cosine limited to l_j < 3.
        Eq10L3 = "eq10-l3",
        /// The constant matrix K in the normal frame.
        Eq11 = "eq11",
        /// Eq. 11 for world-frame L, rotated into the normal frame by zxzxz.
        /// Takes (l, angles: vec4) with angles = `normal_frame_angles(n)`.
        Eq11Rot = "eq11-rot",
    }
}

impl Method {
    /// What an engine uses: Eq. 11, in the normal frame and with rotation.
    /// The others are comparison methods, emitted when asked for.
    pub const DEFAULT: [Method; 2] = [Method::Eq11, Method::Eq11Rot];

    /// The function that computes T.
    pub fn function(self) -> Name {
        match self {
            Method::Eq5 => Name::MulCosEq5,
            Method::Eq10 => Name::MulCosEq10,
            Method::Eq10L3 => Name::MulCosEq10L3,
            Method::Eq11 => Name::MulCos,
            Method::Eq11Rot => Name::MulCosWorld,
        }
    }

    /// The largest band count this method is generated for.
    pub fn max_bands(self) -> u32 {
        match self {
            Method::Eq11 | Method::Eq11Rot => crate::bands::MAX_BANDS,
            _ => TRIPLE_MAX_BANDS,
        }
    }

    /// Adds the method's functions (the registry's of its family) and what
    /// they call, unoptimised, to `module`.
    fn add_to(self, module: &mut Module, bands: u32) {
        for entry in registry::REGISTRY {
            if matches!(entry.family, registry::Family::Methods(of) if of.contains(&self)) {
                registry::add_with_callees(module, entry.name, bands);
            }
        }
    }
}

fn mul_cos_eq10_all(bands: u32) -> Function {
    mul_cos_eq10(bands, None)
}

fn mul_cos_eq10_l3(bands: u32) -> Function {
    mul_cos_eq10(bands, Some(3))
}

/// The include for `bands` bands: the registry's functions that the library
/// of `methods` holds ([`registry::Entry::in_library`]), in its dependency
/// order, unoptimised, then the RGB forms of those that have one, then the
/// padded form of each function that takes RGB SH.
pub fn library(bands: u32, methods: &[Method]) -> Module {
    library_with_zonal(bands, methods, &[])
}

/// [`library`] with the products by the zonal functions of `zonal`,
/// `mul_<kernel>` and `mul_<kernel>_world`, in both channel forms.
pub fn library_with_zonal(bands: u32, methods: &[Method], zonal: &[ZonalKernel]) -> Module {
    let mut module = Module::default();
    for entry in library_entries(bands, methods) {
        if entry.has_scalar_form() {
            registry::add_with_callees(&mut module, entry.name, bands);
        }
    }
    if !zonal.is_empty() {
        registry::add_with_callees(&mut module, Name::NormalFrameAngles, bands);
        registry::add_with_callees(&mut module, Name::RotateZxzxz, bands);
    }
    for &kernel in zonal {
        module.add(products::mul_zonal(kernel, bands));
        module.add(rotation::mul_zonal_world(kernel, bands));
    }
    for entry in library_entries(bands, methods) {
        if let Some(form) = rgb::form_of(entry, &module, bands) {
            for callee in form.callees().into_iter().filter(|callee| !callee.rgb) {
                registry::add_with_callees(&mut module, callee.name, bands);
            }
            module.add(form);
        }
    }
    let zonal_forms: Vec<Function> = zonal
        .iter()
        .flat_map(|&kernel| [Name::MulZonal(kernel), Name::MulZonalWorld(kernel)])
        .filter_map(|name| module.function(name).map(rgb_form))
        .collect();
    for form in zonal_forms {
        module.add(form);
    }
    let padded_forms: Vec<Function> = module.functions.iter().filter_map(padded_form).collect();
    for form in padded_forms {
        module.add(form);
    }
    module
}

/// The registry's entries that the library of `methods` at `bands` holds.
fn library_entries(
    bands: u32,
    methods: &[Method],
) -> impl Iterator<Item = &'static registry::Entry> {
    registry::REGISTRY
        .iter()
        .filter(move |entry| entry.in_library(bands, methods))
}

/// The run-time zonal helpers at `bands`, unoptimised: `cap_zh`, `phong_zh`
/// and `zh_rotate` with the `eval` it calls.
pub fn zonal_module(bands: u32) -> Module {
    registry::module_of(
        &[Name::Eval, Name::CapZh, Name::PhongZh, Name::ZhRotate],
        bands,
    )
}

/// The names of [`library`]'s functions and natives at `bands`, without
/// building them.
pub fn library_names(bands: u32, methods: &[Method]) -> Vec<Name> {
    library_entries(bands, methods)
        .map(|entry| entry.name)
        .collect()
}

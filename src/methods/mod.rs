//! Builders that turn exact brackets into IR functions, one per operation.

mod eval;
mod irradiance;
pub mod lights;
pub mod paths;
mod products;
mod rgb;
mod rotation;
mod triple;
mod zonal;

use crate::brackets::ZonalKernel;
use crate::ir::{Function, Module, Name};

pub use eval::{emit_eval, eval};
pub use irradiance::{
    diffuse_local, irradiance, irradiance_constants, irradiance_prescaled, prescale_irradiance,
};
pub use products::{diffuse_from_product, dot, mul_cos, mul_cos_eq5, mul_cos_eq10};
pub use rgb::rgb_form;
pub use rotation::{
    NORMAL_FRAME_ANGLES_WGSL, mul_cos_world, normal_frame_angles, normal_frame_angles_f64,
    rotate_direction, rotate_to_world, rotate_zxzxz, signed_permutation_band, x90_band,
};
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

    /// The builders of the method's function and everything it calls, by
    /// name, so that a module holding one already does not build it again.
    fn functions(self) -> &'static [(Name, Builder)] {
        match self {
            Method::Eq5 => &[(Name::Triple, triple), (Name::MulCosEq5, mul_cos_eq5)],
            Method::Eq10 => &[(Name::MulCosEq10, mul_cos_eq10_all)],
            Method::Eq10L3 => &[(Name::MulCosEq10L3, mul_cos_eq10_l3)],
            Method::Eq11 => &[(Name::MulCos, mul_cos)],
            Method::Eq11Rot => &[
                (Name::MulCos, mul_cos),
                (Name::RotateZxzxz, rotate_zxzxz),
                (Name::MulCosWorld, mul_cos_world),
            ],
        }
    }

    /// Adds the method's functions, unoptimised, to `module`.
    fn add_to(self, module: &mut Module, bands: u32) {
        for &(name, build) in self.functions() {
            module.add_with(name, || build(bands));
        }
    }
}

/// Builds one function at a band count.
pub(crate) type Builder = fn(u32) -> Function;

fn mul_cos_eq10_all(bands: u32) -> Function {
    mul_cos_eq10(bands, None)
}

fn mul_cos_eq10_l3(bands: u32) -> Function {
    mul_cos_eq10(bands, Some(3))
}

/// The include for `bands` bands: eval, dot, diffuse_from_product, and the
/// functions of `methods` (the triple product with eq5), in dependency
/// order, unoptimised. With eq11-rot come the ZH helpers and the light-list
/// functions of [`lights`]. The engine functions linear in SH
/// ([`RGB_FORMS`]) also come in their RGB form.
pub fn library(bands: u32, methods: &[Method]) -> Module {
    library_with_zonal(bands, methods, &[])
}

/// [`library`] with the products by the zonal functions of `zonal`,
/// `mul_<kernel>` and `mul_<kernel>_world`, in both channel forms.
pub fn library_with_zonal(bands: u32, methods: &[Method], zonal: &[ZonalKernel]) -> Module {
    let mut module = Module::default();
    for (name, build) in library_parts(methods) {
        module.add_with(name, || build(bands));
    }
    if methods.contains(&Method::Eq11Rot) || !zonal.is_empty() {
        module.add_native(rotation::normal_frame_angles());
    }
    if !zonal.is_empty() {
        module.add_with(Name::RotateZxzxz, || rotate_zxzxz(bands));
    }
    for &kernel in zonal {
        module.add(products::mul_zonal(kernel, bands));
        module.add(rotation::mul_zonal_world(kernel, bands));
    }
    let zonal_names = zonal
        .iter()
        .flat_map(|&kernel| [Name::MulZonal(kernel), Name::MulZonalWorld(kernel)]);
    let forms: Vec<Function> = RGB_FORMS
        .into_iter()
        .chain(zonal_names)
        .filter_map(|name| module.function(name).map(rgb_form))
        .collect();
    for form in forms {
        module.add(form);
    }
    module
}

/// The functions linear in an SH input that engines call on RGB
/// coefficients; the comparison methods (eq5, eq10, eq10-l3) have no RGB
/// form.
pub const RGB_FORMS: [Name; 8] = [
    Name::Dot,
    Name::DiffuseFromProduct,
    Name::PrescaleIrradiance,
    Name::IrradiancePrescaled,
    Name::MulCos,
    Name::RotateZxzxz,
    Name::MulCosWorld,
    Name::RotateToWorld,
];

/// The run-time zonal helpers at `bands`, unoptimised: `cap_zh`, `phong_zh`
/// and `zh_rotate` with the `eval` it calls.
pub fn zonal_module(bands: u32) -> Module {
    let mut module = Module::default();
    for f in [
        eval(bands),
        cap_zh(bands),
        phong_zh(bands),
        zh_rotate(bands),
    ] {
        module.add(f);
    }
    module
}

/// The names of [`library`]'s functions and natives, without building them.
pub fn library_names(methods: &[Method]) -> Vec<Name> {
    let mut names: Vec<Name> = library_parts(methods)
        .into_iter()
        .map(|(name, _)| name)
        .collect();
    if methods.contains(&Method::Eq11Rot) {
        names.push(Name::NormalFrameAngles);
    }
    names
}

/// The functions of [`library`] by name, in dependency order, each once.
fn library_parts(methods: &[Method]) -> Vec<(Name, Builder)> {
    let mut parts: Vec<(Name, Builder)> = vec![
        (Name::Eval, eval),
        (Name::Dot, dot),
        (Name::DiffuseFromProduct, diffuse_from_product),
        (Name::PrescaleIrradiance, prescale_irradiance),
        (Name::IrradiancePrescaled, irradiance_prescaled),
    ];
    for method in methods {
        let mut method_parts = method.functions().to_vec();
        if *method == Method::Eq11Rot {
            method_parts.extend(lights::parts());
        }
        for part in method_parts {
            if !parts.iter().any(|(name, _)| *name == part.0) {
                parts.push(part);
            }
        }
    }
    parts
}

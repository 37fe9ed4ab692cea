//! The function registry: every function shgen generates, one entry each,
//! with its name in shader code, its builder and its traits. [`Name`] is
//! made from this table, so that adding a function is one entry here: the
//! library's contents, the RGB forms, what validation dispatches and skips,
//! and what the bench and `shgen isa` build all derive from it.
//!
//! The table is in dependency order (every callee before its callers), the
//! order in which a library holds the functions and emits them.

use crate::brackets::ZonalKernel;
use crate::ir::{Function, Module, Native};

use super::Method;

/// Which libraries (`shgen emit` without `--path`) hold a function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Every library.
    Core,
    /// The library of any of these methods.
    Methods(&'static [Method]),
    /// The light-list functions, in the library of eq11-rot.
    Lights,
    /// Every library of at least this many bands: the low-order forms.
    From(u32),
    /// Every library of this many bands, inclusive: the splat functions,
    /// whose files hold degree 0 to 3.
    Within(u32, u32),
    /// No library: built by what calls it (a path's `shade` and what only
    /// a path takes, a zonal kernel's products).
    Elsewhere,
}

/// How a function is built.
#[derive(Clone, Copy)]
pub enum Build {
    /// At a band count.
    Bands(fn(u32) -> Function),
    /// A hand-written native.
    Native(fn() -> Native),
    /// By its caller ([`Family::Elsewhere`]).
    Caller,
}

/// Whether a function comes in an RGB form (`<name>_rgb`), and how.
#[derive(Clone, Copy)]
pub enum Rgb {
    /// None: per channel only.
    No,
    /// The function called once per channel on one vec3 per coefficient of
    /// its first SH parameter ([`super::rgb_form`]).
    PerChannel,
    /// As `PerChannel`, with the SH parameters named here RGB too.
    PerChannelAlso(&'static [&'static str]),
    /// Per channel, with the SH input (`Input`) or the array result
    /// (`Output`) packed four floats to a vec4.
    Packed(Packing),
    /// A builder of its own: channels that share work (a luminance axis, a
    /// direction of all channels).
    Own(fn(u32) -> Function),
    /// Only an RGB form, by this builder: there is no per-channel function.
    Only(fn(u32) -> Function),
}

/// Which side of a packed RGB form is packed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Packing {
    Input,
    Output,
}

/// One function of the registry.
#[derive(Clone, Copy)]
pub struct Entry {
    pub name: Name,
    /// Its name in shader code, before the prefix.
    pub text: &'static str,
    pub family: Family,
    pub build: Build,
    pub rgb: Rgb,
}

impl Entry {
    /// Whether the library of `methods` at `bands` holds it.
    pub fn in_library(&self, bands: u32, methods: &[Method]) -> bool {
        match self.family {
            Family::Core => true,
            Family::Methods(of) => of.iter().any(|m| methods.contains(m)),
            Family::Lights => methods.contains(&Method::Eq11Rot),
            Family::From(least) => bands >= least,
            Family::Within(least, most) => (least..=most).contains(&bands),
            Family::Elsewhere => false,
        }
    }

    /// Whether it has a per-channel function (all but [`Rgb::Only`]).
    pub fn has_scalar_form(&self) -> bool {
        !matches!(self.rgb, Rgb::Only(_))
    }

    /// Whether it has an RGB form.
    pub fn has_rgb_form(&self) -> bool {
        !matches!(self.rgb, Rgb::No)
    }
}

macro_rules! registry {
    ($(
        $(#[doc = $doc:literal])*
        $variant:ident = $text:literal, $family:expr, $build:expr, $rgb:expr;
    )*) => {
        /// Every function shgen generates: an identity, not a string. Each
        /// name in shader code is the registry's `text`; the emitter puts
        /// the prefix before it.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Name {
            $( $(#[doc = $doc])* $variant, )*
            /// Eq. 11 for a zonal function f: K^f·L in the normal frame.
            MulZonal(ZonalKernel),
            /// K^f·L for a world-frame L.
            MulZonalWorld(ZonalKernel),
        }

        /// The registry, in dependency order.
        pub const REGISTRY: &[Entry] = &[
            $( Entry { name: Name::$variant, text: $text, family: $family, build: $build, rgb: $rgb }, )*
        ];
    };
}

use super::{eval, irradiance, lights, low_order, products, rotation, splat, triple, zonal};
use Build::{Bands, Caller};
use Family::{Core, Elsewhere, From, Lights, Methods, Within};
use Rgb::{No, PerChannel};

const EQ11_AND_ROT: &[Method] = &[Method::Eq11, Method::Eq11Rot];
const ROT: &[Method] = &[Method::Eq11Rot];

registry! {
    /// Y_i(d).
    Eval = "eval", Core, Bands(eval::eval), No;
    /// Σ a_i b_i (Eq. 4).
    Dot = "dot", Core, Bands(products::dot), PerChannel;
    /// √(4π)·t_0 (Eq. 9).
    DiffuseFromProduct = "diffuse_from_product", Core, Bands(products::diffuse_from_product), PerChannel;
    /// A probe's pre-scaled irradiance coefficients, once per probe.
    PrescaleIrradiance = "prescale_irradiance", Core, Bands(irradiance::prescale_irradiance), Rgb::Packed(Packing::Output);
    /// E(n)/π from pre-scaled coefficients: raw polynomials in n.
    IrradiancePrescaled = "irradiance_prescaled", Core, Bands(irradiance::irradiance_prescaled), Rgb::Packed(Packing::Input);
    /// The truncated triple product (Eq. 5).
    Triple = "triple", Methods(&[Method::Eq5]), Bands(triple::triple), No;
    /// The cosine projected around n, then the triple product.
    MulCosEq5 = "mul_cos_eq5", Methods(&[Method::Eq5]), Bands(products::mul_cos_eq5), No;
    /// Eq. 10.
    MulCosEq10 = "mul_cos_eq10", Methods(&[Method::Eq10]), Bands(super::mul_cos_eq10_all), No;
    /// Eq. 10 with l_j < 3.
    MulCosEq10L3 = "mul_cos_eq10_l3", Methods(&[Method::Eq10L3]), Bands(super::mul_cos_eq10_l3), No;
    /// Eq. 11: K·L in the normal frame.
    MulCos = "mul_cos", Methods(EQ11_AND_ROT), Bands(products::mul_cos), PerChannel;
    /// zxzxz rotation of a world-frame SH vector into the normal frame.
    RotateZxzxz = "rotate_zxzxz", Methods(ROT), Bands(rotation::rotate_zxzxz), PerChannel;
    /// Eq. 11 for a world-frame L.
    MulCosWorld = "mul_cos_world", Methods(ROT), Bands(rotation::mul_cos_world), PerChannel;
    /// The angles of the rotation that takes n to +z (a native).
    NormalFrameAngles = "normal_frame_angles", Methods(ROT), Build::Native(rotation::normal_frame_angles), No;
    /// A direction rotated into the normal frame.
    RotateDirection = "rotate_direction", Lights, Bands(|_| rotation::rotate_direction()), No;
    /// The ZH of a spherical cap.
    CapZh = "cap_zh", Lights, Bands(zonal::cap_zh), No;
    /// The ZH of a normalised Phong lobe.
    PhongZh = "phong_zh", Lights, Bands(zonal::phong_zh), No;
    /// A zonal vector rotated to a direction.
    ZhRotate = "zh_rotate", Lights, Bands(zonal::zh_rotate), No;
    /// SH coefficients rotated from the normal frame back to the world frame.
    RotateToWorld = "rotate_to_world", Lights, Bands(rotation::rotate_to_world), PerChannel;
    /// What a shading point holds for every light: G = K·F_N, albedo/π, angles.
    ShadingPoint = "shading_point", Lights, Bands(lights::shading_point), No;
    /// RGB radiance from a spherical light at a shading point.
    SphereLight = "sphere_light", Lights, Bands(lights::sphere_light), No;
    /// RGB radiance from a directional light at a shading point.
    DirectionalLight = "directional_light", Lights, Bands(lights::directional_light), No;
    /// RGB radiance from an RGB SH environment in the world frame.
    EnvironmentLight = "environment_light", Lights, Bands(lights::environment_light), No;
    /// One spherical light from (n, r, s, albedo, specular): point and light.
    ShadeSphereLight = "shade_sphere_light", Lights, Bands(lights::shade_sphere_light), No;
    /// One directional light from (n, r, s, albedo, specular).
    ShadeDirectionalLight = "shade_directional_light", Lights, Bands(lights::shade_directional_light), No;
    /// An RGB SH environment from (n, r, s, albedo, specular).
    ShadeEnvironment = "shade_environment", Lights, Bands(lights::shade_environment), No;
    /// E(n) from world-frame L.
    Irradiance = "irradiance", Core, Bands(irradiance::irradiance), PerChannel;
    /// The SH function at a direction.
    Evaluate = "evaluate", Core, Bands(low_order::evaluate), Rgb::Own(low_order::evaluate_rgb);
    /// a + t·(b − a).
    Lerp = "lerp", Core, Bands(low_order::lerp), Rgb::PerChannelAlso(&["b"]);
    /// L convolved with the clamped cosine: the SH of E.
    ConvolveCos = "convolve_cos", Core, Bands(low_order::convolve_cos), PerChannel;
    /// L0 and L1 of an SH: its first four coefficients.
    L1Form = "l1_form", From(3), Bands(low_order::l1_form), PerChannel;
    /// Geomerics' non-linear L1 irradiance.
    GeomericsIrradiance = "geomerics_irradiance", From(2), Bands(low_order::geomerics_irradiance), PerChannel;
    /// A probe's pre-scaled Geomerics form, once per probe.
    PrescaleGeomerics = "prescale_geomerics", From(2), Bands(low_order::prescale_geomerics), PerChannel;
    /// Geomerics' irradiance from the pre-scaled form.
    GeomericsIrradiancePrescaled = "geomerics_irradiance_prescaled", From(2), Bands(low_order::geomerics_irradiance_prescaled), PerChannel;
    /// ZH3 of a probe about its own L1 axis.
    Zh3Project = "zh3_project", From(3), Bands(low_order::zh3_project), PerChannel;
    /// ZH3 of an RGB probe about its luminance L1 axis (RGB only).
    Zh3LuminanceProject = "zh3_luminance_project", From(3), Caller, Rgb::Only(low_order::zh3_luminance_project);
    /// The irradiance of a ZH3 probe about its own L1 axis.
    Zh3Irradiance = "zh3_irradiance", From(2), Bands(low_order::zh3_irradiance), PerChannel;
    /// The irradiance of an RGB ZH3 probe about its luminance axis (RGB only).
    Zh3LuminanceIrradiance = "zh3_luminance_irradiance", From(2), Caller, Rgb::Only(low_order::zh3_luminance_irradiance);
    /// The irradiance of L1 with its zonal L2 hallucinated.
    Zh3HallucinateIrradiance = "zh3_hallucinate_irradiance", From(2), Bands(low_order::zh3_hallucinate_irradiance), Rgb::Own(low_order::zh3_hallucinate_irradiance_rgb);
    /// The optimal linear direction of a probe.
    DominantDirection = "dominant_direction", From(2), Bands(low_order::dominant_direction), Rgb::Own(low_order::dominant_direction_rgb);
    /// The colour of the directional light that best fits a probe's L1.
    DominantColour = "dominant_colour", From(2), Bands(low_order::dominant_colour), PerChannel;
    /// The specular term of a probe's dominant light.
    DominantSpecular = "dominant_specular", From(2), Bands(low_order::dominant_specular), Rgb::Own(low_order::dominant_specular_rgb);
    /// SH coefficients turned by a rotation matrix.
    RotateMatrix = "rotate_matrix", Core, Bands(rotation::rotate_matrix), PerChannel;
    /// The same by Euler angles extracted in the textbook way: what
    /// `rotate_matrix` is counted against.
    RotateMatrixEuler = "rotate_matrix_euler", Elsewhere, Bands(rotation::rotate_matrix_euler), No;
    /// A Gaussian splat's view-dependent colour, as the 3DGS rasteriser computes it.
    SplatColour = "splat_colour", Within(1, 4), Bands(splat::splat_colour), No;
    /// A splat's SH turned by one rotation's band blocks: the bulk kernel's
    /// work (from 2 bands: band 0 does not turn).
    RotateSplat = "rotate_splat", Within(2, 4), Bands(splat::rotate_splat), No;
    /// The band blocks `rotate_splat` takes, built from a rotation matrix.
    RotationBlocks = "rotation_blocks", Within(2, 4), Bands(rotation::rotation_blocks), No;
    /// Row 0 of K: the diffuse term in the normal frame.
    DiffuseLocal = "diffuse_local", Elsewhere, Bands(irradiance::diffuse_local), No;
    /// The one top-level function of a path's module.
    Shade = "shade", Elsewhere, Caller, No;
}

/// The entry of `name`: every name but the zonal kernels' has one.
pub fn entry(name: Name) -> Option<&'static Entry> {
    REGISTRY.iter().find(|e| e.name == name)
}

impl Name {
    /// The name in shader code, before the prefix, of a name with an entry.
    pub(crate) fn text(self) -> &'static str {
        entry(self).map_or("", |e| e.text)
    }
}

/// `name`'s function at `bands`, unoptimised, in `module` with everything
/// it calls, callees first; nothing already there is built again.
pub fn add_with_callees(module: &mut Module, name: Name, bands: u32) {
    if module.function(name).is_some() || module.native(name).is_some() {
        return;
    }
    let entry = entry(name).unwrap_or_else(|| panic!("{name:?} has no entry"));
    match entry.build {
        Build::Native(build) => module.add_native(build()),
        Build::Bands(build) => {
            let function = build(bands);
            for callee in function.callees() {
                add_with_callees(module, callee.name, bands);
            }
            module.add(function);
        }
        Build::Caller => panic!("{name:?} is built by its caller"),
    }
}

/// The RGB form of `name` at `bands` in `module`, with what it calls.
pub fn add_rgb_with_callees(module: &mut Module, name: Name, bands: u32) {
    let id = crate::ir::FunctionId::from(name).rgb();
    if module.function(id).is_some() {
        return;
    }
    let entry = entry(name).unwrap_or_else(|| panic!("{name:?} has no entry"));
    if entry.has_scalar_form() {
        add_with_callees(module, name, bands);
    }
    let form = super::rgb::form_of(entry, module, bands)
        .unwrap_or_else(|| panic!("{name:?} has no RGB form"));
    for callee in form.callees() {
        match callee.rgb {
            false => add_with_callees(module, callee.name, bands),
            true => add_rgb_with_callees(module, callee.name, bands),
        }
    }
    module.add(form);
}

/// The module of `roots` at `bands` and everything they call.
pub fn module_of(roots: &[Name], bands: u32) -> Module {
    let mut module = Module::default();
    for &root in roots {
        add_with_callees(&mut module, root, bands);
    }
    module
}

//! The shading paths of the paper's Fig. 3, each one top-level function
//! `shade` returning the outgoing radiance L_o = ρ_d/π·D + k_s·S of one
//! colour channel (call it once per channel, or pass each channel's
//! coefficients separately).
//!
//! Common inputs: `r` is the unit reflection of the view direction about the
//! normal, `s` the Phong exponent, `albedo` ρ_d and `specular` the weight k_s.
//! The specular lobe is F = P_N[(s+1)/(2π)·max(0, r·ω)^s], built at run time
//! by `zh_rotate(phong_zh(s), r)`; S = Σ_k T_k F_k and, by Eq. 9,
//! D = √(4π)·T_0, where T is the product of everything but the lobe.
//! Arrays hold K = N² coefficients in ACN order; n and r are unit vectors
//! and s > −1.
//!
//! On prt and cos-light, T is P_N[L·V·cos⁺] (the triple product of the two
//! packed inputs), and Eq. 9 gives the double product exactly, one multiply
//! instead of K: √(4π)·(a ⊗ b)_0 = Σ_i a_i·b_i since Γ_ij0 = δ_ij/√(4π).
//!
//! | path | `shade` parameters | T |
//! |---|---|---|
//! | `magenta` | `l, n, r, s, albedo, specular` (`l, r, …` for eq11) | method(L, n) |
//! | `prt` | `l, t_vis, r, s, albedo, specular` | L ⊗ t_vis, t_vis = P_N[V·cos⁺] |
//! | `cos-light` | `t, v, r, s, albedo, specular` | t ⊗ V, t = P_N[L·cos⁺] |
//! | `general` | `l, v, n, r, s, albedo, specular` (`l, v, r, …` for eq11) | method(L ⊗ V, n) |
//! | `transfer` | `t, r, s, albedo, specular` | t = P_N[L·cos⁺] precomputed, no visibility |
//! | `irradiance` | `l, n, albedo` (`l, albedo` for eq11) | none: ρ_d/π·E(n), diffuse only |
//!
//! [`Terms`] drops the diffuse or the specular term with its inputs: without
//! the specular term, prt and cos-light need no product, D = a·b.
//!
//! Frames: with eq11-rot, `l` (and `v`) and `r` are in the world frame, and
//! `shade` rotates both into the normal frame of n. With eq11 everything is
//! already in the normal frame (n = +z, so there is no `n`). With eq5, eq10
//! and eq10-l3 everything is in the world frame. For prt and cos-light all
//! inputs share whatever frame the precomputation used.

use serde::Serialize;

use crate::bands::{Bands, MAX_BANDS};
use crate::brackets::{Window, ZonalKernel};
use crate::error::{Error, Result};
use crate::exact::Cut;
use crate::ir::{FunctionId, Module, Name};

use super::irradiance::{diffuse_local, irradiance};
use super::products::mul_zonal;
use super::rgb::per_channel;
use super::rotation::{mul_zonal_world, normal_frame_angles, rotate_direction, rotate_to_world};
use super::zonal::{phong_zh, zh_rotate};
use super::{Method, TRIPLE_MAX_BANDS, dot, eval, triple};

mod shade;

use shade::{has_rgb_shade, shade, shade_rgb};

crate::vocabulary::vocabulary! {
    "path";
    /// A path of Fig. 3: which functions are separate SH inputs at run time.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
    pub enum Path {
        /// The paper's evaluation path: L and cos separate, no visibility.
        Magenta = "magenta",
        /// Traditional PRT: the cosine packed with the visibility per vertex.
        Prt = "prt",
        /// The cosine packed with the light; visibility separate (dynamic).
        CosLight = "cos-light",
        /// L, V and cos all separate.
        General = "general",
        /// The cosine packed with the light and no visibility: T precomputed.
        Transfer = "transfer",
        /// The diffuse term alone, E(n) from row 0 of K (Ramamoorthi & Hanrahan at 3 bands).
        Irradiance = "irradiance",
    }
}

// The vocabulary table takes no `#[default]` on a variant.
#[allow(clippy::derivable_impls)]
impl Default for Path {
    fn default() -> Self {
        Path::Magenta
    }
}

/// The terms of L_o = ρ_d/π·D + k_s·S that `shade` computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Terms {
    /// albedo/π·D, from the product (Eq. 9).
    pub diffuse: bool,
    /// specular·S, the lobe against the product.
    pub specular: bool,
}

impl Terms {
    /// L_o = albedo/π·D + specular·S.
    pub const BOTH: Terms = Terms {
        diffuse: true,
        specular: true,
    };

    /// The diffuse term alone.
    pub const DIFFUSE: Terms = Terms {
        diffuse: true,
        specular: false,
    };

    /// The specular term alone.
    pub const SPECULAR: Terms = Terms {
        diffuse: false,
        specular: true,
    };

    /// The `--terms` value.
    pub fn names(self) -> &'static str {
        match (self.diffuse, self.specular) {
            (true, true) => "diffuse,specular",
            (true, false) => "diffuse",
            _ => "specular",
        }
    }

    /// L_o in the names of `shade`'s inputs.
    pub fn radiance(self) -> &'static str {
        match (self.diffuse, self.specular) {
            (true, true) => "albedo/π·D + specular·S",
            (true, false) => "albedo/π·D",
            _ => "specular·S",
        }
    }
}

impl Path {
    /// The method used when none is given: eq11-rot for the paths that
    /// multiply by the cosine at run time (world-frame input, exact cosine,
    /// the fewest operations of the world-frame methods), none for the others.
    /// Irradiance takes eq11 alone, for L in the normal frame.
    pub fn default_method(self) -> Option<Method> {
        match self {
            Path::Magenta | Path::General => Some(Method::Eq11Rot),
            Path::Prt | Path::CosLight | Path::Transfer | Path::Irradiance => None,
        }
    }

    /// The most bands of this path with `method`.
    pub fn max_bands(self, method: Option<Method>) -> u32 {
        match (self, method) {
            (Path::Magenta | Path::Irradiance, Some(m)) => m.max_bands(),
            (Path::General, Some(m)) => m.max_bands().min(TRIPLE_MAX_BANDS),
            (Path::Transfer | Path::Irradiance, None) => MAX_BANDS,
            _ => TRIPLE_MAX_BANDS,
        }
    }

    /// The terms its `shade` computes unless told: the diffuse term alone
    /// for irradiance, both for every other path.
    pub fn default_terms(self) -> Terms {
        match self {
            Path::Irradiance => Terms::DIFFUSE,
            _ => Terms::BOTH,
        }
    }

    /// Whether this path runs at `bands` with its default method.
    pub fn supports(self, bands: Bands) -> bool {
        bands.get() <= self.max_bands(self.default_method())
    }
}

/// A path with its method and terms, checked to exist at a band count:
/// what a path's module is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shading {
    bands: Bands,
    path: Path,
    method: Option<Method>,
    terms: Terms,
    /// What the light is multiplied by: the clamped cosine, or the cosine
    /// through a visibility cone.
    kernel: ZonalKernel,
    /// The specular lobe about r: none for the normalised Phong lobe of the
    /// exponent `s`, a parameter; else a fixed zonal lobe (`ggx:ALPHA`, a
    /// `zh` table) and the window on it, its f_l·w_l constants and no `s`.
    lobe: Option<(ZonalKernel, Window)>,
}

impl Shading {
    /// `path` at `bands` with `method` (none: [`Path::default_method`]),
    /// computing `terms`, or why that combination does not exist.
    /// Irradiance computes the diffuse term alone ([`Path::default_terms`]).
    pub fn new(bands: Bands, path: Path, method: Option<Method>, terms: Terms) -> Result<Shading> {
        let method = match (path, path.default_method(), method) {
            (Path::Irradiance, _, Some(Method::Eq11)) => Some(Method::Eq11),
            (Path::Irradiance, _, Some(m)) => {
                return Err(Error::usage(format!(
                    "path irradiance takes no method or eq11 (L in the normal frame), got {}",
                    m.name()
                )));
            }
            (_, None, Some(m)) => {
                return Err(Error::usage(format!(
                    "path {} takes no method, got {}",
                    path.name(),
                    m.name()
                )));
            }
            (_, default, given) => given.or(default),
        };
        let high = path.max_bands(method);
        if bands.get() > high {
            let with = method.map_or(String::new(), |m| format!(" with method {}", m.name()));
            return Err(Error::usage(format!(
                "path {}{with} supports 1 to {high} bands, got {bands}",
                path.name()
            )));
        }
        if !terms.diffuse && !terms.specular {
            return Err(Error::usage(format!(
                "{} needs the diffuse or the specular term",
                Name::Shade
            )));
        }
        if path == Path::Irradiance && terms.specular {
            return Err(Error::usage(
                "path irradiance computes the diffuse term alone: --terms specular does not apply",
            ));
        }
        Ok(Shading {
            bands,
            path,
            method,
            terms,
            kernel: ZonalKernel::Cos,
            lobe: None,
        })
    }

    /// The specular term with the fixed zonal lobe `lobe` about r in place
    /// of the Phong lobe, each f_l scaled by `window`'s w_l: `shade` takes
    /// no exponent.
    pub fn with_lobe(self, lobe: ZonalKernel, window: Window) -> Result<Shading> {
        if !self.terms.specular {
            return Err(Error::usage(format!(
                "the specular lobe {lobe} needs the specular term, which this shading does not compute"
            )));
        }
        Ok(Shading {
            lobe: Some((lobe, window)),
            ..self
        })
    }

    /// The fixed specular lobe and its window, if any (none: Phong of the
    /// exponent `s`).
    pub fn lobe(self) -> Option<(ZonalKernel, Window)> {
        self.lobe
    }

    /// The magenta path with visibility a cone of half-angle acos `cone`
    /// around the normal: T = K^f·L for f = cos⁺·[z ≥ cone] (`cos-cap`), D
    /// from T_0 by Eq. 9 and S = ⟨T, F⟩ as for the cosine. No cone leaves
    /// the shading as it is.
    pub fn with_cone(self, cone: Option<Cut>) -> Result<Shading> {
        let Some(cone) = cone else {
            return Ok(self);
        };
        let kernel = ZonalKernel::parse(&format!("cos-cap:{cone}")).map_err(Error::usage)?;
        if self.path != Path::Magenta
            || !matches!(self.method, Some(Method::Eq11 | Method::Eq11Rot))
        {
            return Err(Error::usage(
                "a visibility cone is for the magenta path with eq11 or eq11-rot",
            ));
        }
        Ok(Shading { kernel, ..self })
    }

    /// The function the light is multiplied by.
    pub fn kernel(self) -> ZonalKernel {
        self.kernel
    }

    /// Bands as a count, path, method, terms and kernel.
    fn parts(self) -> (u32, Path, Option<Method>, Terms, ZonalKernel) {
        (
            self.bands.get(),
            self.path,
            self.method,
            self.terms,
            self.kernel,
        )
    }

    /// The function that forms T, if the path forms it at run time.
    pub fn product(self) -> Option<Name> {
        let (local, world) = products(self.kernel);
        self.method.map(|method| match method {
            Method::Eq11 => local,
            Method::Eq11Rot => world,
            other => other.function(),
        })
    }

    /// The band count.
    pub fn bands(self) -> Bands {
        self.bands
    }

    /// The Fig. 3 path.
    pub fn path(self) -> Path {
        self.path
    }

    /// The method, after the path's default.
    pub fn method(self) -> Option<Method> {
        self.method
    }

    /// The terms of L_o it computes.
    pub fn terms(self) -> Terms {
        self.terms
    }

    /// Whether its module holds the function `name` that a request may
    /// substitute: the triple product, or the ZH of the lobe (`phong_zh`).
    pub fn holds(self, name: Name) -> bool {
        match name {
            Name::Triple => takes_triple(self.path, self.method, self.terms),
            Name::PhongZh => self.terms.specular && self.lobe.is_none(),
            _ => false,
        }
    }

    /// The module: `shade` and exactly the functions it reaches, unoptimised.
    pub fn module(self) -> Module {
        let Shading {
            bands,
            path,
            method,
            terms,
            kernel,
            lobe,
        } = self;
        let bands = bands.get();
        // What `shade` calls, in dependency order; reachable_from drops the rest.
        let mut module = Module::default();
        module.add(eval(bands));
        module.add(dot(bands));
        if terms.specular {
            if lobe.is_none() {
                module.add(phong_zh(bands));
            }
            module.add(zh_rotate(bands));
        }
        if takes_triple(path, method, terms) {
            module.add(triple(bands));
        }
        match (path, method) {
            (Path::Irradiance, Some(_)) => module.add(diffuse_local(bands)),
            (Path::Irradiance, None) => module.add(irradiance(bands)),
            (_, Some(method)) => method.add_to(&mut module, bands),
            (_, None) => {}
        }
        if kernel != ZonalKernel::Cos {
            module.add(mul_zonal(kernel, bands));
            if method == Some(Method::Eq11Rot) {
                module.add(mul_zonal_world(kernel, bands));
            }
        }
        if method == Some(Method::Eq11Rot) {
            module.add_native(normal_frame_angles());
            module.add(rotate_direction());
            module.add(rotate_to_world(bands));
            // shade_rgb rotates row 0 of K to n.
            module.add(zh_rotate(bands));
        }
        let shade = shade(self);
        let rgb = has_rgb_shade(method).then(|| shade_rgb(self));
        module.add(shade);
        let mut roots = vec![FunctionId::from(Name::Shade)];
        if let Some(rgb) = rgb {
            roots.push(rgb.id);
            module.add(rgb);
        }
        module.reachable_from(&roots)
    }

    /// [`Shading::module`] with `shade_rgb` computed the old way, `shade`
    /// once per colour channel: what validation holds `shade_rgb` to.
    pub fn reference_module(self) -> Module {
        let mut module = self.module();
        let rgb = FunctionId::from(Name::Shade).rgb();
        if let Some(position) = module.functions.iter().position(|f| f.id == rgb) {
            let shade = module
                .function(Name::Shade)
                .expect("a path has its shading function");
            module.functions[position] = per_channel(shade, &["albedo"]);
        }
        module
    }
}

/// Whether `shade` forms the product L·V (or L·t_vis, t·v): not when a
/// precomputed path without a method needs only the diffuse term, D = a·b.
fn takes_triple(path: Path, method: Option<Method>, terms: Terms) -> bool {
    matches!(path, Path::Prt | Path::CosLight | Path::General)
        && (method.is_some() || terms.specular)
}

/// The product by `kernel` in the normal frame, and for world-frame L.
fn products(kernel: ZonalKernel) -> (Name, Name) {
    match kernel {
        ZonalKernel::Cos => (Name::MulCos, Name::MulCosWorld),
        kernel => (Name::MulZonal(kernel), Name::MulZonalWorld(kernel)),
    }
}

//! Passes as users write them, for `shgen isa --subjects user`: a loop over
//! a uniform array of sphere lights, as engines keep lights, and an RGB
//! probe from a uniform buffer, copied in a loop, declared as vec3s or
//! passed padded. wgpu keeps every WGSL loop a loop, so what a user writes
//! is what the driver sees.

use std::sync::Arc;

use askama::Template;
use serde::Serialize;

use crate::bands::Bands;
use crate::emit::{DEFAULT_PREFIX, WORKGROUP_SIZE};
use crate::error::{Error, Result};

use super::spirv::{glslang, naga_spirv, text_of};
use super::subjects::{Front, Subject, What, light_include};

/// How a user's pass hands its probe to `environment_light`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum UserProbe {
    /// `array<vec4<f32>, K>` copied into a local `array<vec3<f32>, K>` in a
    /// loop, then passed.
    CopyLoop,
    /// `array<vec3<f32>, K>` (stride 16, as vec4s) passed as it is.
    Vec3,
    /// `array<vec4<f32>, K>` passed as it is to `environment_light_padded`.
    Padded,
}

impl UserProbe {
    pub fn description(self) -> &'static str {
        match self {
            UserProbe::CopyLoop => "copied into a vec3 array in a loop",
            UserProbe::Vec3 => "declared as vec3s and passed as it is",
            UserProbe::Padded => "declared as vec4s and passed padded",
        }
    }

    fn is_vec3(self) -> bool {
        self == UserProbe::Vec3
    }
}

/// One pass as users write it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct UserPass {
    pub probe: UserProbe,
    /// Whether the environment is shaded before the lights, so that the
    /// shading point stays live across it.
    pub environment_first: bool,
}

impl UserPass {
    /// The passes `shgen isa --subjects user` compiles: the copy loop as
    /// the docs once showed it, the two forms without one, and the padded
    /// one with the environment first.
    pub const ALL: [UserPass; 4] = [
        UserPass {
            probe: UserProbe::CopyLoop,
            environment_first: true,
        },
        UserPass {
            probe: UserProbe::Vec3,
            environment_first: false,
        },
        UserPass {
            probe: UserProbe::Padded,
            environment_first: false,
        },
        UserPass {
            probe: UserProbe::Padded,
            environment_first: true,
        },
    ];

    /// `probe padded, environment last`.
    pub fn name(self) -> String {
        let probe = match self.probe {
            UserProbe::CopyLoop => "copy loop",
            UserProbe::Vec3 => "probe vec3",
            UserProbe::Padded => "probe padded",
        };
        let order = if self.environment_first {
            "first"
        } else {
            "last"
        };
        format!("{probe}, environment {order}")
    }
}

/// Sphere lights in the user's uniform array.
const USER_LIGHTS: u32 = 2;

const ENTRY_POINT: &str = "user_pass";

/// What both templates fill in.
#[derive(Clone, Copy)]
struct UserShape {
    probe: UserProbe,
    environment_first: bool,
    lights: u32,
    coefficients: usize,
    point_size: usize,
    workgroup_size: u32,
    prefix: &'static str,
    entry_point: &'static str,
}

#[derive(Template)]
#[template(path = "isa_user.wgsl")]
struct WgslUser<'a> {
    include: &'a str,
    shape: UserShape,
}

#[derive(Template)]
#[template(path = "isa_user.comp")]
struct GlslUser<'a> {
    include: &'a str,
    shape: UserShape,
}

/// Each pass of `passes` at `bands`, with 2 sphere lights, through each
/// front end of `fronts`.
pub fn user_passes(bands: Bands, passes: &[UserPass], fronts: &[Front]) -> Result<Vec<Subject>> {
    let generated = light_include(bands)?;
    let (wgsl, glsl) = (text_of(&generated[0])?, text_of(&generated[1])?);
    let include_name = format!("sh{bands}.glsl");
    let template_error = |e: askama::Error| Error::internal(format!("template: {e}"));
    let mut subjects = Vec::new();
    for &pass in passes {
        let shape = UserShape {
            probe: pass.probe,
            environment_first: pass.environment_first,
            lights: USER_LIGHTS,
            coefficients: bands.coefficients(),
            point_size: bands.coefficients() + 7,
            workgroup_size: WORKGROUP_SIZE,
            prefix: DEFAULT_PREFIX,
            entry_point: ENTRY_POINT,
        };
        for &front in fronts {
            let (spirv, entry_point) = match front {
                Front::Naga => {
                    let source = WgslUser {
                        include: wgsl,
                        shape,
                    }
                    .render()
                    .map_err(template_error)?;
                    let (parsed, info) = crate::backends::parse(&source)?;
                    (naga_spirv(&parsed, &info, &source, None)?, ENTRY_POINT)
                }
                Front::Glslang => {
                    let source = GlslUser {
                        include: &include_name,
                        shape,
                    }
                    .render()
                    .map_err(template_error)?;
                    (glslang(&source, &[(&include_name, glsl)])?, "main")
                }
            };
            subjects.push(Subject {
                what: What::User(pass),
                bands,
                front,
                spirv: Arc::new(spirv),
                entry_point: entry_point.to_string(),
                ir_live: None,
            });
        }
    }
    Ok(subjects)
}

//! Translation of shgen's WGSL into the other shading languages through naga.
//!
//! Every target is written from the same parsed and validated [`naga::Module`].
//! Choices that hold for all targets:
//!
//! - Bounds checks use [`BoundsCheckPolicy::Restrict`] everywhere (what wgpu does by
//!   default). naga emits no check for a constant index it can prove in range, so the
//!   straight-line SH functions pay nothing; only the kernels' runtime buffer indices
//!   get clamped. (HLSL has no such policy; D3D defines out-of-range buffer reads.)
//!   [`Options::robust_buffer_access`] leaves buffer indices unchecked in SPIR-V, as
//!   wgpu writes it for a Vulkan device with `robustBufferAccess2`.
//! - Writer flags are spelled out, never taken from naga's `Default`, which differs
//!   between debug and release builds; output is byte-identical across runs and builds.
//!
//! Per target: GLSL is `450 core` or ES `310` (see [`Lang`]); SPIR-V is version 1.3
//! (Vulkan 1.1) without debug info or names; MSL is version 2.0; HLSL is shader
//! model 6.0 (DXC).
//!
//! Resource bindings: SPIR-V keeps the WGSL `@group`/`@binding`; HLSL uses register
//! `binding` in `space(group)`; GLSL `binding =` and MSL `[[buffer(i)]]` use the
//! slot `i` from `resource_slots` (the WGSL binding for one group of dense bindings),
//! and MSL passes `_buffer_sizes` (for the runtime-array bounds checks) in the next
//! slot after the last.

mod glsl;

use naga::back::{hlsl, msl, spv};
use naga::proc::{BoundsCheckPolicies, BoundsCheckPolicy};
use naga::valid::{Capabilities, ModuleInfo, ValidationFlags, Validator};
use naga::{EntryPoint, Module, ResourceBinding};

use crate::error::{Error, Result};

crate::vocabulary::vocabulary! {
    "language";
    /// A target shading language.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Lang {
        /// WGSL, passed through unchanged after validation.
        Wgsl = "wgsl",
        /// WGSL's functions alone as a WESL module, to `import` from (WGSL is
        /// valid WESL); no kernels and no `#define_import_path`.
        Wesl = "wesl",
        /// Desktop GLSL 450 core.
        Glsl = "glsl",
        /// GLSL ES 310 (the first ES version with compute shaders).
        GlslEs = "glsl-es",
        /// SPIR-V 1.3 binary for Vulkan 1.1.
        Spirv = "spirv",
        /// Metal Shading Language 2.0.
        Msl = "msl",
        /// HLSL for shader model 6.0.
        Hlsl = "hlsl",
    }
}

impl Lang {
    /// Whether the language can hold the functions alone, as an include; the
    /// others always get the batch kernels. WESL always holds them alone.
    pub fn has_include_mode(self) -> bool {
        matches!(self, Lang::Wgsl | Lang::Wesl | Lang::Glsl | Lang::GlslEs)
    }

    /// File extension (without the dot) for output in this language.
    ///
    /// GLSL ES gets `es.glsl` so that both GLSL flavours of one shader can sit in the
    /// same directory; neither uses a stage extension because include-mode output is
    /// no stage at all.
    pub fn file_extension(self) -> &'static str {
        match self {
            Lang::Wgsl | Lang::Wesl | Lang::Glsl | Lang::Hlsl => self.name(),
            Lang::GlslEs => "es.glsl",
            Lang::Spirv => "spv",
            Lang::Msl => "metal",
        }
    }
}

/// What to translate.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// Entry point to write. `None` writes every entry point, except for GLSL, which
    /// holds one entry point per shader and so needs the module to have exactly one.
    pub entry_point: Option<String>,
    /// GLSL only: write the functions alone as an includable file (see
    /// [`translate`]). An error for other languages.
    pub include: bool,
    /// GLSL include only: the include guard is `SHGEN_<GUARD>_GLSL`, with `GUARD`
    /// upper-cased and every character outside `[A-Z0-9_]` replaced by `_`.
    /// `None` uses the name of the module's first function.
    pub guard: Option<String>,
    /// GLSL include only: the global variables it keeps, with the functions
    /// that read them (a light loop's buffers). Functions that read any
    /// other global stay out, as the kernels do.
    pub include_globals: Vec<String>,
    /// SPIR-V only: the device bounds every buffer access itself (Vulkan's
    /// `robustBufferAccess2`, which wgpu enables wherever a device has it), so
    /// indices into storage and uniform buffers go unchecked, as wgpu's own
    /// SPIR-V for such a device has them. Other indices stay clamped.
    pub robust_buffer_access: bool,
}

/// Translated shader code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output {
    /// Source text (WGSL, GLSL, MSL, HLSL).
    Text(String),
    /// SPIR-V words as little-endian bytes.
    Binary(Vec<u8>),
}

impl Output {
    /// The bytes to write to a file.
    pub fn as_bytes(&self) -> &[u8] {
        match self {
            Output::Text(text) => text.as_bytes(),
            Output::Binary(bytes) => bytes,
        }
    }
}

/// `context: error: its source: ...`, all on one line: a bug in what shgen wrote.
fn chain(context: &str, error: &dyn std::error::Error) -> Error {
    let mut message = format!("{context}: {error}");
    let mut source = error.source();
    while let Some(cause) = source {
        message.push_str(&format!(": {cause}"));
        source = cause.source();
    }
    Error::internal(message.replace('\n', " "))
}

const BOUNDS_CHECKS: BoundsCheckPolicies = BoundsCheckPolicies {
    index: BoundsCheckPolicy::Restrict,
    buffer: BoundsCheckPolicy::Restrict,
    image_load: BoundsCheckPolicy::Restrict,
    binding_array: BoundsCheckPolicy::Restrict,
};

/// [`BOUNDS_CHECKS`] with buffer accesses left to the device.
const ROBUST_DEVICE_BOUNDS_CHECKS: BoundsCheckPolicies = BoundsCheckPolicies {
    buffer: BoundsCheckPolicy::Unchecked,
    ..BOUNDS_CHECKS
};

/// Numbers the module's resource bindings `0, 1, …` in `(group, binding)` order, for
/// targets with one flat slot space. At most 255, so one `u8` slot remains after them.
fn resource_slots(module: &Module) -> Result<Vec<(ResourceBinding, u8)>> {
    let mut bindings: Vec<ResourceBinding> = module
        .global_variables
        .iter()
        .filter_map(|(_, global)| global.binding)
        .collect();
    bindings.sort_unstable_by_key(|b| (b.group, b.binding));
    bindings.dedup();
    if bindings.len() > usize::from(u8::MAX) {
        return Err(Error::internal(format!(
            "{} resource bindings; at most 255 are supported",
            bindings.len()
        )));
    }
    Ok(bindings.into_iter().zip(0..).collect())
}

/// Parses and validates WGSL with naga's default capabilities and
/// [`CORE_CAPABILITIES`].
pub fn parse(wgsl: &str) -> Result<(Module, ModuleInfo)> {
    let module = naga::front::wgsl::parse_str(wgsl).map_err(|error| {
        let at = error
            .location(wgsl)
            .map(|l| format!(" at {}:{}", l.line_number, l.line_position))
            .unwrap_or_default();
        let labels: Vec<&str> = error
            .labels()
            .map(|(_, label)| label)
            .filter(|label| !label.is_empty())
            .collect();
        let detail = if labels.is_empty() {
            String::new()
        } else {
            format!(" ({})", labels.join("; "))
        };
        Error::internal(format!("WGSL parse error{at}: {}{detail}", error.message()))
    })?;
    let info = validate(&module, wgsl)?;
    Ok((module, info))
}

/// What WGSL's core holds beyond naga's default capabilities:
/// `unpack2x16float`, which the probe decoders of f16 words call, and
/// which every backend writes.
const CORE_CAPABILITIES: Capabilities = Capabilities::SHADER_FLOAT16_IN_FLOAT32;

/// Validates a module; `source` locates errors in modules parsed from text.
fn validate(module: &Module, source: &str) -> Result<ModuleInfo> {
    Validator::new(
        ValidationFlags::all(),
        Capabilities::default() | CORE_CAPABILITIES,
    )
    .validate(module)
    .map_err(|error| {
        let context = match error.location(source) {
            Some(l) => format!(
                "WGSL validation error at {}:{}",
                l.line_number, l.line_position
            ),
            None => "WGSL validation error".to_string(),
        };
        chain(&context, error.as_inner())
    })
}

/// Translates a WGSL module into `lang`: [`parse`], then [`write()`].
pub fn translate(wgsl: &str, lang: Lang, options: &Options) -> Result<Output> {
    let (module, info) = parse(wgsl)?;
    write(&module, &info, wgsl, lang, options)
}

/// Writes `module`, parsed from `wgsl` and validated as `info`, in `lang`.
///
/// GLSL has two modes. Full mode writes one entry point as a complete shader, with
/// `#version`, resource blocks and `main`. Include mode writes only the functions that
/// touch no global variable but [`Options::include_globals`], wrapped in an include guard, to be pasted or `#include`d
/// after the `#version` line (and, for ES, the precision statements) of another shader.
pub fn write(
    module: &Module,
    info: &ModuleInfo,
    wgsl: &str,
    lang: Lang,
    options: &Options,
) -> Result<Output> {
    if options.include && !matches!(lang, Lang::Glsl | Lang::GlslEs) {
        return Err(Error::internal(format!(
            "include mode is only for GLSL, not {lang:?}"
        )));
    }
    if options.robust_buffer_access && lang != Lang::Spirv {
        return Err(Error::internal(format!(
            "robust buffer access is only for SPIR-V, not {lang:?}"
        )));
    }
    let entry_point = options
        .entry_point
        .as_deref()
        .map(|name| find_entry_point(module, name))
        .transpose()?;
    match lang {
        Lang::Wgsl => Ok(Output::Text(wgsl.to_string())),
        Lang::Wesl => Err(Error::internal(
            "WESL is WGSL's include text, which generate writes",
        )),
        Lang::Glsl | Lang::GlslEs => {
            let version = match lang {
                Lang::Glsl => naga::back::glsl::Version::Desktop(450),
                _ => naga::back::glsl::Version::new_gles(310),
            };
            let text = if options.include {
                glsl::write_include(module, info, version, options)?
            } else {
                let entry_point = match entry_point {
                    Some(entry_point) => entry_point,
                    None => sole_entry_point(module)?,
                };
                glsl::write_kernel(module, version, entry_point)?
            };
            Ok(Output::Text(text))
        }
        Lang::Spirv => {
            write_spirv(module, info, entry_point, options.robust_buffer_access).map(Output::Binary)
        }
        Lang::Msl => write_msl(module, info, entry_point).map(Output::Text),
        Lang::Hlsl => write_hlsl(module, info, entry_point).map(Output::Text),
    }
}

fn entry_point_names(module: &Module) -> String {
    let names: Vec<&str> = module
        .entry_points
        .iter()
        .map(|ep| ep.name.as_str())
        .collect();
    names.join(", ")
}

fn find_entry_point<'m>(module: &'m Module, name: &str) -> Result<&'m EntryPoint> {
    module
        .entry_points
        .iter()
        .find(|ep| ep.name == name)
        .ok_or_else(|| {
            Error::usage(format!(
                "no kernel named `{name}`; the module has: {}",
                match module.entry_points.len() {
                    0 => "none".to_string(),
                    _ => entry_point_names(module),
                }
            ))
        })
}

fn sole_entry_point(module: &Module) -> Result<&EntryPoint> {
    match module.entry_points.as_slice() {
        [only] => Ok(only),
        [] => Err(Error::usage(
            "a GLSL shader needs an entry point and the module has none; use include mode for functions alone".to_string(),
        )),
        _ => Err(Error::usage(format!(
            "GLSL writes one entry point per shader; choose one of: {}",
            entry_point_names(module)
        ))),
    }
}

fn write_spirv(
    module: &Module,
    info: &ModuleInfo,
    entry_point: Option<&EntryPoint>,
    robust_buffer_access: bool,
) -> Result<Vec<u8>> {
    if module.entry_points.is_empty() {
        return Err(Error::internal(
            "SPIR-V output needs a kernel (entry point); a module of functions alone would need the Linkage capability".to_string(),
        ));
    }
    let options = spv::Options {
        lang_version: (1, 3),
        flags: spv::WriterFlags::empty(),
        bounds_check_policies: if robust_buffer_access {
            ROBUST_DEVICE_BOUNDS_CHECKS
        } else {
            BOUNDS_CHECKS
        },
        debug_info: None,
        ..spv::Options::default()
    };
    let pipeline = entry_point.map(|ep| spv::PipelineOptions {
        shader_stage: ep.stage,
        entry_point: ep.name.clone(),
    });
    let words = spv::write_vec(module, info, &options, pipeline.as_ref())
        .map_err(|error| chain("SPIR-V output", &error))?;
    Ok(words.iter().flat_map(|word| word.to_le_bytes()).collect())
}

fn write_msl(
    module: &Module,
    info: &ModuleInfo,
    entry_point: Option<&EntryPoint>,
) -> Result<String> {
    let slots = resource_slots(module)?;
    let resources = msl::EntryPointResources {
        resources: slots
            .iter()
            .map(|&(binding, slot)| {
                let target = msl::BindTarget {
                    buffer: Some(slot),
                    ..msl::BindTarget::default()
                };
                (binding, target)
            })
            .collect(),
        immediates_buffer: None,
        // `resource_slots` leaves room for this slot.
        sizes_buffer: Some(slots.len() as u8),
    };
    let options = msl::Options {
        lang_version: (2, 0),
        per_entry_point_map: module
            .entry_points
            .iter()
            .map(|ep| (ep.name.clone(), resources.clone()))
            .collect(),
        fake_missing_bindings: false,
        bounds_check_policies: BOUNDS_CHECKS,
        ..msl::Options::default()
    };
    let pipeline = msl::PipelineOptions {
        entry_point: entry_point.map(|ep| (ep.stage, ep.name.clone())),
        ..msl::PipelineOptions::default()
    };
    msl::write_string(module, info, &options, &pipeline)
        .map(|(text, _)| text)
        .map_err(|error| chain("MSL output", &error))
}

fn write_hlsl(
    module: &Module,
    info: &ModuleInfo,
    entry_point: Option<&EntryPoint>,
) -> Result<String> {
    let options = hlsl::Options {
        shader_model: hlsl::ShaderModel::V6_0,
        fake_missing_bindings: true,
        restrict_indexing: true,
        ..hlsl::Options::default()
    };
    let pipeline = hlsl::PipelineOptions {
        entry_point: entry_point.map(|ep| (ep.stage, ep.name.clone())),
    };
    let mut text = String::new();
    hlsl::Writer::new(&mut text, &options, &pipeline)
        .write(module, info, None)
        .map_err(|error| chain("HLSL output", &error))?;
    Ok(text)
}

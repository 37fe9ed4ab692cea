//! GLSL output: one entry point as a full shader, or the functions alone as an include.
//!
//! naga's GLSL writer only writes whole shaders around one entry point. For an include
//! we build a *library* module: the original's functions that touch no global
//! variable but those the options name (a light loop's buffers), plus an anchor compute
//! entry point that calls each of them once with zero arguments. Compacting it drops
//! the kernels, the other globals and every type only they used. Its GLSL is then, by
//! construction of naga's writer:
//!
//! ```text
//! #version …  [#extension …]  [precision …]
//! layout(local_size_x = 1, local_size_y = 1, local_size_z = 1) in;   <- anchor's layout
//! structs, constants and functions                                   <- the include
//! void main() { …calls… }                                            <- anchor, always last
//! ```
//!
//! The include is what lies between the anchor's layout line and the last
//! `void main() {` line; any other shape is reported as an error rather than guessed at.
//! The header must equal that of a module holding only an empty anchor: an extra
//! `#extension` line would be one the functions need and an include cannot enable.
//! The one exception is naga's storage-buffer extension at 4.50, where it is core.

use naga::back::glsl::{self, Version, WriterFlags};
use naga::compact::{KeepUnused, compact};
use naga::valid::ModuleInfo;
use naga::{
    EntryPoint, Expression, Function, Handle, Module, ShaderStage, Span, Statement, TypeInner,
};

use super::{BOUNDS_CHECKS, chain, resource_slots, validate};
use crate::error::{Error, Result};

const ANCHOR_NAME: &str = "shgen_include_anchor";
const ANCHOR_LAYOUT_LINE: &str =
    "\nlayout(local_size_x = 1, local_size_y = 1, local_size_z = 1) in;\n";
const MAIN_LINE: &str = "\nvoid main() {\n";

/// Writes `entry_point` as a complete GLSL shader with only the functions
/// it reaches: a shader holds one entry point, and the others' functions
/// would only make it larger. Resources keep the slots they have in the
/// whole module, so that every kernel's bindings are the same.
pub(super) fn write_kernel(
    module: &Module,
    version: Version,
    entry_point: &EntryPoint,
) -> Result<String> {
    let mut alone = module.clone();
    alone.entry_points.retain(|ep| ep.name == entry_point.name);
    compact(&mut alone, KeepUnused::No);
    let info = validate(&alone, "").map_err(|e| e.context("GLSL shader"))?;
    let binding_map = resource_slots(module)?.into_iter().collect();
    write_with(&alone, &info, version, &alone.entry_points[0], binding_map)
}

/// Writes `entry_point` as a complete GLSL shader.
///
/// Resources get `binding = ` their [`resource_slots`] slot.
fn write_shader(
    module: &Module,
    info: &ModuleInfo,
    version: Version,
    entry_point: &EntryPoint,
) -> Result<String> {
    let binding_map = resource_slots(module)?.into_iter().collect();
    write_with(module, info, version, entry_point, binding_map)
}

fn write_with(
    module: &Module,
    info: &ModuleInfo,
    version: Version,
    entry_point: &EntryPoint,
    binding_map: naga::back::glsl::BindingMap,
) -> Result<String> {
    let options = glsl::Options {
        version,
        writer_flags: WriterFlags::empty(),
        binding_map,
        zero_initialize_workgroup_memory: true,
    };
    let pipeline = glsl::PipelineOptions {
        shader_stage: entry_point.stage,
        entry_point: entry_point.name.clone(),
        multiview: None,
    };
    let mut text = String::new();
    glsl::Writer::new(&mut text, module, info, &options, &pipeline, BOUNDS_CHECKS)
        .and_then(|mut writer| writer.write())
        .map_err(|error| chain("GLSL output", &error))?;
    Ok(text)
}

/// What naga's writer requires of storage buffers at every desktop version,
/// and GLSL has in core from 4.30: an include for 4.50 needs no such line.
const STORAGE_BUFFER_EXTENSION: &str = "#extension GL_ARB_shader_storage_buffer_object : require";

/// Writes the module's functions (and the buffers they read, for a light
/// loop) as a guarded GLSL include.
pub(super) fn write_include(
    module: &Module,
    info: &ModuleInfo,
    version: Version,
    options: &super::Options,
) -> Result<String> {
    let guard = options.guard.as_deref();
    let (library, library_info) = library_module(module, info, &options.include_globals)?;
    // The buffers keep the slots they have in the whole module, as in its kernels.
    let binding_map = resource_slots(module)?.into_iter().collect();
    let shader = write_with(
        &library,
        &library_info,
        version,
        &library.entry_points[0],
        binding_map,
    )?;
    let (header, body) = split_anchored(&shader)?;
    let bare_header = bare_anchor_header(version)?;
    let in_core = |line: &str| version == Version::Desktop(450) && line == STORAGE_BUFFER_EXTENSION;
    let kept: Vec<&str> = header.lines().filter(|line| !in_core(line)).collect();
    if kept != bare_header.lines().collect::<Vec<&str>>() {
        let extra: Vec<&str> = kept
            .into_iter()
            .filter(|line| !bare_header.lines().any(|bare| bare == *line))
            .collect();
        return Err(Error::internal(format!(
            "GLSL include: the functions need a header an include cannot carry: {}",
            extra.join(" ")
        )));
    }
    let stem = guard.unwrap_or_else(|| {
        library
            .functions
            .iter()
            .find_map(|(_, function)| function.name.as_deref())
            .unwrap_or(ANCHOR_NAME)
    });
    let guard: String = stem
        .chars()
        .map(|c| match c.to_ascii_uppercase() {
            c @ ('A'..='Z' | '0'..='9' | '_') => c,
            _ => '_',
        })
        .collect();
    Ok(format!(
        "#ifndef SHGEN_{guard}_GLSL\n#define SHGEN_{guard}_GLSL\n\n{body}\n\n#endif // SHGEN_{guard}_GLSL\n"
    ))
}

/// The header naga writes for the anchor alone, in a module with nothing else.
fn bare_anchor_header(version: Version) -> Result<String> {
    let bare = Module {
        entry_points: vec![anchor_entry_point(Function::default())],
        ..Module::default()
    };
    let info = validate(&bare, "")?;
    let shader = write_shader(&bare, &info, version, &bare.entry_points[0])?;
    split_anchored(&shader).map(|(header, _)| header.to_string())
}

/// The module's functions that use no global variable but `kept`, kept
/// alive by an anchor entry point that calls them; everything else is
/// compacted away.
fn library_module(
    module: &Module,
    info: &ModuleInfo,
    kept: &[String],
) -> Result<(Module, ModuleInfo)> {
    let mut anchor = Function::default();
    for (handle, function) in module.functions.iter() {
        let uses_other_globals = module.global_variables.iter().any(|(global, variable)| {
            !info[handle][global].is_empty()
                && !variable
                    .name
                    .as_ref()
                    .is_some_and(|name| kept.contains(name))
        });
        if uses_other_globals {
            continue;
        }
        let arguments = function
            .arguments
            .iter()
            .map(|argument| match module.types[argument.ty].inner {
                TypeInner::Pointer { .. } | TypeInner::ValuePointer { .. } => Err(Error::internal(
                    format!(
                        "GLSL include: function `{}` takes a pointer; only functions taking values can be included",
                        function.name.as_deref().unwrap_or("?")
                    ),
                )),
                _ => Ok(append(&mut anchor, Expression::ZeroValue(argument.ty))),
            })
            .collect::<Result<Vec<Handle<Expression>>, _>>()?;
        let result = function
            .result
            .as_ref()
            .map(|_| append(&mut anchor, Expression::CallResult(handle)));
        anchor.body.push(
            Statement::Call {
                function: handle,
                arguments,
                result,
            },
            Span::UNDEFINED,
        );
    }
    if anchor.body.is_empty() {
        return Err(Error::internal(
            "GLSL include: the module has no function free of global variables".to_string(),
        ));
    }
    let mut library = module.clone();
    library.entry_points = vec![anchor_entry_point(anchor)];
    // `compact` may panic on an invalid module, so check the anchor first.
    let in_library = |error: Error| error.context("GLSL include library");
    validate(&library, "").map_err(in_library)?;
    compact(&mut library, KeepUnused::No);
    let library_info = validate(&library, "").map_err(in_library)?;
    Ok((library, library_info))
}

fn anchor_entry_point(function: Function) -> EntryPoint {
    EntryPoint {
        name: ANCHOR_NAME.to_string(),
        stage: ShaderStage::Compute,
        early_depth_test: None,
        workgroup_size: [1, 1, 1],
        workgroup_size_overrides: None,
        function,
        mesh_info: None,
        task_payload: None,
        incoming_ray_payload: None,
    }
}

fn append(function: &mut Function, expression: Expression) -> Handle<Expression> {
    function.expressions.append(expression, Span::UNDEFINED)
}

/// Splits an anchor shader into its header (up to the anchor's layout line) and the
/// body between that line and `main`.
fn split_anchored(shader: &str) -> Result<(&str, &str)> {
    let unexpected =
        || Error::internal("GLSL include: unexpected layout of naga's GLSL".to_string());
    let (header, rest) = shader
        .split_once(ANCHOR_LAYOUT_LINE)
        .ok_or_else(unexpected)?;
    let (body, _) = rest.rsplit_once(MAIN_LINE).ok_or_else(unexpected)?;
    Ok((header, body.trim_matches('\n')))
}

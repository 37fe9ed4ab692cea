//! Generated names must be valid WGSL identifiers that shadow nothing.

use crate::ir::{DIRECTIONAL_LIGHT, DIRECTIONAL_LIGHTS, Module, SPHERE_LIGHT, SPHERE_LIGHTS};

use crate::error::{Error, Result};

/// WGSL keywords, reserved words and predeclared names that a generated
/// function could collide with.
const RESERVED: &[&str] = &[
    "alias",
    "bitcast",
    "bool",
    "break",
    "case",
    "const",
    "const_assert",
    "continue",
    "continuing",
    "default",
    "diagnostic",
    "discard",
    "else",
    "enable",
    "false",
    "fn",
    "for",
    "if",
    "let",
    "loop",
    "override",
    "requires",
    "return",
    "struct",
    "switch",
    "true",
    "var",
    "while",
    "f16",
    "f32",
    "i32",
    "u32",
    "vec2",
    "vec3",
    "vec4",
    "mat2x2",
    "mat2x3",
    "mat2x4",
    "mat3x2",
    "mat3x3",
    "mat3x4",
    "mat4x2",
    "mat4x3",
    "mat4x4",
    "array",
    "atomic",
    "ptr",
    "sampler",
    "sampler_comparison",
    "abs",
    "acos",
    "all",
    "any",
    "asin",
    "atan",
    "atan2",
    "ceil",
    "clamp",
    "cos",
    "cosh",
    "cross",
    "degrees",
    "determinant",
    "distance",
    "dot",
    "exp",
    "exp2",
    "floor",
    "fma",
    "fract",
    "frexp",
    "inverseSqrt",
    "length",
    "log",
    "log2",
    "max",
    "min",
    "mix",
    "modf",
    "normalize",
    "pow",
    "radians",
    "reflect",
    "refract",
    "round",
    "saturate",
    "select",
    "sign",
    "sin",
    "sinh",
    "smoothstep",
    "sqrt",
    "step",
    "tan",
    "tanh",
    "transpose",
    "trunc",
    "main",
];

/// The longest prefix, in characters. The longest generated name adds
/// about 80 (a `cos-cap` product's world form's RGB kernel with a 19-digit
/// cut), so every name stays far below glslang's 1024 a name.
pub const MAX_PREFIX_CHARS: usize = 64;

/// The longest import path or kernel name, in characters.
pub const MAX_NAME_CHARS: usize = 256;

/// Checks the spelling of a name the user gives (`field` names where it was
/// given) before anything is built: at most `limit` characters, counted
/// before the name is quoted, so that a huge one is refused at once.
pub fn check_length(name: &str, field: &str, limit: usize) -> std::result::Result<(), String> {
    let chars = name.chars().count();
    if chars > limit {
        return Err(format!(
            "{field} has {chars} characters, more than the {limit} it may have"
        ));
    }
    Ok(())
}

/// Checks a prefix before anything is built: at most [`MAX_PREFIX_CHARS`],
/// and none of the names GLSL reserves whatever the languages, so that
/// one prefix serves every language: no `gl_` at the start (naga renames
/// such functions), no `__` anywhere. Its characters are checked on the
/// names it makes ([`check_prefix`]).
pub fn check_prefix_spelling(prefix: &str, field: &str) -> std::result::Result<(), String> {
    check_length(prefix, field, MAX_PREFIX_CHARS)?;
    if prefix.starts_with("gl_") {
        return Err(format!(
            "{field} '{prefix}': GLSL reserves the names that begin with gl_"
        ));
    }
    if prefix.contains("__") {
        return Err(format!(
            "{field} '{prefix}': GLSL reserves the names that contain __"
        ));
    }
    Ok(())
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !name.starts_with("__")
}

/// Rejects a prefix that makes an invalid or colliding function name.
pub fn check_prefix(prefix: &str, module: &Module) -> Result<()> {
    for id in module.ids() {
        let name = format!("{prefix}{id}");
        if !is_identifier(&name) || RESERVED.contains(&name.as_str()) {
            return Err(Error::usage(format!(
                "prefix '{prefix}' makes the function name '{name}', which is not a free WGSL identifier"
            )));
        }
    }
    Ok(())
}

/// The names a light loop adds under `prefix`: its structs and buffers.
pub fn check_light_loop_names(prefix: &str) -> Result<()> {
    for name in [
        SPHERE_LIGHT,
        DIRECTIONAL_LIGHT,
        SPHERE_LIGHTS,
        DIRECTIONAL_LIGHTS,
    ] {
        let name = format!("{prefix}{name}");
        if !is_identifier(&name) || RESERVED.contains(&name.as_str()) {
            return Err(Error::usage(format!(
                "prefix '{prefix}' makes the light-loop name '{name}', which is not a free WGSL identifier"
            )));
        }
    }
    Ok(())
}

/// An import path is identifiers joined by `::`.
pub fn check_import_path(path: &str) -> Result<()> {
    if path.split("::").all(is_identifier) {
        Ok(())
    } else {
        Err(Error::usage(format!(
            "import path '{path}' is not identifiers joined by '::'"
        )))
    }
}

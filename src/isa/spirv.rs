//! SPIR-V from each front end: naga's as wgpu writes it, and glslang's
//! (`glslangValidator`, its `#include`s resolved in a folder).

use std::process::Command;

use crate::backends::{self, Lang, Output};
use crate::error::{Error, Result};

pub(super) fn text_of(output: &Output) -> Result<&str> {
    match output {
        Output::Text(text) => Ok(text),
        Output::Binary(_) => Err(Error::internal("a text language wrote binary")),
    }
}

/// SPIR-V of `wgsl` (parsed as `module`) as wgpu writes it for a Vulkan
/// device with `robustBufferAccess2`, which [`super::Driver`] enables: the
/// device bounds buffer accesses, so naga checks only the other indices.
pub(super) fn naga_spirv(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    wgsl: &str,
    entry_point: Option<&str>,
) -> Result<Vec<u32>> {
    let options = backends::Options {
        entry_point: entry_point.map(str::to_string),
        robust_buffer_access: true,
        ..Default::default()
    };
    words(&backends::write(module, info, wgsl, Lang::Spirv, &options)?)
}

fn words(output: &Output) -> Result<Vec<u32>> {
    bytes_to_words(output.as_bytes())
}

fn bytes_to_words(bytes: &[u8]) -> Result<Vec<u32>> {
    if !bytes.len().is_multiple_of(4) {
        return Err(Error::internal("SPIR-V of a length not a multiple of 4"));
    }
    Ok(bytes
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect())
}

/// glslang's SPIR-V for the compute shader `source`, with `includes`
/// (name, text) beside it for `#include`.
pub(super) fn glslang(source: &str, includes: &[(&str, &str)]) -> Result<Vec<u32>> {
    let directory = tempfile::tempdir()
        .map_err(|e| Error::device(format!("cannot make a folder for glslang: {e}")))?;
    let write = |name: &str, text: &str| {
        std::fs::write(directory.path().join(name), text)
            .map_err(|e| Error::device(format!("cannot write {name} for glslang: {e}")))
    };
    for (name, text) in includes {
        write(name, text)?;
    }
    compile(source, directory.path(), directory.path(), None)
}

/// [`glslang`] of a user's shader whose `#include`s are beside it in
/// `includes`: GLSL, or HLSL (glslang's HLSL front end) when `hlsl_entry`
/// names its entry point.
pub(super) fn glslang_file(
    source: &str,
    includes: &std::path::Path,
    hlsl_entry: Option<&str>,
) -> Result<Vec<u32>> {
    let directory = tempfile::tempdir()
        .map_err(|e| Error::device(format!("cannot make a folder for glslang: {e}")))?;
    compile(source, directory.path(), includes, hlsl_entry)
}

/// glslang on `source`, written into `work` with its SPIR-V, `#include`
/// searched in `includes`; HLSL from `hlsl_entry` when given.
fn compile(
    source: &str,
    work: &std::path::Path,
    includes: &std::path::Path,
    hlsl_entry: Option<&str>,
) -> Result<Vec<u32>> {
    let file = work.join(if hlsl_entry.is_some() {
        "shader.hlsl"
    } else {
        "shader.comp"
    });
    std::fs::write(&file, source)
        .map_err(|e| Error::device(format!("cannot write the shader for glslang: {e}")))?;
    let output = work.join("shader.spv");
    let hlsl: &[&str] = match hlsl_entry {
        Some(entry) => &["-D", "-e", entry],
        None => &[],
    };
    let run = Command::new("glslangValidator")
        .args(["-V", "--target-env", "vulkan1.1", "-S", "comp"])
        .args(hlsl)
        .arg("-o")
        .arg(&output)
        .arg(format!("-I{}", includes.display()))
        .arg(&file)
        .output()
        .map_err(|e| {
            Error::no_adapter(format!(
                "cannot run glslangValidator: {e} (install glslang-tools)"
            ))
        })?;
    if !run.status.success() {
        let log = String::from_utf8_lossy(&run.stdout);
        let first = log
            .lines()
            .find(|l| l.contains("ERROR"))
            .unwrap_or("no message");
        return Err(Error::internal(format!(
            "glslang refused the shader: {first}"
        )));
    }
    let bytes = std::fs::read(&output)
        .map_err(|e| Error::device(format!("cannot read glslang's SPIR-V: {e}")))?;
    bytes_to_words(&bytes)
}

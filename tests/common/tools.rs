//! Run the external shader validators. They are required: a missing tool is an
//! error naming the Debian package to install, so the test fails instead of skipping.

use std::io::Write;
use std::path::Path;
use std::process::Command;

/// Validates a SPIR-V binary with `spirv-val --target-env vulkan1.1`.
pub fn spirv_val(bytes: &[u8]) -> Result<(), String> {
    let file = temp_file("spv", bytes)?;
    run(
        "spirv-val",
        "spirv-tools",
        &["--target-env", "vulkan1.1"],
        file.path(),
    )
}

/// Compiles GLSL with `glslangValidator` for the stage named by `stage_ext`
/// (`comp`, `vert`, `frag`, ...). Desktop or ES follows the source's `#version` line.
pub fn glslang_validate(source: &str, stage_ext: &str) -> Result<(), String> {
    glslang_validate_all(&[("the shader".to_string(), source.to_string())], stage_ext)
}

/// Compiles many GLSL shaders of one stage with one `glslangValidator`
/// process, which compiles each file on its own (they are not linked): the
/// process start is most of a small shader's time. A rejection names the
/// label of each shader it rejected.
pub fn glslang_validate_all(shaders: &[(String, String)], stage_ext: &str) -> Result<(), String> {
    let dir = tempfile::Builder::new()
        .prefix("shgen-glsl-")
        .tempdir()
        .map_err(|e| format!("cannot create a temporary folder: {e}"))?;
    let files: Vec<_> = (0..shaders.len())
        .map(|i| dir.path().join(format!("{i}.{stage_ext}")))
        .collect();
    for (file, (_, source)) in files.iter().zip(shaders) {
        std::fs::write(file, source)
            .map_err(|e| format!("cannot write {}: {e}", file.display()))?;
    }
    let output = Command::new("glslangValidator")
        .args(&files)
        .output()
        .map_err(|e| {
            format!("cannot run glslangValidator ({e}); install the Debian package glslang-tools")
        })?;
    if output.status.success() {
        return Ok(());
    }
    // glslang prints each file's path, then that file's errors.
    let report = String::from_utf8_lossy(&output.stdout);
    let mut rejected = Vec::new();
    let mut current = None;
    for line in report.lines() {
        if let Some(i) = files.iter().position(|f| f.as_os_str() == line) {
            current = Some(i);
        } else if line.starts_with("ERROR")
            && let Some(i) = current.take()
        {
            rejected.push(shaders[i].0.as_str());
        }
    }
    Err(format!(
        "glslangValidator rejected {rejected:?} ({}): {}",
        output.status,
        report.trim()
    ))
}

fn temp_file(extension: &str, contents: &[u8]) -> Result<tempfile::NamedTempFile, String> {
    let mut file = tempfile::Builder::new()
        .prefix("shgen-")
        .suffix(&format!(".{extension}"))
        .tempfile()
        .map_err(|e| format!("cannot create a temporary file: {e}"))?;
    file.write_all(contents)
        .map_err(|e| format!("cannot write a temporary file: {e}"))?;
    Ok(file)
}

fn run(tool: &str, package: &str, args: &[&str], file: &Path) -> Result<(), String> {
    let output = Command::new(tool)
        .args(args)
        .arg(file)
        .output()
        .map_err(|e| format!("cannot run {tool} ({e}); install the Debian package {package}"))?;
    if output.status.success() {
        return Ok(());
    }
    let report = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    Err(format!(
        "{tool} rejected the shader ({}): {}",
        output.status,
        report.trim()
    ))
}

/// `spirv-opt -O` on a SPIR-V binary: the optimised binary.
pub fn spirv_opt(bytes: &[u8]) -> Result<Vec<u8>, String> {
    let input = temp_file("spv", bytes)?;
    let output = tempfile::Builder::new()
        .prefix("shgen-")
        .suffix(".opt.spv")
        .tempfile()
        .map_err(|e| format!("cannot create a temporary file: {e}"))?;
    run(
        "spirv-opt",
        "spirv-tools",
        &[
            "-O",
            "-o",
            output.path().to_str().expect("a UTF-8 temporary path"),
        ],
        input.path(),
    )?;
    std::fs::read(output.path()).map_err(|e| format!("cannot read spirv-opt's output: {e}"))
}

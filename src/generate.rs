//! The whole pipeline from a band count and a selection of methods to
//! shader code in one language: build, optimise, split, emit, translate.

use std::fmt;

use crate::backends::{self, Lang, Output};
use crate::emit;
use crate::ir::Module;
use crate::methods::paths::{self, Path, Terms};
use crate::methods::{self, Method};
use crate::passes;

/// What to generate.
#[derive(Clone, Debug)]
pub struct Request {
    pub bands: u32,
    /// With a path, at most one method (none: the path's default).
    pub methods: Vec<Method>,
    /// One shading function `shade` for this path of Fig. 3, instead of
    /// the library of every method.
    pub path: Option<Path>,
    /// The terms of L_o that the path's `shade` computes.
    pub terms: Terms,
    pub lang: Lang,
    pub prefix: String,
    pub import_path: Option<String>,
    /// Functions alone (WGSL and GLSL only).
    pub include: bool,
    /// The GLSL kernel to write when the module has several.
    pub kernel: Option<String>,
    pub fuse_fma: bool,
    /// Recorded in the header.
    pub command_line: String,
}

impl Request {
    /// The default selection at `bands`: every method, WGSL include, prefix `sh_`.
    pub fn new(bands: u32, lang: Lang) -> Self {
        Request {
            bands,
            methods: Method::ALL.to_vec(),
            path: None,
            terms: Terms::BOTH,
            lang,
            prefix: "sh_".to_string(),
            import_path: None,
            include: false,
            kernel: None,
            fuse_fma: false,
            command_line: String::new(),
        }
    }
}

#[derive(Debug, PartialEq, Eq)]
pub struct GenerateError(pub String);

impl fmt::Display for GenerateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// The optimised and split IR module of `request`.
pub fn module(request: &Request) -> Result<Module, GenerateError> {
    Ok(optimised(request, &unoptimised(request)?))
}

/// The module of `request` straight from the exact brackets: what each
/// function means, before any pass.
pub fn unoptimised(request: &Request) -> Result<Module, GenerateError> {
    match request.path {
        Some(path) => path_module(request, path),
        None => library_module(request),
    }
}

/// `module`, built for `request`, through the passes and the split that
/// `emit` applies.
pub fn optimised(request: &Request, module: &Module) -> Module {
    let options = passes::Options {
        fuse_fma: request.fuse_fma,
    };
    let mut optimised = passes::optimize_module(module, options);
    if request.path.is_some() {
        // The passes may drop calls (e.g. to eval at 1 band): prune again.
        optimised = optimised.reachable_from(&["shade"]);
    }
    emit::split_long_functions(&optimised)
}

fn path_module(request: &Request, path: Path) -> Result<Module, GenerateError> {
    let method = match request.methods.as_slice() {
        [] => None,
        [method] => Some(*method),
        _ => {
            return Err(GenerateError(format!(
                "path {} takes one method, got {}",
                path.name(),
                request.methods.len()
            )));
        }
    };
    paths::shading_module_with(request.bands, path, method, request.terms)
        .map_err(|e| GenerateError(e.0))
}

fn library_module(request: &Request) -> Result<Module, GenerateError> {
    for method in &request.methods {
        if request.bands > method.max_bands() {
            return Err(GenerateError(format!(
                "method {} supports 1 to {} bands, got {}",
                method.name(),
                method.max_bands(),
                request.bands
            )));
        }
    }
    Ok(methods::library(request.bands, &request.methods))
}

/// The WGSL text of `request` (the input of every other language).
pub fn wgsl(request: &Request, module: &Module) -> Result<String, GenerateError> {
    let include = request.include && request.lang == Lang::Wgsl;
    let options = emit::Options {
        prefix: request.prefix.clone(),
        import_path: request.import_path.clone(),
        include,
        header: emit::header(&request.command_line, request.bands),
    };
    emit::wgsl(module, &options).map_err(|e| GenerateError(e.0))
}

/// Generates `request` in its language.
pub fn generate(request: &Request) -> Result<Output, GenerateError> {
    check_options(request)?;
    from_module(request, &module(request)?)
}

/// The options that only some languages take.
fn check_options(request: &Request) -> Result<(), GenerateError> {
    if request.include && !matches!(request.lang, Lang::Wgsl | Lang::Glsl | Lang::GlslEs) {
        return Err(GenerateError(
            "--include is for wgsl, glsl and glsl-es".to_string(),
        ));
    }
    if request.import_path.is_some() && request.lang != Lang::Wgsl {
        return Err(GenerateError("--import-path is for wgsl".to_string()));
    }
    Ok(())
}

/// Generates `module`, built for `request` (possibly restricted), in the request's language.
pub fn from_module(request: &Request, module: &Module) -> Result<Output, GenerateError> {
    check_options(request)?;
    let text = wgsl(request, module)?;
    if request.lang == Lang::Wgsl {
        return Ok(Output::Text(text));
    }
    let options = backends::Options {
        entry_point: request.kernel.clone(),
        include: request.include,
        guard: Some(format!("{}{}", request.prefix, request.bands)),
    };
    let output = backends::translate(&text, request.lang, &options)
        .map_err(|e| GenerateError(e.to_string()))?;
    Ok(match output {
        Output::Text(body) => {
            let header: String = emit::header(&request.command_line, request.bands)
                .iter()
                .map(|line| format!("// {line}\n"))
                .collect();
            // `#version` must stay the first line.
            match body.split_once('\n') {
                Some((version, rest)) if version.starts_with("#version") => {
                    Output::Text(format!("{version}\n{header}{rest}"))
                }
                _ => Output::Text(header + &body),
            }
        }
        binary => binary,
    })
}

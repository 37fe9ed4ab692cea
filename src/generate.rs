//! The whole pipeline from a band count and a selection of methods to
//! shader code in each requested language: build, optimise, split, emit,
//! translate.

use std::fmt;

use rayon::prelude::*;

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
    pub prefix: String,
    pub import_path: Option<String>,
    /// Functions alone, in the languages that have an include mode.
    pub include: bool,
    /// The one batch kernel to write, in every language that has kernels
    /// (GLSL needs one when the module has several). A path defaults to the
    /// kernel of `shade`.
    pub kernel: Option<String>,
    pub fuse_fma: bool,
    /// Recorded in the header.
    pub command_line: String,
}

impl Request {
    /// The default selection at `bands`: every method with kernels, prefix `sh_`.
    pub fn new(bands: u32) -> Self {
        Request {
            bands,
            methods: Method::ALL.to_vec(),
            path: None,
            terms: Terms::BOTH,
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
        optimised = optimised.reachable_from(&[paths::SHADE]);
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

/// The WGSL text of `request`: an include (`request.include`) or the module
/// with its batch kernels, under `request.import_path` when set.
pub fn wgsl(request: &Request, module: &Module) -> Result<String, GenerateError> {
    wgsl_text(request, &render(request, module)?)
}

fn render(request: &Request, module: &Module) -> Result<emit::Rendered, GenerateError> {
    emit::render(module, &request.prefix).map_err(|e| GenerateError(e.0))
}

/// `request`'s WGSL from `rendered`.
fn wgsl_text(request: &Request, rendered: &emit::Rendered) -> Result<String, GenerateError> {
    text_of(
        request,
        rendered,
        request.include,
        request.import_path.as_deref(),
    )
}

fn text_of(
    request: &Request,
    rendered: &emit::Rendered,
    include: bool,
    import_path: Option<&str>,
) -> Result<String, GenerateError> {
    let header = emit::header(&request.command_line, request.bands);
    rendered
        .text(import_path, include, &header)
        .map_err(|e| GenerateError(e.0))
}

/// Generates `request` in `lang`.
pub fn generate(request: &Request, lang: Lang) -> Result<Output, GenerateError> {
    let mut outputs = generate_each(request, &[lang])?;
    Ok(outputs.pop().expect("one output per language"))
}

/// Generates `request` in every language of `langs`, in that order, from one
/// module and one naga parse.
pub fn generate_each(request: &Request, langs: &[Lang]) -> Result<Vec<Output>, GenerateError> {
    check_options(request, langs)?;
    write_languages(request, &module(request)?, langs)
}

/// The options that only some languages take, each for at least one of `langs`.
fn check_options(request: &Request, langs: &[Lang]) -> Result<(), GenerateError> {
    if request.include && !langs.iter().any(|lang| lang.has_include_mode()) {
        return Err(GenerateError(
            "--include is for wgsl, glsl and glsl-es".to_string(),
        ));
    }
    if request.import_path.is_some() && !langs.contains(&Lang::Wgsl) {
        return Err(GenerateError("--import-path is for wgsl".to_string()));
    }
    Ok(())
}

/// Generates `module`, built for `request` (possibly restricted), in every
/// language of `langs`. `request.include` applies to the languages that have
/// an include mode, `request.import_path` to WGSL. Every language but WGSL is
/// written from one naga parse of the WGSL with kernels, the writers in parallel.
pub fn from_module(
    request: &Request,
    module: &Module,
    langs: &[Lang],
) -> Result<Vec<Output>, GenerateError> {
    check_options(request, langs)?;
    write_languages(request, module, langs)
}

/// [`from_module`] once the options are checked.
fn write_languages(
    request: &Request,
    module: &Module,
    langs: &[Lang],
) -> Result<Vec<Output>, GenerateError> {
    let rendered = render(request, module)?;
    let source = if langs.iter().any(|lang| *lang != Lang::Wgsl) {
        let text = text_of(request, &rendered, false, None)?;
        let parsed = backends::parse(&text).map_err(|e| GenerateError(e.to_string()))?;
        Some((text, parsed))
    } else {
        None
    };
    // The parsed text is the WGSL output too when neither option changes it.
    let wgsl_is_parsed = !request.include && request.import_path.is_none();
    let outputs: Vec<Result<Output, GenerateError>> = langs
        .par_iter()
        .map(|&lang| match (&source, lang) {
            (Some((text, _)), Lang::Wgsl) if wgsl_is_parsed => Ok(Output::Text(text.clone())),
            (_, Lang::Wgsl) => wgsl_text(request, &rendered).map(Output::Text),
            (Some((text, (parsed, info))), lang) => {
                let options = backends::Options {
                    entry_point: request.kernel.clone().or_else(|| {
                        // A path's GLSL holds the kernel of its one top-level function.
                        request
                            .path
                            .map(|_| emit::kernel_name(&request.prefix, paths::SHADE))
                    }),
                    include: request.include && lang.has_include_mode(),
                    guard: Some(format!("{}{}", request.prefix, request.bands)),
                };
                let output = backends::write(parsed, info, text, lang, &options)
                    .map_err(|e| GenerateError(e.to_string()))?;
                Ok(with_header(request, output))
            }
            (None, _) => unreachable!("parsed for every language but WGSL"),
        })
        .collect();
    // The first failure in the order of `langs`, whichever thread met one first.
    outputs
        .into_iter()
        .zip(langs)
        .map(|(output, lang)| match output {
            Err(e) if langs.len() > 1 => Err(GenerateError(format!("{}: {}", lang.name(), e.0))),
            output => output,
        })
        .collect()
}

/// `output` under the header comment; `#version` stays the first line.
fn with_header(request: &Request, output: Output) -> Output {
    match output {
        Output::Text(body) => {
            let header: String = emit::header(&request.command_line, request.bands)
                .iter()
                .map(|line| format!("// {line}\n"))
                .collect();
            match body.split_once('\n') {
                Some((version, rest)) if version.starts_with("#version") => {
                    Output::Text(format!("{version}\n{header}{rest}"))
                }
                _ => Output::Text(header + &body),
            }
        }
        binary => binary,
    }
}

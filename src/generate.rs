//! The whole pipeline from a band count and a selection of methods to
//! shader code in each requested language: build, optimise, split, emit,
//! translate.

use rayon::prelude::*;

use crate::backends::{self, Lang, Output};
use crate::bands::Bands;
use crate::brackets::{Window, ZonalKernel};
use crate::emit;
use crate::error::{Error, Result};
use crate::ir::{FunctionId, LightLoop, Module, Name};
use crate::methods::lights::LightSet;
use crate::methods::paths::{Path, Shading, Terms};
use crate::methods::{self, Method, TripleProduct};
use crate::passes;

/// What to generate: one module, checked once where the request is made
/// (the command line, a scene file, a library caller) and passed down
/// unchanged. Its fields are private: it is made by [`Request::new`] (or
/// [`Request::library`], [`Request::path`]) and the `with_` methods, and
/// read through its getters.
#[derive(Clone, Debug)]
pub struct Request {
    /// What the module holds.
    contents: Contents,
    /// Prepended to every emitted name.
    prefix: String,
    /// naga_oil's `#define_import_path`, for WGSL.
    import_path: Option<String>,
    /// Functions alone, in the languages that have an include mode.
    include: bool,
    /// The one batch kernel to write, in every language that has kernels
    /// (GLSL needs one when the module has several). A path defaults to the
    /// kernel of `shade`.
    kernel: Option<String>,
    /// a·b + c fused into fma.
    fuse_fma: bool,
    /// The algorithm of the triple product; `None` takes each band count's
    /// default ([`TripleProduct::default_for`]).
    triple: Option<TripleProduct>,
    /// The window that scales the light's and the lobe's ZH (`cap_zh`,
    /// `phong_zh`) per band, against ringing.
    window: Window,
    /// Which forms of the functions that have an RGB form to keep.
    channels: Channels,
    /// Recorded in the header.
    command_line: String,
}

crate::vocabulary::vocabulary! {
    "channel set";
    /// The forms kept of each function that comes both per channel and in an
    /// RGB form (`<name>_rgb`, one vec3 per coefficient). A function with one
    /// form only, such as eval or the light-list functions, is always kept.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Channels {
        /// Both forms.
        Both = "both",
        /// The per-channel form, for engines that hold SH one channel at a
        /// time (Unity, Unreal).
        Scalar = "scalar",
        /// The RGB form, for engines that hold one RGB value per coefficient
        /// (Filament, three.js, Godot).
        Rgb = "rgb",
    }
}

// The vocabulary table takes no `#[default]` on a variant.
#[allow(clippy::derivable_impls)]
impl Default for Channels {
    fn default() -> Self {
        Channels::Both
    }
}

impl Channels {
    /// Whether `id`, a whole function of `module`, is kept.
    fn keeps(self, id: FunctionId, module: &Module) -> bool {
        match self {
            Channels::Both => true,
            Channels::Scalar => !id.rgb,
            Channels::Rgb => id.rgb || module.function(id.rgb()).is_none(),
        }
    }
}

/// Which module a request generates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Contents {
    /// The include of every function: eval, dot, Eq. 9, the triple product
    /// and the functions of these methods, each supporting the band count,
    /// with the products by the zonal functions of `zonal`.
    Library {
        bands: Bands,
        methods: Vec<Method>,
        zonal: Vec<ZonalKernel>,
    },
    /// One `shade` for a path of Fig. 3 (what `shgen scene` decides too).
    Path(Shading),
    /// One RGB `shade` over a fixed set of lights, by the light-list
    /// functions (what `shgen scene` emits for lobe and environment lights).
    Lights(LightSet),
}

impl Contents {
    /// The library of `methods` at `bands`, or the first method that does
    /// not support that band count.
    pub fn library(bands: Bands, methods: &[Method]) -> Result<Contents> {
        if let Some(method) = methods.iter().find(|m| bands.get() > m.max_bands()) {
            return Err(Error::usage(format!(
                "method {} supports 1 to {} bands, got {bands}",
                method.name(),
                method.max_bands()
            )));
        }
        let mut methods = methods.to_vec();
        methods.sort();
        methods.dedup();
        Ok(Contents::Library {
            bands,
            methods,
            zonal: Vec::new(),
        })
    }

    /// [`Contents::library`] with the products by `zonal`'s functions.
    pub fn library_with_zonal(
        bands: Bands,
        methods: &[Method],
        zonal: &[ZonalKernel],
    ) -> Result<Contents> {
        let mut contents = Contents::library(bands, methods)?;
        if let Contents::Library { zonal: kernels, .. } = &mut contents {
            kernels.extend(zonal);
            kernels.sort();
            kernels.dedup();
        }
        Ok(contents)
    }

    /// The loop over light buffers that emission adds to the module.
    pub fn light_loop(&self) -> Option<&LightLoop> {
        match self {
            Contents::Lights(set) => set.light_loop(),
            Contents::Library { .. } | Contents::Path(_) => None,
        }
    }

    /// The band count of what is generated.
    pub fn bands(&self) -> Bands {
        match self {
            Contents::Library { bands, .. } => *bands,
            Contents::Path(shading) => shading.bands(),
            Contents::Lights(set) => set.bands(),
        }
    }
}

impl Request {
    /// `contents` with kernels, prefix [`emit::DEFAULT_PREFIX`], no fma.
    pub fn new(contents: Contents) -> Self {
        Request {
            contents,
            prefix: emit::DEFAULT_PREFIX.to_string(),
            import_path: None,
            include: false,
            kernel: None,
            fuse_fma: false,
            triple: None,
            window: Window::NONE,
            channels: Channels::Both,
            command_line: String::new(),
        }
    }

    /// The library of every method that supports `bands`.
    pub fn library(bands: Bands) -> Self {
        let methods: Vec<Method> = Method::ALL
            .into_iter()
            .filter(|m| bands.get() <= m.max_bands())
            .collect();
        Request::new(Contents::Library {
            bands,
            methods,
            zonal: Vec::new(),
        })
    }

    /// The `shade` of `path` with its default method and both terms, or
    /// why `path` does not run at `bands`.
    pub fn path(bands: Bands, path: Path) -> Result<Self> {
        let shading = Shading::new(bands, path, None, Terms::BOTH)?;
        Ok(Request::new(Contents::Path(shading)))
    }

    /// The band count of its contents.
    pub fn bands(&self) -> Bands {
        self.contents.bands()
    }

    /// What the module holds.
    pub fn contents(&self) -> &Contents {
        &self.contents
    }

    /// The prefix of every emitted name.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// Under `prefix`.
    pub fn with_prefix(self, prefix: impl Into<String>) -> Self {
        Request {
            prefix: prefix.into(),
            ..self
        }
    }

    /// Under naga_oil's `#define_import_path`, when given.
    pub fn with_import_path(self, import_path: Option<String>) -> Self {
        Request {
            import_path,
            ..self
        }
    }

    /// The functions alone, when `include`, in the languages that have an
    /// include mode.
    pub fn with_include(self, include: bool) -> Self {
        Request { include, ..self }
    }

    /// With `kernel` the one batch kernel written, when given.
    pub fn with_kernel(self, kernel: Option<String>) -> Self {
        Request { kernel, ..self }
    }

    /// With a·b + c fused into fma, when `fuse_fma`.
    pub fn with_fuse_fma(self, fuse_fma: bool) -> Self {
        Request { fuse_fma, ..self }
    }

    /// With the triple product by `triple`, or each band count's default.
    pub fn with_triple(self, triple: Option<TripleProduct>) -> Self {
        Request { triple, ..self }
    }

    /// With the ZH of lights and lobes scaled by `window`.
    pub fn with_window(self, window: Window) -> Self {
        Request { window, ..self }
    }

    /// Keeping the `channels` forms of the functions that have two.
    pub fn with_channels(self, channels: Channels) -> Self {
        Request { channels, ..self }
    }

    /// Recording `command_line` in the header.
    pub fn with_command_line(self, command_line: impl Into<String>) -> Self {
        Request {
            command_line: command_line.into(),
            ..self
        }
    }

    /// The kernel GLSL writes when none is named: a path's `shade`, in its
    /// RGB form when only that is kept.
    fn default_kernel(&self) -> Option<String> {
        match self.contents {
            Contents::Path(_) | Contents::Lights(_) => {
                let shade = FunctionId::from(Name::Shade);
                let id = match self.channels {
                    Channels::Rgb => shade.rgb(),
                    Channels::Both | Channels::Scalar => shade,
                };
                Some(emit::kernel_name(&self.prefix, id))
            }
            Contents::Library { .. } => None,
        }
    }
}

/// The optimised and split IR module of `request`.
pub fn module(request: &Request) -> Module {
    optimised(request, &unoptimised(request))
}

/// The module of `request` straight from the exact brackets: what each
/// function means, before any pass.
pub fn unoptimised(request: &Request) -> Module {
    let mut module = match &request.contents {
        Contents::Path(shading) => shading.module(),
        Contents::Lights(set) => set.module(),
        Contents::Library {
            bands,
            methods,
            zonal,
        } => methods::library_with_zonal(bands.get(), methods, zonal),
    };
    substitute(
        &mut module,
        request.bands().get(),
        request.triple,
        request.window,
    );
    module
}

/// Puts into `module`, where it has them, the triple product by `triple`
/// (when given) and the ZH helpers under `window`, at `bands` bands.
pub fn substitute(module: &mut Module, bands: u32, triple: Option<TripleProduct>, window: Window) {
    if let Some(triple) = triple {
        module.replace(Name::Triple, || triple.build(bands));
    }
    if !window.is_none() {
        module.replace(Name::CapZh, || methods::windowed_cap_zh(bands, window));
        module.replace(Name::PhongZh, || methods::windowed_phong_zh(bands, window));
    }
}

/// `module`, built for `request`, through the passes and the split that
/// `emit` applies.
pub fn optimised(request: &Request, module: &Module) -> Module {
    let options = passes::Options {
        fuse_fma: request.fuse_fma,
    };
    let optimised = passes::optimize_module(module, options);
    // A path keeps its `shade`; the passes may drop calls (e.g. to eval at
    // 1 band), and the RGB forms are inlined: prune from what is kept.
    let entries: Option<Vec<FunctionId>> = match &request.contents {
        Contents::Library { .. } => None,
        Contents::Path(_) => Some(vec![
            Name::Shade.into(),
            FunctionId::from(Name::Shade).rgb(),
        ]),
        Contents::Lights(set) => Some(set.roots()),
    };
    let roots: Vec<FunctionId> = optimised
        .ids()
        .filter(|&id| {
            !id.is_part()
                && entries.as_ref().is_none_or(|e| e.contains(&id))
                && request.channels.keeps(id, &optimised)
        })
        .collect();
    emit::split_long_functions(&optimised.reachable_from(&roots))
}

/// The WGSL text of `request`: an include (`request.include`) or the module
/// with its batch kernels, under `request.import_path` when set.
pub fn wgsl(request: &Request, module: &Module) -> Result<String> {
    wgsl_text(request, &render(request, module)?)
}

fn render(request: &Request, module: &Module) -> Result<emit::Rendered> {
    emit::render(module, request.contents.light_loop(), &request.prefix)
}

/// `request`'s WGSL from `rendered`.
fn wgsl_text(request: &Request, rendered: &emit::Rendered) -> Result<String> {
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
) -> Result<String> {
    let header = emit::header(&request.command_line, request.bands());
    rendered.text(import_path, include, &header)
}

/// Generates `request` in `lang`.
pub fn generate(request: &Request, lang: Lang) -> Result<Output> {
    let mut outputs = generate_each(request, &[lang])?;
    Ok(outputs.pop().expect("one output per language"))
}

/// Generates `request` in every language of `langs`, in that order, from one
/// module and one naga parse.
pub fn generate_each(request: &Request, langs: &[Lang]) -> Result<Vec<Output>> {
    check_options(request, langs)?;
    let meaning = unoptimised(request);
    check_substitutes(request, &meaning)?;
    let module = optimised(request, &meaning);
    check_kernel(request, &module)?;
    write_languages(request, &module, langs)
}

/// The options that only some languages take, each for at least one of `langs`.
fn check_options(request: &Request, langs: &[Lang]) -> Result<()> {
    let all_include = langs.iter().all(|lang| lang.has_include_mode());
    if let (true, true, Some(kernel)) = (request.include, all_include, &request.kernel) {
        return Err(Error::usage(format!(
            "--kernel {kernel} names a batch kernel, and --include writes none in these languages"
        )));
    }
    if request.include && !langs.iter().any(|lang| lang.has_include_mode()) {
        return Err(Error::usage(
            "--include is for wgsl, wesl, glsl and glsl-es",
        ));
    }
    if request.import_path.is_some() && !langs.contains(&Lang::Wgsl) {
        return Err(Error::usage("--import-path is for wgsl"));
    }
    Ok(())
}

/// What [`substitute`] swaps in must have a function to replace: a triple
/// product the triple product, a window a ZH helper.
fn check_substitutes(request: &Request, meaning: &Module) -> Result<()> {
    let holds = |name: Name| meaning.function(name).is_some();
    if let (Some(triple), false) = (request.triple, holds(Name::Triple)) {
        return Err(Error::usage(format!(
            "--triple {} needs the triple product: method eq5, or a path that takes it (prt, cos-light, general)",
            triple.name()
        )));
    }
    if !request.window.is_none() && !holds(Name::CapZh) && !holds(Name::PhongZh) {
        return Err(Error::usage(format!(
            "--window {} scales cap_zh and phong_zh, which this module does not hold (the default methods and the paths with a lobe do)",
            request.window
        )));
    }
    Ok(())
}

/// A named kernel must be one of `module`'s, whatever the language.
fn check_kernel(request: &Request, module: &Module) -> Result<()> {
    let Some(kernel) = &request.kernel else {
        return Ok(());
    };
    let looped = request.contents.light_loop().map(|_| Name::Shade.into());
    let kernels: Vec<String> = module
        .ids()
        .filter(|id| !id.is_part())
        .chain(looped)
        .map(|id: FunctionId| emit::kernel_name(&request.prefix, id))
        .collect();
    if kernels.contains(kernel) {
        Ok(())
    } else {
        Err(Error::usage(format!(
            "no kernel named `{kernel}`; the module has: {}",
            kernels.join(", ")
        )))
    }
}

/// Generates `module`, built for `request` (possibly restricted), in every
/// language of `langs`. `request.include` applies to the languages that have
/// an include mode, `request.import_path` to WGSL. Every language but WGSL and WESL is
/// written from one naga parse of the WGSL with kernels, the writers in parallel.
pub fn from_module(request: &Request, module: &Module, langs: &[Lang]) -> Result<Vec<Output>> {
    check_options(request, langs)?;
    check_kernel(request, module)?;
    write_languages(request, module, langs)
}

/// [`from_module`] once the options are checked.
fn write_languages(request: &Request, module: &Module, langs: &[Lang]) -> Result<Vec<Output>> {
    let rendered = render(request, module)?;
    let source = if langs
        .iter()
        .any(|lang| !matches!(lang, Lang::Wgsl | Lang::Wesl))
    {
        let text = text_of(request, &rendered, false, None)?;
        let parsed = backends::parse(&text)?;
        Some((text, parsed))
    } else {
        None
    };
    // The parsed text is the WGSL output too when neither option changes it.
    let wgsl_is_parsed = !request.include && request.import_path.is_none();
    let outputs: Vec<Result<Output>> = langs
        .par_iter()
        .map(|&lang| match (&source, lang) {
            (Some((text, _)), Lang::Wgsl) if wgsl_is_parsed => Ok(Output::Text(text.clone())),
            (_, Lang::Wgsl) => wgsl_text(request, &rendered).map(Output::Text),
            (_, Lang::Wesl) => text_of(request, &rendered, true, None).map(Output::Text),
            (Some((text, (parsed, info))), lang) => {
                let options = backends::Options {
                    entry_point: request.kernel.clone().or_else(|| request.default_kernel()),
                    include: request.include && lang.has_include_mode(),
                    guard: Some(format!("{}{}", request.prefix, request.bands())),
                    include_globals: request
                        .contents
                        .light_loop()
                        .map_or_else(Vec::new, |l| l.buffer_names(&request.prefix)),
                    robust_buffer_access: false,
                };
                let output = backends::write(parsed, info, text, lang, &options)?;
                Ok(with_header(request, output))
            }
            (None, _) => unreachable!("parsed for every language but WGSL and WESL"),
        })
        .collect();
    // The first failure in the order of `langs`, whichever thread met one first.
    outputs
        .into_iter()
        .zip(langs)
        .map(|(output, lang)| match output {
            Err(e) if langs.len() > 1 => Err(e.context(lang.name())),
            output => output,
        })
        .collect()
}

/// `output` under the header comment; `#version` stays the first line.
fn with_header(request: &Request, output: Output) -> Output {
    match output {
        Output::Text(body) => {
            let header: String = emit::header(&request.command_line, request.bands())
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

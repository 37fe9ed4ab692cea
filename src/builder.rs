//! shgen as a library for build scripts, in the manner of cbindgen: say
//! what to generate, then [`Builder::generate`] and [`Generated::write_to`].

use std::path::Path as FsPath;

use rayon::prelude::*;

use crate::backends::{Lang, Output};
use crate::bands::Bands;
use crate::brackets::{Window, ZonalKernel};
use crate::emit::DEFAULT_PREFIX;
use crate::error::{Error, Result};
use crate::generate::{self, Channels, Contents, Request};
use crate::methods::paths::{Path, Shading, Terms};
use crate::methods::{Method, TripleProduct};

/// What to generate at one band count, and in which languages.
///
/// The defaults are `shgen emit`'s: the library of [`Method::DEFAULT`]
/// (eq11 and eq11-rot, with the light-list functions), both channel forms,
/// WGSL, prefix `sh_`, batch kernels included. Nothing is checked until
/// [`generate`](Builder::generate), which reports the first problem as a
/// usage [`Error`].
///
/// From a build script, with `shgen = { version = "0.1", default-features = false }`
/// under `[build-dependencies]` (no GPU stack, no clap):
///
/// ```
/// use shgen::{Builder, Channels, Lang};
///
/// # fn main() -> shgen::Result<()> {
/// # let out_dir = tempfile::tempdir().unwrap();
/// # let out_dir = out_dir.path();
/// // let out_dir = std::env::var("OUT_DIR").unwrap();
/// let generated = Builder::new(3)
///     .languages(&[Lang::Wgsl, Lang::Glsl])
///     .channels(Channels::Rgb)
///     .include(true)
///     .generate()?;
/// generated.write_to(&out_dir)?; // sh3.wgsl and sh3.glsl
///
/// let wgsl = std::fs::read_to_string(out_dir.join("sh3.wgsl")).unwrap();
/// assert!(wgsl.contains("fn sh_mul_cos_rgb(l: array<vec3<f32>, 9>)"));
/// # Ok(())
/// # }
/// ```
#[derive(Clone, Debug)]
pub struct Builder {
    bands: u32,
    methods: Vec<Method>,
    zonal: Vec<ZonalKernel>,
    path: Option<Path>,
    terms: Terms,
    channels: Channels,
    languages: Vec<Lang>,
    prefix: String,
    include: bool,
    import_path: Option<String>,
    kernel: Option<String>,
    fuse_fma: bool,
    triple: Option<TripleProduct>,
    window: Window,
    command_line: Option<String>,
}

impl Builder {
    /// The library at `bands` bands (1 to 16; checked by `generate`).
    pub fn new(bands: u32) -> Builder {
        Builder {
            bands,
            methods: Vec::new(),
            zonal: Vec::new(),
            path: None,
            terms: Terms::BOTH,
            channels: Channels::Both,
            languages: vec![Lang::Wgsl],
            prefix: DEFAULT_PREFIX.to_string(),
            include: false,
            import_path: None,
            kernel: None,
            fuse_fma: false,
            triple: None,
            window: Window::NONE,
            command_line: None,
        }
    }

    /// The methods of the library (default [`Method::DEFAULT`]), or the one
    /// method of a [`path`](Builder::path) (default: the path's own).
    pub fn methods(mut self, methods: &[Method]) -> Builder {
        self.methods = methods.to_vec();
        self
    }

    /// Adds to the library `mul_<kernel>(l)` (T = K^f·L in the normal frame)
    /// and `mul_<kernel>_world(l, angles)` for each zonal function, in both
    /// channel forms.
    pub fn zonal(mut self, kernels: &[ZonalKernel]) -> Builder {
        self.zonal = kernels.to_vec();
        self
    }

    /// One `shade` for a path of the paper's Fig. 3 instead of the library.
    pub fn path(mut self, path: Path) -> Builder {
        self.path = Some(path);
        self
    }

    /// The terms of a path's `shade` (default both).
    pub fn terms(mut self, terms: Terms) -> Builder {
        self.terms = terms;
        self
    }

    /// The forms of the functions that come per channel and in RGB.
    pub fn channels(mut self, channels: Channels) -> Builder {
        self.channels = channels;
        self
    }

    /// One file per language, in this order, named `sh<N>.<ext>` (the
    /// path's name instead of `sh` for a path), as `shgen emit --out-dir`.
    pub fn languages(mut self, languages: &[Lang]) -> Builder {
        self.languages = languages.to_vec();
        self
    }

    /// The prefix of every function name (default `sh_`).
    pub fn prefix(mut self, prefix: &str) -> Builder {
        self.prefix = prefix.to_string();
        self
    }

    /// The functions alone, without batch kernels, in the languages that
    /// have an include mode (WGSL, GLSL; WESL always is one).
    pub fn include(mut self, include: bool) -> Builder {
        self.include = include;
        self
    }

    /// naga_oil's `#define_import_path` (WGSL only).
    pub fn import_path(mut self, import_path: &str) -> Builder {
        self.import_path = Some(import_path.to_string());
        self
    }

    /// The one batch kernel to write (see `shgen emit --kernel`).
    pub fn kernel(mut self, kernel: &str) -> Builder {
        self.kernel = Some(kernel.to_string());
        self
    }

    /// Fuse a·b + c into fma.
    pub fn fma(mut self, fuse_fma: bool) -> Builder {
        self.fuse_fma = fuse_fma;
        self
    }

    /// The algorithm of the triple product (default: the band count's
    /// [`TripleProduct::default_for`]), for eq5 and the paths that take it.
    pub fn triple(mut self, triple: TripleProduct) -> Builder {
        self.triple = Some(triple);
        self
    }

    /// The window that scales the ZH of lights (`cap_zh`) and lobes
    /// (`phong_zh`) per band, against ringing (default none).
    pub fn window(mut self, window: Window) -> Builder {
        self.window = window;
        self
    }

    /// The command recorded in each file's header; by default the
    /// `shgen emit` command that writes the same files.
    pub fn command_line(mut self, command_line: &str) -> Builder {
        self.command_line = Some(command_line.to_string());
        self
    }

    /// The checked request, or the first usage error.
    pub fn request(&self) -> Result<Request> {
        let bands = Bands::new(self.bands)?;
        let contents = match self.path {
            Some(path) => {
                let method = match self.methods.as_slice() {
                    [] => None,
                    [method] => Some(*method),
                    several => {
                        return Err(Error::usage(format!(
                            "path {} takes one method, got {}",
                            path.name(),
                            several.len()
                        )));
                    }
                };
                if !self.zonal.is_empty() {
                    return Err(Error::usage(
                        "zonal products are for the library, not a path",
                    ));
                }
                Contents::Path(Shading::new(bands, path, method, self.terms)?)
            }
            None if self.terms != Terms::BOTH => {
                return Err(Error::usage("terms are chosen for a path"));
            }
            None if self.methods.is_empty() => {
                Contents::library_with_zonal(bands, &Method::DEFAULT, &self.zonal)?
            }
            None => Contents::library_with_zonal(bands, &self.methods, &self.zonal)?,
        };
        if self.languages.is_empty() {
            return Err(Error::usage("no language to generate"));
        }
        Ok(Request::new(contents)
            .with_prefix(&self.prefix)
            .with_import_path(self.import_path.clone())
            .with_include(self.include)
            .with_kernel(self.kernel.clone())
            .with_fuse_fma(self.fuse_fma)
            .with_triple(self.triple)
            .with_window(self.window)
            .with_channels(self.channels)
            .with_command_line(
                self.command_line
                    .clone()
                    .unwrap_or_else(|| self.emit_command()),
            ))
    }

    /// Generates every language from one module.
    pub fn generate(&self) -> Result<Generated> {
        self.generate_request(&self.request()?)
    }

    /// `request`, this builder's, in every language.
    fn generate_request(&self, request: &Request) -> Result<Generated> {
        let outputs = generate::generate_each(request, &self.languages)?;
        let stem = self.path.map_or("sh", Path::name);
        let files = self
            .languages
            .iter()
            .zip(outputs)
            .map(|(&lang, output)| GeneratedFile {
                name: format!("{stem}{}.{}", request.bands(), lang.file_extension()),
                lang,
                output,
            })
            .collect();
        Ok(Generated { files })
    }

    /// Generates every builder of `builders` as one set of files: every
    /// request is made and checked before any work starts (what needs the
    /// module, such as a kernel name, a triple product or a window, is
    /// checked on it), then the largest band
    /// count goes first, so that the longest work starts at once. The first
    /// failure is reported in the order given.
    pub fn generate_all(builders: &[Builder]) -> Result<Generated> {
        let several = builders.len() > 1;
        let in_context = |builder: &Builder, e: Error| {
            if several {
                e.context(format!("{} bands", builder.bands))
            } else {
                e
            }
        };
        let requests = builders
            .iter()
            .map(|b| b.request().map_err(|e| in_context(b, e)))
            .collect::<Result<Vec<_>>>()?;
        let mut order: Vec<usize> = (0..builders.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(builders[i].bands));
        let mut results: Vec<(usize, Result<Generated>)> = order
            .into_par_iter()
            .map(|i| (i, builders[i].generate_request(&requests[i])))
            .collect();
        results.sort_by_key(|(i, _)| *i);
        let mut files = Vec::new();
        for ((_, result), builder) in results.into_iter().zip(builders) {
            files.extend(result.map_err(|e| in_context(builder, e))?.files);
        }
        Ok(Generated { files })
    }

    /// The `shgen emit` command that generates the same files.
    fn emit_command(&self) -> String {
        let mut words = vec![format!("shgen emit --bands {}", self.bands)];
        if let Some(path) = self.path {
            words.push(format!("--path {}", path.name()));
            if self.terms != Terms::BOTH {
                words.push(format!("--terms {}", self.terms.names()));
            }
        }
        if !self.methods.is_empty() {
            let names: Vec<&str> = self.methods.iter().map(|m| m.name()).collect();
            words.push(format!("--method {}", names.join(",")));
        }
        if !self.zonal.is_empty() {
            let specs: Vec<String> = self.zonal.iter().map(ZonalKernel::to_string).collect();
            words.push(format!("--zonal {}", specs.join(",")));
        }
        if self.channels != Channels::Both {
            words.push(format!("--channels {}", self.channels.name()));
        }
        let langs: Vec<&str> = self.languages.iter().map(|l| l.name()).collect();
        words.push(format!("--lang {}", langs.join(",")));
        if self.prefix != DEFAULT_PREFIX {
            words.push(format!("--prefix {}", self.prefix));
        }
        if let Some(import_path) = &self.import_path {
            words.push(format!("--import-path {import_path}"));
        }
        if self.include {
            words.push("--include".to_string());
        }
        if let Some(kernel) = &self.kernel {
            words.push(format!("--kernel {kernel}"));
        }
        if self.fuse_fma {
            words.push("--fma".to_string());
        }
        if let Some(triple) = self.triple {
            words.push(format!("--triple {}", triple.name()));
        }
        if !self.window.is_none() {
            words.push(format!("--window {}", self.window));
        }
        words.join(" ")
    }
}

/// The files a [`Builder`] generated, in the order of its languages.
#[derive(Clone, Debug)]
pub struct Generated {
    /// One file per band count and language.
    pub files: Vec<GeneratedFile>,
}

/// One generated file.
#[derive(Clone, Debug)]
pub struct GeneratedFile {
    /// `sh<N>.<ext>`, or `<path><N>.<ext>` for a path.
    pub name: String,
    /// Its language.
    pub lang: Lang,
    /// Its text, or SPIR-V's words.
    pub output: Output,
}

impl Generated {
    /// The output in `lang`, if it was asked for.
    pub fn get(&self, lang: Lang) -> Option<&Output> {
        self.files
            .iter()
            .find(|file| file.lang == lang)
            .map(|file| &file.output)
    }

    /// Writes every file into `directory`, creating it, all or none.
    pub fn write_to(&self, directory: impl AsRef<FsPath>) -> Result<()> {
        let files: Vec<(String, &[u8])> = self
            .files
            .iter()
            .map(|file| (file.name.clone(), file.output.as_bytes()))
            .collect();
        crate::output::write_into(directory.as_ref(), &files)
    }
}

//! shgen as a library for build scripts, in the manner of cbindgen: say
//! what to generate, then [`Builder::generate`] and [`Generated::write_to`].

use std::path::Path as FsPath;

use rayon::prelude::*;

use crate::backends::{Lang, Output};
use crate::brackets::{Window, ZonalKernel};
use crate::error::{Error, Result};
use crate::generate::{Channels, Checked, Pipeline, Request};
use crate::methods::paths::{Path, Terms};
use crate::methods::{Method, TripleProduct};

/// What to generate at one band count, and in which languages.
///
/// The defaults are `shgen emit`'s: the library of [`Method::DEFAULT`]
/// (eq11 and eq11-rot, with the light-list functions), both channel forms,
/// WGSL, prefix `sh_`, batch kernels included. A builder is setters over
/// the one options type, [`Request`], which `shgen emit` makes too, so the
/// two accept and refuse the same options. Nothing is checked until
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
    request: Request,
}

impl Builder {
    /// The library at `bands` bands (1 to 16; checked by `generate`).
    pub fn new(bands: u32) -> Builder {
        Builder {
            request: Request::new(bands),
        }
    }

    fn with(self, set: impl FnOnce(Request) -> Request) -> Builder {
        Builder {
            request: set(self.request),
        }
    }

    /// The methods of the library (default [`Method::DEFAULT`]), or the one
    /// method of a [`path`](Builder::path) (default: the path's own).
    pub fn methods(self, methods: &[Method]) -> Builder {
        self.with(|r| r.methods(methods))
    }

    /// Adds to the library `mul_<kernel>(l)` (T = K^f·L in the normal frame)
    /// and `mul_<kernel>_world(l, angles)` for each zonal function, in both
    /// channel forms.
    pub fn zonal(self, kernels: &[ZonalKernel]) -> Builder {
        self.with(|r| r.zonal(kernels))
    }

    /// One `shade` for a path of the paper's Fig. 3 instead of the library.
    pub fn path(self, path: Path) -> Builder {
        self.with(|r| r.path(path))
    }

    /// The terms of a path's `shade` (default: the path's own, both but
    /// for irradiance, which computes the diffuse term alone).
    pub fn terms(self, terms: Terms) -> Builder {
        self.with(|r| r.terms(terms))
    }

    /// A path's specular lobe: this fixed zonal function about r (`ggx:1/5`,
    /// a `zh` table, …) in place of the Phong lobe of the exponent `s`.
    pub fn lobe(self, lobe: ZonalKernel) -> Builder {
        self.with(|r| r.lobe(lobe))
    }

    /// The forms of the functions that come per channel and in RGB.
    pub fn channels(self, channels: Channels) -> Builder {
        self.with(|r| r.channels(channels))
    }

    /// One file per language, in this order, named `sh<N>.<ext>` (the
    /// path's name instead of `sh` for a path), as `shgen emit --out-dir`.
    pub fn languages(self, languages: &[Lang]) -> Builder {
        self.with(|r| r.languages(languages))
    }

    /// The prefix of every function name (default `sh_`).
    pub fn prefix(self, prefix: &str) -> Builder {
        self.with(|r| r.prefix(prefix))
    }

    /// The functions alone, without batch kernels, in the languages that
    /// have an include mode (WGSL, GLSL; WESL always is one).
    pub fn include(self, include: bool) -> Builder {
        self.with(|r| r.include(include))
    }

    /// naga_oil's `#define_import_path` (WGSL only).
    pub fn import_path(self, import_path: &str) -> Builder {
        self.with(|r| r.import_path(Some(import_path)))
    }

    /// The one batch kernel to write (see `shgen emit --kernel`).
    pub fn kernel(self, kernel: &str) -> Builder {
        self.with(|r| r.kernel(Some(kernel)))
    }

    /// Fuse a·b + c into fma.
    pub fn fma(self, fuse_fma: bool) -> Builder {
        self.with(|r| r.fuse_fma(fuse_fma))
    }

    /// The algorithm of the triple product (default: the band count's
    /// [`TripleProduct::default_for`]), for eq5 and the paths that take it.
    pub fn triple(self, triple: TripleProduct) -> Builder {
        self.with(|r| r.triple(Some(triple)))
    }

    /// The window that scales the ZH of lights (`cap_zh`) and lobes
    /// (`phong_zh`) per band, against ringing (default none).
    pub fn window(self, window: Window) -> Builder {
        self.with(|r| r.window(window))
    }

    /// The command recorded in each file's header; by default the
    /// `shgen emit` command that writes the same files.
    pub fn command_line(self, command_line: &str) -> Builder {
        self.with(|r| r.command_line(command_line))
    }

    /// The request, its options as set, unchecked.
    pub fn request(&self) -> &Request {
        &self.request
    }

    /// Generates every language from one module.
    pub fn generate(&self) -> Result<Generated> {
        self.generate_checked(&self.request.check()?)
    }

    /// `checked`, this builder's, in every language.
    fn generate_checked(&self, checked: &Checked) -> Result<Generated> {
        let outputs = Pipeline::new(checked).outputs()?;
        let stem = self.request.shading_path().map_or("sh", Path::name);
        let files = checked
            .languages()
            .iter()
            .zip(outputs)
            .map(|(&lang, output)| GeneratedFile {
                name: format!("{stem}{}.{}", checked.bands(), lang.file_extension()),
                lang,
                output,
            })
            .collect();
        Ok(Generated { files })
    }

    /// Generates every builder of `builders` as one set of files: every
    /// request is checked before any work starts, then the largest band
    /// count goes first, so that the longest work starts at once. The first
    /// failure is reported in the order given.
    pub fn generate_all(builders: &[Builder]) -> Result<Generated> {
        let several = builders.len() > 1;
        let in_context = |builder: &Builder, e: Error| {
            if several {
                e.context(format!("{} bands", builder.request.bands()))
            } else {
                e
            }
        };
        let checked = builders
            .iter()
            .map(|b| b.request.check().map_err(|e| in_context(b, e)))
            .collect::<Result<Vec<_>>>()?;
        let mut order: Vec<usize> = (0..builders.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(builders[i].request.bands()));
        let mut results: Vec<(usize, Result<Generated>)> = order
            .into_par_iter()
            .map(|i| (i, builders[i].generate_checked(&checked[i])))
            .collect();
        results.sort_by_key(|(i, _)| *i);
        let mut files = Vec::new();
        for ((_, result), builder) in results.into_iter().zip(builders) {
            files.extend(result.map_err(|e| in_context(builder, e))?.files);
        }
        Ok(Generated { files })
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

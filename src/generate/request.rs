//! The options of one generation, as the command line, a build script's
//! [`Builder`](crate::Builder) or a scene give them: nothing checked, until
//! [`Request::check`].

use crate::backends::Lang;
use crate::brackets::{Window, ZonalKernel};
use crate::emit::DEFAULT_PREFIX;
use crate::methods::paths::{Path, Terms};
use crate::methods::{Method, TripleProduct};

use super::{Channels, Contents};

/// What to generate at one band count, and in which languages: the one
/// options type of `shgen emit`, the [`Builder`](crate::Builder) and
/// `shgen scene`.
///
/// The defaults are `shgen emit`'s: the library of [`Method::DEFAULT`],
/// both channel forms, WGSL, prefix `sh_`, batch kernels included.
#[derive(Clone, Debug)]
pub struct Request {
    pub(super) bands: u32,
    pub(super) methods: Vec<Method>,
    pub(super) zonal: Vec<ZonalKernel>,
    pub(super) path: Option<Path>,
    pub(super) terms: Option<Terms>,
    pub(super) lobe: Option<ZonalKernel>,
    /// Contents a caller made (a scene's light set, a path with a cone).
    pub(super) contents: Option<Contents>,
    pub(super) channels: Channels,
    pub(super) languages: Vec<Lang>,
    pub(super) prefix: String,
    pub(super) include: bool,
    pub(super) import_path: Option<String>,
    pub(super) kernel: Option<String>,
    pub(super) fuse_fma: bool,
    pub(super) triple: Option<TripleProduct>,
    pub(super) window: Window,
    pub(super) command_line: Option<String>,
}

impl Request {
    /// The library at `bands` bands (1 to 16; checked by [`Request::check`]).
    pub fn new(bands: u32) -> Request {
        Request {
            bands,
            methods: Vec::new(),
            zonal: Vec::new(),
            path: None,
            terms: None,
            lobe: None,
            contents: None,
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

    /// `contents` that the caller made and checked (a scene's light set, a
    /// path with its cone, a library of its own methods).
    pub fn of(contents: Contents) -> Request {
        Request {
            contents: Some(contents.clone()),
            ..Request::new(contents.bands().get())
        }
    }

    /// The methods of the library (default [`Method::DEFAULT`]), or the one
    /// method of a path (default: the path's own).
    pub fn methods(self, methods: &[Method]) -> Request {
        Request {
            methods: methods.to_vec(),
            ..self
        }
    }

    /// Adds to the library `mul_<kernel>(l)` and `mul_<kernel>_world(l,
    /// angles)` for each zonal function, in both channel forms.
    pub fn zonal(self, kernels: &[ZonalKernel]) -> Request {
        Request {
            zonal: kernels.to_vec(),
            ..self
        }
    }

    /// One `shade` for a path of the paper's Fig. 3 instead of the library.
    pub fn path(self, path: Path) -> Request {
        Request {
            path: Some(path),
            ..self
        }
    }

    /// The terms of a path's `shade` (default: the path's own, both but
    /// for irradiance).
    pub fn terms(self, terms: Terms) -> Request {
        Request {
            terms: Some(terms),
            ..self
        }
    }

    /// A path's specular lobe: this fixed zonal function about r (its f_l
    /// constants, under the window) in place of the Phong lobe of `s`.
    pub fn lobe(self, lobe: ZonalKernel) -> Request {
        Request {
            lobe: Some(lobe),
            ..self
        }
    }

    /// The forms of the functions that come per channel and in RGB.
    pub fn channels(self, channels: Channels) -> Request {
        Request { channels, ..self }
    }

    /// The languages, one output each, in this order.
    pub fn languages(self, languages: &[Lang]) -> Request {
        Request {
            languages: languages.to_vec(),
            ..self
        }
    }

    /// The prefix of every function name (default `sh_`).
    pub fn prefix(self, prefix: &str) -> Request {
        Request {
            prefix: prefix.to_string(),
            ..self
        }
    }

    /// The functions alone, without batch kernels, in the languages that
    /// have an include mode.
    pub fn include(self, include: bool) -> Request {
        Request { include, ..self }
    }

    /// naga_oil's `#define_import_path` (WGSL only).
    pub fn import_path(self, import_path: Option<&str>) -> Request {
        Request {
            import_path: import_path.map(str::to_string),
            ..self
        }
    }

    /// The one batch kernel to write.
    pub fn kernel(self, kernel: Option<&str>) -> Request {
        Request {
            kernel: kernel.map(str::to_string),
            ..self
        }
    }

    /// a·b + c fused into fma.
    pub fn fuse_fma(self, fuse_fma: bool) -> Request {
        Request { fuse_fma, ..self }
    }

    /// The algorithm of the triple product (default: each band count's).
    pub fn triple(self, triple: Option<TripleProduct>) -> Request {
        Request { triple, ..self }
    }

    /// The window that scales the ZH of lights and lobes per band.
    pub fn window(self, window: Window) -> Request {
        Request { window, ..self }
    }

    /// The command recorded in each file's header; by default the `shgen
    /// emit` command that writes the same files ([`Request::emit_command`]).
    pub fn command_line(self, command_line: &str) -> Request {
        Request {
            command_line: Some(command_line.to_string()),
            ..self
        }
    }

    /// Its band count, as given.
    pub fn bands(&self) -> u32 {
        self.bands
    }

    /// Its path, if it asks for one.
    pub fn shading_path(&self) -> Option<Path> {
        self.path
    }

    /// Its languages.
    pub fn langs(&self) -> &[Lang] {
        &self.languages
    }

    /// The `shgen emit` command that generates the same files.
    pub fn emit_command(&self) -> String {
        let mut words = vec![format!("shgen emit --bands {}", self.bands)];
        if let Some(path) = self.path {
            words.push(format!("--path {}", path.name()));
        }
        if let Some(terms) = self.terms {
            words.push(format!("--terms {}", terms.names()));
        }
        if let Some(lobe) = self.lobe {
            words.push(format!("--lobe {lobe}"));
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

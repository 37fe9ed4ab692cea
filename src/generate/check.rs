//! Every rule between a request's options, in one place: the command line,
//! a [`Builder`](crate::Builder) and a scene are checked here alike, so
//! they accept and refuse the same requests with the same messages.

use crate::backends::Lang;
use crate::bands::Bands;
use crate::brackets::Window;
use crate::emit;
use crate::error::{Error, Result};
use crate::ir::Name;
use crate::methods::paths::Shading;
use crate::methods::{self, Method, TripleProduct};

use super::{Channels, Contents, Request};

/// A request whose options hold together: what a [`Pipeline`](super::Pipeline)
/// is made from. Its command line is recorded in the header.
#[derive(Clone, Debug)]
pub struct Checked {
    pub(super) contents: Contents,
    pub(super) channels: Channels,
    pub(super) languages: Vec<Lang>,
    pub(super) prefix: String,
    pub(super) include: bool,
    pub(super) import_path: Option<String>,
    pub(super) kernel: Option<String>,
    pub(super) fuse_fma: bool,
    pub(super) triple: Option<TripleProduct>,
    pub(super) window: Window,
    pub(super) command_line: String,
}

impl Request {
    /// The checked request, or the first rule its options break, as a
    /// usage error.
    pub fn check(&self) -> Result<Checked> {
        check_names(self)?;
        let contents = match &self.contents {
            Some(contents) => contents.clone(),
            None => self.contents()?,
        };
        if self.languages.is_empty() {
            return Err(Error::usage("no language to generate"));
        }
        check_languages(self)?;
        check_substitutes(self, &contents)?;
        Ok(Checked {
            contents,
            channels: self.channels,
            languages: self.languages.clone(),
            prefix: self.prefix.clone(),
            include: self.include,
            import_path: self.import_path.clone(),
            kernel: self.kernel.clone(),
            fuse_fma: self.fuse_fma,
            triple: self.triple,
            window: self.window,
            command_line: self
                .command_line
                .clone()
                .unwrap_or_else(|| self.emit_command()),
        })
    }

    /// The library or the path the options ask for.
    fn contents(&self) -> Result<Contents> {
        let bands = Bands::new(self.bands)?;
        match self.path {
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
                let terms = self.terms.unwrap_or(path.default_terms());
                let shading = Shading::new(bands, path, method, terms)?;
                Ok(Contents::Path(match self.lobe {
                    Some(lobe) => shading.with_lobe(lobe, self.window)?,
                    None => shading,
                }))
            }
            None if self.terms.is_some() => Err(Error::usage(
                "--terms needs a --path: terms are chosen for a path",
            )),
            None if self.lobe.is_some() => Err(Error::usage(
                "--lobe needs a --path: it is the specular lobe of a path's shade",
            )),
            None => {
                let methods = match self.methods.as_slice() {
                    [] => &Method::DEFAULT[..],
                    methods => methods,
                };
                Contents::library_with_zonal(bands, methods, &self.zonal)
            }
        }
    }
}

/// The names' spelling, before anything is built: the prefix's length and
/// what GLSL reserves, and the import path's and kernel's lengths (their
/// characters are checked where the names are emitted).
fn check_names(request: &Request) -> Result<()> {
    emit::check_prefix_spelling(&request.prefix, "--prefix").map_err(Error::usage)?;
    if let Some(import_path) = &request.import_path {
        emit::check_length(import_path, "--import-path", emit::MAX_NAME_CHARS)
            .map_err(Error::usage)?;
    }
    if let Some(kernel) = &request.kernel {
        emit::check_length(kernel, "--kernel", emit::MAX_NAME_CHARS).map_err(Error::usage)?;
    }
    Ok(())
}

/// The options that only some languages take, each for at least one of them.
fn check_languages(request: &Request) -> Result<()> {
    let langs = &request.languages;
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

/// What a request swaps in must have a function to replace: a triple
/// product the triple product, a window a ZH helper.
fn check_substitutes(request: &Request, contents: &Contents) -> Result<()> {
    if let (Some(triple), false) = (request.triple, contents.holds(Name::Triple)) {
        return Err(Error::usage(format!(
            "--triple {} needs the triple product: method eq5, or a path that takes it (prt, cos-light, general)",
            triple.name()
        )));
    }
    let fixed_lobe = matches!(contents, Contents::Path(shading) if shading.lobe().is_some());
    if !request.window.is_none()
        && !contents.holds(Name::CapZh)
        && !contents.holds(Name::PhongZh)
        && !fixed_lobe
    {
        return Err(Error::usage(format!(
            "--window {} scales cap_zh, phong_zh or a --lobe, which this module does not hold (the default methods and the paths with a specular term do)",
            request.window
        )));
    }
    Ok(())
}

impl Contents {
    /// Whether its module holds `name`, known without building it.
    pub fn holds(&self, name: Name) -> bool {
        match self {
            Contents::Library { bands, methods, .. } => {
                methods::library_names(bands.get(), methods).contains(&name)
            }
            Contents::Path(shading) => shading.holds(name),
            Contents::Lights(_) => matches!(name, Name::CapZh | Name::PhongZh),
        }
    }
}

impl Checked {
    /// What the module holds.
    pub fn contents(&self) -> &Contents {
        &self.contents
    }

    /// The band count of its contents.
    pub fn bands(&self) -> Bands {
        self.contents.bands()
    }

    /// The prefix of every emitted name.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// Its languages, in order.
    pub fn languages(&self) -> &[Lang] {
        &self.languages
    }

    /// Its window.
    pub fn window(&self) -> Window {
        self.window
    }
}

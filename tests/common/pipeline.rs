//! The pipeline's stages for the tests: a request checked and run.

use shgen::backends::{Lang, Output};
use shgen::generate::{Pipeline, Request};
use shgen::ir::Module;
use shgen::methods::Method;

/// The library of every method that supports `bands`.
pub fn library(bands: u32) -> Request {
    let methods: Vec<Method> = Method::ALL
        .into_iter()
        .filter(|m| bands <= m.max_bands())
        .collect();
    Request::new(bands).methods(&methods)
}

/// `request`'s optimised and split module.
pub fn optimised(request: &Request) -> Module {
    let checked = request.check().unwrap();
    Pipeline::new(&checked).optimised().clone()
}

/// `request`'s unoptimised module, what each function means.
pub fn meaning(request: &Request) -> Module {
    let checked = request.check().unwrap();
    Pipeline::new(&checked).meaning().clone()
}

/// `request`'s WGSL.
pub fn wgsl(request: &Request) -> String {
    let checked = request.check().unwrap();
    Pipeline::new(&checked).wgsl().unwrap()
}

/// `request`'s optimised module and its WGSL, from one run of the pipeline.
pub fn optimised_and_wgsl(request: &Request) -> (Module, String) {
    let checked = request.check().unwrap();
    let pipeline = Pipeline::new(&checked);
    (pipeline.optimised().clone(), pipeline.wgsl().unwrap())
}

/// `request` in `lang` alone.
pub fn output(request: &Request, lang: Lang) -> Output {
    shgen::generate::generate(&request.clone().languages(&[lang]))
        .unwrap()
        .pop()
        .unwrap()
}

/// `request` in `lang` alone, or its error.
pub fn try_output(request: &Request, lang: Lang) -> shgen::Result<Output> {
    shgen::generate::generate(&request.clone().languages(&[lang])).map(|mut o| o.pop().unwrap())
}

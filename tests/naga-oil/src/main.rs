//! `shgen-naga-oil-compose INCLUDE USER`: adds INCLUDE (a WGSL file with
//! `#define_import_path`) to naga_oil's composer, composes USER (WGSL that
//! `#import`s from it) and prints the composed module as WGSL.

use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderLanguage, ShaderType,
};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [include, user] = args.as_slice() else {
        eprintln!("usage: shgen-naga-oil-compose INCLUDE USER");
        std::process::exit(2);
    };
    let read = |path: &str| std::fs::read_to_string(path).unwrap_or_else(|e| fail(path, e));
    let (include_text, user_text) = (read(include), read(user));
    let mut composer = Composer::default();
    composer
        .add_composable_module(ComposableModuleDescriptor {
            source: &include_text,
            file_path: include,
            language: ShaderLanguage::Wgsl,
            ..Default::default()
        })
        .unwrap_or_else(|e| fail(include, format!("{e:?}")));
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source: &user_text,
            file_path: user,
            shader_type: ShaderType::Wgsl,
            ..Default::default()
        })
        .unwrap_or_else(|e| fail(user, format!("{e:?}")));
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap_or_else(|e| fail(user, format!("{e:?}")));
    let wgsl =
        naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
            .unwrap_or_else(|e| fail(user, e));
    print!("{wgsl}");
}

fn fail(what: &str, error: impl std::fmt::Display) -> ! {
    eprintln!("{what}: {}", error.to_string().replace('\n', " "));
    std::process::exit(1);
}

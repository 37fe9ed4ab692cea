//! Every shader snippet of the README and docs/ is a test: each fenced
//! `wgsl`, `wesl`, `glsl` or `hlsl` block is one of the snippets below,
//! each is found in its document, and each compiles in its language with a
//! kernel around it and spills nothing at 3 and 9 bands on RDNA2 (navi21)
//! or RDNA3 (gfx1100): `shgen isa --shader`, WGSL through naga with wgpu's
//! options. tests/composers.rs dispatches the engine notes on the GPU.

use crate::common;
use crate::composers::{self, GLSL, HLSL, NAGA_OIL, Note, UNITY, WESL, WGPU};

use std::path::{Path, PathBuf};

use common::binary::shgen;
use serde_json::Value;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Language {
    Wgsl,
    Glsl,
    Hlsl,
}

impl Language {
    fn extension(self) -> &'static str {
        match self {
            Language::Wgsl => "wgsl",
            Language::Glsl => "comp",
            Language::Hlsl => "hlsl",
        }
    }
}

struct Snippet {
    /// The document that shows it, from the crate root.
    document: &'static str,
    /// The command that writes its include (WGSL snippets are compiled with
    /// the raw-wgpu include in place of their import), and its text.
    note: &'static Note,
    language: Language,
    /// The kernel the driver compiles around it, and its entry point; none
    /// for declarations, which naga only validates.
    kernel: Option<(&'static str, &'static str)>,
    bands: &'static [u32],
}

/// The fragment shader of docs/cli.md's light-list functions.
const FRAGMENT: Note = Note {
    command: "shgen emit --bands 9 --include -o sh9.wgsl",
    snippet: include_str!("snippets/fragment.wgsl"),
};

/// docs/cli.md's light buffers, as `shgen scene` declares them.
const LIGHT_BUFFERS: Note = Note {
    command: "",
    snippet: include_str!("snippets/light_buffers.wgsl"),
};

/// A G-buffer around the fragment shader's `shade_pixel`, in group 1.
const FRAGMENT_KERNEL: &str = "
@group(1) @binding(0) var<storage, read> gbuffer: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> color: array<vec4<f32>>;

@compute @workgroup_size(64)
fn pixel_kernel(@builtin(global_invocation_id) id: vec3<u32>) {
    let at = id.x * 3u;
    let albedo = vec3<f32>(gbuffer[at].w, gbuffer[at + 1u].w, gbuffer[at + 2u].w);
    color[id.x] = vec4<f32>(shade_pixel(gbuffer[at].xyz, gbuffer[at + 1u].xyz, gbuffer[at + 2u].xyz, albedo), 1.0);
}
";

/// Three channels of 3-band SH and a normal per record, through the
/// include's own batch buffers.
const UNITY_KERNEL: &str = "
[numthreads(64, 1, 1)]
void irradiance_kernel(uint3 id : SV_DispatchThreadID) {
    uint at = id.x * 30;
    float r[9], g[9], b[9];
    for (uint i = 0; i < 9; i++) {
        r[i] = asfloat(sh_batch_input.Load((at + i) * 4));
        g[i] = asfloat(sh_batch_input.Load((at + 9 + i) * 4));
        b[i] = asfloat(sh_batch_input.Load((at + 18 + i) * 4));
    }
    float3 n = asfloat(sh_batch_input.Load3((at + 27) * 4));
    sh_batch_output.Store3(id.x * 12, asuint(irradiance(r, g, b, n)));
}
";

const BANDS: &[u32] = &[3, 9];

fn snippets() -> [Snippet; 7] {
    let lit_wgsl = Some((composers::WGSL_KERNEL, "lit_kernel"));
    [
        Snippet {
            document: "README.md",
            note: &WESL,
            language: Language::Wgsl,
            kernel: lit_wgsl,
            bands: BANDS,
        },
        Snippet {
            document: "README.md",
            note: &NAGA_OIL,
            language: Language::Wgsl,
            kernel: lit_wgsl,
            bands: BANDS,
        },
        Snippet {
            document: "README.md",
            note: &GLSL,
            language: Language::Glsl,
            kernel: Some((composers::GLSL_KERNEL, "main")),
            bands: BANDS,
        },
        Snippet {
            document: "README.md",
            note: &HLSL,
            language: Language::Hlsl,
            kernel: Some((composers::HLSL_KERNEL, "lit_kernel")),
            bands: BANDS,
        },
        Snippet {
            document: "README.md",
            note: &UNITY,
            language: Language::Hlsl,
            kernel: Some((UNITY_KERNEL, "irradiance_kernel")),
            bands: &[3],
        },
        Snippet {
            document: "docs/cli.md",
            note: &FRAGMENT,
            language: Language::Wgsl,
            kernel: Some((FRAGMENT_KERNEL, "pixel_kernel")),
            bands: BANDS,
        },
        Snippet {
            document: "docs/cli.md",
            note: &LIGHT_BUFFERS,
            language: Language::Wgsl,
            kernel: None,
            bands: &[],
        },
    ]
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The fenced shader blocks of a Markdown text.
fn shader_blocks(markdown: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut open: Option<String> = None;
    for line in markdown.lines() {
        match &mut open {
            Some(block) if line == "```" => {
                blocks.push(std::mem::take(block));
                open = None;
            }
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
            None if ["```wgsl", "```wesl", "```glsl", "```hlsl"].contains(&line) => {
                open = Some(String::new());
            }
            None => {}
        }
    }
    blocks
}

fn documents() -> Vec<PathBuf> {
    let mut documents = vec![PathBuf::from("README.md")];
    let docs = std::fs::read_dir(root().join("docs")).unwrap();
    documents.extend(
        docs.map(|entry| PathBuf::from("docs").join(entry.unwrap().file_name()))
            .filter(|path| path.extension().is_some_and(|e| e == "md")),
    );
    documents
}

#[test]
fn every_shader_block_of_the_docs_is_a_tested_snippet() {
    let snippets = snippets();
    let mut found = vec![0; snippets.len()];
    for document in documents() {
        let text = std::fs::read_to_string(root().join(&document)).unwrap();
        for block in shader_blocks(&text) {
            let known = snippets
                .iter()
                .position(|s| Path::new(s.document) == document && s.note.snippet == block);
            let index = known.unwrap_or_else(|| {
                panic!(
                    "{}: a shader block no test compiles:\n{block}",
                    document.display()
                )
            });
            found[index] += 1;
        }
    }
    for (snippet, count) in snippets.iter().zip(found) {
        assert_eq!(
            count, 1,
            "{} shows this snippet {count} times:\n{}",
            snippet.document, snippet.note.snippet
        );
        let document = std::fs::read_to_string(root().join(snippet.document)).unwrap();
        assert!(
            document.contains(snippet.note.command),
            "{}",
            snippet.note.command
        );
    }
}

#[test]
fn the_declarations_validate() {
    for snippet in snippets().iter().filter(|s| s.kernel.is_none()) {
        let text = snippet.note.snippet;
        let module = naga::front::wgsl::parse_str(text)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(text)));
        naga::valid::Validator::new(Default::default(), Default::default())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{e:?}"));
    }
}

/// `text` at `bands` (written for 9): its names and its probe's size.
fn at_bands(text: &str, bands: u32) -> String {
    composers::at_bands(text, bands).replace(", 81>", &format!(", {}>", bands * bands))
}

/// The include `note`'s command writes at `bands`, run once per command
/// and band count into `dir`: its file name and text.
fn include(
    note: &Note,
    bands: u32,
    dir: &Path,
    made: &mut Vec<(String, String, String)>,
) -> (String, String) {
    let command = composers::at_bands(note.command, bands);
    if let Some((_, file, text)) = made.iter().find(|(c, _, _)| *c == command) {
        return (file.clone(), text.clone());
    }
    let folder = dir.join(format!("include-{}", made.len()));
    std::fs::create_dir(&folder).unwrap();
    let file = note.emit(bands, &folder);
    let text = std::fs::read_to_string(folder.join(&file)).unwrap();
    made.push((command, file.clone(), text.clone()));
    (file, text)
}

/// Writes `snippet` at `bands` with its kernel into a folder of `dir`, its
/// include beside it (WGSL: joined before it, in place of any import).
fn write_shader(
    dir: &Path,
    index: usize,
    snippet: &Snippet,
    bands: u32,
    made: &mut Vec<(String, String, String)>,
) -> PathBuf {
    let (kernel, _) = snippet.kernel.expect("a kernel");
    let folder = dir.join(format!("{index}-{bands}"));
    std::fs::create_dir(&folder).unwrap();
    let text = at_bands(snippet.note.snippet, bands);
    let source = match snippet.language {
        Language::Wgsl => {
            let (_, include) = include(&WGPU, bands, dir, made);
            let own: String = text
                .lines()
                .filter(|line| !line.starts_with("import ") && !line.starts_with("#import "))
                .map(|line| format!("{line}\n"))
                .collect();
            format!("{include}{own}{kernel}")
        }
        Language::Glsl | Language::Hlsl => {
            let (file, include) = include(snippet.note, bands, dir, made);
            std::fs::write(folder.join(file), include).unwrap();
            format!("{text}{kernel}")
        }
    };
    let path = folder.join(format!("snippet.{}", snippet.language.extension()));
    std::fs::write(&path, source).unwrap();
    path
}

fn statistic(row: &Value, name: &str) -> f64 {
    row["statistics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .and_then(|s| s["value"].as_f64())
        .unwrap_or_else(|| panic!("no {name} in {row}"))
}

#[test]
fn no_snippet_spills_on_rdna2_or_rdna3() {
    let dir = tempfile::tempdir().unwrap();
    let snippets = snippets();
    // One `shgen isa` per language and entry point, over every band count.
    let mut runs: Vec<(Language, &str, Vec<PathBuf>)> = Vec::new();
    let mut made = Vec::new();
    for (index, snippet) in snippets.iter().enumerate() {
        let Some((_, entry_point)) = snippet.kernel else {
            continue;
        };
        for &bands in snippet.bands {
            let path = write_shader(dir.path(), index, snippet, bands, &mut made);
            match runs
                .iter_mut()
                .find(|(l, e, _)| *l == snippet.language && *e == entry_point)
            {
                Some((_, _, paths)) => paths.push(path),
                None => runs.push((snippet.language, entry_point, vec![path])),
            }
        }
    }
    let mut compiled = 0;
    for (language, entry_point, paths) in &runs {
        let mut args = vec!["isa".to_string(), "--format".into(), "json".into()];
        if *language != Language::Wgsl {
            args.extend(["--entry-point".to_string(), entry_point.to_string()]);
        }
        for path in paths {
            args.extend(["--shader".to_string(), path.display().to_string()]);
        }
        let output = shgen(&args);
        assert!(
            output.status.success(),
            "{language:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let rows: Vec<Value> = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(rows.len(), 2 * paths.len(), "two families per shader");
        for row in &rows {
            for spill in ["Spilled VGPRs", "Spilled SGPRs"] {
                assert_eq!(statistic(row, spill), 0.0, "{spill}: {row}");
            }
        }
        compiled += rows.len();
    }
    assert_eq!(compiled, 2 * (5 * BANDS.len() + 1));
}

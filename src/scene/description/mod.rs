//! The scene file (TOML, or JSON by extension) and its validation into a [`Scene`].
//!
//! `wire` holds what serde reads, `scene` the validated types, `validate`
//! the one from the other and `environment` the environment light's file.

mod environment;
mod scene;
mod validate;
mod wire;

use std::path::Path;

use crate::error::{Error, Result};

pub use scene::{
    DirectionalLight, Dynamic, Frame, Lambert, Lobe, Outputs, Phong, Scene, SphericalLight, Target,
    Visibility,
};
use validate::validate;
use wire::Description;

/// The syntax of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Toml,
    Json,
}

impl Format {
    /// JSON for a `.json` file, TOML otherwise.
    pub fn of_path(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Format::Json,
            _ => Format::Toml,
        }
    }
}

/// Reads and validates the scene file at `path`.
pub fn load(path: &Path) -> Result<Scene> {
    let text = crate::input::read_text(path)?;
    parse(&text, Format::of_path(path), path)
}

/// Parses and validates scene `text` that came from `source` (which locates
/// the environment file and names the scene in messages).
pub fn parse(text: &str, format: Format, source: &Path) -> Result<Scene> {
    let name = source.display();
    let description: Description = match format {
        Format::Toml => toml::from_str(text).map_err(|e| {
            let (line, column) = e
                .span()
                .map_or((1, 1), |span| line_column(text, span.start));
            Error::usage(format!("{name}:{line}:{column}: {}", one_line(e.message())))
        })?,
        Format::Json => serde_json::from_str(text).map_err(|e| {
            let message = e.to_string();
            let message = message
                .rsplit_once(" at line ")
                .map_or(message.as_str(), |(m, _)| m);
            Error::usage(format!(
                "{name}:{}:{}: {}",
                e.line(),
                e.column(),
                one_line(message)
            ))
        })?,
    };
    validate(description, source).map_err(|e| Error::usage(format!("{name}: {e}")))
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..text.floor_char_boundary(offset.min(text.len()))];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brackets::Window;
    use crate::emit::DEFAULT_PREFIX;

    const MINIMAL: &str = r#"
visibility = "none"
[lights]
directional = [{ direction = [0, 0, 1], radiance = [1, 1, 1] }]
[brdf.lambert]
albedo = [0.5, 0.5, 0.5]
[target]
bands = 3
[outputs]
languages = ["wgsl"]
"#;

    fn parse_toml(text: &str) -> Result<Scene> {
        parse(text, Format::Toml, Path::new("s.toml"))
    }

    #[test]
    fn minimal_scene_parses_with_defaults() {
        let scene = parse_toml(MINIMAL).unwrap();
        assert_eq!(
            scene.target,
            Target::Bands {
                bands: 3,
                window: Window::NONE
            }
        );
        assert_eq!(scene.outputs.prefix, DEFAULT_PREFIX);
        assert_eq!(scene.light_frame, Frame::World);
        assert_eq!(scene.dynamic, Dynamic::default());
    }

    #[test]
    fn unknown_key_gives_its_line_and_column() {
        let text = MINIMAL.replace("bands = 3", "bands = 3\ncolour = 1");
        let error = parse_toml(&text).unwrap_err().message;
        assert!(
            error.starts_with("s.toml:9:1: unknown field `colour`"),
            "{error}"
        );
    }

    #[test]
    fn line_column_counts_characters() {
        assert_eq!(line_column("ab\nçd", 5), (2, 2));
        assert_eq!(line_column("x", 0), (1, 1));
    }

    #[test]
    fn json_errors_have_line_and_column() {
        let error = parse("{\n  \"lights\": 3}", Format::Json, Path::new("s.json"))
            .unwrap_err()
            .message;
        assert!(error.starts_with("s.json:2:"), "{error}");
        assert!(!error.contains(" at line "), "{error}");
    }

    #[test]
    fn contradicting_dynamic_visibility_is_rejected() {
        let text = format!("{MINIMAL}\n[dynamic]\nvisibility = true\n");
        let error = parse_toml(&text).unwrap_err().message;
        assert!(error.contains("contradicts"), "{error}");
    }

    #[test]
    fn numbers_beyond_f32_or_not_finite_are_refused_by_field() {
        let spherical = |light: &str| {
            MINIMAL.replace(
                "directional = [{ direction = [0, 0, 1], radiance = [1, 1, 1] }]",
                &format!("spherical = [{light}]"),
            )
        };
        let cases = [
            (
                spherical("{ position = [nan, 0, 5], radius = 0.5, radiance = [1, 1, 1] }"),
                "lights.spherical[0].position must be finite and within f32",
            ),
            (
                spherical("{ position = [0, 0, 5], radius = 0.5, radiance = [1e39, 1, 1] }"),
                "lights.spherical[0].radiance must be finite and within f32",
            ),
            (
                spherical("{ direction = [0, 0, 1], radius = inf, radiance = [1, 1, 1] }"),
                "lights.spherical[0].radius must be finite and within f32",
            ),
            (
                MINIMAL.replace("radiance = [1, 1, 1]", "radiance = [1, -inf, 1]"),
                "lights.directional[0].radiance must be finite and within f32",
            ),
            (
                MINIMAL.replace("albedo = [0.5, 0.5, 0.5]", "albedo = [0.5, 1e300, 0.5]"),
                "brdf.lambert.albedo must be finite and within f32",
            ),
        ];
        for (text, reason) in cases {
            let error = parse_toml(&text).unwrap_err().message;
            assert!(error.contains(reason), "{error}");
        }
        // The largest f32 itself is accepted.
        let largest = MINIMAL.replace("radiance = [1, 1, 1]", "radiance = [3.4028234e38, 1, 1]");
        assert!(parse_toml(&largest).is_ok());
    }
}

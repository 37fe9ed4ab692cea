//! Gaussian splat files: the binary .ply that 3D Gaussian splatting
//! writes (one `vertex` element of `float` properties: x, y, z, optional
//! nx, ny, nz, f_dc_0..2, f_rest_* channel-major, opacity, scale_*, rot_0..3),
//! read strictly and written back with its header as it was.

#[cfg(feature = "gpu")]
mod gpu;
mod rotate;

#[cfg(feature = "gpu")]
pub use gpu::{entry_point, kernel_wgsl};
pub use rotate::{RotationTiming, band_blocks, rotate};

use crate::error::{Error, Result};

/// The most bytes of a splat file: 10⁷ splats of degree 3.
pub const MAX_SPLAT_BYTES: u64 = 4 << 30;

/// A splat file: its header's lines, its property names and its floats,
/// splat by splat.
#[derive(Clone, Debug, PartialEq)]
pub struct SplatFile {
    header: Vec<String>,
    properties: Vec<String>,
    pub values: Vec<f32>,
}

/// SH floats per channel of f_rest at each degree 0..3.
const REST_PER_DEGREE: [usize; 4] = [0, 3, 8, 15];

impl SplatFile {
    /// A file of `count` splats of SH `degree` (0..=3), every value 0 but
    /// the quaternion's w, for tests and tools to fill.
    pub fn new(count: usize, degree: usize, normals: bool) -> SplatFile {
        let mut properties: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
        if normals {
            properties.extend(["nx", "ny", "nz"].map(String::from));
        }
        properties.extend((0..3).map(|c| format!("f_dc_{c}")));
        properties.extend((0..3 * REST_PER_DEGREE[degree]).map(|k| format!("f_rest_{k}")));
        properties.push("opacity".to_string());
        properties.extend((0..3).map(|k| format!("scale_{k}")));
        properties.extend((0..4).map(|k| format!("rot_{k}")));
        let mut header = vec![
            "ply".to_string(),
            "format binary_little_endian 1.0".to_string(),
            format!("element vertex {count}"),
        ];
        header.extend(properties.iter().map(|p| format!("property float {p}")));
        header.push("end_header".to_string());
        let mut file = SplatFile {
            header,
            values: vec![0.0; count * properties.len()],
            properties,
        };
        let (w, stride) = (file.index("rot_0").expect("rot_0"), file.stride());
        for splat in file.values.chunks_exact_mut(stride) {
            splat[w] = 1.0;
        }
        file
    }

    /// Floats per splat.
    pub fn stride(&self) -> usize {
        self.properties.len()
    }

    pub fn count(&self) -> usize {
        self.values.len() / self.stride()
    }

    /// The position of property `name` in a splat, if the file has it.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.properties.iter().position(|p| p == name)
    }

    /// The SH degree, 0..=3, from the number of f_rest properties.
    pub fn degree(&self) -> usize {
        let rest = self
            .properties
            .iter()
            .filter(|p| p.starts_with("f_rest_"))
            .count();
        REST_PER_DEGREE
            .iter()
            .position(|&r| 3 * r == rest)
            .expect("checked when read")
    }

    /// Parses `bytes` read from `file` (named in errors).
    pub fn parse(bytes: &[u8], file: &str) -> Result<SplatFile> {
        let fail = |what: String| Error::usage(format!("{file}: {what}"));
        let end = b"end_header\n";
        let body_start = bytes
            .windows(end.len())
            .position(|w| w == end)
            .map(|at| at + end.len())
            .ok_or_else(|| fail("not a splat file: no end_header line".to_string()))?;
        let text = std::str::from_utf8(&bytes[..body_start])
            .map_err(|_| fail("the header is not text".to_string()))?;
        let header: Vec<String> = text.lines().map(str::to_string).collect();
        if header.first().map(String::as_str) != Some("ply") {
            return Err(fail(
                "not a PLY file: it does not start with `ply`".to_string(),
            ));
        }
        let mut count = None;
        let mut properties = Vec::new();
        for line in &header[1..header.len() - 1] {
            let words: Vec<&str> = line.split_whitespace().collect();
            match words.as_slice() {
                ["format", "binary_little_endian", "1.0"] => {}
                ["format", format, ..] => {
                    return Err(fail(format!(
                        "format {format}: shgen reads binary_little_endian 1.0, as 3DGS writes"
                    )));
                }
                ["comment", ..] | ["obj_info", ..] => {}
                ["element", "vertex", n] if count.is_none() => {
                    count = Some(
                        n.parse::<usize>()
                            .map_err(|_| fail(format!("element vertex {n}: not a count")))?,
                    );
                }
                ["element", name, ..] => {
                    return Err(fail(format!(
                        "element {name}: a splat file holds one element, vertex"
                    )));
                }
                ["property", "float", name] => properties.push(name.to_string()),
                ["property", "list", ..] => {
                    return Err(fail(format!("{line}: a splat file holds no lists")));
                }
                ["property", kind, name] => {
                    return Err(fail(format!(
                        "property {name} is {kind}: 3DGS writes float"
                    )));
                }
                _ => return Err(fail(format!("header line `{line}` is not PLY"))),
            }
        }
        let count = count.ok_or_else(|| fail("no element vertex".to_string()))?;
        check_properties(&properties).map_err(fail)?;
        let stride = properties.len();
        let body = &bytes[body_start..];
        let needed = count
            .checked_mul(stride * 4)
            .ok_or_else(|| fail(format!("element vertex {count}: too many splats")))?;
        if body.len() != needed {
            return Err(fail(match body.len() < needed {
                true => format!(
                    "truncated: {count} splats of {stride} floats need {needed} bytes after the header, the file has {}",
                    body.len()
                ),
                false => format!("{} bytes after the {count} splats", body.len() - needed),
            }));
        }
        let values: Vec<f32> = body
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        if let Some(at) = values.iter().position(|v| !v.is_finite()) {
            return Err(fail(format!(
                "splat {}: {} is {}",
                at / stride,
                properties[at % stride],
                values[at]
            )));
        }
        Ok(SplatFile {
            header,
            properties,
            values,
        })
    }

    /// The file's bytes: its header as read, then its floats.
    pub fn bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.values.len() * 4 + 64 * self.header.len());
        for line in &self.header {
            out.extend_from_slice(line.as_bytes());
            out.push(b'\n');
        }
        for v in &self.values {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }
}

/// Whether `properties` are a splat's: x, y, z, f_dc_0..2 and rot_0..3,
/// and f_rest_0.. in order, as many as SH of degree 0 to 3 holds.
fn check_properties(properties: &[String]) -> std::result::Result<(), String> {
    let required = [
        "x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "rot_0", "rot_1", "rot_2", "rot_3",
    ];
    if let Some((k, name)) = properties
        .iter()
        .enumerate()
        .find(|(k, name)| properties[..*k].contains(name))
    {
        return Err(format!("property {name} appears twice (again at {k})"));
    }
    if let Some(missing) = required
        .iter()
        .find(|r| !properties.iter().any(|p| p == *r))
    {
        return Err(format!("no property {missing}: not a Gaussian splat file"));
    }
    let rest: Vec<&String> = properties
        .iter()
        .filter(|p| p.starts_with("f_rest_"))
        .collect();
    for (k, name) in rest.iter().enumerate() {
        if **name != format!("f_rest_{k}") {
            return Err(format!(
                "the f_rest properties must be f_rest_0, f_rest_1, … in order: found {name} at {k}"
            ));
        }
    }
    if !REST_PER_DEGREE.iter().any(|&r| 3 * r == rest.len()) {
        return Err(format!(
            "{} f_rest properties: SH of degree 0 to 3 has 0, 9, 24 or 45",
            rest.len()
        ));
    }
    Ok(())
}

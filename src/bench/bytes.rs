//! The little-endian contents of the bench's GPU buffers.

/// Little-endian buffer contents.
#[derive(Default)]
pub(super) struct Bytes(pub(super) Vec<u8>);

impl Bytes {
    pub(super) fn f32(&mut self, value: f32) {
        self.0.extend(value.to_le_bytes());
    }

    pub(super) fn u32(&mut self, value: u32) {
        self.0.extend(value.to_le_bytes());
    }

    pub(super) fn vec4(&mut self, xyz: [f32; 3], w: f32) {
        for value in xyz {
            self.f32(value);
        }
        self.f32(w);
    }

    /// Zero-pads to the next multiple of `stride`.
    pub(super) fn pad_to(&mut self, stride: usize) {
        self.0.resize(self.0.len().next_multiple_of(stride), 0);
    }
}

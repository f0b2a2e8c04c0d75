//! NumPy `.npy` files (format version 1.0), written by hand: a magic string, a header
//! dictionary padded to a multiple of 64 bytes, then the raw little-endian values in C
//! (row-major) order.

/// The element type of an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NpyType {
    F32,
    U32,
}

impl NpyType {
    fn descr(self) -> &'static str {
        match self {
            NpyType::F32 => "<f4",
            NpyType::U32 => "<u4",
        }
    }
}

/// The bytes of an `.npy` file of `shape` holding `values` (4-byte words, already in
/// row-major order; `values.len()` is the product of `shape`).
pub fn encode(kind: NpyType, shape: &[usize], values: impl Iterator<Item = [u8; 4]>) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape_text = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut header = format!(
        "{{'descr': '{}', 'fortran_order': False, 'shape': {shape_text}, }}",
        kind.descr()
    );
    // magic (6) + version (2) + header length (2) + header, ending in '\n', to 64 bytes.
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + 4 * shape.iter().product::<usize>());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    values.for_each(|v| bytes.extend_from_slice(&v));
    bytes
}

/// An `.npy` of f32 values.
pub fn encode_f32(shape: &[usize], values: impl Iterator<Item = f32>) -> Vec<u8> {
    encode(NpyType::F32, shape, values.map(f32::to_le_bytes))
}

/// An `.npy` of u32 values.
pub fn encode_u32(shape: &[usize], values: impl Iterator<Item = u32>) -> Vec<u8> {
    encode(NpyType::U32, shape, values.map(u32::to_le_bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_padded_to_64_bytes() {
        let bytes = encode_f32(&[2, 3], [1.0f32; 6].into_iter());
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        assert_eq!(bytes[10 + header_len - 1], b'\n');
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(header.contains("'shape': (2, 3)"), "{header}");
        assert_eq!(bytes.len(), 10 + header_len + 24);
        assert_eq!(&bytes[10 + header_len..][..4], &1.0f32.to_le_bytes());
    }
}

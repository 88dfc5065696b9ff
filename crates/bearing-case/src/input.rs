//! Reading an input file (a case, a sweep spec, a base case) with a bound.
//!
//! `std::fs::read_to_string` reads `/dev/zero` until memory runs out and
//! waits forever on a FIFO nobody writes. Inputs are small text files, so
//! anything that is not a regular file is refused before it is opened, and
//! a file is read to at most [`MAX_INPUT_BYTES`].

use std::io::Read as _;
use std::path::Path;

/// The largest input file read: 16 MiB. The repository's largest spec is a
/// few KiB; a spec's text is also copied into its table's metadata.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Reads the text of an input file: a regular file (or a link to one) of
/// at most [`MAX_INPUT_BYTES`], in UTF-8. The error says what was wrong,
/// without the path (the caller names it).
pub fn read_input_file(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    let metadata = std::fs::metadata(path)?;
    if !metadata.is_file() {
        let what = if metadata.is_dir() {
            "a folder"
        } else {
            "a device, FIFO or socket"
        };
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("not a regular file ({what}); an input must be a text file"),
        ));
    }
    let too_large = || {
        Error::new(
            ErrorKind::InvalidData,
            format!(
                "larger than {} MiB, the largest input read",
                MAX_INPUT_BYTES >> 20
            ),
        )
    };
    if metadata.len() > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    // The file may have grown since its metadata was read.
    std::fs::File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_large());
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::new(
            ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_folders_and_large_files_are_refused() {
        let dev = read_input_file(Path::new("/dev/zero")).unwrap_err();
        assert!(dev.to_string().contains("not a regular file"), "{dev}");
        let dir = std::env::temp_dir().join(format!("bearing-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let folder = read_input_file(&dir).unwrap_err();
        assert!(folder.to_string().contains("a folder"), "{folder}");
        let large = dir.join("large.toml");
        let file = std::fs::File::create(&large).unwrap();
        file.set_len(MAX_INPUT_BYTES + 1).unwrap();
        let error = read_input_file(&large).unwrap_err();
        assert!(error.to_string().contains("larger than 16 MiB"), "{error}");
        let small = dir.join("small.toml");
        std::fs::write(&small, "a = 1\n").unwrap();
        assert_eq!(read_input_file(&small).unwrap(), "a = 1\n");
        std::fs::remove_dir_all(&dir).ok();
    }
}

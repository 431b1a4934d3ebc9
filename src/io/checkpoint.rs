//! Restartable state files (bincode), written atomically. What a run's checkpoint holds is the
//! run driver's ([`crate::run::checkpoint::Checkpoint`]).
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::Path;

/// Errors reading or writing a checkpoint.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// I/O.
    #[error("checkpoint {path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Error.
        source: std::io::Error,
    },
    /// Encoding.
    #[error("checkpoint {path}: {message}")]
    Codec {
        /// Path.
        path: String,
        /// Message.
        message: String,
    },
}

/// Write `value` to `path` atomically (temporary file, then rename).
pub fn write<T: Serialize>(path: &Path, value: &T) -> Result<(), CheckpointError> {
    let p = path.display().to_string();
    let bytes = bincode::serialize(value).map_err(|e| CheckpointError::Codec {
        path: p.clone(),
        message: e.to_string(),
    })?;
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).map_err(|source| CheckpointError::Io {
        path: p.clone(),
        source,
    })?;
    std::fs::rename(&tmp, path).map_err(|source| CheckpointError::Io { path: p, source })
}

/// Read what [`write()`] wrote.
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T, CheckpointError> {
    let p = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
        path: p.clone(),
        source,
    })?;
    bincode::deserialize(&bytes).map_err(|e| CheckpointError::Codec {
        path: p,
        message: e.to_string(),
    })
}

//! Every file format Umbra reads or writes: TOML scene files, OBJ/MTL, glTF
//! and images. The only library crate that touches the file system.
//!
//! Step 2 fills this crate.

//! Runnable examples for synctrack; see the `[[example]]` programs in this folder.

//! synctrack-sweep (under construction).

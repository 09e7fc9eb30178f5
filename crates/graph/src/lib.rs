//! synctrack-graph (under construction).

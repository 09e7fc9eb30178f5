//! synctrack-report (under construction).

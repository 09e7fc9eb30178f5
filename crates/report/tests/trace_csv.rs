//! `read_trace_csv` against files written by hand: known values in shuffled columns, and
//! errors that name the file, line, column and reason.

mod common;
use common::out_dir;
use synctrack_report::{ReportError, read_trace_csv};

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let path = out_dir(&format!("csv-{name}")).join("trace.csv");
    std::fs::write(&path, text).unwrap();
    path
}

/// Two followers, three rows, columns in a scrambled order plus an unknown extra column.
const GOOD: &str = "\
u_2,t,y_1,extra,y_d,u_1,s_1,theta_norm_1,phi_hat_1,eta_1,y_2,s_2,theta_norm_2,phi_hat_2,eta_2
-3.5,0.00,4.3,9,5.5,75.6,1.0,0.0,0.0,95.3567,4.8,2.0,0.0,0.0,95.3567
 -3.0 ,0.01,4.31,9,5.49,75.5,0.9,0.1,0.01,95.36,4.79,1.9,0.2,0.02,95.35
NaN,0.02,4.32,9,5.48,75.4,0.8,0.2,0.02,95.37,4.78,1.8,0.3,0.03,95.34
";

#[test]
fn reads_known_values_from_shuffled_columns() {
    let tr = read_trace_csv(&write("good", GOOD)).unwrap();
    assert_eq!(tr.followers(), 2);
    assert_eq!(tr.t, vec![0.0, 0.01, 0.02]);
    assert_eq!(tr.y_d, vec![5.5, 5.49, 5.48]);
    let a1 = &tr.agents[0];
    assert_eq!(a1.y, vec![4.3, 4.31, 4.32]);
    assert_eq!(a1.u, vec![75.6, 75.5, 75.4]);
    assert_eq!(a1.s, vec![1.0, 0.9, 0.8]);
    // The law's diagnostics, in the order they first appear in the header.
    assert_eq!(tr.diagnostic_names, ["theta_norm", "phi_hat"]);
    assert_eq!(a1.diagnostics[0], vec![0.0, 0.1, 0.2]);
    assert_eq!(a1.diagnostics[1], vec![0.0, 0.01, 0.02]);
    assert_eq!(a1.eta, vec![vec![95.3567, 95.36, 95.37]]);
    let a2 = &tr.agents[1];
    assert_eq!(a2.y, vec![4.8, 4.79, 4.78]);
    assert_eq!(&a2.u[..2], &[-3.5, -3.0]); // spaces around a cell are trimmed
    assert!(a2.u[2].is_nan()); // a diverged run's NaN is kept
    assert_eq!(a2.eta1(), Some(&[95.3567, 95.35, 95.34][..]));
    assert_eq!(tr.u_limit, None);
}

#[test]
fn missing_column_is_named() {
    // Every per-follower column present for one follower must be there for all: without
    // `phi_hat_2`, follower 2 lacks a diagnostic that follower 1 has.
    let text = GOOD
        .replace(",phi_hat_2,", ",")
        .lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            if !l.starts_with("u_2") {
                cells.remove(13);
            }
            cells.join(",")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let path = write("missing", &text);
    let err = read_trace_csv(&path).unwrap_err();
    assert!(
        matches!(&err, ReportError::MissingColumn { column, .. } if column == "phi_hat_2"),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("trace.csv") && msg.contains("`phi_hat_2`"),
        "{msg}"
    );
    let no_t = GOOD.replacen("u_2,t,", "u_2,time,", 1);
    let err = read_trace_csv(&write("missing-t", &no_t)).unwrap_err();
    assert!(err.to_string().contains("missing column `t`"), "{err}");
}

#[test]
fn bad_cell_names_line_column_and_text() {
    // the third line of the file (second data row), column y_1
    let text = GOOD.replacen("0.01,4.31,", "0.01,four,", 1);
    let err = read_trace_csv(&write("badcell", &text)).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("line 3") && msg.contains("`y_1`") && msg.contains("`four` is not a number"),
        "{msg}"
    );
    let empty = GOOD.replacen("0.01,4.31,", "0.01,,", 1);
    let msg = read_trace_csv(&write("emptycell", &empty))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("line 3") && msg.contains("empty cell"),
        "{msg}"
    );
}

#[test]
fn short_row_duplicate_header_and_no_rows_are_format_errors() {
    let short = GOOD.replacen(",95.34\n", "\n", 1);
    let msg = read_trace_csv(&write("short", &short))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("line 4") && msg.contains("14 fields but the header has 15"),
        "{msg}"
    );
    let dup = GOOD.replacen("extra", "t", 1);
    let msg = read_trace_csv(&write("dup", &dup)).unwrap_err().to_string();
    assert!(
        msg.contains("line 1") && msg.contains("`t` appears twice"),
        "{msg}"
    );
    let header_only = GOOD.lines().next().unwrap().to_string() + "\n";
    let msg = read_trace_csv(&write("header", &header_only))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("no data rows"), "{msg}");
}

#[test]
fn unreadable_file_is_an_io_error_naming_it() {
    let path = out_dir("csv-absent").join("nope.csv");
    let err = read_trace_csv(&path).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }) && err.to_string().contains("nope.csv"));
}

#[test]
fn a_recorded_subset_of_followers_keeps_its_ids() {
    // followers 2 and 7 of a larger team
    let text = GOOD.replace("_1", "_7");
    let tr = read_trace_csv(&write("subset", &text)).unwrap();
    assert_eq!(tr.agent_ids, vec![2, 7]);
    assert_eq!(tr.agents[1].y, vec![4.3, 4.31, 4.32]); // the former y_1 column, now y_7
    assert_eq!(tr.agents[0].y, vec![4.8, 4.79, 4.78]);
}

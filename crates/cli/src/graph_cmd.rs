//! `synctrack graph check FILE [--json]`: Theorem 1's hypothesis and certificate.
//!
//! Exit 0 when every follower is reachable from the leader, 1 when not, 2 for a file that
//! cannot be read or is not a valid graph (the message names the file and the reason).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Subcommand;
use synctrack_graph::{Certificate, CertifyOptions, DEFAULT_DENSE_LIMIT, GraphSource, Work};

use crate::Failure;

/// Graph subcommands.
#[derive(Debug, Subcommand)]
pub enum GraphCommand {
    /// Check a graph file against Theorem 1.
    ///
    /// FILE is a graph file `{"followers": N, "edges": [{"from": j, "to": i, "weight": w}]}`
    /// (node 0 is the leader; an edge j -> i means i receives j's state) or a generator
    /// `{"generator": {"kind": "random-digraph", "followers": N, "mean_in_degree": 3, "seed": 1}}`.
    /// Exit 0 when every follower is reachable from the leader, 1 when not, 2 for a bad file.
    Check {
        /// Graph file (JSON).
        file: PathBuf,
        /// Print one JSON object instead of the readable report.
        #[arg(long)]
        json: bool,
        /// Largest matrix size N + 1 for the dense spectral fields (symmetric part,
        /// ‖L⁻¹‖₂); above it they are null. Also bounds the block work (Σ m³ over cycle
        /// blocks of m nodes).
        #[arg(long, default_value_t = DEFAULT_DENSE_LIMIT)]
        dense_limit: usize,
    },
}

/// Dispatch a graph subcommand.
pub fn main(cmd: GraphCommand) -> Result<(), Failure> {
    match cmd {
        GraphCommand::Check {
            file,
            json,
            dense_limit,
        } => check(&file, json, dense_limit),
    }
}

fn check(file: &Path, json: bool, dense_limit: usize) -> Result<(), Failure> {
    let text = std::fs::read_to_string(file).map_err(|e| {
        Failure::BadInput(format!("cannot read graph file `{}`: {e}", file.display()))
    })?;
    let graph = GraphSource::from_json_str(&text)
        .and_then(|source| source.build())
        .map_err(|e| Failure::BadInput(format!("graph file `{}`: {e}", file.display())))?;
    let cert = synctrack_graph::certify(&graph, &CertifyOptions { dense_limit });
    let out = if json {
        let mut s = serde_json::to_string_pretty(&cert)
            .map_err(|e| Failure::Failed(format!("cannot serialise the certificate: {e}")))?;
        s.push('\n');
        s
    } else {
        report(file, &cert)
    };
    // no println!: it panics when stdout is closed (`| head`)
    std::io::stdout()
        .write_all(out.as_bytes())
        .map_err(|e| Failure::Failed(format!("cannot write to stdout: {e}")))?;
    if cert.holds() {
        Ok(())
    } else {
        Err(Failure::Failed(format!(
            "graph file `{}`: Theorem 1's hypothesis does not hold: {} of {} followers are not reachable from the leader ({})",
            file.display(),
            cert.unreachable.len(),
            cert.followers,
            id_list(&cert.unreachable, 20)
        )))
    }
}

fn id_list(ids: &[usize], max: usize) -> String {
    let mut s = ids
        .iter()
        .take(max)
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(", ");
    if ids.len() > max {
        let _ = write!(s, ", ... ({} more)", ids.len() - max);
    }
    s
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// The readable report: verdict, certificate, unreachable followers.
fn report(file: &Path, c: &Certificate) -> String {
    let n = c.followers + 1;
    let mut out = String::new();
    if c.holds() {
        let _ = writeln!(
            out,
            "{}: Theorem 1 holds: all {} followers are reachable from the leader (node 0).",
            file.display(),
            c.followers
        );
    } else {
        let _ = writeln!(
            out,
            "{}: Theorem 1 does NOT hold: {} of {} followers are not reachable from the leader (node 0).",
            file.display(),
            c.unreachable.len(),
            c.followers
        );
    }
    let dense_na = match c.dense_spectra {
        Work::OverLimit => format!("n/a (N + 1 = {n} > dense limit {})", c.dense_limit),
        _ => "n/a (dense solver did not converge)".to_string(),
    };
    let block_na = match c.block_spectra {
        Work::OverLimit => format!(
            "n/a (cycle blocks too large for dense limit {}; largest {})",
            c.dense_limit, c.largest_cycle_block
        ),
        _ => "n/a (eigen-solver did not converge)".to_string(),
    };
    let num = |v: Option<f64>, na: &str| match v {
        Some(x) => format!("{x:.6}"),
        None => na.to_string(),
    };
    let singular_or = |na: &str, computed: bool| {
        if computed && !c.nonsingular {
            "n/a (L is singular)".to_string()
        } else {
            na.to_string()
        }
    };
    let block_inv = singular_or(&block_na, c.block_spectra == Work::Computed);
    let dense_inv = singular_or(&dense_na, c.dense_spectra == Work::Computed);
    let rows: Vec<(&str, String)> = vec![
        (
            "followers / edges",
            format!("{} / {}", c.followers, c.edges),
        ),
        (
            "spanning tree rooted at the leader",
            yes_no(c.spanning_tree).into(),
        ),
        ("A sub-stochastic", yes_no(c.sub_stochastic).into()),
        ("L nonsingular M-matrix", yes_no(c.m_matrix).into()),
        ("L nonsingular", yes_no(c.nonsingular).into()),
        (
            "acyclic",
            format!(
                "{} (largest cycle block: {})",
                yes_no(c.acyclic),
                c.largest_cycle_block
            ),
        ),
        ("rho(A)", num(c.spectral_radius_a, &block_na)),
        ("min Re lambda(L)", num(c.min_real_eig_l, &block_na)),
        (
            "rho(L^-1) (Lemma 2's lambda_max)",
            num(c.inv_l_spectral_radius, &block_inv),
        ),
        (
            "min eig of (L + L^T)/2",
            num(c.symmetric_part_min_eig, &dense_na),
        ),
        (
            "x^T L x > 0 for all x != 0",
            match c.symmetric_part_positive_definite {
                Some(b) => yes_no(b).into(),
                None => dense_na.clone(),
            },
        ),
        ("||L^-1||_2", num(c.inv_l_norm2, &dense_inv)),
        ("||L^-1||_inf", num(c.inv_l_norm_inf, &block_inv)),
    ];
    let _ = writeln!(
        out,
        "Certificate (extended {n}x{n} matrices, A row-normalised, L = I - A):"
    );
    for (name, value) in rows {
        let _ = writeln!(out, "  {name:<36} {value}");
    }
    if c.unreachable.is_empty() {
        let _ = writeln!(out, "Unreachable followers: none");
    } else {
        let _ = writeln!(
            out,
            "Unreachable followers ({}): {}",
            c.unreachable.len(),
            id_list(&c.unreachable, usize::MAX)
        );
    }
    out
}

//! `kill -9` and `--resume`: the smoke sweep is killed (SIGKILL) again and again, each time
//! after a new result line appears, with a torn line left behind once; resuming finishes it
//! with every run recorded exactly once and the same records as an uninterrupted sweep.

mod sweep_support;

use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

use sweep_support::*;

fn spawn(out: &std::path::Path, resume: bool) -> Child {
    let mut cmd = synctrack();
    cmd.arg("sweep")
        .arg(smoke())
        .arg("--out")
        .arg(out)
        .args(["--jobs", "1"]);
    if resume {
        cmd.arg("--resume");
    }
    cmd.stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

#[test]
fn killed_sweeps_resume_to_the_uninterrupted_result() {
    let reference = tmp("resume_reference");
    ok(&sweep(&smoke(), &reference, &["--jobs", "1"]));

    let out = tmp("resume_killed");
    let mut kills_mid_sweep = 0;
    for round in 0..3 * SMOKE_RUNS {
        let before = complete_lines(&out);
        let mut child = spawn(&out, round > 0);
        let deadline = Instant::now() + Duration::from_secs(60);
        // Wait for one more line (or the end), then kill at once.
        let finished = loop {
            if let Some(status) = child.try_wait().unwrap() {
                assert!(status.success(), "round {round}: exit {status:?}");
                break true;
            }
            if complete_lines(&out) > before {
                break false;
            }
            assert!(Instant::now() < deadline, "round {round}: no progress");
            std::thread::sleep(Duration::from_millis(1));
        };
        if finished {
            break;
        }
        child.kill().unwrap(); // SIGKILL on Unix
        child.wait().unwrap();
        if complete_lines(&out) < SMOKE_RUNS {
            kills_mid_sweep += 1;
        }
        if round == 0 {
            // What a kill during a write would leave: half a record, no newline.
            use std::io::Write;
            let mut f = std::fs::OpenOptions::new()
                .append(true)
                .open(out.join("results.jsonl"))
                .unwrap();
            f.write_all(br#"{"run":"0123456789abcdef","params":{"contr"#)
                .unwrap();
        }
    }
    eprintln!("killed {kills_mid_sweep} times mid-sweep");
    assert!(
        kills_mid_sweep >= 1,
        "the sweep always finished before it could be killed"
    );
    // One more resume after the end does nothing and succeeds.
    ok(&sweep(&smoke(), &out, &["--jobs", "1", "--resume"]));

    let ids = ids(&out);
    let distinct: std::collections::BTreeSet<&String> = ids.iter().collect();
    assert_eq!(ids.len(), SMOKE_RUNS, "lines: {ids:?}");
    assert_eq!(distinct.len(), SMOKE_RUNS);
    assert_eq!(canonical(&out), canonical(&reference));
    // The torn half line was cut away: the file ends with a newline and every line parses.
    let text = std::fs::read_to_string(out.join("results.jsonl")).unwrap();
    assert!(text.ends_with('\n'));
    assert!(!text.contains("contr\""));
}

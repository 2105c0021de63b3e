//! `gauntlet report`: the HTML page loads in headless Chromium with no errors and every
//! figure is drawn.

use std::path::{Path, PathBuf};
use std::process::Command;

use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO};
use gauntlet_scenarios::glove_fuzzy_ur3e::run;

fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

fn recorded(dir: &Path) -> PathBuf {
    let loaded = Loaded::embedded()
        .and_then(|l| l.with_time_limit(20.0))
        .expect("loads");
    let path = dir.join("run.mcap");
    let opts = RunOptions {
        record: Some(path.clone()),
        ..RunOptions::default()
    };
    run(&loaded, opts, &mut ()).expect("runs");
    path
}

#[test]
fn the_report_draws_every_figure_in_headless_chromium() {
    let dir = std::env::temp_dir().join(format!("gauntlet-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mcap = recorded(&dir);
    check(
        &dir,
        &mcap,
        &[
            "fig4", "fig8-10", "fig13-14", "fig15-18", "fig17", "fig19", "latency",
        ],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_dual_arm_report_draws_seed_002s_figures_in_headless_chromium() {
    let dir = std::env::temp_dir().join(format!("gauntlet-report-dual-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mcap = dir.join("dual.mcap");
    let opts = RunOptions {
        record: Some(mcap.clone()),
        ..RunOptions::default()
    };
    dual_arm::run(DUAL_SCENARIO, "embedded", opts, &mut ()).expect("runs");
    let page = check(&dir, &mcap, &["fig5", "clearance", "holds"]);
    // The summary table reads as numbers, not raw floats or `null`.
    assert!(
        !page.contains("null") && !page.contains("0000000"),
        "raw values in the table"
    );
    assert!(page.contains("× hold") && page.contains("hold: environment_collision"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Write the report of `mcap`, check that it holds exactly the figures `ids` and no network
/// reference, and that headless Chromium draws every one of them with no error. Returns the page.
fn check(dir: &Path, mcap: &Path, ids: &[&str]) -> String {
    let html = mcap.with_extension("html");
    let out = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args([
            "report".as_ref(),
            mcap.as_os_str(),
            "--out".as_ref(),
            html.as_os_str(),
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let page = std::fs::read_to_string(&html).expect("written");
    assert_eq!(page.matches("<figure").count(), ids.len());
    // No network: nothing is loaded from elsewhere (SVG's namespace URLs are only names).
    assert!(!page.contains("src=\"http") && !page.contains("href=\"http"));
    for id in ids {
        assert!(page.contains(&format!("id=\"{id}\"")), "{id}");
    }

    let Some(browser) = chromium() else {
        // tools/setup.sh installs Chromium from Debian; the CI test command runs it first.
        assert!(
            std::env::var_os("GAUNTLET_REFERENCE_PYTHON").is_none(),
            "tools/setup.sh ran but /usr/bin/chromium is missing"
        );
        eprintln!("chromium not installed: browser check skipped (tools/setup.sh installs it)");
        return page;
    };
    let profile = dir.join(format!(
        "profile-{}",
        mcap.file_stem().and_then(|s| s.to_str()).unwrap_or("x")
    ));
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    let body = dom
        .lines()
        .find(|l| l.contains("<body"))
        .unwrap_or_else(|| panic!("no body in the dumped DOM: {dom:.400}"));
    assert!(!body.contains("data-errors"), "script errors: {body}");
    let n = ids.len();
    assert!(
        body.contains(&format!("data-figures=\"{n}\""))
            && body.contains(&format!("data-drawn=\"{n}\"")),
        "not every figure drawn: {body}"
    );
    let console_errors: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("CONSOLE") && (l.contains("Uncaught") || l.contains("rror")))
        .collect();
    assert!(console_errors.is_empty(), "{console_errors:?}");
    page
}

//! The README and the book under `docs/` checked against the tree and the binary: every relative
//! link resolves (file and heading), and every `gauntlet …` command line they show parses
//! against the binary's own argument definitions.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// README.md and every Markdown file under docs/.
fn pages() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("docs folder") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut out = vec![root().join("README.md")];
    walk(&root().join("docs"), &mut out);
    out.sort();
    out
}

/// A heading's anchor as mdBook and GitHub make it: lower case, spaces to `-`, other
/// punctuation dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// A page's lines, each with whether it is inside a fenced code block (the fences themselves
/// left out).
fn lines(text: &str) -> Vec<(bool, &str)> {
    let mut fence = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with("```") {
            fence = !fence;
        } else {
            out.push((fence, line));
        }
    }
    out
}

/// The anchors of a page's headings (outside code blocks).
fn anchors(text: &str) -> Vec<String> {
    lines(text)
        .into_iter()
        .filter(|(code, l)| !code && l.starts_with('#'))
        .map(|(_, l)| anchor(l.trim_start_matches('#')))
        .collect()
}

/// `[text](target)` links, outside code.
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (_, line) in lines(text).into_iter().filter(|(code, _)| !code) {
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            let Some(end) = after.find(')') else { break };
            out.push(after[..end].to_owned());
            rest = &after[end..];
        }
    }
    out
}

#[test]
fn every_relative_link_of_the_docs_resolves() {
    let mut bad = Vec::new();
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("readable");
        for link in links(&text) {
            if link.contains("://") || link.starts_with("mailto:") {
                continue;
            }
            let (file, frag) = match link.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (link.as_str(), None),
            };
            let target = if file.is_empty() {
                page.clone()
            } else {
                page.parent().expect("a folder").join(file)
            };
            if !target.exists() {
                bad.push(format!("{}: `{link}`: no such file", page.display()));
                continue;
            }
            if let Some(frag) = frag
                && target.extension().is_some_and(|x| x == "md")
            {
                let t = std::fs::read_to_string(&target).expect("readable");
                if !anchors(&t).iter().any(|a| a == frag) {
                    bad.push(format!("{}: `{link}`: no such heading", page.display()));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// Split a shell command line into words (single and double quotes; no expansion).
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quote = None;
    let mut any = false;
    for c in line.chars() {
        match (quote, c) {
            (None, '\'' | '"') => {
                quote = Some(c);
                any = true;
            }
            (Some(q), c) if c == q => quote = None,
            (None, c) if c.is_whitespace() => {
                if any {
                    out.push(std::mem::take(&mut word));
                    any = false;
                }
            }
            (_, c) => {
                word.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(word);
    }
    out
}

/// The `gauntlet …` command lines of a page: lines of code blocks, and code spans, that begin
/// with `gauntlet ` (after a `$ ` prompt or `cargo run [--release] -- `), cut at a pipe, a
/// redirection, `&&`, `;` or a comment.
fn command_lines(text: &str) -> Vec<String> {
    let mut candidates = Vec::new();
    for (code, line) in lines(text) {
        if code {
            candidates.push(line.trim().to_owned());
        } else {
            for (k, span) in line.split('`').enumerate() {
                if k % 2 == 1 {
                    candidates.push(span.to_owned());
                }
            }
        }
    }
    candidates
        .into_iter()
        .filter_map(|c| {
            let c = c.trim_start_matches("$ ").trim();
            let c = ["cargo run -- ", "cargo run --release -- "]
                .iter()
                .find_map(|p| c.strip_prefix(p))
                .map(|r| format!("gauntlet {r}"))
                .unwrap_or_else(|| c.to_owned());
            let rest = c.strip_prefix("gauntlet ")?;
            let cut = [" | ", " > ", " 2>", " && ", "; ", " #", " &"]
                .iter()
                .filter_map(|s| rest.find(s))
                .min()
                .unwrap_or(rest.len());
            Some(rest[..cut].trim().to_owned())
        })
        .filter(|c| !c.is_empty())
        .collect()
}

#[test]
fn every_gauntlet_command_line_in_the_docs_parses() {
    let mut bad = Vec::new();
    let mut n = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).expect("readable");
        for line in command_lines(&text) {
            let mut args = words(&line);
            // Placeholders and elisions are the reader's to fill: a line that shows one is an
            // outline, not a command.
            if args
                .iter()
                .any(|a| a.contains('…') || a.contains('|') || a.contains("..."))
            {
                continue;
            }
            // A synopsis: `[--json]` is an option it may take, and an upper-case word (`N`, `HZ`,
            // `FILE`, `--live[=PORT]`) a value the reader supplies: a number parses as any.
            for a in &mut args {
                a.retain(|c| c != '[' && c != ']');
                let (head, value) = match a.split_once('=') {
                    Some((h, v)) if h.starts_with("--") => (format!("{h}="), v.to_owned()),
                    _ => (String::new(), a.clone()),
                };
                let placeholder = !value.is_empty()
                    && value.chars().all(|c| c.is_ascii_uppercase() || c == '_')
                    && value.len() <= 8;
                if placeholder {
                    *a = format!("{head}1");
                }
            }
            args.retain(|a| !a.is_empty());
            // `--help` parses what comes before it and stops: the check runs nothing.
            args.push("--help".into());
            let out = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
                .args(&args)
                .output()
                .expect("runs");
            n += 1;
            if !out.status.success() {
                bad.push(format!(
                    "{}: `gauntlet {line}`: {}",
                    page.display(),
                    String::from_utf8_lossy(&out.stderr)
                        .lines()
                        .next()
                        .unwrap_or("")
                ));
            }
        }
    }
    assert!(n > 50, "only {n} command lines found");
    assert!(bad.is_empty(), "{} of {n}:\n{}", bad.len(), bad.join("\n"));
}

#[test]
fn the_book_lists_the_scenarios_as_run_list_does() {
    let page = std::fs::read_to_string(root().join("docs/scenarios/README.md")).expect("readable");
    let start = page.find("$ gauntlet run --list\n").expect("the listing") + 22;
    let shown = &page[start..start + page[start..].find("```").expect("its end")];
    let out = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args(["run", "--list"])
        .output()
        .expect("runs");
    assert_eq!(shown, String::from_utf8_lossy(&out.stdout));
}

//! The README cannot drift: its verdict table and the figures it quotes are those of
//! `spacearm reproduce`, the scenario block of docs/scenarios.md is the example file itself,
//! and every file they link or name exists.

use crate::common;

use common::{repo, spacearm_in};
use serde_json::Value;

fn readme() -> String {
    std::fs::read_to_string(repo().join("README.md")).unwrap()
}

/// The metrics of a case (paper or beyond) in summary.json.
fn metrics<'a>(summary: &'a Value, name: &str) -> &'a Value {
    let all = summary["cases"].as_array().unwrap();
    let beyond = summary["beyond"].as_array().unwrap();
    &all.iter()
        .chain(beyond)
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no case {name}"))["metrics"]
}

fn worst(v: &Value) -> f64 {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .fold(0.0, f64::max)
}

/// `number` as the README shows it: the same decimals.
fn shown_as(number: f64, text: &str) -> bool {
    let decimals = text.split('.').nth(1).map_or(0, str::len);
    format!("{number:.decimals$}") == text
}

/// The number just before `unit_and_words` in `text` (e.g. "0.14" before " rad on joint 1").
fn number_before<'a>(text: &'a str, unit_and_words: &str) -> &'a str {
    let end = text
        .find(unit_and_words)
        .unwrap_or_else(|| panic!("{unit_and_words:?} not in {text:?}"));
    let start = text[..end]
        .rfind(|c: char| !(c.is_ascii_digit() || c == '.'))
        .map_or(0, |i| i + 1);
    &text[start..end]
}

#[test]
fn the_verdict_table_and_quoted_figures_are_those_of_reproduce() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = spacearm_in(dir.path(), &["reproduce", "--no-plots"]);
    assert_eq!(code, 0, "{err}");
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/reproduce/summary.json")).unwrap(),
    )
    .unwrap();
    let text = readme();
    let rows: Vec<(&str, &str)> = text
        .lines()
        .filter(|l| l.starts_with("| C"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            (cells[1], cells[2])
        })
        .collect();
    let claims = summary["claims"].as_array().unwrap();
    assert_eq!(rows.len(), claims.len(), "one row per claim");
    for ((claim, verdict), c) in rows.iter().zip(claims) {
        let id = c["id"].as_str().unwrap();
        assert!(claim.starts_with(id), "{claim} vs {id}");
        let holds = c["holds"].as_bool().unwrap();
        assert_eq!(
            verdict.starts_with("holds"),
            holds,
            "{id}: README says {verdict:?}"
        );
    }
    let row = |id: &str| rows.iter().find(|r| r.0.starts_with(id)).unwrap().1;
    let checks = [
        (
            number_before(row("C1"), " rad)"),
            worst(&metrics(&summary, "fig09-pid-ground")["rms_joint_error"]),
        ),
        (
            number_before(row("C2"), " rad on joint 1"),
            metrics(&summary, "fig10-pid-space")["final_joint_error"][0]
                .as_f64()
                .unwrap(),
        ),
        (
            number_before(row("C3"), " rad RMS on the ground"),
            worst(&metrics(&summary, "fig12-fuzzy-ground")["rms_joint_error"]),
        ),
        (
            number_before(&text, " mm RMS)"),
            1e3 * metrics(&summary, "beyond-orbit-task-space")["rms_task_error"]
                .as_f64()
                .unwrap(),
        ),
        (
            number_before(&text, " mm with the paper's base-frame references"),
            1e3 * metrics(&summary, "fig13-fuzzy-space")["rms_task_error"]
                .as_f64()
                .unwrap(),
        ),
    ];
    for (shown, value) in checks {
        assert!(
            shown_as(value, shown),
            "README shows {shown}, reproduce gives {value}"
        );
    }
    // The study's answer is quoted word for word.
    let answer = summary["study"]["answer"].as_str().unwrap();
    assert!(
        text.contains(&format!("> {answer}")),
        "README must quote the study's answer: {answer}"
    );
}

#[test]
fn the_scenario_block_is_the_example_file() {
    let text = std::fs::read_to_string(repo().join("docs/scenarios.md")).unwrap();
    let start = text.find("```toml\n").expect("a toml block") + "```toml\n".len();
    let block = &text[start..start + text[start..].find("```").unwrap()];
    let example = std::fs::read_to_string(repo().join("examples/fuzzy-space.toml")).unwrap();
    assert_eq!(
        block, example,
        "paste examples/fuzzy-space.toml into docs/scenarios.md"
    );
}

/// GitHub's heading anchors of a Markdown text: lower case, spaces to '-', punctuation dropped.
fn anchors(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix('#'))
        .map(|h| {
            h.trim_start_matches('#')
                .trim()
                .to_lowercase()
                .chars()
                .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-')
                .map(|c| if c == ' ' { '-' } else { c })
                .collect()
        })
        .collect()
}

/// Every relative link of `page` (a Markdown file of the repository) leads to a file, and to
/// one of its headings when it names one.
fn links_resolve(page: &str) {
    let path = repo().join(page);
    let dir = path.parent().unwrap().to_path_buf();
    let text = std::fs::read_to_string(&path).unwrap();
    for link in text.split("](").skip(1) {
        let target = link.split(')').next().unwrap();
        if target.starts_with("http") || target.starts_with('#') {
            continue;
        }
        let (file, anchor) = target.split_once('#').unwrap_or((target, ""));
        let linked = dir.join(file);
        assert!(linked.exists(), "{page} links {target}");
        if !anchor.is_empty() {
            let text = std::fs::read_to_string(&linked).unwrap();
            assert!(
                anchors(&text).iter().any(|s| s == anchor),
                "{page}: {file} has no heading #{anchor}"
            );
        }
    }
}

#[test]
fn every_file_the_readme_and_the_docs_link_or_name_exists() {
    links_resolve("README.md");
    links_resolve("ARCHITECTURE.md");
    for entry in std::fs::read_dir(repo().join("docs")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".md") {
            links_resolve(&format!("docs/{name}"));
        }
    }
    let text = readme();
    for word in text.split(|c: char| c.is_whitespace() || c == '`') {
        if (word.starts_with("examples/") || word.starts_with("presets/")) && word.contains('.') {
            let word = word.trim_end_matches([',', ')', '.', ':']);
            assert!(repo().join(word).exists(), "README names {word}");
        }
    }
}

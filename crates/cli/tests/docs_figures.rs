//! The README's figures in docs/figures/ are what `spacearm reproduce` draws today: each
//! figure kept there (an SVG and its PNG) must equal, byte for byte, the one a fresh
//! reproduction writes. When this fails, run `scripts/docs-figures` and commit the result.

use crate::common;

use common::{repo, spacearm};

#[test]
fn docs_figures_are_not_stale() {
    let docs = repo().join("docs/figures");
    let mut kept: Vec<String> = std::fs::read_dir(&docs)
        .unwrap()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.strip_suffix(".svg").map(String::from)
        })
        .collect();
    kept.sort();
    assert!(kept.len() >= 3, "docs/figures holds {kept:?}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rp");
    let (code, _, err) = spacearm(&["reproduce", "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let mut stale = Vec::new();
    for stem in &kept {
        for ext in ["svg", "png"] {
            let name = format!("{stem}.{ext}");
            let fresh = std::fs::read(out.join("figures").join(&name))
                .unwrap_or_else(|e| panic!("reproduce wrote no figures/{name}: {e}"));
            let committed = std::fs::read(docs.join(&name)).unwrap_or_default();
            if fresh != committed {
                stale.push(name);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale in docs/figures: {stale:?}; run scripts/docs-figures and commit the result"
    );
}

#[test]
fn every_image_the_readme_and_the_docs_show_exists() {
    // The README's images are under docs/figures/, the docs' under figures/ beside them.
    let mut pages = vec![("README.md".to_string(), "docs/figures/")];
    for entry in std::fs::read_dir(repo().join("docs")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".md") {
            pages.push((format!("docs/{name}"), "figures/"));
        }
    }
    let mut shown = Vec::new();
    for (page, prefix) in &pages {
        let text = std::fs::read_to_string(repo().join(page)).unwrap();
        for (i, _) in text.match_indices(&format!("]({prefix}")) {
            let rest = &text[i + 2..];
            let img = format!(
                "docs/figures/{}",
                &rest[prefix.len()..rest.find(')').unwrap()]
            );
            assert!(repo().join(&img).is_file(), "{page} shows missing {img}");
            shown.push(img);
        }
    }
    assert!(
        shown.iter().any(|i| i == "docs/figures/report-motion.png"),
        "{shown:?}"
    );
}

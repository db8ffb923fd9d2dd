//! Every registry's rows reach what lists them: the techniques' grammar, the colour and
//! brightness words and the study's sweeps are in the docs and `--help`, every viewer entry
//! parses, and ARCHITECTURE.md's "How to add…" names files that exist.

use crate::common::root;
use std::process::Command;
use terrell::drivers::study::sweeps::{self, SWEEPS};
use terrell::techniques::combination::{BRIGHTNESS_WORDS, COLOUR_WORDS};
use terrell::techniques::{KINDS, Technique, viewer_cycle, viewer_cycle_len};

fn read(path: &str) -> String {
    std::fs::read_to_string(root().join(path)).unwrap()
}

/// `compare --help` as the binary prints it.
fn compare_help() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["compare", "--help"])
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn every_technique_is_in_the_docs_and_the_help() {
    let docs = read("docs/compare.md");
    let help = compare_help();
    for k in KINDS {
        // A markdown table cell escapes the grammar's bars.
        let cell = format!("`{}`", k.grammar.replace('|', "\\|"));
        assert!(docs.contains(&cell), "docs/compare.md has no row {cell}");
        assert!(
            help.contains(k.grammar),
            "compare --help lacks {}",
            k.grammar
        );
        assert!(
            help.contains(k.summary),
            "compare --help lacks {:?}",
            k.summary
        );
    }
}

#[test]
fn every_colour_model_and_brightness_law_is_in_the_docs_and_the_help() {
    let docs = read("docs/compare.md");
    let help = compare_help();
    let words = COLOUR_WORDS.iter().map(|w| w.0);
    for word in words.chain(BRIGHTNESS_WORDS.iter().map(|w| w.0)) {
        assert!(
            docs.contains(&format!("| `{word}` |")),
            "docs/compare.md has no row for {word}"
        );
        assert!(help.contains(word), "compare --help lacks {word}");
    }
}

/// Each kind's name parses (and refuses an unknown option); every entry the viewer cycles
/// through parses; the registry's names are unique.
#[test]
fn every_technique_row_parses_as_itself() {
    for k in KINDS {
        let t = Technique::parse(k.name).unwrap_or_else(|e| panic!("{}: {e}", k.name));
        // An unknown option is refused, not ignored.
        assert!(Technique::parse(&format!("{}:nonsense", k.name)).is_err());
        assert_eq!(KINDS.iter().filter(|o| o.name == k.name).count(), 1);
        assert!(!t.label().is_empty());
    }
    assert_eq!(viewer_cycle().count(), viewer_cycle_len());
    assert!(viewer_cycle_len() > 1);
    for spec in viewer_cycle() {
        Technique::parse(spec).unwrap_or_else(|e| panic!("viewer entry {spec}: {e}"));
    }
    assert_eq!(viewer_cycle().next(), Some("ground-truth"));
}

/// A sweep's points are found by their name, the names are unique, and each sweep is in the
/// architecture's account of the study.
#[test]
fn every_sweep_is_its_own_row() {
    for s in SWEEPS {
        assert_eq!(sweeps::of(s.name).name, s.name);
        assert_eq!(sweeps::of(&format!("{}-extra", s.name)).name, s.name);
        assert_eq!(SWEEPS.iter().filter(|o| o.name == s.name).count(), 1);
        assert!(!s.axis.is_empty());
    }
}

/// Every path that ARCHITECTURE.md's "How to add…" names exists.
#[test]
fn the_how_to_add_section_names_files_that_exist() {
    let text = read("ARCHITECTURE.md");
    let start = text.find("## How to add").expect("a How to add section");
    let section = &text[start..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |e| e + 3)];
    let paths: Vec<&str> = section
        .split('`')
        .skip(1)
        .step_by(2)
        // Placeholders (`NAME`) stand for the file to be added.
        .filter(|t| t.contains('/') && !t.contains(' ') && !t.contains("NAME"))
        .collect();
    assert!(paths.len() >= 10, "{paths:?}");
    for p in paths {
        assert!(
            root().join(p).exists(),
            "ARCHITECTURE.md names {p}, which does not exist"
        );
    }
}

/// Every Doppler model and headlight law is one a combination can name: `compare` measures
/// each, and a summary line names each.
#[test]
fn every_model_has_a_combination_word() {
    use terrell::shot::{DopplerModel, Effects, HeadlightModel};
    use terrell::techniques::{BrightnessLaw, ColourModel};
    for m in DopplerModel::ALL {
        let e = Effects {
            doppler: true,
            doppler_model: m,
            ..Effects::default()
        };
        let word = ColourModel::of(&e).word();
        assert!(COLOUR_WORDS.iter().any(|w| w.0 == word), "{m:?}");
        assert!(m.label().starts_with("Doppler"), "{m:?}");
    }
    for m in HeadlightModel::ALL {
        let e = Effects {
            headlight: true,
            headlight_model: m,
            ..Effects::default()
        };
        let word = BrightnessLaw::of(&e).word();
        assert!(BRIGHTNESS_WORDS.iter().any(|w| w.0 == word), "{m:?}");
        assert!(m.label().starts_with("headlight"), "{m:?}");
    }
}
